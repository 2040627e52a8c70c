//! drillstring: static equilibrium and Campbell diagram of a drill string in a 3D well.
//!
//! The data flow one way, in the order of the paper's Fig. 3:
//! case → well → mesh → assembly → statics → modal basis → Campbell → outputs.
//!
//! ```text
//! let model = Model::new(Case::from_file(path)?)?;   // well, mesh, constraints
//! let statics = statics::solve(&model.case, &model.mesh, &model.dofs)?;
//! let basis = basis::ModalBasis::new(&model, &statics)?;       // Eq. 17
//! let campbell = campbell::sweep(&model, &statics, &basis)?;   // Eq. 18–20
//! ```

pub mod assembly;
pub mod banded;
pub mod basis;
pub mod campbell;
pub mod case;
pub mod contact;
pub mod element;
pub mod kind;
pub mod mesh;
pub mod modal;
pub mod output;
pub mod plot;
pub mod statics;
pub mod vec3;
pub mod well;

use assembly::DofMap;
use case::Case;
use mesh::Mesh;
use well::Well;

/// Any failure of the pipeline, with its context.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error(transparent)]
    Case(#[from] case::CaseError),
    #[error(transparent)]
    Mesh(#[from] mesh::MeshError),
    #[error(transparent)]
    Static(#[from] statics::StaticError),
    #[error(transparent)]
    Modal(#[from] modal::ModalError),
    #[error("{0}")]
    Output(String),
}

/// The discretized problem: case, well, mesh and free dofs.
#[derive(Debug, Clone)]
pub struct Model {
    pub case: Case,
    pub well: Well,
    pub mesh: Mesh,
    pub dofs: DofMap,
}

impl Model {
    pub fn new(case: Case) -> Result<Model, Error> {
        let well = Well::new(&case.stations, &case.sections);
        let mesh = Mesh::new(&case, &well)?;
        let dofs = DofMap::new(&case, &mesh);
        Ok(Model {
            case,
            well,
            mesh,
            dofs,
        })
    }

    pub fn from_file(path: &std::path::Path) -> Result<Model, Error> {
        Model::new(Case::from_file(path)?)
    }
}

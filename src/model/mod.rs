//! The discretized problem: the well trajectory and sections, the mesh of the string, the
//! free dofs and the lumped parts (MODEL.md §1–§4).

pub mod dofs;
pub mod mesh;
pub mod parts;
pub mod section;
pub mod well;

use crate::case::Case;
use crate::Error;
use dofs::DofMap;
use mesh::Mesh;
use well::Well;

/// The discretized problem: case, well, mesh and free dofs.
#[derive(Debug, Clone)]
pub struct Model {
    pub case: Case,
    pub well: Well,
    pub mesh: Mesh,
    pub dofs: DofMap,
    /// Disks, supports and stabilizer springs as nodal matrices.
    pub parts: parts::Parts,
}

impl Model {
    pub fn new(case: Case) -> Result<Model, Error> {
        let well = Well::new(&case.stations, &case.sections);
        let mesh = Mesh::new(&case, &well)?;
        let dofs = DofMap::new(&case, &mesh);
        let parts = parts::Parts::new(&case, &mesh);
        Ok(Model {
            case,
            well,
            mesh,
            dofs,
            parts,
        })
    }

    pub fn from_file(path: &std::path::Path) -> Result<Model, Error> {
        Model::new(Case::from_file(path)?)
    }
}

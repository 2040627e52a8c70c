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
pub mod parallel;
pub mod parts;
pub mod plot;
pub mod rigid;
pub mod statics;
pub mod vec3;
pub mod well;

/// glibc's malloc gives every freed block above 128 KB back to the system at once and
/// maps a new one for the next allocation, so each Newton iteration, Krylov block and
/// band assembly pays page faults on fresh memory (and, with two threads, the other
/// core's TLB flushes, which are slow in a virtual machine): on the paper case the system
/// time was 0.13 s of 0.22 s. Blocks up to 32 MB are now taken from the heap and reused,
/// and the heap keeps up to 64 MB of free memory at its top (10 km string: system time
/// 0.61 -> 0.27 s, peak memory 285 -> 291 MB; see docs/performance.md). Called once at
/// the start of a program (the CLI, the benchmark).
#[cfg(all(target_os = "linux", target_env = "gnu"))]
pub fn keep_freed_memory() {
    extern "C" {
        fn mallopt(param: i32, value: i32) -> i32;
    }
    const M_TRIM_THRESHOLD: i32 = -1;
    const M_MMAP_THRESHOLD: i32 = -3;
    // SAFETY: mallopt only sets two of the allocator's parameters, under the allocator's
    // own lock (a rejected value leaves the default).
    unsafe {
        mallopt(M_MMAP_THRESHOLD, 32 << 20);
        mallopt(M_TRIM_THRESHOLD, 64 << 20);
    }
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
pub fn keep_freed_memory() {}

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

/// The whole pipeline up to the reduced system, for callers that want every stage:
/// statics, prestressed system matrices, modal basis and its projection.
#[derive(Debug, Clone)]
pub struct Analysis {
    pub model: Model,
    pub statics: statics::StaticSolution,
    pub system: basis::SystemMatrices,
    pub basis: basis::ModalBasis,
    pub reduced: campbell::ReducedSystem,
}

impl Analysis {
    /// Runs statics, assembly, the modal basis and the reduction for a case.
    pub fn new(case: Case) -> Result<Analysis, Error> {
        let model = Model::new(case)?;
        let statics = statics::solve(&model.case, &model.mesh, &model.dofs)?;
        let system = basis::SystemMatrices::new(&model, &statics);
        let basis = basis::ModalBasis::new(&model, &system)?;
        let reduced = campbell::ReducedSystem::new(&model, &system, &basis);
        Ok(Analysis {
            model,
            statics,
            system,
            basis,
            reduced,
        })
    }

    /// The Campbell diagram over the case's speeds on `threads` workers.
    pub fn campbell(&self, threads: usize) -> Result<campbell::Campbell, Error> {
        Ok(campbell::campbell(
            &self.model,
            &self.reduced,
            &self.basis,
            threads,
            &|_, _| {},
        )?)
    }
}

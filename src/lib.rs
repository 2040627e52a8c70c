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

pub mod campbell;
pub mod case;
pub mod fe;
pub mod linalg;
pub mod modal;
pub mod model;
pub mod parallel;
pub mod pipeline;
pub mod report;
pub mod statics;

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

pub use model::Model;
pub use pipeline::Analysis;

/// Any failure of the pipeline, with its context.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error(transparent)]
    Case(#[from] case::CaseError),
    #[error(transparent)]
    Mesh(#[from] model::mesh::MeshError),
    #[error(transparent)]
    Static(#[from] statics::StaticError),
    #[error(transparent)]
    Modal(#[from] linalg::sym_eigen::ModalError),
    #[error("{0}")]
    Output(String),
}

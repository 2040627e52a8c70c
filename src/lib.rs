//! drillstring: static equilibrium and Campbell diagram of a drill string in a 3D well.
//!
//! The data flow one way, in the order of the paper's Fig. 3, one folder a stage
//! (`docs/architecture.md`):
//! case → model (well, mesh, dofs) → fe (elements, assembly, contacts) → statics →
//! modal (system matrices, basis) → campbell → report (CSV, JSON, figures).
//! [`pipeline::Run`] wires the stages once:
//!
//! ```
//! use drillstring::{case::Case, pipeline::Run};
//! use std::path::Path;
//!
//! let case = Case::from_file(Path::new("cases/friswell_5_9_1.toml"))?;
//! let mut run = Run::new(case)?; // well, mesh, constraints, lumped parts
//! run.statics()?; // static equilibrium with contacts (MODEL.md §5–§6)
//! let basis = run.modal()?; // prestressed modal basis, Eq. 17
//! assert!(basis.len() >= 8);
//! let campbell = run.campbell(Some(1), &|_, _| {})?; // Eq. 18–20 at every speed
//! assert!(!campbell.critical_speeds.is_empty());
//! # Ok::<(), drillstring::Error>(())
//! ```

pub mod buckling;
pub mod campbell;
pub mod case;
pub mod dynamics;
pub mod fatigue;
pub mod fe;
pub mod linalg;
pub mod map;
pub mod modal;
pub mod model;
pub mod parallel;
pub mod pipeline;
pub mod report;
pub mod response;
pub mod statics;
pub mod torque_drag;

pub use model::Model;
pub use pipeline::{Analysis, Run};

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
    Modal(#[from] linalg::eigen::ModalError),
    #[error(transparent)]
    Campbell(#[from] campbell::CampbellError),
    #[error(transparent)]
    Response(#[from] response::ResponseError),
    #[error(transparent)]
    Dynamics(#[from] dynamics::DynamicsError),
    #[error("{0}")]
    Fatigue(String),
    #[error("{0}")]
    Output(String),
    /// A knot of speed-dependent loads whose statics or modal basis failed.
    #[error("speed-dependent loads, knot {rpm} rpm (WOB {wob} N, TOB {tob} N.m): {message}")]
    LoadKnot {
        rpm: f64,
        wob: f64,
        tob: f64,
        message: String,
    },
    #[error(transparent)]
    Map(#[from] map::MapError),
    /// A command-line option that does not fit the case.
    #[error("{0}")]
    Input(String),
    /// A stage asked for the result of one that has not run (a bug of the caller).
    #[error("internal: the {0} stage has not run")]
    Stage(&'static str),
}

//! What can fail in the Campbell stage, and where.

use crate::linalg::quadratic::QuadraticError;
use crate::parallel::PoolError;

/// A failure of the Campbell stage (sweep, tracking, refinement), with where it failed.
#[derive(Debug, thiserror::Error)]
pub enum CampbellError {
    /// The quadratic eigenproblem (Eq. 19) of the reduced system at one speed.
    #[error("campbell: the quadratic eigenproblem at {speed_rpm} rpm failed: {source}")]
    Quadratic {
        speed_rpm: f64,
        source: QuadraticError,
    },
    /// The stage's pool of workers (a worker's panic, or a pool that could not start).
    #[error("campbell: {0}")]
    Pool(#[from] PoolError),
    /// The speeds where a real root passes through zero (`campbell::divergence`).
    #[error("campbell: the speeds where a root passes through zero could not be computed: {0}")]
    Divergence(String),
    /// A diagram with no solved speed, asked for a mode.
    #[error("campbell: the diagram has no solved speed to take a mode from")]
    NoSpeed,
    /// A track the diagram does not have.
    #[error("campbell: the diagram has no track {track} (it has {tracks})")]
    NoTrack { track: usize, tracks: usize },
    /// A solve at a speed that gave no root to follow a mode to.
    #[error("campbell: the solve at {speed_rpm} rpm gave no root to follow a mode to")]
    NoRoot { speed_rpm: f64 },
}

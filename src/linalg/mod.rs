//! Linear algebra the stages share: band matrices (one storage for real and complex scalars) and their factorizations, the
//! eigenvalues and inertia of symmetric band matrices and pencils (`eigen/`), the small quadratic eigenproblem, 3-vectors.

pub mod band;
pub mod eigen;
pub mod projection;
pub mod quadratic;
pub mod vec3;

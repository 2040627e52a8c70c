//! Linear algebra the stages share: band matrices (one storage for real and complex scalars) and their factorizations, the
//! symmetric banded eigensolver, the small quadratic eigenproblem, 3-vectors.

pub mod band;
pub mod dense_eigen;
pub mod projection;
pub mod quadratic;
pub mod sym_eigen;
pub mod vec3;

//! The buckling stage: stability of the static solution, the critical WOB, the states
//! along the string (`docs/buckling.md`).

pub mod criteria;

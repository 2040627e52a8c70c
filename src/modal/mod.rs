//! The prestressed system matrices, the pseudo-modal basis and the mode kinds
//! (MODEL.md §7, §9).

pub mod basis;
pub mod common_basis;
pub mod kind;
pub mod system;

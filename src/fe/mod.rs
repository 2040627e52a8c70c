//! Finite elements: the beam element matrices, their assembly in nodal frames, the
//! contact law (MODEL.md §3–§5).

pub mod assembly;
pub mod contact;
pub mod element;

//! drillstring: static equilibrium and Campbell diagram of a drill string in a 3D well.
//!
//! The data flow one way, in the order of the paper's Fig. 3:
//! case → well → mesh → assembly → statics → modal basis → Campbell → outputs.

pub mod assembly;
pub mod banded;
pub mod case;
pub mod element;
pub mod mesh;
pub mod vec3;
pub mod well;

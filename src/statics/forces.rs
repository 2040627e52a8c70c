//! Internal forces of a displacement: element axial forces and torques, and the
//! reaction at the top (hook load and surface torque).

use super::stiffness::StaticStiffness;
use crate::fe::assembly::{self, Coupling};
use crate::fe::contact::NodeContact;
use crate::fe::element;
use crate::model::mesh::{Element, Mesh};

/// Element axial forces and torques from a full displacement vector.
pub fn element_forces(mesh: &Mesh, coupling: Coupling, full: &[f64]) -> (Vec<f64>, Vec<f64>) {
    mesh.elements
        .iter()
        .enumerate()
        .map(|(e, el)| {
            let q = assembly::element_dofs(mesh, e, coupling, full);
            (axial_force(el, &q), element_torque(el, &q))
        })
        .unzip()
}

/// `F0 = E S (w2 - w1) / l` from the element's dofs in its own frame.
pub(super) fn axial_force(el: &Element, q: &[f64; 12]) -> f64 {
    let s = &el.section;
    s.young_modulus * s.area * (q[6 + element::W] - q[element::W]) / el.length
}

/// `T0 = G Ip (rz2 - rz1) / l` from the element's dofs in its own frame.
fn element_torque(el: &Element, q: &[f64; 12]) -> f64 {
    let s = &el.section;
    s.shear_modulus * s.polar_inertia * (q[6 + element::RZ] - q[element::RZ]) / el.length
}

/// Hook load and surface torque (MODEL.md §12): the axial force and the moment about the
/// string axis of the reaction at the top node, `K d - F_s - F_c` there, in its nodal
/// frame (`top_contact`: the top node's contact, zero when it is held on the axis; a top
/// left free laterally can touch the wall, and its axial friction and friction torque
/// then reach the hook and the rotary table like the load of any node).
pub(super) fn top_reaction(
    cache: &StaticStiffness,
    full: &[f64],
    top_axial_force: Option<f64>,
    loads: &[f64],
    top_contact: &NodeContact,
) -> (f64, f64) {
    // The top element's nodal-frame stiffness, as assembled in the Newton iterations.
    let mut nodal = cache.elastic[0];
    if let Some(f0) = top_axial_force {
        for i in 0..12 {
            for j in 0..12 {
                nodal[i][j] += f0 * cache.geometric_unit[0][i][j];
            }
        }
    }
    let mut reaction = [0.0; 6];
    for (i, r) in reaction.iter_mut().enumerate() {
        *r = (0..12).map(|j| nodal[i][j] * full[j]).sum::<f64>() - loads[i];
    }
    // The top node's frame has its z axis along the string there (downhole), so the
    // axial reaction is the tension the hook carries, whatever the inclination.
    reaction[2] -= top_contact.axial_friction;
    reaction[5] -= top_contact.friction_torque;
    (-reaction[2], reaction[5])
}

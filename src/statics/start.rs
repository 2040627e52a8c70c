//! The start of the Newton iterations: the string on the well axis, with the nodes of a
//! strongly inclined hole moved onto its low side.

use super::loads::buoyed_weight;
use crate::case::Case;
use crate::linalg::band::{BandMatrix, FactorError};
use crate::linalg::vec3;
use crate::model::dofs::DofMap;
use crate::model::mesh::Mesh;

/// The first iterate: the axial and torsional solution on the well axis (lateral dofs
/// held at 0, `k` the static stiffness with the supports), then [`low_side_start`].
pub(super) fn initial_iterate(
    case: &Case,
    mesh: &Mesh,
    dofs: &DofMap,
    k: &BandMatrix,
    loads: &[f64],
    candidates: &[bool],
) -> Result<Vec<f64>, FactorError> {
    let mut k_axis = k.clone();
    let mut rhs = dofs.restrict(loads);
    for (i, &full) in dofs.full_index.iter().enumerate() {
        if !matches!(full % 6, 2 | 5) {
            k_axis.pin(i);
            rhs[i] = 0.0;
        }
    }
    k_axis.lu()?.solve_in_place(&mut rhs);
    let mut d = rhs;
    low_side_start(case, mesh, dofs, candidates, &mut d);
    Ok(d)
}

/// Inclination above which a node starts on the low side of the hole (see
/// [`low_side_start`]).
const LOW_SIDE_INCLINATION_DEG: f64 = 60.0;

/// The neighbourhood whose widest part sets a node's low-side start (m, and nodes).
const LOW_SIDE_REACH_M: f64 = 10.0;
const LOW_SIDE_WINDOW: usize = 40;

/// Moves the start of the nodes of a strongly inclined hole onto the low side of the hole
/// (in contact, by the penetration that carries the node's lateral weight), as a soft
/// string lies there. From the well axis, the Newton step of a long, nearly horizontal
/// string with no contact yet is a sag of kilometres; the lateral step bound then cuts
/// it to 1e-7 of itself and the contacts are found a few nodes an iteration (dozens of
/// creeping iterations on an extended-reach string). Only the start changes: the
/// equilibrium is the same.
fn low_side_start(case: &Case, mesh: &Mesh, dofs: &DofMap, candidates: &[bool], d: &mut [f64]) {
    if case.loads.gravity <= 0.0 || !case.contact.enabled {
        return;
    }
    let threshold = LOW_SIDE_INCLINATION_DEG.to_radians().sin();
    for (k, node) in mesh.nodes.iter().enumerate() {
        if !candidates[k] {
            continue;
        }
        let (Some(iu), Some(iv)) = (dofs.free_index[6 * k], dofs.free_index[6 * k + 1]) else {
            continue;
        };
        // Downward vertical in the nodal frame; its lateral part points to the low side.
        let g = vec3::mul_vec(&mesh.node_frames[k], [0.0, 0.0, 1.0]);
        let lateral = (g[0] * g[0] + g[1] * g[1]).sqrt();
        if lateral < threshold {
            continue;
        }
        // Lateral weight of the half elements around the node, carried by the wall.
        let weight: f64 = mesh
            .elements
            .iter()
            .skip(k.saturating_sub(1))
            .take(2)
            .filter(|el| el.top == k || el.bottom == k)
            .map(|el| 0.5 * el.length * buoyed_weight(case, &el.section).abs())
            .sum::<f64>()
            * lateral;
        // On the line of the widest parts nearby (tool joints, stabilizer-free collars):
        // the smallest clearance within a pipe joint's length either side.
        let clearance = mesh
            .nodes
            .iter()
            .skip(k.saturating_sub(LOW_SIDE_WINDOW))
            .take(2 * LOW_SIDE_WINDOW + 1)
            .filter(|n| (n.md - node.md).abs() <= LOW_SIDE_REACH_M)
            .map(|n| n.clearance)
            .fold(node.clearance, f64::min);
        let penetration = if clearance < node.clearance {
            0.0
        } else {
            weight / case.contact.stiffness
        };
        let offset = clearance + penetration;
        d[iu] = offset * g[0] / lateral;
        d[iv] = offset * g[1] / lateral;
    }
}

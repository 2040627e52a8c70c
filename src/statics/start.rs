//! The start of the Newton iterations: the string on the well axis, with the nodes that a
//! soft string would have on the wall moved onto it.

use super::loads::buoyed_weight;
use crate::case::Case;
use crate::fe::assembly::Coupling;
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

/// The span over which a node's lateral load is judged able to bring the string onto
/// the wall (m): a few pipe joints, the distance between contacts of a string lying in a
/// hold (see [`low_side_start`]).
const SPAN_M: f64 = 30.0;

/// The neighbourhood whose widest part sets a node's start on the wall (m, and nodes).
const LOW_SIDE_REACH_M: f64 = 10.0;
const LOW_SIDE_WINDOW: usize = 40;

/// Moves the start of the nodes that a soft string would have on the wall onto it (in
/// contact, by the penetration that carries the node's lateral load), on the side the
/// soft string presses: the lateral load per length on the straight string's axis is
/// `q_n = q g_lat + T kappa`, the buoyed weight's lateral part plus the axial force `T`
/// (tension positive) times the curvature vector of the string's path (towards the
/// centre of the bend: tension pulls the string to the inside of a bend, compression
/// pushes it out). A node starts there when that load would sag a span of [`SPAN_M`]
/// held at both ends by more than the clearance, `q_n L^2 / (8 T+ + 384 EI / L^2)`.
/// From the well axis, the Newton step of a long string with no contact yet is a sag of
/// kilometres; the lateral step bound then cuts it to 1e-6 of itself and the contacts
/// are found a few nodes an iteration (hundreds of creeping iterations on a 2 km
/// 45-degree hole, issue 25). Only the start changes: the equilibrium is the same.
fn low_side_start(case: &Case, mesh: &Mesh, dofs: &DofMap, candidates: &[bool], d: &mut [f64]) {
    if !case.contact.enabled {
        return;
    }
    let full = dofs.expand(d);
    let (axial, _) = super::forces::element_forces(mesh, Coupling::AxisFollowingTorsion, &full);
    let n_el = mesh.elements.len();
    for (k, node) in mesh.nodes.iter().enumerate() {
        if !candidates[k] || n_el == 0 {
            continue;
        }
        let (Some(iu), Some(iv)) = (dofs.free_index[6 * k], dofs.free_index[6 * k + 1]) else {
            continue;
        };
        let frame = &mesh.node_frames[k];
        // The elements meeting at the node (one at an end).
        let above = k.checked_sub(1);
        let below = (k < n_el).then_some(k);
        let meeting: Vec<usize> = above.into_iter().chain(below).collect();
        let count = meeting.len() as f64;
        let tension = meeting.iter().map(|&e| axial[e]).sum::<f64>() / count;
        let weight_per_length = meeting
            .iter()
            .map(|&e| buoyed_weight(case, &mesh.elements[e].section))
            .sum::<f64>()
            / count;
        let bending = meeting
            .iter()
            .map(|&e| {
                let s = &mesh.elements[e].section;
                s.young_modulus * s.inertia
            })
            .fold(0.0, f64::max);
        let tributary: f64 = meeting.iter().map(|&e| 0.5 * mesh.elements[e].length).sum();
        // Curvature of the chords' path at the node, global.
        let curvature = match (above, below) {
            (Some(a), Some(b)) => {
                let (ta, tb) = (mesh.elements[a].frame[2], mesh.elements[b].frame[2]);
                let ds = 0.5 * (mesh.elements[a].length + mesh.elements[b].length);
                vec3::scale(vec3::sub(tb, ta), 1.0 / ds.max(1e-12))
            }
            _ => [0.0; 3],
        };
        let global = vec3::add(
            [0.0, 0.0, weight_per_length],
            vec3::scale(curvature, tension),
        );
        let local = vec3::mul_vec(frame, global);
        let load = local[0].hypot(local[1]);
        let sag =
            load * SPAN_M * SPAN_M / (8.0 * tension.max(0.0) + 384.0 * bending / (SPAN_M * SPAN_M));
        if !(load > 0.0 && sag > node.clearance) {
            continue;
        }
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
            load * tributary / case.contact.stiffness
        };
        let offset = clearance + penetration;
        d[iu] = offset * local[0] / load;
        d[iv] = offset * local[1] / load;
    }
}

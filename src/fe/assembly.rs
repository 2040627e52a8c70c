//! Assembly of element matrices into global band matrices in nodal frames, and the
//! constraints (MODEL.md §2, §4).
//!
//! Dofs are numbered node by node (`u, v, w, rx, ry, rz`), constrained dofs are removed
//! from the numbering, so every global matrix is a band of half-width at most 11.

use crate::fe::element::{Mat12, ZERO12};
use crate::linalg::band::BandMatrix;
use crate::linalg::vec3::{self, Mat3};
use crate::model::dofs::DofMap;
use crate::model::mesh::Mesh;

/// How element rotations are related to nodal rotations at a kink of the chords.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Coupling {
    /// The exact linear change of frame: the dynamic model (bending and torsion of a
    /// curved string couple, the paper's F/T coupling).
    Full,
    /// Statics: each node's spin `rz` is about its own tangent for both elements that
    /// meet there, and bending rotations put no twist into the neighbour element, so the
    /// torque follows the string's axis through the bends (MODEL.md §6).
    AxisFollowingTorsion,
}

/// The 12×12 change of frame of element `e`: `q_element = T q_nodal`, with the top node
/// in its nodal frame (its upper element's frame) and the bottom node in the element's
/// own frame (so that block is the identity).
pub fn element_transform(mesh: &Mesh, e: usize, coupling: Coupling) -> Mat12 {
    let el = &mesh.elements[e];
    // Nodal components -> global -> element components.
    let r: Mat3 = vec3::mul_transpose(&el.frame, &mesh.node_frames[el.top]);
    let mut rot = r;
    if coupling == Coupling::AxisFollowingTorsion {
        for k in 0..3 {
            rot[2][k] = 0.0;
            rot[k][2] = 0.0;
        }
        rot[2][2] = 1.0;
    }
    let bottom: Mat3 = vec3::mul_transpose(&el.frame, &mesh.node_frames[el.bottom]);
    let mut t = ZERO12;
    for i in 0..3 {
        for j in 0..3 {
            t[i][j] = r[i][j];
            t[3 + i][3 + j] = rot[i][j];
            t[6 + i][6 + j] = bottom[i][j];
            t[9 + i][9 + j] = bottom[i][j];
        }
    }
    t
}

/// Assembles `sum_e T_e^T A_e T_e` over the free dofs, where `element_matrix(e)` is the
/// element matrix in the element frame.
pub fn assemble(
    mesh: &Mesh,
    dofs: &DofMap,
    coupling: Coupling,
    mut element_matrix: impl FnMut(usize) -> Option<Mat12>,
) -> BandMatrix {
    let mut global = BandMatrix::zeros(dofs.free_count(), dofs.half_bandwidth);
    for e in 0..mesh.elements.len() {
        let Some(a) = element_matrix(e) else { continue };
        let t = element_transform(mesh, e, coupling);
        let nodal = crate::fe::element::congruence_blocks(&a, &t);
        add_element(&mut global, dofs, mesh.elements[e].top, &nodal);
    }
    global
}

/// [`assemble`] for `K` matrices at once: each element's change of frame is computed
/// once, and `element_matrices(e)` may share work between the matrices of one element
/// (its mass enters two of them, its outer-fluid terms three).
///
/// The two halves of the string are assembled on two threads (see [`crate::parallel`]):
/// the elements above the middle node write only the rows of the nodes above it, those
/// below only the rows below; the one element across it is added last.
pub fn assemble_many<const K: usize>(
    mesh: &Mesh,
    dofs: &DofMap,
    coupling: Coupling,
    element_matrices: impl Fn(usize) -> [Option<Mat12>; K] + Sync,
) -> [BandMatrix; K] {
    let mut globals: [BandMatrix; K] =
        std::array::from_fn(|_| BandMatrix::zeros(dofs.free_count(), dofs.half_bandwidth));
    // The element's nodal-frame matrices, one per global matrix.
    let nodal = |e: usize| -> [Option<Mat12>; K] {
        let matrices = element_matrices(e);
        if matrices.iter().all(|m| m.is_none()) {
            return matrices;
        }
        let t = element_transform(mesh, e, coupling);
        matrices.map(|a| a.map(|a| crate::fe::element::congruence_blocks(&a, &t)))
    };
    let middle = mesh.nodes.len() / 2;
    // Rows of the nodes above the middle node: its free dofs' count.
    let split = dofs.free_index[..6 * middle].iter().flatten().count();
    let elements = mesh.elements.len();
    let above: Vec<usize> = (0..elements)
        .filter(|&e| mesh.elements[e].top + 1 < middle)
        .collect();
    let below: Vec<usize> = (0..elements)
        .filter(|&e| mesh.elements[e].top >= middle)
        .collect();
    {
        let (mut tops, mut bottoms): (Vec<_>, Vec<_>) =
            globals.iter_mut().map(|g| g.split_rows_mut(split)).unzip();
        let add = |list: &[usize], parts: &mut [crate::linalg::band::BandRows<'_>]| {
            for &e in list {
                let idx = element_indices(dofs, mesh.elements[e].top);
                for (part, m) in parts.iter_mut().zip(nodal(e)) {
                    if let Some(m) = m {
                        part.add_block(&idx, &m);
                    }
                }
            }
        };
        crate::parallel::pair(
            dofs.free_count(),
            || add(&above, &mut tops),
            || add(&below, &mut bottoms),
        );
    }
    for e in (0..elements).filter(|&e| mesh.elements[e].top + 1 == middle) {
        for (global, m) in globals.iter_mut().zip(nodal(e)) {
            if let Some(m) = m {
                add_element(global, dofs, mesh.elements[e].top, &m);
            }
        }
    }
    globals
}

/// The free indices of the 12 dofs of the element whose top node is `top`.
fn element_indices(dofs: &DofMap, top: usize) -> [Option<usize>; 12] {
    std::array::from_fn(|i| dofs.free_index[6 * top + i])
}

/// Adds a 12×12 nodal-frame matrix of the element whose top node is `top`.
pub fn add_element(global: &mut BandMatrix, dofs: &DofMap, top: usize, nodal: &Mat12) {
    global.add_block(&element_indices(dofs, top), nodal);
}

/// The element's 12 dofs in its own frame, from a full nodal-frame vector.
pub fn element_dofs(mesh: &Mesh, e: usize, coupling: Coupling, full: &[f64]) -> [f64; 12] {
    let t = element_transform(mesh, e, coupling);
    let top = mesh.elements[e].top;
    let mut out = [0.0; 12];
    for (i, o) in out.iter_mut().enumerate() {
        *o = (0..12).map(|j| t[i][j] * full[6 * top + j]).sum();
    }
    out
}

/// Adds an element-frame load vector (12) to a full nodal-frame vector: `f += T^T f_e`.
pub fn add_element_load(
    mesh: &Mesh,
    e: usize,
    coupling: Coupling,
    load: &[f64; 12],
    full: &mut [f64],
) {
    let t = element_transform(mesh, e, coupling);
    let top = mesh.elements[e].top;
    for j in 0..12 {
        full[6 * top + j] += (0..12).map(|i| t[i][j] * load[i]).sum::<f64>();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn removing_dofs_keeps_the_band() {
        let mut fixed = vec![false; 6 * 4];
        for f in fixed.iter_mut().take(6) {
            *f = true;
        }
        let map = DofMap::from_fixed(&fixed);
        assert_eq!(map.free_count(), 18);
        assert_eq!(map.half_bandwidth, 11);
        let full = map.expand(&[1.0; 18]);
        assert_eq!(full.iter().sum::<f64>(), 18.0);
        assert_eq!(map.restrict(&full).len(), 18);
    }
}

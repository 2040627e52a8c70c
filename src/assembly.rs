//! Assembly of element matrices into global band matrices in nodal frames, and the
//! constraints (MODEL.md §2, §4).
//!
//! Dofs are numbered node by node (`u, v, w, rx, ry, rz`), constrained dofs are removed
//! from the numbering, so every global matrix is a band of half-width at most 11.

use crate::banded::BandMatrix;
use crate::case::{Case, DOF_NAMES};
use crate::element::{Mat12, ZERO12};
use crate::mesh::Mesh;
use crate::vec3::{self, Mat3};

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

/// The free (unconstrained) dofs and their numbering.
#[derive(Debug, Clone)]
pub struct DofMap {
    /// For each full dof `6 node + local`: its index among the free dofs.
    pub free_index: Vec<Option<usize>>,
    /// For each free dof: its full dof.
    pub full_index: Vec<usize>,
    /// Half bandwidth of the assembled matrices.
    pub half_bandwidth: usize,
}

impl DofMap {
    /// The constraints of the case (or the paper's defaults), plus the stabilizer gauges.
    pub fn new(case: &Case, mesh: &Mesh) -> DofMap {
        let n_nodes = mesh.nodes.len();
        let mut fixed = vec![false; 6 * n_nodes];
        let mut fix = |node: usize, dofs: &[usize]| {
            for &d in dofs {
                fixed[6 * node + d] = true;
            }
        };
        match &case.constraints {
            None => {
                fix(0, &[0, 1, 2, 3, 4, 5]);
                fix(mesh.bit_node, &[0, 1]);
            }
            Some(list) => {
                for c in list {
                    fix(crate::parts::node_of(c.at, mesh), &c.dofs);
                }
            }
        }
        // A stabilizer's gauge node is held on the axis unless its blades are given a
        // finite stiffness (then it is a spring, see `parts`).
        for (&g, &c) in mesh.gauge_nodes.iter().zip(&mesh.gauge_components) {
            if case.components[c].gauge_stiffness.is_none() {
                fix(g, &[0, 1]);
            }
        }
        DofMap::from_fixed(&fixed)
    }

    /// From a flag per full dof.
    pub fn from_fixed(fixed: &[bool]) -> DofMap {
        let mut free_index = vec![None; fixed.len()];
        let mut full_index = Vec::new();
        for (k, &f) in fixed.iter().enumerate() {
            if !f {
                free_index[k] = Some(full_index.len());
                full_index.push(k);
            }
        }
        // Element matrices couple the 12 consecutive full dofs of two nodes.
        let n_nodes = fixed.len() / 6;
        let mut half_bandwidth = 0;
        for node in 0..n_nodes.saturating_sub(1) {
            let ids: Vec<usize> = (6 * node..6 * node + 12)
                .filter_map(|k| free_index[k])
                .collect();
            if let (Some(a), Some(b)) = (ids.first(), ids.last()) {
                half_bandwidth = half_bandwidth.max(b - a);
            }
        }
        DofMap {
            free_index,
            full_index,
            half_bandwidth,
        }
    }

    pub fn free_count(&self) -> usize {
        self.full_index.len()
    }

    pub fn is_free(&self, node: usize, local: usize) -> bool {
        self.free_index[6 * node + local].is_some()
    }

    /// Full vector (zeros on constrained dofs) of a free-dof vector.
    pub fn expand(&self, free: &[f64]) -> Vec<f64> {
        let mut full = vec![0.0; self.free_index.len()];
        for (k, &f) in self.full_index.iter().enumerate() {
            full[f] = free[k];
        }
        full
    }

    /// Free-dof part of a full vector.
    pub fn restrict(&self, full: &[f64]) -> Vec<f64> {
        self.full_index.iter().map(|&f| full[f]).collect()
    }

    /// Names of the constrained dofs of a node, for summaries.
    pub fn constrained_names(&self, node: usize) -> Vec<&'static str> {
        (0..6)
            .filter(|&d| self.free_index[6 * node + d].is_none())
            .map(|d| DOF_NAMES[d])
            .collect()
    }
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
        let nodal = crate::element::congruence_blocks(&a, &t);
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
        matrices.map(|a| a.map(|a| crate::element::congruence_blocks(&a, &t)))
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
        let add = |list: &[usize], parts: &mut [crate::banded::BandRows<'_>]| {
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

//! The degrees of freedom: their numbering without the constrained ones, and the kind
//! (flexural, torsional, longitudinal) a mode or a dof belongs to.
//!
//! Dofs are numbered node by node (`u, v, w, rx, ry, rz`), constrained dofs are removed
//! from the numbering, so every global matrix is a band of half-width at most 11.

use crate::case::{Case, DOF_NAMES};
use crate::model::mesh::Mesh;

/// F, T or L.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Kind {
    Flexural,
    Torsional,
    Longitudinal,
}

impl Kind {
    pub fn letter(self) -> &'static str {
        match self {
            Kind::Flexural => "F",
            Kind::Torsional => "T",
            Kind::Longitudinal => "L",
        }
    }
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
    /// The constraints of the case, plus the stabilizer gauges. Without `[[constraints]]`
    /// the paper's defaults for the case's operation: the top node clamped, and the bit
    /// node's `u, v` held when the bit is on bottom (`StaticSettings::bit_on_bottom`); off
    /// bottom the bit is free and meets the wall through the contact law. A constraint
    /// the case lists (`at = "bit"` included) holds in every operation.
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
                if case.statics.bit_on_bottom(&case.loads) {
                    fix(mesh.bit_node, &[0, 1]);
                }
            }
            Some(list) => {
                for c in list {
                    fix(mesh.node_at(c.at), &c.dofs);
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

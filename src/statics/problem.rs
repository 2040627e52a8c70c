//! The static problem on the free dofs: contact forces, the residual
//! `K d - F_s - F_c(d)` and the contact part of its Jacobian.

use crate::fe::contact::{ContactLaw, NodeContact};
use crate::linalg::band::BandMatrix;
use crate::model::dofs::DofMap;
use crate::model::mesh::Mesh;

/// One evaluation of the contact forces at every candidate node.
pub(super) struct ContactState {
    pub(super) nodes: Vec<NodeContact>,
}

/// The static problem: the mesh and its free dofs, which nodes may touch the wall (and
/// their friction coefficients), and the loads `F_s` (full vector) with their norm on the
/// free dofs.
pub(super) struct Problem<'a> {
    pub(super) mesh: &'a Mesh,
    pub(super) dofs: &'a DofMap,
    pub(super) candidates: Vec<bool>,
    /// Circumferential friction coefficient of each node (`mu` times the operation's
    /// circumferential share).
    pub(super) friction: Vec<f64>,
    /// The fraction of each node's circumferential friction whose lateral push acts
    /// (1, but where a rotating buckled string cannot hold it: `buckled`); its torque
    /// always acts in full.
    pub(super) push: Vec<f64>,
    /// Signed axial friction coefficient of each node (`mu` times the axial share,
    /// downhole positive).
    pub(super) axial_friction: Vec<f64>,
    pub(super) loads: Vec<f64>,
    pub(super) load_norm: f64,
}

impl Problem<'_> {
    pub(super) fn contacts(&self, law: &ContactLaw, full: &[f64]) -> ContactState {
        let mut state = ContactState { nodes: Vec::new() };
        self.contacts_into(law, full, &mut state);
        state
    }

    /// [`Problem::contacts`] into `state`, reusing its storage.
    pub(super) fn contacts_into(&self, law: &ContactLaw, full: &[f64], state: &mut ContactState) {
        let count = self.mesh.nodes.len();
        state.nodes.resize(count, NodeContact::default());
        let evaluate = |first: usize, out: &mut [NodeContact]| {
            for (k, c) in (first..).zip(out.iter_mut()) {
                let node = &self.mesh.nodes[k];
                *c = if self.candidates[k] {
                    law.evaluate_split(
                        full[6 * k],
                        full[6 * k + 1],
                        node.clearance,
                        [
                            self.push[k] * self.friction[k],
                            self.friction[k],
                            self.axial_friction[k],
                        ],
                        node.outer_radius,
                    )
                } else {
                    NodeContact::default()
                };
            }
        };
        let half = count / 2;
        let (top, bottom) = state.nodes.split_at_mut(half);
        crate::parallel::pair(
            self.mesh.dof_count(),
            || evaluate(0, top),
            || evaluate(half, bottom),
        );
    }

    /// Residual `K d - F_s - F_c(d)` on the free dofs.
    pub(super) fn residual(&self, k: &BandMatrix, d: &[f64], state: &ContactState) -> Vec<f64> {
        let mut r = vec![0.0; d.len()];
        self.residual_into(k, d, state, &mut r);
        r
    }

    /// [`Problem::residual`] into `r` (the length of `d`).
    pub(super) fn residual_into(
        &self,
        k: &BandMatrix,
        d: &[f64],
        state: &ContactState,
        r: &mut [f64],
    ) {
        k.mul_vec_into(d, r);
        for (ri, &full) in r.iter_mut().zip(&self.dofs.full_index) {
            *ri -= self.loads[full];
        }
        for (node, c) in state.nodes.iter().enumerate() {
            if !self.candidates[node] {
                continue;
            }
            for (a, value) in [
                (0usize, c.force[0]),
                (1, c.force[1]),
                (2, c.axial_friction),
                (5, c.friction_torque),
            ] {
                if let Some(i) = self.dofs.free_index[6 * node + a] {
                    r[i] -= value;
                }
            }
        }
    }

    /// The round-off floor of the residual (absolute, N): `sqrt(2b + 1) eps || |K| |d| +
    /// |F_s| + |F_c| ||`. A row of `K d - F` sums up to `2b + 1` products, each exact to
    /// `eps` of its size, and `d` itself is known only to `eps` of each component: no
    /// iterate, and no evaluation of the residual, can do better than `eps |K| |d|` in
    /// each row (Higham, *Accuracy and Stability of Numerical Algorithms*, §3.1 and the
    /// `sqrt(n)` rule of thumb of §3.6 for the sum of `n` independent rounding errors).
    /// A residual below it is a backward error of rounding size (Rigal and Gaches): the
    /// iterate is the exact equilibrium of data perturbed by a few ulps.
    pub(super) fn residual_floor(&self, k: &BandMatrix, d: &[f64], state: &ContactState) -> f64 {
        let b = k.half_bandwidth();
        let n = d.len();
        let mut size: Vec<f64> = (0..n)
            .map(|i| {
                let (j0, j1) = (i.saturating_sub(b), (i + b).min(n.saturating_sub(1)));
                (j0..=j1).map(|j| (k.get(i, j) * d[j]).abs()).sum::<f64>()
                    + self.loads[self.dofs.full_index[i]].abs()
            })
            .collect();
        for (node, c) in state.nodes.iter().enumerate() {
            if !self.candidates[node] {
                continue;
            }
            for (a, value) in [
                (0usize, c.force[0]),
                (1, c.force[1]),
                (2, c.axial_friction),
                (5, c.friction_torque),
            ] {
                if let Some(i) = self.dofs.free_index[6 * node + a] {
                    size[i] += value.abs();
                }
            }
        }
        ((2 * b + 1) as f64).sqrt() * f64::EPSILON * Self::norm(&size)
    }

    /// The contact part of the Jacobian `K - dF_c/dd`: the entries `-dF_c/dd` to add to
    /// `K`, each `(row, column)` at most once (the factorization adds them to its copy of
    /// `K`, which saves a copy of the whole matrix).
    pub(super) fn jacobian_contact_terms(
        &self,
        state: &ContactState,
        terms: &mut Vec<(usize, usize, f64)>,
    ) {
        terms.clear();
        for (node, c) in state.nodes.iter().enumerate() {
            if !self.candidates[node] {
                continue;
            }
            let idx = |a: usize| self.dofs.free_index[6 * node + a];
            for a in 0..2 {
                for b in 0..2 {
                    if let (Some(ia), Some(ib)) = (idx(a), idx(b)) {
                        terms.push((ia, ib, -c.force_jacobian[a][b]));
                    }
                }
                if let (Some(it), Some(ib)) = (idx(5), idx(a)) {
                    terms.push((it, ib, -c.torque_gradient[a]));
                }
                if c.axial_gradient[a] != 0.0 {
                    if let (Some(iw), Some(ib)) = (idx(2), idx(a)) {
                        terms.push((iw, ib, -c.axial_gradient[a]));
                    }
                }
            }
        }
    }

    pub(super) fn norm(v: &[f64]) -> f64 {
        crate::linalg::band::dot(v, v).sqrt()
    }

    /// The nodes with the largest residual, for messages.
    pub(super) fn worst_nodes(&self, r: &[f64]) -> String {
        let mut per_node = vec![0.0; self.mesh.nodes.len()];
        for (i, &full) in self.dofs.full_index.iter().enumerate() {
            per_node[full / 6] += r[i] * r[i];
        }
        let mut order: Vec<usize> = (0..per_node.len()).collect();
        order.sort_by(|&a, &b| per_node[b].total_cmp(&per_node[a]));
        order
            .iter()
            .take(3)
            .map(|&n| {
                format!(
                    "node {} (MD {:.1} m, residual {:.3e} N)",
                    n,
                    self.mesh.nodes[n].md,
                    per_node[n].sqrt()
                )
            })
            .collect::<Vec<_>>()
            .join(", ")
    }
}

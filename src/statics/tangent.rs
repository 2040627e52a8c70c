//! The symmetric tangent stiffness of the static problem at an equilibrium (MODEL.md §12,
//! "stability of a static solution"): `K_a + K_GF(F0) + K_b`, with the supports and the
//! grounding springs of the rigid motions nothing holds, in the static coupling
//! (axis-following torsion). Its inertia (`crate::linalg::eigen`) says whether the
//! equilibrium is stable; along the axial forces of another load it is the pencil whose
//! critical factor is the critical WOB (`crate::buckling`).

use super::problem::Problem;
use crate::fe::contact::NodeContact;
use crate::linalg::band::{BandMatrix, ScaledSum};
use crate::linalg::eigen::Pencil;

/// `K_a + K_b` at a state and the positions of `sum_e F_e K_GF^e(1)`.
#[derive(Debug, Clone)]
pub struct StaticTangent {
    /// `K_a`, the supports, the grounding springs and the symmetric contact tangent.
    base: BandMatrix,
    geometric: ScaledSum,
    /// Free index of the bit's axial dof (`None` when it is constrained).
    pub bit_axial: Option<usize>,
}

impl StaticTangent {
    /// `elastic`: `K_a` with supports and grounds; `contacts`: the state's contacts.
    pub(super) fn new(
        problem: &Problem,
        elastic: &BandMatrix,
        geometric: ScaledSum,
        contacts: &[NodeContact],
    ) -> StaticTangent {
        let mut base = elastic.clone();
        add_contact_tangent(problem, contacts, &mut base);
        StaticTangent {
            base,
            geometric,
            bit_axial: problem.dofs.free_index[6 * problem.mesh.bit_node + 2],
        }
    }

    /// `K_a + K_b + sum_e axial_e K_GF^e(1)`.
    pub fn at(&self, axial: &[f64]) -> BandMatrix {
        let mut out = BandMatrix::zeros(self.base.size(), self.base.half_bandwidth());
        self.geometric.evaluate(&self.base, axial, &mut out);
        out
    }

    /// `sum_e axial_e K_GF^e(1)` alone, without `K_a + K_b`: the part of the tangent a
    /// load adds (`at(dead + lambda unit) = at(dead) + lambda geometric_at(unit)`).
    pub fn geometric_at(&self, axial: &[f64]) -> BandMatrix {
        let zero = BandMatrix::zeros(self.base.size(), self.base.half_bandwidth());
        let mut out = zero.clone();
        self.geometric.evaluate(&zero, axial, &mut out);
        out
    }

    pub fn size(&self) -> usize {
        self.base.size()
    }

    /// The tangent along the load path `dead + lambda unit` of the axial forces, as the
    /// affine pencil `K(lambda) = at(dead + lambda unit) = K(0) + lambda K1` whose
    /// critical factor is the critical load (`K1 = geometric_at(unit)`).
    pub fn pencil<'a>(
        &'a self,
        dead: &'a [f64],
        unit: &'a [f64],
    ) -> Pencil<impl Fn(f64) -> BandMatrix + 'a> {
        Pencil {
            at: move |lambda: f64| {
                let axial: Vec<f64> = (dead.iter().zip(unit))
                    .map(|(d, u)| d + lambda * u)
                    .collect();
                self.at(&axial)
            },
            k1: self.geometric_at(unit),
        }
    }
}

/// The symmetric part of the normal contact tangent `-dFn/d(u, v)` of every candidate
/// node (friction, which makes the Jacobian non-symmetric, is left out: it does no work
/// in a static perturbation about the axis of the hole).
fn add_contact_tangent(problem: &Problem, contacts: &[NodeContact], k: &mut BandMatrix) {
    for (node, c) in contacts.iter().enumerate() {
        if !problem.candidates[node] {
            continue;
        }
        let idx = |a: usize| problem.dofs.free_index[6 * node + a];
        for a in 0..2 {
            for b in 0..2 {
                if let (Some(i), Some(j)) = (idx(a), idx(b)) {
                    let s = 0.5 * (c.normal_stiffness[a][b] + c.normal_stiffness[b][a]);
                    k.add(i, j, s);
                }
            }
        }
    }
}

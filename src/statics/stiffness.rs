//! The static stiffness: `K_a`, and the element matrices from which `K(F0) = K_a +
//! K_GF(F0)` is formed at every Newton iteration.

use super::forces::axial_force;
use crate::fe::assembly::{self, Coupling};
use crate::fe::element;
use crate::linalg::band::{BandMatrix, ScaledSum};
use crate::model::dofs::DofMap;
use crate::model::mesh::Mesh;

/// `K_a` in the given coupling.
pub fn stiffness(mesh: &Mesh, dofs: &DofMap, coupling: Coupling) -> BandMatrix {
    StaticStiffness::new(mesh, coupling).assemble(mesh, dofs)
}

/// The element stiffnesses of the static problem in nodal frames, computed once:
/// `K(F0) = K_a + sum_e F0_e K_GF^e(1)` is then formed at every Newton iteration by
/// additions only (see [`StaticStiffness::geometric`]).
pub(super) struct StaticStiffness {
    transforms: Vec<element::Mat12>,
    /// `K_a^e` of each element in nodal frames.
    pub(super) elastic: Vec<element::Mat12>,
    /// `K_GF^e(1)` of each element in nodal frames.
    pub(super) geometric_unit: Vec<element::Mat12>,
}

impl StaticStiffness {
    pub(super) fn new(mesh: &Mesh, coupling: Coupling) -> StaticStiffness {
        let transforms: Vec<element::Mat12> = (0..mesh.elements.len())
            .map(|e| assembly::element_transform(mesh, e, coupling))
            .collect();
        let elastic = mesh
            .elements
            .iter()
            .zip(&transforms)
            .map(|(el, t)| {
                element::congruence_blocks(&element::stiffness(&el.section, el.length), t)
            })
            .collect();
        let geometric_unit = mesh
            .elements
            .iter()
            .zip(&transforms)
            .map(|(el, t)| {
                element::congruence_blocks(&element::geometric_stiffness_axial(el.length, 1.0), t)
            })
            .collect();
        StaticStiffness {
            transforms,
            elastic,
            geometric_unit,
        }
    }

    /// `K_a` (the tension stiffening is added by [`StaticStiffness::geometric`]).
    pub(super) fn assemble(&self, mesh: &Mesh, dofs: &DofMap) -> BandMatrix {
        let mut k = BandMatrix::zeros(dofs.free_count(), dofs.half_bandwidth);
        for (el, m) in mesh.elements.iter().zip(&self.elastic) {
            assembly::add_element(&mut k, dofs, el.top, m);
        }
        k
    }

    /// `sum_e F0_e K_GF^e(1)` with its positions in the band found once: at each Newton
    /// iteration `K(F0)` is `K_a` (with the supports) plus this sum for the new `F0`.
    pub(super) fn geometric(&self, mesh: &Mesh, dofs: &DofMap, shape: &BandMatrix) -> ScaledSum {
        let entries = mesh.elements.iter().enumerate().flat_map(move |(e, el)| {
            let g = &self.geometric_unit[e];
            let idx: [Option<usize>; 12] = std::array::from_fn(|i| dofs.free_index[6 * el.top + i]);
            (0..12).flat_map(move |i| {
                (0..12).filter_map(move |j| match (idx[i], idx[j]) {
                    (Some(gi), Some(gj)) if g[i][j] != 0.0 => Some((gi, gj, e, g[i][j])),
                    _ => None,
                })
            })
        });
        ScaledSum::new(shape, entries)
    }

    /// Adds to `jacobian` the part of the tangent of `K(F0(d)) d` that comes from `F0`
    /// depending on `d`: `sum_e (K_GF^e(1) d_e) (dF0_e / dd_e)^T`, with `F0_e = E S (w2 -
    /// w1) / l` linear in the element's dofs. With it the Jacobian of the residual is
    /// exact (not symmetric); without it Newton converges only linearly, at a rate that
    /// grows with the lateral displacement (docs/robustness.md).
    pub(super) fn add_tension_tangent(
        &self,
        mesh: &Mesh,
        dofs: &DofMap,
        full: &[f64],
        jacobian: &mut BandMatrix,
    ) {
        for (e, el) in mesh.elements.iter().enumerate() {
            let top = 6 * el.top;
            let d_e = &full[top..top + 12];
            let g = &self.geometric_unit[e];
            let t = &self.transforms[e];
            let lateral: [f64; 12] =
                std::array::from_fn(|i| (0..12).map(|j| g[i][j] * d_e[j]).sum());
            let s = &el.section;
            let axial = s.young_modulus * s.area / el.length;
            let gradient: [f64; 12] =
                std::array::from_fn(|j| axial * (t[6 + element::W][j] - t[element::W][j]));
            let block: element::Mat12 =
                std::array::from_fn(|i| std::array::from_fn(|j| lateral[i] * gradient[j]));
            assembly::add_element(jacobian, dofs, el.top, &block);
        }
    }

    /// Element axial forces (`E S (w2 - w1) / l`) of a full displacement vector (each
    /// half of the string on its own thread).
    pub(super) fn axial_forces(&self, mesh: &Mesh, full: &[f64]) -> Vec<f64> {
        let forces = |range: std::ops::Range<usize>| -> Vec<f64> {
            mesh.elements[range.clone()]
                .iter()
                .zip(&self.transforms[range])
                .map(|(el, t)| {
                    // Only the two axial dofs of the element frame are needed.
                    let top = 6 * el.top;
                    let mut q = [0.0; 12];
                    for i in [element::W, 6 + element::W] {
                        q[i] = (0..12).map(|j| t[i][j] * full[top + j]).sum();
                    }
                    axial_force(el, &q)
                })
                .collect()
        };
        let (count, half) = (mesh.elements.len(), mesh.elements.len() / 2);
        let (mut top, bottom) =
            crate::parallel::pair(mesh.dof_count(), || forces(0..half), || forces(half..count));
        top.extend(bottom);
        top
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::Case;
    use crate::model::Model;
    use std::path::Path;

    /// `R(d) = K(F0(d)) d` is quadratic in `d`, so its central difference is exact up to
    /// rounding: `J v = K(F0(d)) v + sum_e (K_GF^e(1) d_e)(dF0_e/dd_e . v_e)` must match
    /// `(R(d + v) - R(d - v)) / 2` to rounding (measured 1.5e-14 of it; bound 1e-10), on
    /// the paper's S well (1811 elements, kinked chords) with a metre of lateral and a
    /// centimetre of axial displacement; without the tangent the mismatch is 42 %.
    #[test]
    fn tension_tangent_matches_central_differences() {
        let text = std::fs::read_to_string("cases/paper_s_well.toml").expect("case file");
        let case = Case::from_str_in(&text, Path::new("paper_s_well.toml"), Path::new("cases"))
            .expect("valid case");
        let model = Model::new(case).expect("mesh");
        let (mesh, dofs) = (&model.mesh, &model.dofs);
        let cache = StaticStiffness::new(mesh, Coupling::AxisFollowingTorsion);
        let k_a = cache.assemble(mesh, dofs);
        let sum = cache.geometric(mesh, dofs, &k_a);
        let n = dofs.free_count();
        let d: Vec<f64> = (0..n)
            .map(|i| match dofs.full_index[i] % 6 {
                0 | 1 => (0.01 * i as f64).sin(),
                2 => 1e-2 * (0.003 * i as f64).cos(),
                _ => 1e-3 * (0.02 * i as f64).sin(),
            })
            .collect();
        let v: Vec<f64> = (0..n).map(|i| 1e-3 * (0.7 * i as f64).cos()).collect();
        let residual = |x: &[f64]| {
            let mut k = BandMatrix::zeros(n, dofs.half_bandwidth);
            sum.evaluate(&k_a, &cache.axial_forces(mesh, &dofs.expand(x)), &mut k);
            k.mul_vec(x)
        };
        let plus: Vec<f64> = d.iter().zip(&v).map(|(a, b)| a + b).collect();
        let minus: Vec<f64> = d.iter().zip(&v).map(|(a, b)| a - b).collect();
        let difference: Vec<f64> = residual(&plus)
            .iter()
            .zip(residual(&minus))
            .map(|(p, m)| 0.5 * (p - m))
            .collect();
        let mut frozen = BandMatrix::zeros(n, dofs.half_bandwidth);
        sum.evaluate(
            &k_a,
            &cache.axial_forces(mesh, &dofs.expand(&d)),
            &mut frozen,
        );
        let mut exact = frozen.clone();
        cache.add_tension_tangent(mesh, dofs, &dofs.expand(&d), &mut exact);
        let norm = |x: &[f64]| x.iter().map(|a| a * a).sum::<f64>().sqrt();
        let error = |j: &BandMatrix| {
            let jv = j.mul_vec(&v);
            let e: Vec<f64> = jv.iter().zip(&difference).map(|(a, b)| a - b).collect();
            norm(&e) / norm(&difference)
        };
        assert!(error(&exact) < 1e-10, "exact tangent: {:e}", error(&exact));
        assert!(error(&frozen) > 0.1, "frozen tangent: {:e}", error(&frozen));
    }
}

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

//! From a complex displacement to what the engineer reads at every node (MODEL.md §12):
//! the orbit's major semi-axis, the bending moment from the element end forces and the
//! alternating bending stress.
//!
//! - A pair of complex amplitudes `(A_x, A_y)` of two perpendicular components traces an
//!   ellipse whose major semi-axis is `(|A_x + i A_y| + |conj(A_x) + i conj(A_y)|) / 2`
//!   (its forward and backward circular parts added).
//! - The end forces of element `e` in nodal frames are `g_e = T_eᵀ K_a,e T_e x_e`. At a node
//!   between two elements the internal bending moment is `g_e[rx, ry]` at the upper
//!   element's bottom end and `−g_{e+1}[rx, ry]` at the lower element's top end (both in
//!   the node's frame); their mean is taken (they differ by the inertia of the elements,
//!   which vanishes with the mesh). End nodes take their one element's value.
//! - The stress is `σ = |M| R / I`, with the larger `R / I` of the elements that meet at
//!   the node.

use crate::fe::assembly::{self, Coupling};
use crate::fe::element::{self, Mat12};
use crate::Model;
use faer::c64;

/// Amplitudes of one harmonic response at every node (0-peak).
#[derive(Debug, Clone, PartialEq)]
pub struct NodeAmplitudes {
    /// m: major semi-axis of the lateral orbit.
    pub lateral: Vec<f64>,
    /// N·m: major semi-axis of the bending moment's path.
    pub bending_moment: Vec<f64>,
    /// Pa.
    pub bending_stress: Vec<f64>,
    /// Degrees: arg of the `u` amplitude minus the force's phase φ, in (−180, 180].
    pub phase_deg: Vec<f64>,
    /// m: axial amplitude at the bit.
    pub bit_axial: f64,
    /// rad: twist amplitude at the bit.
    pub bit_torsional: f64,
}

/// Major semi-axis of the ellipse `Re((a, b) e^{iωt})`.
pub fn major_semi_axis(a: c64, b: c64) -> f64 {
    let i = c64::new(0.0, 1.0);
    0.5 * ((a + i * b).norm() + (a.conj() + i * b.conj()).norm())
}

/// The per-element data of the recovery, computed once.
pub struct Recovery {
    /// `T_eᵀ K_a,e T_e` of each element (nodal frames).
    stiffness: Vec<Mat12>,
    /// Largest `R / I` of the elements at each node (1/m³).
    section_modulus_inverse: Vec<f64>,
}

impl Recovery {
    pub fn new(model: &Model) -> Recovery {
        let mesh = &model.mesh;
        let stiffness = (0..mesh.elements.len())
            .map(|e| {
                let el = &mesh.elements[e];
                let t = assembly::element_transform(mesh, e, Coupling::Full);
                element::congruence_blocks(&element::stiffness(&el.section, el.length), &t)
            })
            .collect();
        let mut section_modulus_inverse = vec![0.0f64; mesh.nodes.len()];
        for el in &mesh.elements {
            let r = el.section.outer_radius / el.section.inertia;
            for node in [el.top, el.bottom] {
                section_modulus_inverse[node] = section_modulus_inverse[node].max(r);
            }
        }
        Recovery {
            stiffness,
            section_modulus_inverse,
        }
    }

    /// The amplitudes of the free-dof response `x` to a force of phase `phase_deg`.
    pub fn amplitudes(&self, model: &Model, x: &[c64], phase_deg: f64) -> NodeAmplitudes {
        let mesh = &model.mesh;
        let nodes = mesh.nodes.len();
        let mut full = vec![c64::new(0.0, 0.0); mesh.dof_count()];
        for (k, &f) in model.dofs.full_index.iter().enumerate() {
            full[f] = x[k];
        }
        // Bending moments (rx, ry) at each node, summed from the elements meeting there.
        let mut moment = vec![[c64::new(0.0, 0.0); 2]; nodes];
        let mut count = vec![0u32; nodes];
        for (e, k) in self.stiffness.iter().enumerate() {
            let el = &mesh.elements[e];
            let xe = &full[6 * el.top..6 * el.top + 12];
            let g = |row: usize| -> c64 { k[row].iter().zip(xe).map(|(a, b)| b * *a).sum() };
            moment[el.top][0] -= g(3);
            moment[el.top][1] -= g(4);
            moment[el.bottom][0] += g(9);
            moment[el.bottom][1] += g(10);
            count[el.top] += 1;
            count[el.bottom] += 1;
        }
        let mut out = NodeAmplitudes {
            lateral: Vec::with_capacity(nodes),
            bending_moment: Vec::with_capacity(nodes),
            bending_stress: Vec::with_capacity(nodes),
            phase_deg: Vec::with_capacity(nodes),
            bit_axial: full[6 * mesh.bit_node + 2].norm(),
            bit_torsional: full[6 * mesh.bit_node + 5].norm(),
        };
        for node in 0..nodes {
            let (u, v) = (full[6 * node], full[6 * node + 1]);
            out.lateral.push(major_semi_axis(u, v));
            let share = 1.0 / f64::from(count[node].max(1));
            let m = major_semi_axis(moment[node][0] * share, moment[node][1] * share);
            out.bending_moment.push(m);
            out.bending_stress
                .push(m * self.section_modulus_inverse[node]);
            out.phase_deg.push(phase_of(u, phase_deg));
        }
        out
    }
}

/// `arg(u) − φ` in degrees, in (−180, 180]; 0 for a zero amplitude.
fn phase_of(u: c64, phase_deg: f64) -> f64 {
    if u.norm() == 0.0 {
        return 0.0;
    }
    let mut p = u.arg().to_degrees() - phase_deg;
    while p > 180.0 {
        p -= 360.0;
    }
    while p <= -180.0 {
        p += 360.0;
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn major_semi_axis_of_lines_circles_and_ellipses() {
        let c = |re, im| c64::new(re, im);
        // A line along x: u = 2 cos ωt.
        assert!((major_semi_axis(c(2.0, 0.0), c(0.0, 0.0)) - 2.0).abs() < 1e-15);
        // A forward circle of radius 3: u = 3 cos, v = 3 sin (V = −3i).
        assert!((major_semi_axis(c(3.0, 0.0), c(0.0, -3.0)) - 3.0).abs() < 1e-15);
        // An ellipse u = 2 cos, v = 1 sin: semi-axes 2 and 1.
        assert!((major_semi_axis(c(2.0, 0.0), c(0.0, -1.0)) - 2.0).abs() < 1e-15);
        // A line at 45°, sampled: the largest distance from the centre over a period.
        let (a, b) = (c(1.0, 0.5), c(1.0, 0.5));
        let sampled = (0..10000)
            .map(|k| {
                let t = c64::from_polar(1.0, k as f64 * 2.0 * std::f64::consts::PI / 10000.0);
                ((a * t).re.powi(2) + (b * t).re.powi(2)).sqrt()
            })
            .fold(0.0, f64::max);
        assert!((major_semi_axis(a, b) - sampled).abs() < 1e-6);
    }

    #[test]
    fn phase_is_wrapped_and_relative_to_the_force() {
        assert!((phase_of(c64::new(0.0, -1.0), 0.0) + 90.0).abs() < 1e-12);
        assert!((phase_of(c64::new(-1.0, -1e-9), 90.0) - 90.0).abs() < 1e-6);
        assert_eq!(phase_of(c64::new(0.0, 0.0), 30.0), 0.0);
    }
}

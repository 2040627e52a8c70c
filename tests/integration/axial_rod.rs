//! # Longitudinal vibration of a fixed–free rod
//!
//! **Reference.** The clamped–free bar: S. S. Rao, *Vibration of Continuous Systems*,
//! 2nd ed., Wiley 2019, §9.3 (longitudinal vibration of a bar fixed at one end and free at
//! the other), or any text on the 1D wave equation `rho u_tt = E u_zz`:
//! `f_n = (2n - 1) c / (4 L)`, `c = sqrt(E / rho)`. The finite-element answer itself is
//! also known in closed form (the dispersion relation of a uniform chain of linear
//! elements with consistent mass, e.g. T. J. R. Hughes, *The Finite Element Method*,
//! Dover 2000, §9.2; derived below).
//!
//! **Goal.** The axial part of the element (MODEL.md §3: `E S / l` and the consistent mass
//! `rho S l / 6 [2, 1; 1, 2]`) and the whole pipeline that carries it (case → mesh →
//! statics → prestressed basis → mode kinds): the three lowest longitudinal modes of the
//! basis, picked by their kind (Eq. 20), must be the rod's, and converge as h².
//!
//! **Sketch** (a straight vertical "well", node 0 at the top):
//!
//! ```text
//!   ///////  node 0, MD 0: all six dofs fixed (clamped)
//!      |
//!      |     solid steel rod, D = 0.2 m, L = 5 m, N equal elements
//!      |
//!      o     bit node, MD 5 m: free
//! ```
//!
//! **Boundary conditions.** Top: u, v, w, rx, ry, rz fixed. Bottom: free. Gravity 0, no
//! fluid, no contact, no WOB/TOB, so there is no prestress and the basis pencil is
//! `(K_a, M_a)`. Lateral and torsional modes are in the basis too (26 of them lie below
//! the third longitudinal mode, which is basis mode 27 on every mesh used); the
//! longitudinal ones are those of kind `L`, and each has all its energy in `w`
//! (`N_L = 2`).
//!
//! **Parameters.** E = 2.1e11 Pa, rho = 7860 kg/m³, nu = 0.3; L = 5 m; c = 5168.90 m/s.
//!
//! **Expected numbers.**
//!
//! - Continuum: f_1, f_2, f_3 = c/(4L) × (1, 3, 5) = 258.445, 775.335, 1292.225 Hz.
//! - Finite elements, N elements of length h = L/N: a mode `w_j = sin(j theta)` of the
//!   interior equation `E S / h (2 - 2 cos theta) = w² rho S h / 6 (4 + 2 cos theta)`
//!   satisfies the free end (a symmetry plane of a fixed–fixed rod of 2N elements) when
//!   `theta_n = (2n - 1) pi / (2N)`, so exactly
//!   `f_n^h = (c / (2 pi h)) sqrt(6 (1 - cos theta_n) / (2 + cos theta_n))`.
//!   Its error `f_n^h / f_n - 1 = theta_n² / 24 + O(theta_n⁴)`: 1.03e-3, 9.28e-3, 2.59e-2
//!   on 10 elements, 1.61e-5, 1.45e-4, 4.02e-4 on 80 elements; each halving of h
//!   divides it by 4.001 to 4.017 (n = 3, from 10 to 20 elements, is the farthest from 4).
//!
//! **Tolerances and why.**
//!
//! - Basis frequency against the exact FE value: 1e-9 relative. The axial problem of a
//!   straight string is uncoupled from bending and torsion (all frames are the identity),
//!   so the only error is the eigensolver's; its Ritz values are accurate to the square of
//!   its residual tolerance 1e-6 (src/linalg/eigen/krylov.rs), far below 1e-9.
//! - Continuum on 80 elements: 0.1 % (the brief); the expected error is 4.0e-4 at n = 3.
//! - Convergence: the ratio of errors between N and 2N elements within 4 ± 0.05: the
//!   O(theta⁴) term moves it from 4 by at most 0.017 on these meshes.

use crate::common;

use common::{StraightPipe, CLAMPED_TOP};
use drillstring::model::dofs::Kind;

const LENGTH: f64 = 5.0;
const DIAMETER: f64 = 0.2;
const DENSITY: f64 = 7860.0;
const YOUNG: f64 = 2.1e11;
/// Modes asked of the basis: enough to reach the third longitudinal mode on every mesh.
const MODES: usize = 40;

/// The case: a clamped–free solid rod in a wide straight vertical hole, `elements` long.
fn rod_case(elements: usize) -> String {
    StraightPipe {
        name: "axial_rod",
        length: LENGTH,
        hole: 10.0,
        od: DIAMETER,
        id: 0.0,
        elements,
        density: DENSITY,
        young_modulus: YOUNG,
        constraints: CLAMPED_TOP,
        extra: &format!("[campbell]\nmodes = {MODES}"),
        ..StraightPipe::STEEL
    }
    .toml()
}

/// The three lowest longitudinal frequencies (Hz) of the basis on `elements` elements.
fn longitudinal_frequencies(elements: usize) -> [f64; 3] {
    let basis = common::analysis("axial_rod.toml", &rod_case(elements)).basis;
    // A pure axial mode of a straight rod has all its energy in w: N_L = 2.
    common::three_lowest_pure_modes(&basis, Kind::Longitudinal, |k| k.n_l, elements)
}

/// `c = sqrt(E / rho)`.
fn wave_speed() -> f64 {
    (YOUNG / DENSITY).sqrt()
}

#[test]
fn longitudinal_modes_of_a_fixed_free_rod_converge_as_h_squared() {
    let rod = common::FixedFreeChain {
        length: LENGTH,
        wave_speed: wave_speed(),
    };
    rod.assert_converges_as_h_squared(longitudinal_frequencies);
}

//! # Torsional vibration of a fixed–free shaft
//!
//! **Reference.** The clamped–free shaft in torsion: S. S. Rao, *Vibration of Continuous
//! Systems*, 2nd ed., Wiley 2019, §10.2 (torsional vibration of uniform shafts, fixed–free
//! end conditions), the 1D wave equation `rho Ip phi_tt = G Ip phi_zz`:
//! `f_n = (2n - 1) c / (4 L)`, `c = sqrt(G / rho)`, `G = E / (2 (1 + nu))`. For a circular
//! section the torsion constant is `Ip`, so this is exact for the 1D model. The
//! finite-element answer is known in closed form too (the dispersion relation of a
//! uniform chain of linear elements with consistent mass, e.g. T. J. R. Hughes, *The Finite
//! Element Method*, Dover 2000, §9.2; derived below).
//!
//! **Goal.** The torsional part of the element (MODEL.md §3: `G Ip / l` and the consistent
//! inertia `rho Ip l / 6 [2, 1; 1, 2]` on `rz`) and the pipeline that carries it (case →
//! mesh → statics → prestressed basis → mode kinds): the three lowest torsional modes of
//! the basis, picked by their kind (Eq. 20), must be the shaft's, and converge as h².
//!
//! **Sketch** (a straight vertical "well", node 0 at the top):
//!
//! ```text
//!   ///////  node 0, MD 0: all six dofs fixed (clamped)
//!      |
//!      |     solid steel shaft, D = 0.2 m, L = 5 m, N equal elements
//!      |
//!      o     bit node, MD 5 m: free
//! ```
//!
//! **Boundary conditions.** Top: u, v, w, rx, ry, rz fixed. Bottom: free. Gravity 0, no
//! fluid, no contact, no WOB/TOB, so there is no prestress and the basis pencil is
//! `(K_a, M_a)`. Lateral and longitudinal modes are in the basis too (the third torsional
//! mode is basis mode 19 on every mesh used); the torsional ones are those of kind `T`,
//! and each has all its energy in `rz` (`N_T = 2`).
//!
//! **Parameters.** E = 2.1e11 Pa, rho = 7860 kg/m³, nu = 0.3 (G = 8.0769e10 Pa); L = 5 m;
//! c = 3205.60 m/s.
//!
//! **Expected numbers.**
//!
//! - Continuum: f_1, f_2, f_3 = c/(4L) × (1, 3, 5) = 160.280, 480.840, 801.400 Hz.
//! - Finite elements, N elements of length h = L/N: a mode `rz_j = sin(j theta)` of the
//!   interior equation `G Ip / h (2 - 2 cos theta) = w² rho Ip h / 6 (4 + 2 cos theta)`
//!   satisfies the free end (a symmetry plane of a fixed–fixed shaft of 2N elements) when
//!   `theta_n = (2n - 1) pi / (2N)`, so exactly
//!   `f_n^h = (c / (2 pi h)) sqrt(6 (1 - cos theta_n) / (2 + cos theta_n))`.
//!   Its error `f_n^h / f_n - 1 = theta_n² / 24 + O(theta_n⁴)` is the same as for the
//!   axial rod (it depends on theta only): 1.03e-3, 9.28e-3, 2.59e-2 on 10 elements,
//!   1.61e-5, 1.45e-4, 4.02e-4 on 80 elements; each halving of h divides it by 4.001 to
//!   4.017.
//!
//! **Tolerances and why.**
//!
//! - Basis frequency against the exact FE value: 1e-9 relative. Torsion of a straight
//!   string is uncoupled from bending and stretching (all frames are the identity), so the
//!   only error is the eigensolver's; its Ritz values are accurate to the square of its
//!   residual tolerance 1e-6 (src/linalg/eigen/krylov.rs), far below 1e-9.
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
const POISSON: f64 = 0.3;
/// Modes asked of the basis: enough to reach the third torsional mode on every mesh.
const MODES: usize = 40;

/// The case: a clamped–free solid shaft in a wide straight vertical hole, `elements` long.
fn shaft_case(elements: usize) -> String {
    StraightPipe {
        name: "torsional_rod",
        length: LENGTH,
        hole: 10.0,
        od: DIAMETER,
        id: 0.0,
        elements,
        density: DENSITY,
        young_modulus: YOUNG,
        poisson_ratio: POISSON,
        constraints: CLAMPED_TOP,
        extra: &format!("[campbell]\nmodes = {MODES}"),
        ..StraightPipe::STEEL
    }
    .toml()
}

/// The three lowest torsional frequencies (Hz) of the basis on `elements` elements.
fn torsional_frequencies(elements: usize) -> [f64; 3] {
    let basis = common::analysis("torsional_rod.toml", &shaft_case(elements)).basis;
    // A pure torsional mode of a straight shaft has all its energy in rz: N_T = 2.
    common::three_lowest_pure_modes(&basis, Kind::Torsional, |k| k.n_t, elements)
}

/// `c = sqrt(G / rho)`, `G = E / (2 (1 + nu))`.
fn wave_speed() -> f64 {
    (YOUNG / (2.0 * (1.0 + POISSON)) / DENSITY).sqrt()
}

#[test]
fn torsional_modes_of_a_fixed_free_shaft_converge_as_h_squared() {
    let shaft = common::FixedFreeChain {
        length: LENGTH,
        wave_speed: wave_speed(),
    };
    shaft.assert_converges_as_h_squared(torsional_frequencies);
}

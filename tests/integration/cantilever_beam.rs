//! # Lateral vibration of a slender cantilever tube
//!
//! **Reference.** The clamped–free Euler–Bernoulli beam: S. S. Rao, *Vibration of
//! Continuous Systems*, 2nd ed., Wiley 2019, §11.5 (Table 11.1, fixed–free beam), or
//! Timoshenko, Young & Weaver, *Vibration Problems in Engineering*, 4th ed., §5.3:
//! `cos(beta L) cosh(beta L) = -1`, beta L = 1.875104, 4.694091, 7.854757, and
//! `f_n = (beta_n L)² / (2 pi L²) sqrt(E I / (rho S))`.
//!
//! **Goal.** The bending part of the Timoshenko element (MODEL.md §3: shear-consistent mass,
//! rotary inertia and stiffness), its assembly and the modal basis: the first three
//! lateral frequencies of a slender cantilever, and both copies of every double
//! eigenvalue (a round tube bends alike in the u and the v plane; the Campbell reduction
//! needs both copies of a whirling pair).
//!
//! **Sketch** (a straight vertical "well", node 0 at the top):
//!
//! ```text
//!   ///////  node 0, MD 0: all six dofs fixed (clamped)
//!      |
//!      |     steel tube OD 0.127 m, ID 0.1086 m (5 in drill-pipe body), L = 40 m,
//!      |     40 elements of 1 m
//!      |
//!      o     bit node, MD 40 m: free
//! ```
//!
//! **Boundary conditions.** Top: u, v, w, rx, ry, rz fixed. Bottom: free. Gravity 0, no
//! fluid, no contact, no WOB/TOB: no prestress, the basis pencil is `(K_a, M_a)`.
//!
//! **Parameters.** E = 2.1e11 Pa, rho = 7860 kg/m³, nu = 0.3, shear factor beta = 0.9
//! (the default). S = 3.40473e-3 m², I = 5.94189e-6 m⁴, radius of gyration
//! r = sqrt(I/S) = 0.041775 m; L / OD = 315, L / r = 958.
//!
//! **Expected numbers.** sqrt(E I / (rho S)) = 215.933 m²/s, so
//! f_1, f_2, f_3 = 0.075521, 0.473285, 1.325210 Hz, each a double eigenvalue (u and v
//! planes).
//! The first torsional mode is at c_T / (4 L) = 20.0 Hz and the first axial one at
//! 32.3 Hz: the six lowest basis modes are these three lateral pairs.
//!
//! **Tolerances and why.**
//!
//! - 0.5 % against Euler–Bernoulli (the brief). The model is a Timoshenko beam: shear
//!   and rotary inertia lower a frequency by about
//!   `(beta_n L)² (r / L)² (1 + E / (beta G)) / 2` (Timoshenko's correction; r/L = 1.044e-3,
//!   `1 + E/(beta G) = 3.89`): 7.5e-6, 4.7e-5, 1.3e-4 for n = 1, 2, 3, so a slender tube
//!   (L/D ≥ 100) is Euler–Bernoulli to better than 2e-4, and shear is negligible against
//!   0.5 %. The mesh error of cubic elements goes as (beta h)⁴ and is below 1e-6 here
//!   (beta_3 h = 0.196). The test also checks the sign and size of the Timoshenko
//!   correction: every computed frequency lies below Euler–Bernoulli's (shear and rotary
//!   inertia soften more than 40 cubic elements stiffen) and within 3e-4 of it, about
//!   twice the estimate above (measured: -9.9e-6, -6.9e-5, -1.6e-4, 24 to 47 % more than
//!   the estimate, whose coefficient is exact for pinned ends only).
//! - Double eigenvalues: the two copies within 1e-6 relative (the brief). In a straight
//!   vertical string the u and v planes are exact copies of each other, so they differ
//!   only by the eigensolver's error (Ritz values to the square of its 1e-6 residual).

use crate::common;

use common::{StraightPipe, CLAMPED_TOP};
use drillstring::model::dofs::Kind;
use std::f64::consts::PI;

const LENGTH: f64 = 40.0;
const OD: f64 = 0.127;
const ID: f64 = 0.1086;
const DENSITY: f64 = 7860.0;
const YOUNG: f64 = 2.1e11;
const ELEMENTS: usize = 40;

/// Roots of `cos(x) cosh(x) = -1`.
const BETA_L: [f64; 3] = [1.875_104_07, 4.694_091_13, 7.854_757_44];

fn case_text() -> String {
    StraightPipe {
        name: "cantilever_beam",
        length: LENGTH,
        hole: 10.0,
        od: OD,
        id: ID,
        elements: ELEMENTS,
        density: DENSITY,
        young_modulus: YOUNG,
        constraints: CLAMPED_TOP,
        extra: "[campbell]\nmodes = 6",
        ..StraightPipe::STEEL
    }
    .toml()
}

/// `f_n = (beta_n L)² / (2 pi L²) sqrt(E I / (rho S))`.
fn euler_bernoulli(n: usize) -> f64 {
    let area = common::tube_area(OD, ID);
    let inertia = common::tube_inertia(OD, ID);
    BETA_L[n - 1].powi(2) / (2.0 * PI * LENGTH * LENGTH)
        * (YOUNG * inertia / (DENSITY * area)).sqrt()
}

#[test]
fn cantilever_tube_matches_euler_bernoulli_with_both_copies_of_each_pair() {
    let basis = common::analysis("cantilever_beam.toml", &case_text()).basis;
    let f = basis.frequencies_hz();
    assert!(basis.len() >= 6, "basis of {} modes", basis.len());
    for n in 1..=3 {
        let (a, b) = (2 * n - 2, 2 * n - 1);
        for m in [a, b] {
            assert_eq!(
                basis.kinds[m].kind,
                Kind::Flexural,
                "mode {m}: {:?}",
                basis.kinds[m]
            );
        }
        let split = (f[b] - f[a]).abs() / f[a];
        let exact = euler_bernoulli(n);
        let (ea, eb) = (
            common::relative_error(f[a], exact),
            common::relative_error(f[b], exact),
        );
        println!(
            "n = {n}: f = {:.6} / {:.6} Hz (split {split:.1e}), Euler-Bernoulli {exact:.6} Hz, \
             error {ea:+.3e} / {eb:+.3e}",
            f[a], f[b]
        );
        assert!(split < 1e-6, "n = {n}: the two copies differ by {split:e}");
        for e in [ea, eb] {
            assert!(e.abs() < 5e-3, "n = {n}: {e:e}");
            // Timoshenko below Euler–Bernoulli, by less than twice the shear correction.
            assert!(e < 0.0 && e > -3e-4, "n = {n}: {e:e}");
        }
    }
}

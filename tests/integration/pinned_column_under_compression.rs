//! # A pinned–pinned column under end compression: frequency drop with the axial load
//!
//! **Reference.** The axially loaded simply supported beam: S. S. Rao, *Vibration of
//! Continuous Systems*, 2nd ed., Wiley 2019, §11.10 (effect of axial force), or
//! Timoshenko, Young & Weaver, *Vibration Problems in Engineering*, 4th ed., §5.11:
//! `EI w'''' + P w'' + rho S w_tt = 0` with pinned ends has the modes `sin(n pi z / L)` for
//! every P, and `f_n(P) = f_n(0) sqrt(1 - P / P_n)`, `P_n = n² pi² E I / L²`; for n = 1,
//! `f_1(P) / f_1(0) = sqrt(1 - P / Pcr)`, `Pcr = pi² E I / L²` (Euler's load).
//!
//! **Goal.** The geometric stiffness of the axial force (MODEL.md §3, Eq. 7 first term,
//! `K_GF = F0 integral N'^T N' dz`), with its sign (compression softens), and the way a
//! static WOB reaches the prestressed modal basis (MODEL.md §4, §7): statics gives
//! `F0 = -WOB` in every element, `SystemMatrices` builds `K1 = K_a + K_GF`, the basis
//! solves `sym(K1) phi = w² M phi`.
//!
//! **Sketch** (a straight vertical "well", node 0 at the top):
//!
//! ```text
//!   ---o---  node 0, MD 0: u, v, w, rz fixed (pinned; torsion held)
//!      |
//!      |     steel tube OD 0.127 m, ID 0.1086 m, L = 20 m, 40 elements of 0.5 m
//!      |
//!   ---o---  bit node, MD 20 m: u, v fixed (pinned, free to slide axially)
//!      ^
//!      P = WOB = 0.5 Pcr (compression)
//! ```
//!
//! **Boundary conditions.** Top: u, v, w, rz fixed; bottom: u, v fixed; both ends free to
//! rotate in bending. Gravity 0, no fluid, no contact, TOB 0. Two runs of the same model:
//! WOB = 0 and WOB = 0.5 Pcr.
//!
//! **Parameters.** E = 2.1e11 Pa, rho = 7860 kg/m³, nu = 0.3, beta = 0.9;
//! S = 3.40473e-3 m², I = 5.94189e-6 m⁴, EI = 1.24780e6 N m², r = sqrt(I/S) = 0.041775 m;
//! Pcr = pi² EI / L² = 30 788.1 N, WOB = 15 394.1 N.
//!
//! **Expected numbers.**
//!
//! - Statics: axial force -15 394.1 N in every element.
//! - f_1(0) = (pi / (2 L²)) sqrt(EI / (rho S)) = 0.847967 Hz (Euler–Bernoulli; a double
//!   eigenvalue, u and v planes).
//! - f_1(P) / f_1(0) = sqrt(1 - P/Pcr) = sqrt(0.5) = 0.707107 for Euler–Bernoulli.
//!   The model is a Timoshenko beam with `K_GF` on the slope of the deflection (Engesser's
//!   form); for the mode sin(pi z / L) the lateral stiffness per unit modal displacement
//!   becomes `k² (EI k² / (1 + s) - P)`, `k = pi / L`, `s = EI k² / (beta G S) = 1.2440e-4`,
//!   and the modal mass does not depend on P, so
//!   `f_1(P) / f_1(0) = sqrt(1 - (P / Pcr)(1 + s)) = 0.707063`, 6.22e-5 below sqrt(0.5).
//!
//! **Tolerances and why.**
//!
//! - Frequency ratio against sqrt(1 - P/Pcr): 0.5 % (the brief), met a hundred times over
//!   (the shear term above is 6.2e-5).
//! - Frequency ratio against the Timoshenko value: 1e-5. What is left is the mesh error of
//!   the cubic shapes, which goes as h⁴ (pi h / L = 0.079) and cancels to first order in
//!   the ratio, and the P-dependence of the rotary inertia's share of the modal mass
//!   (through w², of order (k r)² P/Pcr = 2e-5 of a 1e-5 effect). A sign error or a factor
//!   in `K_GF`, or a WOB applied as tension, would break it by orders of magnitude.
//! - f_1(0) against Euler–Bernoulli: 0.1 %; shear and rotary inertia lower it by about
//!   `(k r)² (1 + E / (beta G)) / 2 = 8.4e-5`.
//! - Statics: F0 = -WOB to 1e-9 relative (a linear solve of an axial chain).

use crate::common;

use common::{StraightPipe, PINNED_ENDS};
use drillstring::model::dofs::Kind;
use std::f64::consts::PI;

const LENGTH: f64 = 20.0;
const OD: f64 = 0.127;
const ID: f64 = 0.1086;
const DENSITY: f64 = 7860.0;
const YOUNG: f64 = 2.1e11;
const POISSON: f64 = 0.3;
/// beta of the reduced shear section (the case's default).
const SHEAR_FACTOR: f64 = 0.9;
const ELEMENTS: usize = 40;

fn area() -> f64 {
    common::tube_area(OD, ID)
}

fn inertia() -> f64 {
    common::tube_inertia(OD, ID)
}

/// Euler's load `pi² E I / L²`.
fn euler_load() -> f64 {
    PI * PI * YOUNG * inertia() / (LENGTH * LENGTH)
}

fn case_text(wob: f64) -> String {
    StraightPipe {
        name: "pinned_column_under_compression",
        length: LENGTH,
        hole: 10.0,
        od: OD,
        id: ID,
        elements: ELEMENTS,
        density: DENSITY,
        young_modulus: YOUNG,
        poisson_ratio: POISSON,
        shear_factor: SHEAR_FACTOR,
        constraints: PINNED_ENDS,
        loads: &format!("wob = {wob:e}\ntob = 0.0"),
        extra: "[campbell]\nmodes = 4",
    }
    .toml()
}

/// The first lateral frequency (Hz, both copies) and the static axial forces.
fn first_lateral_mode(wob: f64) -> ([f64; 2], Vec<f64>) {
    let analysis = common::analysis("pinned_column_under_compression.toml", &case_text(wob));
    let lateral = common::frequencies_of_kind(&analysis.basis, Kind::Flexural);
    assert!(
        lateral.len() >= 2,
        "WOB {wob}: {} flexural modes",
        lateral.len()
    );
    ([lateral[0], lateral[1]], analysis.statics.axial_force)
}

#[test]
fn half_the_euler_load_lowers_the_first_frequency_by_sqrt_two() {
    let pcr = euler_load();
    let wob = 0.5 * pcr;
    let (f0, axial0) = first_lateral_mode(0.0);
    let (fp, axial) = first_lateral_mode(wob);

    // Statics: no prestress at WOB 0, a uniform compression -WOB otherwise.
    assert!(axial0.iter().all(|&f| f.abs() < 1e-9 * pcr));
    for (e, &f) in axial.iter().enumerate() {
        assert!(
            (f + wob).abs() < 1e-9 * wob,
            "element {e}: F0 = {f} N, WOB {wob} N"
        );
    }

    // The unloaded column against Euler–Bernoulli.
    let eb = PI / (2.0 * LENGTH * LENGTH) * (YOUNG * inertia() / (DENSITY * area())).sqrt();
    let e0 = common::relative_error(f0[0], eb);
    println!(
        "Pcr = {pcr:.1} N; f1(0) = {:.6} / {:.6} Hz, Euler-Bernoulli {eb:.6} Hz ({e0:+.2e})",
        f0[0], f0[1]
    );
    assert!(e0.abs() < 1e-3, "{e0:e}");

    // The loaded column: both copies of the pair.
    let expected = (1.0 - wob / pcr).sqrt();
    let k = PI / LENGTH;
    let shear_modulus = YOUNG / (2.0 * (1.0 + POISSON));
    let shear = YOUNG * inertia() * k * k / (SHEAR_FACTOR * shear_modulus * area());
    let timoshenko = (1.0 - wob / pcr * (1.0 + shear)).sqrt();
    for c in 0..2 {
        let ratio = fp[c] / f0[c];
        let error = common::relative_error(ratio, expected);
        println!(
            "copy {c}: f1(P) = {:.6} Hz, f1(P)/f1(0) = {ratio:.6}, sqrt(1 - P/Pcr) = {expected:.6} ({error:+.2e})",
            fp[c]
        );
        assert!(error.abs() < 5e-3, "{error:e}");
        let error_t = common::relative_error(ratio, timoshenko);
        println!("        Timoshenko ratio {timoshenko:.6} ({error_t:+.2e})");
        assert!(error_t.abs() < 1e-5, "{error_t:e}");
    }
}

//! # Greenhill's problem: a pinned–pinned shaft buckled by an end torque
//!
//! **Reference.** A. G. Greenhill, "On the strength of shafting when exposed both to
//! torsion and to end thrust", Proc. Inst. Mech. Eng. 1883, pp. 182–225; S. P. Timoshenko
//! and J. M. Gere, *Theory of Elastic Stability*, 2nd ed., McGraw-Hill 1961, §2.13
//! (buckling of a shaft under torque): a shaft on two pinned ends, loaded by an axial
//! torque T, buckles into a helix at `T = 2 pi E I / L` (no end thrust). MODEL.md §3 states
//! the check for this program, and §7 says why the symmetric part of the stiffness is not a
//! buckling test.
//!
//! **Goal.** The torque geometric stiffness `K_GT` (MODEL.md §3, Eq. 7 second term: the
//! torque `T0` does the virtual work `T0 integral (v' du'' - u' dv'') dz`, `K_GT` is minus
//! its derivative and is not symmetric) together with `K_a`, and the way a TOB reaches
//! `K1` through the statics. Buckling = the non-symmetric `K_a + K_GT` becomes singular.
//!
//! **Sketch** (a straight vertical "well", node 0 at the top):
//!
//! ```text
//!   ---o---  node 0, MD 0: u, v, w, rz fixed (pinned; holds the torque)
//!      |
//!      |     steel tube OD 0.127 m, ID 0.1086 m, L = 20 m, 20 elements of 1 m
//!      |
//!   ---o---  bit node, MD 20 m: u, v fixed (pinned)
//!      ^
//!      torque on bit T (the element torque is T0 = -T everywhere)
//! ```
//!
//! **Boundary conditions.** Top: u, v, w, rz fixed; bottom: u, v fixed. Gravity 0, no
//! fluid, no contact, WOB 0, so `K1 = K_a + K_GT(T0)`.
//!
//! **Parameters.** E = 2.1e11 Pa, nu = 0.3, beta = 0.9, rho = 7860 kg/m³;
//! S = 3.40473e-3 m², I = 5.94189e-6 m⁴, EI = 1.24780e6 N m²;
//! T_G = 2 pi E I / L = 392 006.8 N m.
//!
//! **How the critical torque is found.** The eigenvalues of `K_a + K_GT(T)` near zero are a
//! real double pair (the u and v planes turn into each other under a quarter turn about the
//! axis); the pair crosses zero together, so the determinant `∝ lambda²` touches zero
//! without changing sign and cannot be bisected. The lowest real eigenvalue can: it is
//! bracketed in [0.9, 1.1] T_G and bisected to 1e-9 relative (dense eigenvalues of the
//! 120 × 120 free-dof matrix, `faer::Mat::eigenvalues`). Closer than that is rounding: an
//! eigenvalue is computed to about 1e-16 of the largest entry of K (7e8), 7e-8, and the pair
//! moves by 1.9e3 per unit of T / T_G, so T_cr is defined to about 4e-11 only.
//!
//! **Expected numbers.**
//!
//! - Euler–Bernoulli: T_cr = T_G.
//! - With shear (the model is a Timoshenko beam; MODEL.md §3 says "slightly below"): the
//!   buckled shape is the helix `u + i v ∝ 1 - exp(i k z)`, `k = 2 pi / L`, and a helix of
//!   wavenumber k sees the bending stiffness `EI / (1 + EI k² / (beta G S))`, so
//!   `T_cr = T_G / (1 + s2)`, `s2 = EI (2 pi / L)² / (beta G S) = 4.976e-4`:
//!   T_cr / T_G = 0.999503. (Our estimate; MODEL.md's 0.998 is for a stubbier shaft, as
//!   s2 grows as (r / L)².)
//! - sym(K_a + K_GT) has a negative eigenvalue at 0.9 T_G, where `K_a + K_GT` itself has
//!   only positive eigenvalues (MODEL.md §7). Its own onset is well below: measured here
//!   at 0.7815 T_G, the same on 20, 40 and 80 elements.
//!
//! **Tolerances and why.**
//!
//! - T_cr / T_G within 1 % (the brief) and within 1e-4 of the Timoshenko estimate. The
//!   mesh error falls fast onto the estimate: measured T_cr / estimate - 1 = +2.3e-4,
//!   +1.8e-5, +2.1e-6, +5.6e-7 on 10, 20, 40, 80 elements (k h = 0.31 on 20); what is
//!   left on the finest mesh is of the order of the estimate's neglected s2² = 2.5e-7.
//!   20 elements is the first mesh inside 1e-4, with a margin of 5.
//! - The pipeline's `K1` (case with TOB = T_cr → statics → `SystemMatrices`) must equal the
//!   directly assembled `K_a + K_GT(-T_cr)` to 1e-12 of its largest entry (the statics give
//!   T0 = -TOB exactly in a straight string) and be singular there: its smallest
//!   eigenvalue below 1e-6 of the smallest at T = 0.
//! - The double pair: the two eigenvalues nearest zero equal to 1e-6 of the smallest
//!   eigenvalue at T = 0 on both sides of T_cr (only rounding separates them; measured
//!   below 3e-11). The opposite torque gives the same eigenvalues to 1e-9 of that eigenvalue
//!   (a mirror image: `K(-T) = D K(T) D` with D flipping the signs of v, rx and rz).

use crate::common;

use common::{StraightPipe, PINNED_ENDS};
use drillstring::fe::assembly::{self, Coupling};
use drillstring::fe::element;
use drillstring::linalg::band::BandMatrix;
use drillstring::modal::system::SystemMatrices;
use drillstring::{statics, Model};
use faer::{c64, Mat, Side};
use std::f64::consts::PI;

const LENGTH: f64 = 20.0;
const OD: f64 = 0.127;
const ID: f64 = 0.1086;
const YOUNG: f64 = 2.1e11;
const POISSON: f64 = 0.3;
const SHEAR_FACTOR: f64 = 0.9;
const ELEMENTS: usize = 20;

fn case_text(tob: f64) -> String {
    StraightPipe {
        name: "greenhill_torque",
        length: LENGTH,
        hole: 10.0,
        od: OD,
        id: ID,
        elements: ELEMENTS,
        young_modulus: YOUNG,
        poisson_ratio: POISSON,
        shear_factor: SHEAR_FACTOR,
        constraints: PINNED_ENDS,
        loads: &format!("wob = 0.0\ntob = {tob:e}"),
        ..StraightPipe::STEEL
    }
    .toml()
}

fn model(tob: f64) -> Model {
    Model::new(common::case_from_toml(
        "greenhill_torque.toml",
        &case_text(tob),
    ))
    .expect("model")
}

fn inertia() -> f64 {
    common::tube_inertia(OD, ID)
}

fn area() -> f64 {
    common::tube_area(OD, ID)
}

/// Greenhill's torque `2 pi E I / L`.
fn greenhill() -> f64 {
    2.0 * PI * YOUNG * inertia() / LENGTH
}

fn dense(a: &BandMatrix) -> Mat<f64> {
    Mat::from_fn(a.size(), a.size(), |i, j| a.get(i, j))
}

/// `K_a + K_GT(-tob)`, assembled on the free dofs (the element torque is -TOB).
fn stiffness_under_torque(model: &Model, tob: f64) -> Mat<f64> {
    let (mesh, dofs) = (&model.mesh, &model.dofs);
    let ka = statics::stiffness(mesh, dofs, Coupling::Full);
    let kgt = assembly::assemble(mesh, dofs, Coupling::Full, |e| {
        Some(element::geometric_stiffness_torque(
            mesh.elements[e].length,
            -tob,
        ))
    });
    dense(&ka.plus_scaled(&kgt, 1.0))
}

/// Eigenvalues sorted by real part.
fn eigenvalues(k: &Mat<f64>) -> Vec<c64> {
    let mut ev = k.eigenvalues().expect("eigenvalues");
    ev.sort_by(|a, b| a.re.total_cmp(&b.re));
    ev
}

#[test]
fn end_torque_buckles_a_pinned_shaft_at_greenhills_torque() {
    let tg = greenhill();
    let m = model(0.0);
    let lowest = |tob: f64| eigenvalues(&stiffness_under_torque(&m, tob));
    let scale = lowest(0.0)[0].re;
    assert!(scale > 0.0);

    // Bracket and bisect the zero of the lowest real eigenvalue.
    let (mut a, mut b) = (0.9 * tg, 1.1 * tg);
    assert!(lowest(a)[0].re > 0.0 && lowest(b)[0].re < 0.0);
    while b - a > 1e-9 * tg {
        let c = 0.5 * (a + b);
        if lowest(c)[0].re > 0.0 {
            a = c;
        } else {
            b = c;
        }
    }
    let t_cr = 0.5 * (a + b);
    let shear_modulus = YOUNG / (2.0 * (1.0 + POISSON));
    let s2 =
        YOUNG * inertia() * (2.0 * PI / LENGTH).powi(2) / (SHEAR_FACTOR * shear_modulus * area());
    let estimate = 1.0 / (1.0 + s2);
    println!(
        "T_G = {tg:.1} N m; T_cr = {t_cr:.1} N m = {:.6} T_G; Timoshenko estimate {estimate:.6} T_G \
         ({:+.1e})",
        t_cr / tg,
        common::relative_error(t_cr / tg, estimate)
    );
    assert!((t_cr / tg - 1.0).abs() < 1e-2);
    assert!(common::relative_error(t_cr / tg, estimate).abs() < 1e-4);

    // A double pair: the determinant does not change sign through T_cr.
    for (side, t) in [("below", 0.99 * t_cr), ("above", 1.01 * t_cr)] {
        let ev = lowest(t);
        let pair_gap = (ev[0] - ev[1]).norm() / scale;
        let negative = ev.iter().filter(|z| z.re < 0.0).count();
        println!(
            "{side} T_cr: lowest pair {:.4e}, {:.4e} (gap {pair_gap:.1e} of lambda(0)), {negative} negative",
            ev[0].re, ev[1].re
        );
        assert!(pair_gap < 1e-6, "{side}: {pair_gap:e}");
        assert!(ev[0].im.abs() < 1e-6 * scale && ev[1].im.abs() < 1e-6 * scale);
        assert_eq!(negative, if side == "below" { 0 } else { 2 });
    }
    // The opposite torque (the mirror image y -> -y) gives the same eigenvalues.
    for t in [0.99 * t_cr, 1.01 * t_cr] {
        let (plus, minus) = (lowest(t), lowest(-t));
        for (p, q) in plus.iter().zip(&minus).take(4) {
            assert!((p - q).norm() < 1e-9 * scale, "T = {t}: {p} vs {q}");
        }
    }

    // The pipeline: TOB = T_cr through the statics into K1.
    let mp = model(t_cr);
    let st = statics::solve(&mp.case, &mp.mesh, &mp.dofs).expect("statics");
    for (e, &t0) in st.torque.iter().enumerate() {
        assert!((t0 + t_cr).abs() < 1e-9 * t_cr, "element {e}: T0 = {t0}");
    }
    let sys = SystemMatrices::new(&mp, &st);
    let k1 = dense(&sys.stiffness);
    let direct = stiffness_under_torque(&m, t_cr);
    let largest = sys.stiffness.max_abs();
    let mut worst: f64 = 0.0;
    for i in 0..k1.nrows() {
        for j in 0..k1.ncols() {
            worst = worst.max((k1[(i, j)] - direct[(i, j)]).abs());
        }
    }
    println!(
        "pipeline K1 vs direct K_a + K_GT: {:.1e} of the largest entry",
        worst / largest
    );
    assert!(worst < 1e-12 * largest);
    let nearest = eigenvalues(&k1)
        .iter()
        .map(|z| z.norm())
        .fold(f64::INFINITY, f64::min);
    println!(
        "pipeline K1 at T_cr: smallest |eigenvalue| = {:.1e} of lambda(0)",
        nearest / scale
    );
    assert!(nearest < 1e-6 * scale);

    // MODEL.md §7: the symmetric part is not the buckling test.
    let sym_lowest = |tob: f64| {
        let k = stiffness_under_torque(&m, tob);
        let sym = Mat::<f64>::from_fn(k.nrows(), k.ncols(), |i, j| 0.5 * (k[(i, j)] + k[(j, i)]));
        sym.self_adjoint_eigenvalues(Side::Lower).expect("eigen")[0]
    };
    let at_09 = lowest(0.9 * tg);
    let sym_09 = sym_lowest(0.9 * tg);
    println!(
        "0.9 T_G: lowest eigenvalue of K_a + K_GT {:.4e} (> 0), of its symmetric part {sym_09:.4e} (< 0)",
        at_09[0].re
    );
    assert!(sym_09 < 0.0);
    assert!(at_09.iter().all(|z| z.re > 0.0));
    // Where the symmetric part turns indefinite (0.7815 T_G on 20, 40 and 80 elements).
    let (mut a, mut b) = (0.0, 0.9 * tg);
    assert!(sym_lowest(a) > 0.0);
    while b - a > 1e-6 * tg {
        let c = 0.5 * (a + b);
        if sym_lowest(c) > 0.0 {
            a = c;
        } else {
            b = c;
        }
    }
    println!("sym(K_a + K_GT) turns indefinite at {:.4} T_G", a / tg);
    assert!(a < 0.85 * tg);
}

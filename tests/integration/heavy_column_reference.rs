//! # The reference for the critical WOB of a hanging heavy column checks itself
//!
//! **Reference.** `tests/common/heavy_column.rs` solves the planar buckling of a vertical
//! string hanging from the rig with its bit on the bottom,
//! `(EI y'')'' − (N y')' = 0`, `N(x) = ∫₀ˣ w − WOB` (tension positive, `x` up from the
//! bit), bit laterally pinned (`y = y'' = 0`), top clamped, pinned or guided, by the
//! compound matrix method (RK4 on the 2×2 minors of the bit's solution plane; no code of
//! the crate). This file checks it against what is known in closed form or in print:
//!
//! - Weightless limits (Timoshenko & Gere, *Theory of Elastic Stability*, 2nd ed. 1961,
//!   §2.1–2.2): clamped–pinned `x₁² EI/L²`, `x₁ = 4.493409…` the first root of
//!   `tan x = x` (20.190729); pinned–pinned `π² EI/L²`; pinned–guided `π² EI/(4L²)`;
//!   a stepped weightless pinned–pinned column, `k₂ tan(k₁a) + k₁ tan(k₂b) = 0`,
//!   `kᵢ = sqrt(P/EIᵢ)` (continuity of `y` and `y'` at the step, `M = −P y`).
//! - Issue 14's planar numbers for 6¼ in collars (OD 6.25 in = 0.15875 m, ID 2.8125 in =
//!   0.0714375 m, E = 2.07e11 Pa, steel 7850 kg/m³ in 1200 kg/m³ mud, g = 9.81 m/s²:
//!   I = 2.98979e-5 m⁴, EI = 6.18886e6 N m², A = 1.578513e-2 m², buoyed
//!   w = A g (7850 − 1200) = 1029.766 N/m, m = (EI/w)^(1/3) = 18.181 m): top clamped,
//!   WOB_cr / (w m) ≈ 2.15 at 100 m, 1.75 at 300 m, 1.63 at 600 m.
//! - The long string. As `L → ∞` the critical WOB of a pinned bit tends to `−a'₁ w m`,
//!   `a'₁ = −1.018792971647…` the first zero of Ai' (Abramowitz & Stegun, Table 10.13):
//!   far above the neutral point the slope solving `EI θ'' + (WOB − w x) θ = V` must
//!   decay, `θ = Ai(x/m − WOB/(w m))`, and `M(0) = 0` is `Ai'(−WOB/(w m)) = 0`. With a
//!   guided top (no lateral force, `V = 0`) the limit is reached exponentially fast; a
//!   clamped or pinned top holds the string on the hole axis, the shear `V` it needs
//!   decays only like `1/ln L`, and so does the critical WOB: 1.657, 1.560, 1.488 w·m
//!   at L/m = 27.5, 55, 110 (top clamped). Lubinski's 1.94 w·m, often quoted as the
//!   long-string value, is the clamped top at L/m = 8.36 (152 m of these collars), the
//!   pinned top at L/m = 7.93: one point of the length-dependent curve, not its limit
//!   (docs/buckling.md, "Reference: the heavy column").
//!
//! **Goal.** That the reference is right and converged (better than 1e-5) before the
//! finite-element critical WOB is measured against it.
//!
//! **Tolerances and why.** RK4 on steps of 1/64 of the local length scale: the error
//! goes as steps⁻⁴ and is about 1e-9 (measured here with 32, 64 and 128 steps); the
//! weightless limits to 1e-8; the issue's figures to the digits they are given; the
//! guided long-string limit to 1e-8; the three-point extrapolation of the clamped values
//! in `c / (ln L + b)` to 5 % (higher-order terms of the slow approach).

use crate::common;

use common::heavy_column::{critical_wob, critical_wob_of, critical_wob_resolved, Segment, TopEnd};
use std::f64::consts::PI;

/// 6¼ in collars of the issue, buoyed in 1200 kg/m³ mud: (EI N m², w N/m).
fn collars() -> (f64, f64) {
    let (od, id): (f64, f64) = (6.25 * 0.0254, 2.8125 * 0.0254);
    let inertia = PI / 64.0 * (od.powi(4) - id.powi(4));
    let area = PI / 4.0 * (od * od - id * id);
    (2.07e11 * inertia, area * 9.81 * (7850.0 - 1200.0))
}

/// m = (EI/w)^(1/3), Lubinski's length unit.
fn lubinski_m(ei: f64, w: f64) -> f64 {
    (ei / w).cbrt()
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// A root of `f` in `[a, b]` by bisection (f(a), f(b) of opposite signs).
fn bisect(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let fa = f(a);
    assert!(fa * f(b) < 0.0, "no sign change in [{a}, {b}]");
    for _ in 0..200 {
        let c = 0.5 * (a + b);
        if (f(c) > 0.0) == (fa > 0.0) {
            a = c;
        } else {
            b = c;
        }
    }
    0.5 * (a + b)
}

#[test]
fn weightless_limits_are_euler() {
    let (ei, l) = (1.0e6, 10.0);
    let euler = ei / (l * l);
    // First root of tan x = x, i.e. of sin x − x cos x, in (π, 3π/2).
    let x1 = bisect(|x| x.sin() - x * x.cos(), PI + 0.1, 1.5 * PI - 1e-9);
    assert!((x1 * x1 - 20.1907).abs() < 1e-4, "x1² = {}", x1 * x1);
    let cases = [
        (TopEnd::Clamped, x1 * x1),
        (TopEnd::Pinned, PI * PI),
        (TopEnd::Guided, PI * PI / 4.0),
    ];
    for (top, exact) in cases {
        let got = critical_wob(ei, 0.0, l, top) / euler;
        println!("{top:?}: {got:.10} EI/L² against {exact:.10}");
        assert!(
            relative(got, exact) < 1e-8,
            "{top:?}: {got} against {exact}"
        );
        // A trace of weight (w L³/EI = 1e-6) moves it by about that much.
        let heavy = critical_wob(ei, 1e-6 * ei / (l * l * l), l, top) / euler;
        assert!(
            heavy > got && relative(heavy, got) < 1e-6,
            "{top:?}: {heavy}"
        );
    }
}

#[test]
fn stepped_weightless_column_matches_its_characteristic_equation() {
    // a = 4 m of EI₁ = 4e6 at the bit, b = 6 m of EI₂ = 1e6 above, pinned–pinned.
    let (a, ei1, b, ei2) = (4.0, 4.0e6, 6.0, 1.0e6);
    let g = |p: f64| {
        let (k1, k2) = ((p / ei1).sqrt(), (p / ei2).sqrt());
        // k₂ tan(k₁a) + k₁ tan(k₂b) = 0, times cos(k₁a) cos(k₂b) (no poles).
        k2 * (k1 * a).sin() * (k2 * b).cos() + k1 * (k2 * b).sin() * (k1 * a).cos()
    };
    // The stepped column lies between the uniform ones of EI₂ and EI₁: scan, then bisect.
    let (lo, hi) = (PI * PI * ei2 / 100.0, PI * PI * ei1 / 100.0);
    let n = 1000;
    let p = (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / n as f64)
        .zip((1..=n).map(|i| lo + (hi - lo) * i as f64 / n as f64))
        .find(|&(x, y)| g(x) * g(y) <= 0.0)
        .map(|(x, y)| bisect(g, x, y))
        .expect("a root between the uniform columns");
    let segments = [
        Segment {
            length: a,
            ei: ei1,
            w: 0.0,
        },
        Segment {
            length: b,
            ei: ei2,
            w: 0.0,
        },
    ];
    let got = critical_wob_of(&segments, TopEnd::Pinned);
    println!("stepped column: {got:.6} N against {p:.6} N");
    assert!(relative(got, p) < 1e-8, "{got} against {p}");
}

#[test]
fn segments_of_one_section_are_one_section() {
    let (ei, w) = collars();
    let whole = critical_wob(ei, w, 300.0, TopEnd::Clamped);
    let split = critical_wob_of(
        &[
            Segment {
                length: 120.0,
                ei,
                w,
            },
            Segment {
                length: 180.0,
                ei,
                w,
            },
        ],
        TopEnd::Clamped,
    );
    assert!(relative(split, whole) < 1e-8, "{split} against {whole}");
    // A top part a million times stiffer is a clamp for the part below (its weight does
    // not load the collars below it).
    let stiff_top = critical_wob_of(
        &[
            Segment {
                length: 100.0,
                ei,
                w,
            },
            Segment {
                length: 50.0,
                ei: 1e6 * ei,
                w,
            },
        ],
        TopEnd::Clamped,
    );
    let clamped = critical_wob(ei, w, 100.0, TopEnd::Clamped);
    assert!(
        relative(stiff_top, clamped) < 1e-5,
        "{stiff_top} against {clamped}"
    );
}

#[test]
fn converged_to_better_than_1e_5() {
    let (ei, w) = collars();
    let (pei, pw) = (1.22997e6, 222.113); // 5 in drill pipe (0.127 × 0.1086 m) in the mud
    let strings = [
        vec![Segment {
            length: 300.0,
            ei,
            w,
        }],
        vec![
            Segment {
                length: 100.0,
                ei,
                w,
            },
            Segment {
                length: 400.0,
                ei: pei,
                w: pw,
            },
        ],
    ];
    for s in &strings {
        let [coarse, default, fine] =
            [32, 64, 128].map(|n| critical_wob_resolved(s, TopEnd::Clamped, n));
        println!("32, 64, 128 steps: {coarse:.9} {default:.9} {fine:.9} N");
        assert!(relative(default, fine) < 1e-7, "{default} against {fine}");
        assert!(relative(coarse, fine) < 1e-5, "{coarse} against {fine}");
    }
}

#[test]
fn issue_14_planar_numbers() {
    let (ei, w) = collars();
    let m = lubinski_m(ei, w);
    println!("EI = {ei:.6e} N m², w = {w:.4} N/m, m = {m:.4} m");
    assert!((m - 18.0).abs() < 0.5, "m = {m}");
    // (length m, the issue's WOB_cr / (w m) to two decimals, this reference's value)
    for (length, issue, reference) in [
        (100.0, 2.15, 2.146_147),
        (300.0, 1.75, 1.752_470),
        (600.0, 1.63, 1.628_377),
    ] {
        let got = critical_wob(ei, w, length, TopEnd::Clamped) / (w * m);
        println!("{length} m: WOB_cr = {got:.6} w m (issue: {issue})");
        assert!(
            (got - issue).abs() <= 0.005,
            "{length} m: {got} against {issue}"
        );
        assert!(
            relative(got, reference) < 1e-6,
            "{length} m: {got} against {reference}"
        );
    }
}

#[test]
fn long_string_tends_to_the_zero_of_airy_prime() {
    const AIRY_PRIME_ZERO: f64 = 1.018_792_971_647_471; // −a'₁
    let (ei, w) = collars();
    let m = lubinski_m(ei, w);
    let scaled = |r: f64, top| critical_wob(ei, w, r * m, top) / (w * m);
    // Guided top: exponentially fast.
    for r in [12.0, 20.0] {
        let got = scaled(r, TopEnd::Guided);
        assert!(relative(got, AIRY_PRIME_ZERO) < 1e-8, "L = {r} m: {got}");
    }
    // Clamped and pinned tops: down toward it, slowly, pinned below clamped.
    let lengths = [8.0, 27.5, 55.0, 110.0];
    let clamped = lengths.map(|r| scaled(r, TopEnd::Clamped));
    let pinned = lengths.map(|r| scaled(r, TopEnd::Pinned));
    println!("L/m {lengths:?}\nclamped {clamped:.6?}\npinned  {pinned:.6?}");
    for i in 0..lengths.len() {
        assert!(pinned[i] < clamped[i] && pinned[i] > AIRY_PRIME_ZERO);
        if i > 0 {
            assert!(clamped[i] < clamped[i - 1] && pinned[i] < pinned[i - 1]);
        }
    }
    // Lubinski's 1.94 sits near L = 8 m, far from the limit.
    assert!((clamped[0] - 1.94).abs() < 0.03, "L = 8 m: {}", clamped[0]);
    // λ = λ∞ + c / (ln L + b) through 27.5, 55, 110 m (ln L equally spaced): λ∞ solves
    // 2/(λ₂ − λ∞) = 1/(λ₁ − λ∞) + 1/(λ₃ − λ∞).
    let [_, l1, l2, l3] = clamped;
    let f = |s: f64| 2.0 / (l2 - s) - 1.0 / (l1 - s) - 1.0 / (l3 - s);
    let limit = bisect(f, 0.5, 1.2);
    println!("extrapolated limit {limit:.4} against {AIRY_PRIME_ZERO:.4}");
    assert!(relative(limit, AIRY_PRIME_ZERO) < 0.05, "{limit}");
}

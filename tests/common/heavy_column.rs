//! An independent reference for the critical WOB of a vertical drill string hanging from
//! the rig with its bit on the bottom (planar, wide hole, no wall contact). No code of the
//! crate is used here: this is the yardstick the buckling stage is measured against.
//!
//! **Equation.** `x` measured from the bit upward, `N(x) = ∫₀ˣ w ds − WOB` the axial force
//! (tension positive), `y` the lateral deflection in one plane:
//!
//! ```text
//!   (EI y'')'' − (N y')' = 0
//! ```
//!
//! (a tension stiffens, so it enters with a minus sign; for one section,
//! `EI y'''' + ((WOB − w x) y')' = 0`). Integrated once, `(EI y'')' − N y' = V`, the shear
//! force, constant along the string (no lateral load). First-order form with the
//! state `u = (y, θ, M, V)`, `θ = y'`, `M = EI y''` (all four continuous across a change of
//! section, where `EI` and `w` jump):
//!
//! ```text
//!   y' = θ,   θ' = M / EI,   M' = N θ + V,   V' = 0
//! ```
//!
//! **Ends.** Bit (`x = 0`) laterally pinned: `y = 0`, `M = 0`. Top (`x = L`) clamped:
//! `y = θ = 0`, pinned: `y = M = 0`, or guided: `θ = V = 0`.
//!
//! **Method: compound matrices.** The solutions that meet the bit conditions span the
//! plane of `u_a(0) = e_θ` and `u_b(0) = e_V`. A WOB is critical when a combination of them
//! also meets the top conditions, i.e. when a 2×2 minor of `[u_a u_b]` vanishes at `x = L`:
//! `Φ_yθ` (clamped) or `Φ_yM` (pinned). The minors are integrated directly, as the
//! antisymmetric matrix `Φ = u_a u_bᵀ − u_b u_aᵀ`, `Φ' = A Φ + Φ Aᵀ`, instead of `u_a`
//! and `u_b` themselves: in the tensioned part above the neutral point both grow like
//! `exp(∫ sqrt(N/EI))` (≈ e¹²⁶ at the top of 600 m of collars), and the determinant of
//! the two would cancel all its digits away; the minors carry the plane, not two nearly
//! parallel vectors, and lose nothing (Ng & Reid 1979, the compound matrix method).
//! `Φ` is rescaled after every step (a zero does not depend on the scale).
//!
//! Integration: classical Runge–Kutta 4, steps aligned on the section changes, the step a
//! fraction `1/steps` of the local length scale `min(m, sqrt(EI/|N|max), L)`,
//! `m = (EI/w)^(1/3)`. Root: a coarse scan of the WOB upward by factors of 1.03 from below
//! `π² EI_min / (4 L²)`, a lower bound of the critical WOB for the three tops (Rayleigh:
//! `WOB ∫θ² = ∫EI θ'² + ∫(∫₀ˣw) θ²` with `θ'(0) = 0`, and `∫θ'²/∫θ² ≥ (π/2L)²` whether
//! `θ(L) = 0` or `∫θ = 0`), on a coarse grid; then regula falsi (Illinois) to 1e-13 on the
//! fine grid inside the bracket. RK4's error goes as `steps⁻⁴`: `DEFAULT_STEPS` = 64 is
//! converged to about 1e-9 (`tests/integration/heavy_column_reference.rs` shows it with three
//! resolutions).
#![allow(dead_code)]

use std::f64::consts::PI;

/// The top end of the string.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TopEnd {
    /// `y = 0`, `y' = 0` (the rotary table, the kelly or the top drive).
    Clamped,
    /// `y = 0`, `y'' = 0`.
    Pinned,
    /// `y' = 0` and no lateral force (`V = 0`), free to slide sideways: not a rig, but the
    /// end whose limit `L → ∞` is reached exponentially fast (see `docs/buckling.md`).
    Guided,
}

/// One uniform section of the string, listed from the bit up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// m
    pub length: f64,
    /// Bending stiffness, N m².
    pub ei: f64,
    /// Buoyed weight per length, N/m.
    pub w: f64,
}

/// RK4 steps a local length scale.
pub const DEFAULT_STEPS: usize = 64;

/// The smallest WOB > 0 (N) at which the uniform string of `length` (m), stiffness `ei`
/// (N m²) and buoyed weight `w` (N/m) has a buckled neighbour of its straight state.
pub fn critical_wob(ei: f64, w: f64, length: f64, top: TopEnd) -> f64 {
    critical_wob_of(&[Segment { length, ei, w }], top)
}

/// The same for a string of sections listed from the bit up (collars, then pipe).
pub fn critical_wob_of(segments: &[Segment], top: TopEnd) -> f64 {
    critical_wob_resolved(segments, top, DEFAULT_STEPS)
}

/// The same with `steps` RK4 steps a local length scale.
pub fn critical_wob_resolved(segments: &[Segment], top: TopEnd, steps: usize) -> f64 {
    let length: f64 = segments.iter().map(|s| s.length).sum();
    let ei_min = segments.iter().map(|s| s.ei).fold(f64::INFINITY, f64::min);
    assert!(
        length > 0.0 && ei_min > 0.0 && segments.iter().all(|s| s.w >= 0.0),
        "a string of positive length and stiffness, weights ≥ 0"
    );
    let coarse = (steps / 8).max(8);
    let sign_at = |wob: f64, n: usize| top_minor(segments, top, wob, n).signum();

    // Coarse scan from below a lower bound of the critical WOB: the weightless
    // pinned–guided column of the smallest EI (see the header).
    let mut low = 0.9 * PI * PI * ei_min / (4.0 * length * length);
    let stable = sign_at(low, coarse);
    let mut high = low * 1.03;
    while sign_at(high, coarse) == stable {
        low = high;
        high *= 1.03;
        assert!(high.is_finite(), "no critical WOB found");
    }
    // The fine grid's root lies within a few 1e-4 of the coarse one: the bracket one scan
    // step wider on each side straddles it. Illinois' regula falsi on the fine grid (the
    // minor is continuous in the WOB), bisection-safe.
    let (mut a, mut b) = (low / 1.03, high * 1.03);
    let minor = |wob: f64| top_minor(segments, top, wob, steps);
    let (mut fa, mut fb) = (minor(a), minor(b));
    assert!(
        fa.signum() != fb.signum(),
        "the coarse bracket [{a}, {b}] holds no root on the fine grid"
    );
    let mut side = 0;
    let mut x = a;
    for _ in 0..200 {
        let next = (a * fb - b * fa) / (fb - fa);
        let next = if next > a && next < b {
            next
        } else {
            0.5 * (a + b)
        };
        let done = (next - x).abs() <= 1e-14 * next || (b - a) <= 1e-13 * b;
        x = next;
        let fx = minor(x);
        if done || fx == 0.0 {
            break;
        }
        if fx.signum() == fa.signum() {
            (a, fa) = (x, fx);
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        } else {
            (b, fb) = (x, fx);
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
    }
    x
}

/// The top minor (`Φ_yθ` clamped, `Φ_yM` pinned, `Φ_θV` guided) at `wob`, up to a positive factor: its
/// zeros are the critical WOBs.
pub fn top_minor(segments: &[Segment], top: TopEnd, wob: f64, steps: usize) -> f64 {
    // Φ[i][j], state order (y, θ, M, V); at the bit: u_a = e_θ, u_b = e_V.
    let mut phi = [[0.0_f64; 4]; 4];
    phi[1][3] = 1.0;
    phi[3][1] = -1.0;
    let total_weight: f64 = segments.iter().map(|s| s.w * s.length).sum();
    let length: f64 = segments.iter().map(|s| s.length).sum();
    let mut n_bottom = -wob; // N at the bottom of the current segment
    for s in segments {
        let n_top = n_bottom + s.w * s.length;
        let n_max = n_bottom.abs().max(n_top.abs());
        let m = if s.w > 0.0 {
            (s.ei / s.w).cbrt()
        } else {
            f64::INFINITY
        };
        let tension_scale = if n_max > 0.0 {
            (s.ei / n_max).sqrt()
        } else {
            f64::INFINITY
        };
        let scale = m.min(tension_scale).min(length);
        let n_steps = ((s.length / scale) * steps as f64).ceil().max(4.0) as usize;
        let h = s.length / n_steps as f64;
        for k in 0..n_steps {
            let n0 = n_bottom + s.w * h * k as f64;
            rk4_step(&mut phi, s.ei, n0, s.w, h);
            let scale = phi
                .iter()
                .flatten()
                .fold(0.0_f64, |acc, v| acc.max(v.abs()));
            if scale > 0.0 && scale.is_finite() {
                phi.iter_mut().flatten().for_each(|v| *v /= scale);
            }
        }
        n_bottom = n_top;
    }
    debug_assert!((n_bottom - (total_weight - wob)).abs() <= 1e-9 * total_weight.max(wob));
    match top {
        TopEnd::Clamped => phi[0][1],
        TopEnd::Pinned => phi[0][2],
        TopEnd::Guided => phi[1][3],
    }
}

/// `Φ' = A Φ + Φ Aᵀ = A Φ − (A Φ)ᵀ` (Φ antisymmetric), with `N = n0 + w t` over the step.
fn rk4_step(phi: &mut [[f64; 4]; 4], ei: f64, n0: f64, w: f64, h: f64) {
    let rate = |p: &[[f64; 4]; 4], axial: f64| {
        // A Φ: rows y' = θ, θ' = M/EI, M' = N θ + V, V' = 0.
        let mut ap = [[0.0; 4]; 4];
        for j in 0..4 {
            ap[0][j] = p[1][j];
            ap[1][j] = p[2][j] / ei;
            ap[2][j] = axial * p[1][j] + p[3][j];
        }
        let mut d = [[0.0; 4]; 4];
        for i in 0..4 {
            for j in 0..4 {
                d[i][j] = ap[i][j] - ap[j][i];
            }
        }
        d
    };
    let add = |p: &[[f64; 4]; 4], k: &[[f64; 4]; 4], c: f64| {
        let mut q = *p;
        for i in 0..4 {
            for j in 0..4 {
                q[i][j] += c * k[i][j];
            }
        }
        q
    };
    let k1 = rate(phi, n0);
    let k2 = rate(&add(phi, &k1, 0.5 * h), n0 + 0.5 * w * h);
    let k3 = rate(&add(phi, &k2, 0.5 * h), n0 + 0.5 * w * h);
    let k4 = rate(&add(phi, &k3, h), n0 + w * h);
    for i in 0..4 {
        for j in 0..4 {
            phi[i][j] += h / 6.0 * (k1[i][j] + 2.0 * k2[i][j] + 2.0 * k3[i][j] + k4[i][j]);
        }
    }
}

//! # Whirl instability of a pipe spinning in an annulus of fluid
//!
//! **Reference.** A cylinder spinning at Omega in a concentric annulus drags the fluid
//! round at a mean angular speed of about Omega / 2. The fluid force then acts in a frame
//! turning at Omega / 2: it damps a forward whirl faster than Omega / 2 and drives one
//! slower than Omega / 2, so the rotor whirls unstably above a threshold speed, at a
//! subsynchronous frequency near half the speed (Fritz, "The effects of an annular fluid
//! on the vibrations of a long rotor", J. Basic Eng. 92, 1970, Parts 1 and 2; Muszynska,
//! "Whirl and whip — rotor/bearing stability problems", J. Sound Vib. 110(3), 1986:
//! fluid circumferential average velocity ratio lambda ≈ 1/2, threshold
//! `Omega = (1 / lambda) sqrt(K / M)`). The paper's Eq. 12–13 (MODEL.md §3) is that
//! model with friction: for the complex whirl coordinate `z = u + i v` the annulus adds
//!
//! ```text
//!   − m_a (d/dt − i Omega/2)² z − gamma m_a Omega (d/dt − i Omega/2) z
//!   = − m_a z'' − m_a Omega (gamma − i) z' + m_a Omega² (1/4 + i gamma / 2) z,
//! ```
//!
//! `m_a = rho_f pi Rfi² (Rfi² + Rfe²) / (Rfe² − Rfi²)`, `gamma = f_f (Rfe + Rfi) / (2 h)`.
//! On bending mode n of a pinned–pinned uniform pipe (shape `sin(k z)`, `k = n pi / L`)
//! every term has the same shape, and the mode obeys the single complex equation
//!
//! ```text
//!   M_t s² + [c_M (m + rho I k²) + gamma m_a Omega − i (m_a + rho Ip k²) Omega] s
//!        + M_t w_0² − m_a Omega² (1/4 + i gamma / 2) = 0,
//!   M_t = m + m_fi + m_a + rho I k²,   m = rho S,   m_fi = rho_f pi Ri²,
//! ```
//!
//! with `w_0` the frequency at rest (taken from the basis, which carries the mesh and
//! shear effects), `c_M` the Rayleigh mass damping on `M_a` (MODEL.md §8) and
//! `rho Ip k² Omega` the gyroscopic term. Its root with Im s > 0 is the forward whirl,
//! the other the backward whirl; `r = s = 2 pi (alpha + i f)`. At the onset (`s = i w`):
//! the imaginary part gives `w = (Omega/2) gamma m_a Omega / (c_M m' + gamma m_a Omega)`,
//! `m' = m + rho I k²`: the whirl is subsynchronous, below Omega / 2, and exactly
//! Omega / 2 without structural damping; the real part then gives, for `c_M = 0`,
//! `Omega_onset = 2 w_0 sqrt(M_t / (m + m_fi − 3 rho I k²))` — twice the natural
//! frequency of the pipe and its bore fluid alone, Muszynska's threshold with
//! lambda = 1/2 (the annulus's own inertia drops out when the fluid turns with the whirl).
//!
//! **Goal.** Check the rotating-fluid matrices `C_fe`, `K_fe` (element::outer_fluid), their
//! reduction and the Campbell analysis (campbell::campbell, campbell::analyse,
//! campbell::solve_speed): the first forward mode becomes unstable at a finite speed,
//! everything is stable below it, the reported onset `instability_onset_rpm()` is refined
//! between grid speeds and agrees with direct solves on either side and with the
//! closed form; the whirl at the onset is subsynchronous; the damping of the backward
//! whirl grows with speed (fluid friction `gamma m_a Omega`).
//!
//! **Sketch.**
//!
//! ```text
//!   MD 0    o  top: u = v = w = rz = 0 (pinned)
//!           |      ___________________
//!           |     | mud turning at ~Omega/2 in the annulus, Rfe = 0.10795 m
//!           |     | 5 in pipe body spinning at Omega, Rfi = 0.0635 m, 40 elements
//!           |     |___________________
//!   MD 20   o  bit: u = v = 0 (pinned)
//! ```
//!
//! **Boundary conditions.** Top node u, v, w, rz fixed; bottom node u, v fixed. Gravity
//! 0, no prestress, contact off.
//!
//! **Parameters.** Steel rho 7860 kg/m³, E 2.1e11 Pa, nu 0.3; OD 0.127 m, ID 0.1086 m,
//! L = 20 m; hole 0.2159 m; mud rho_f = 1200 kg/m³, f_f = 0.013 (the paper's), no
//! viscosity (the Chen viscous term is a separate, diagonal damping); Rayleigh
//! c_M = 0.1 1/s (first test), 0 (second test). Grid 0 to 200 rpm by 2 rpm.
//! m = 26.761, m_fi = 11.116, m_a = 31.287 kg/m, gamma = 0.02507, f_0 = 0.52743 Hz.
//!
//! **Expected numbers.**
//! - c_M = 0.1: onset 107.4583 rpm (closed form), whirl there 0.6871 Hz = 0.767 × Omega/2;
//!   the backward whirl's −alpha grows from 0.00308 1/s at rest to 0.663 1/s at 200 rpm.
//! - c_M = 0: onset 85.53 rpm = 2 × 0.7127 Hz × 60, whirl at Omega / 2.
//!
//! **Tolerances.**
//! - Frequencies and growth rates of mode 1 against the single-mode equation, every grid
//!   speed: 1e-6 f_0. The equation is exact for the discrete model except for the
//!   coupling of the modes and for the shear, which shifts a little kinetic energy
//!   between translation and rotary inertia (second order in (k r_g)² = 4.3e-5); on a
//!   uniform pinned–pinned mesh the discrete modes are discrete sines, orthogonal for
//!   all these matrices. Measured: 7.3e-8 f_0 on f, 6.4e-8 f_0 on alpha.
//! - Onset: `analyse` refines a sign change of alpha until the bracket is narrower than
//!   `delta = 1e-3 × grid step` (2e-3 rpm here) and returns the last iterate, so the
//!   true root is within delta of it: alpha < 0 at `onset − delta` and > 0 at
//!   `onset + delta` (direct solves), and the closed-form onset is within delta (its own
//!   error, 1e-6 f_0 on alpha over a slope d alpha / d rpm of 5e-4 s⁻¹/rpm, is 1e-6 rpm).
//!   Measured: 6.7e-4 rpm above the root.
//! - Onset whirl frequency against `(Omega/2) gamma m_a Omega / (c_M m' + gamma m_a
//!   Omega)`: 1e-4 relative (the gyroscopic term, left out of this expression, is of
//!   relative size (k r_g)² m / M_t ≈ 2e-5). Measured: 0.687149 Hz against 0.687151 Hz.
//! - Without damping: onset within 2e-4 of `2 w_0 sqrt(M_t / (m + m_fi − 3 rho I k²))`
//!   (the refinement's delta over 85 rpm is 2.3e-5; measured 85.53043 against 85.53021
//!   rpm, +2.6e-6), and `f / (Omega / 2)` within 1e-3 of 1 there (measured 0.999997).

use crate::common;

use common::{StraightPipe, PINNED_ENDS};
use drillstring::campbell::{self, Campbell, ReducedSystem};
use drillstring::modal::basis::ModalBasis;
use drillstring::model::dofs::Kind;
use drillstring::Analysis;
use faer::c64;
use std::f64::consts::PI;

const LENGTH: f64 = 20.0;
const OD: f64 = 0.127;
const ID: f64 = 0.1086;
const HOLE: f64 = 0.2159;
const RHO: f64 = 7860.0;
const RHO_F: f64 = 1200.0;
const FRICTION_FACTOR: f64 = 0.013;
const STEP_RPM: f64 = 2.0;

fn case_text(mass_damping: f64, from_rpm: f64, to_rpm: f64) -> String {
    StraightPipe {
        name: "rotating_fluid_instability",
        length: LENGTH,
        hole: HOLE,
        od: OD,
        id: ID,
        elements: 40,
        density: RHO,
        constraints: PINNED_ENDS,
        extra: &format!(
            r#"
[fluid]
density = {RHO_F}
friction_factor = {FRICTION_FACTOR}
kinematic_viscosity = 0.0

[damping]
mass = {mass_damping}
stiffness = 0.0

[campbell]
speeds_rpm = {{ from = {from_rpm}, to = {to_rpm}, step = {STEP_RPM} }}
modes = 10
"#
        ),
        ..StraightPipe::STEEL
    }
    .toml()
}

/// Per-length quantities of the section and annulus.
struct Section {
    /// rho S.
    m: f64,
    /// rho I (rotary inertia per length; rho Ip = 2 rho I).
    rho_i: f64,
    m_fi: f64,
    m_a: f64,
    gamma: f64,
}

fn section() -> Section {
    let (re, ri, rfe) = (0.5 * OD, 0.5 * ID, 0.5 * HOLE);
    Section {
        m: RHO * PI * (re * re - ri * ri),
        rho_i: RHO * PI * (re.powi(4) - ri.powi(4)) / 4.0,
        m_fi: RHO_F * PI * ri * ri,
        m_a: RHO_F * PI * re * re * (re * re + rfe * rfe) / (rfe * rfe - re * re),
        gamma: FRICTION_FACTOR * (rfe + re) / (2.0 * (rfe - re)),
    }
}

/// The roots (forward, backward) `s` of the single-mode whirl equation of the header for
/// mode 1, frequency `f0` (Hz) at rest, at `speed_rpm`.
fn single_mode_roots(f0: f64, mass_damping: f64, speed_rpm: f64) -> (c64, c64) {
    let Section {
        m,
        rho_i,
        m_fi,
        m_a,
        gamma,
    } = section();
    let k = PI / LENGTH;
    let omega = speed_rpm * PI / 30.0;
    let w0 = 2.0 * PI * f0;
    let total = m + m_fi + m_a + rho_i * k * k;
    let i = c64::new(0.0, 1.0);
    let a = c64::new(total, 0.0);
    let b = c64::new(
        mass_damping * (m + rho_i * k * k) + gamma * m_a * omega,
        0.0,
    ) - i * (m_a + 2.0 * rho_i * k * k) * omega;
    let c = c64::new(total * w0 * w0 - 0.25 * m_a * omega * omega, 0.0)
        - i * 0.5 * gamma * m_a * omega * omega;
    let d = (b * b - 4.0 * a * c).sqrt();
    let (r1, r2) = ((-b + d) / (2.0 * a), (-b - d) / (2.0 * a));
    if r1.im > r2.im {
        (r1, r2)
    } else {
        (r2, r1)
    }
}

/// Speed (rpm) where the forward root of the single-mode equation crosses Re s = 0, by
/// bisection in `[a, b]`.
fn single_mode_onset(f0: f64, mass_damping: f64, (mut a, mut b): (f64, f64)) -> f64 {
    assert!(single_mode_roots(f0, mass_damping, a).0.re < 0.0);
    assert!(single_mode_roots(f0, mass_damping, b).0.re > 0.0);
    for _ in 0..100 {
        let x = 0.5 * (a + b);
        if single_mode_roots(f0, mass_damping, x).0.re < 0.0 {
            a = x;
        } else {
            b = x;
        }
    }
    0.5 * (a + b)
}

/// The pipeline and the Campbell diagram of the case.
fn solve(mass_damping: f64, from_rpm: f64, to_rpm: f64) -> (Analysis, Campbell) {
    let analysis = common::analysis(
        "rotating_fluid_instability.toml",
        &case_text(mass_damping, from_rpm, to_rpm),
    );
    let campbell = common::campbell(&analysis);
    (analysis, campbell)
}

/// The tracks of the first bending pair: (forward, backward), the forward being the
/// higher at the second grid speed.
fn first_pair_tracks(c: &Campbell, f0: f64) -> (usize, usize) {
    common::pair_tracks(c, f0, 0.25, 1)
}

fn max_growth(reduced: &ReducedSystem, basis: &ModalBasis, rpm: f64) -> f64 {
    campbell::solve_speed(reduced, &basis.energy, rpm)
        .expect("solve")
        .modes
        .iter()
        .map(|m| m.growth_rate)
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn first_forward_whirl_becomes_unstable_at_the_refined_onset() {
    let mass_damping = 0.1;
    let (analysis, c) = solve(mass_damping, 0.0, 200.0);
    let (basis, reduced) = (&analysis.basis, &analysis.reduced);
    let f0 = basis.frequencies_hz()[0];
    let (fw, bw) = first_pair_tracks(&c, f0);
    println!("f0 = {f0:.6} Hz; forward track {fw}, backward track {bw}");

    // Mode 1 against the single-mode equation at every grid speed.
    let (mut worst_f, mut worst_alpha) = (0.0f64, 0.0f64);
    for s in &c.speeds {
        let (r_fw, r_bw) = single_mode_roots(f0, mass_damping, s.speed_rpm);
        for (track, r) in [(fw, r_fw), (bw, r_bw)] {
            let mode = &s.modes[track];
            assert_eq!(mode.kind.kind, Kind::Flexural);
            let (f, alpha) = (r.im.abs() / (2.0 * PI), r.re / (2.0 * PI));
            worst_f = worst_f.max((mode.frequency_hz - f).abs() / f0);
            worst_alpha = worst_alpha.max((mode.growth_rate - alpha).abs() / f0);
            assert!(
                (mode.frequency_hz - f).abs() < 1e-6 * f0,
                "track {track} at {} rpm: f {} vs {f}",
                s.speed_rpm,
                mode.frequency_hz
            );
            assert!(
                (mode.growth_rate - alpha).abs() < 1e-6 * f0,
                "track {track} at {} rpm: alpha {} vs {alpha}",
                s.speed_rpm,
                mode.growth_rate
            );
        }
    }
    println!("largest deviation from the single-mode equation: f {worst_f:.1e} f0, alpha {worst_alpha:.1e} f0");

    // The first instability is the first forward whirl, refined between grid speeds.
    let onset = c
        .instability_onset_rpm()
        .expect("an instability in 0..200 rpm");
    let first = &c.instabilities[0];
    println!("instabilities: {:?}", c.instabilities);
    assert_eq!(first.from_rpm, onset);
    assert_eq!(
        first.track, fw,
        "the forward whirl of mode 1 goes unstable first"
    );
    assert_eq!(first.kind, Kind::Flexural);
    assert!(first.onset_refined);
    let below = c
        .speeds
        .iter()
        .rposition(|s| s.speed_rpm < onset)
        .expect("a grid speed below the onset");
    let (lo, hi) = (c.speeds[below].speed_rpm, c.speeds[below + 1].speed_rpm);
    println!("onset {onset:.6} rpm between grid speeds {lo} and {hi}");
    assert!(onset > lo && onset < hi, "strictly between grid speeds");
    assert!(c.speeds[below + 1].modes[fw].growth_rate > 0.0);

    // Stable everywhere on the grid below the onset.
    for s in &c.speeds[..=below] {
        for (t, m) in s.modes.iter().enumerate() {
            assert!(
                m.growth_rate < 0.0,
                "track {t} at {} rpm: alpha {}",
                s.speed_rpm,
                m.growth_rate
            );
        }
    }

    // Direct solves on either side of the onset, within the refinement's tolerance.
    let delta = 1e-3 * STEP_RPM;
    let (g_below, g_above) = (
        max_growth(reduced, basis, onset - delta),
        max_growth(reduced, basis, onset + delta),
    );
    println!("largest alpha at onset - {delta}: {g_below:.3e}, at onset + {delta}: {g_above:.3e}");
    assert!(g_below < 0.0 && g_above > 0.0);

    // The closed-form onset and the whirl frequency there.
    let exact = single_mode_onset(f0, mass_damping, (lo, hi));
    println!(
        "closed-form onset {exact:.6} rpm ({:+.2e} rpm)",
        onset - exact
    );
    assert!((onset - exact).abs() < delta);
    let Section {
        m,
        rho_i,
        m_a,
        gamma,
        ..
    } = section();
    let k = PI / LENGTH;
    let omega = exact * PI / 30.0;
    let half_speed_hz = exact / 120.0;
    let whirl_hz = half_speed_hz * gamma * m_a * omega
        / (mass_damping * (m + rho_i * k * k) + gamma * m_a * omega);
    let at_onset = campbell::mode_at(reduced, &basis.energy, &c, fw, onset).expect("mode");
    println!(
        "whirl at the onset {:.6} Hz (closed form {whirl_hz:.6} Hz) = {:.4} x Omega/2",
        at_onset.frequency_hz,
        at_onset.frequency_hz / half_speed_hz
    );
    assert!(common::relative_error(at_onset.frequency_hz, whirl_hz).abs() < 1e-4);
    assert!(
        at_onset.frequency_hz < half_speed_hz,
        "subsynchronous, below half speed"
    );

    // The fluid friction damps the backward whirl more and more with speed.
    let mut previous = f64::INFINITY;
    for s in &c.speeds {
        let alpha = s.modes[bw].growth_rate;
        assert!(
            alpha < previous,
            "backward alpha at {} rpm: {alpha}",
            s.speed_rpm
        );
        previous = alpha;
    }
    println!(
        "backward whirl: -alpha {:.5} 1/s at rest, {:.5} 1/s at 200 rpm",
        -c.speeds[0].modes[bw].growth_rate,
        -c.speeds.last().expect("speeds").modes[bw].growth_rate
    );
}

#[test]
fn without_structural_damping_the_whirl_starts_at_half_speed_and_twice_the_bare_frequency() {
    // Speed 0 is left out: undamped, every alpha there is zero up to rounding.
    let (analysis, c) = solve(0.0, 10.0, 120.0);
    let (basis, reduced) = (&analysis.basis, &analysis.reduced);
    let f0 = basis.frequencies_hz()[0];
    let Section {
        m,
        rho_i,
        m_fi,
        m_a,
        ..
    } = section();
    let k = PI / LENGTH;
    let total = m + m_fi + m_a + rho_i * k * k;
    let bare_hz = f0 * (total / (m + m_fi - 3.0 * rho_i * k * k)).sqrt();
    let expected = 2.0 * bare_hz * 60.0;
    let onset = c
        .instability_onset_rpm()
        .expect("an instability in 10..120 rpm");
    let (fw, _) = first_pair_tracks(&c, f0);
    assert_eq!(c.instabilities[0].track, fw);
    let at_onset = campbell::mode_at(reduced, &basis.energy, &c, fw, onset).expect("mode");
    let ratio = at_onset.frequency_hz / (onset / 120.0);
    println!(
        "onset {onset:.5} rpm, 2 x bare frequency {expected:.5} rpm ({:+.2e}); whirl {:.5} Hz \
         = {ratio:.6} x Omega/2",
        common::relative_error(onset, expected),
        at_onset.frequency_hz
    );
    assert!(common::relative_error(onset, expected).abs() < 2e-4);
    assert!((ratio - 1.0).abs() < 1e-3);
}

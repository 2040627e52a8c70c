//! # Forward and backward whirl of a spinning pinned–pinned Timoshenko shaft
//!
//! **Reference.** A uniform shaft spinning at Omega, simply supported at both ends, with
//! shear deformation, rotary inertia and the gyroscopic moment (Timoshenko beam). Its
//! whirl modes are exactly `u + i v = U sin(k z) e^{i w t}`, section rotation
//! `Psi cos(k z) e^{i w t}`, `k = n pi / L`; putting them into the shear-force and
//! bending-moment equations (with the gyroscopic moment `rho Ip Omega` on the section
//! rotation) gives, for each n,
//!
//! ```text
//!   (kGS k² − rho S w²) (EI k² + kGS − rho I w² + s rho Ip Omega w) − (kGS k)² = 0,
//!   kGS = beta G S,   s = +1: forward whirl (with the spin),  s = −1: backward,
//! ```
//!
//! whose lowest positive root is the whirl frequency w (rad/s). Without shear
//! (kGS → ∞) it is the Rayleigh-beam form `(m + rho I k²) w² − s rho Ip Omega k² w −
//! EI k⁴ = 0`, so `w_fw w_bw = w_0²` and `w_fw − w_bw = rho Ip k² Omega / (m + rho I k²)`
//! (the uniform simply supported rotor of Lalanne & Ferraris, *Rotordynamics Prediction
//! in Engineering*, 2nd ed. 1998, and of Friswell, Penny, Garvey & Lees, *Dynamics of
//! Rotating Machines*, 2010, whose Timoshenko shaft equations give the form above; it
//! is written out here so that it can be checked line by line). The roots are found by
//! bisection.
//!
//! **Goal.** Check the gyroscopic matrix `C_ac` (element::gyroscopic, its sign and the
//! factor `Ip = 2 I`) and its reduction (campbell::ReducedSystem), through the tracked
//! Campbell diagram (campbell::campbell): at rest both copies of each bending pair
//! coincide; with speed they split into a forward whirl that rises and a backward whirl
//! that falls, symmetrically to first order (`f_fw − f_0 ≈ f_0 − f_bw`); the split grows
//! with speed; the rising mode whirls with the spin (forward) and the falling one
//! against it; the frequencies and the split agree with the closed form above.
//!
//! **Sketch.**
//!
//! ```text
//!   MD 0 m   o  top: u = v = w = rz = 0 (pinned)         z (downhole) = spin axis,
//!            |                                            Omega right-handed about z
//!            |  solid steel shaft, D = 0.1 m, L = 1 m (L/D = 10), 40 elements
//!            |
//!   MD 1 m   o  bit: u = v = 0 (pinned)
//! ```
//!
//! **Boundary conditions.** Top node u, v, w, rz fixed; bottom node u, v fixed. A 1 m
//! "hole" around it, contact off, gravity 0, no fluid, no damping, no prestress.
//!
//! **Parameters.** rho = 7860 kg/m³, E = 2.1e11 Pa, nu = 0.3 (G = 80.77 GPa),
//! beta = 0.9. Speeds 0 to 60 000 rpm by 2000 rpm (the spin reaches 5 times the first
//! bending frequency: a fat, fast shaft, so that the gyroscopic effect is large);
//! basis of 8 modes (bending pairs 1 and 2, the first torsion and axial modes, pair 3).
//!
//! **Expected numbers** (closed form): at rest f_1 = 200.6012 Hz, f_2 = 776.1411 Hz;
//! at 60 000 rpm, mode 1: backward 194.7623 Hz, forward 206.6024 Hz, split 11.8401 Hz
//! (a Rayleigh beam, without shear, would give 12.2614 Hz, 3.6 % more); mode 2:
//! backward 755.2445 Hz, forward 797.4549 Hz, split 42.2104 Hz (Rayleigh 48.16 Hz).
//! Measured: f_1 = 200.6021 Hz, f_2 = 776.1926 Hz at rest; at 60 000 rpm 194.7690 /
//! 206.6099 Hz (split 11.8409 Hz) and 755.3668 / 797.5925 Hz (split 42.2257 Hz).
//!
//! **Tolerances.**
//! - The two copies at rest: 1e-9 relative (a double eigenvalue of a symmetric pencil;
//!   the eigensolver gives it to ~1e-12).
//! - Frequencies against the closed form: 5e-4. Two errors add up. The mesh (h²): at
//!   rest +4.5e-6 on mode 1 and +6.6e-5 on mode 2 with 40 elements. The pseudo-modal
//!   reduction (MODEL.md §8): a basis of modes at rest cannot follow the speed-dependent
//!   ratio of section rotation to deflection of a Timoshenko whirl mode (that needs the
//!   shear-dominated second spectrum, near 19 kHz here), which lifts both whirl
//!   frequencies of mode 1 by the same +3e-5 at 60 000 rpm (measured: the mean of
//!   forward and backward rises by 0.0875 Hz against 0.0812 Hz in the closed form; a
//!   dense solve of the full, unreduced system gives 0.0817 Hz; the excess does not
//!   change with 20, 40 or 80 elements nor with 8 or 30 basis modes). Largest measured
//!   deviation: +1.7e-4 (mode 2, forward, 60 000 rpm), 3 times below the tolerance.
//! - The split `f_fw − f_bw` against the closed form: 1e-3 relative, at every speed
//!   from 10 000 rpm (below, the split is small and its relative error is that of the
//!   frequencies over the split). Measured: at most 7.2e-5 on mode 1 and 3.6e-4 on mode
//!   2 (at 60 000 rpm). That is 35 times tighter than the difference between the
//!   Timoshenko and Rayleigh splits of mode 1 (3.6 %), so it catches a wrong factor
//!   (`Ip` for `I`), a gyroscopic matrix built on the slopes instead of the section
//!   rotations, or a missing one.
//! - First-order symmetry at 2000 rpm: `|(f_fw − f_0) − (f_0 − f_bw)| < 2e-3 (f_fw −
//!   f_bw)`. The second-order term is `split² / (4 f_0)`, a fraction `split / (4 f_0)`
//!   of the split: 4.9e-4 on mode 1 and 4.5e-4 on mode 2 at 2000 rpm (measured 4.92e-4
//!   and 4.53e-4); it grows in proportion to the speed.
//! - Whirl direction at 30 000 rpm, a quarter of the span from the top (mode 2 has a node
//!   at mid-span): the forward amplitude `|U + i V| / 2` is at least 100 times the
//!   backward one `|U − i V| / 2` for the rising mode and the other way round for the
//!   falling one (an axisymmetric shaft has circular orbits: measured ratios above 1e7).
//!   Forward means turning from x (North) to y (East), the sense of a spin right-handed
//!   about the downhole z axis; this checks the sign of `C_ac`.
//! - Stability (second test): without damping the gyroscopic system is conservative, so
//!   every root is on the imaginary axis and nothing may be reported unstable. The
//!   computed growth rates are rounding: |alpha| < 1e-8 f for every mode (measured: at
//!   most 4.8e-7 1/s for frequencies of 200 to 1700 Hz, i.e. 2.8e-10 of the largest |r|).
//!   The Campbell analysis must then report no instability range and no onset.

use crate::common;

use common::{StraightPipe, PINNED_ENDS};
use drillstring::campbell::{self, Campbell};
use drillstring::model::dofs::Kind;
use drillstring::Analysis;
use faer::c64;
use std::f64::consts::PI;

const LENGTH: f64 = 1.0;
const DIAMETER: f64 = 0.1;
const RHO: f64 = 7860.0;
const E: f64 = 2.1e11;
const NU: f64 = 0.3;
const BETA: f64 = 0.9;
const ELEMENTS: usize = 40;

fn case_text() -> String {
    StraightPipe {
        name: "spinning_shaft_whirl",
        length: LENGTH,
        hole: 1.0,
        od: DIAMETER,
        id: 0.0,
        elements: ELEMENTS,
        density: RHO,
        young_modulus: E,
        poisson_ratio: NU,
        shear_factor: BETA,
        constraints: PINNED_ENDS,
        loads: "",
        extra: "[campbell]\nspeeds_rpm = { from = 0.0, to = 60000.0, step = 2000.0 }\nmodes = 8",
    }
    .toml()
}

/// Whirl frequency (Hz) of bending mode `n` at `speed_rpm`: the lowest positive root of
/// the Timoshenko pinned–pinned whirl equation of the header.
fn exact_whirl_hz(n: usize, speed_rpm: f64, forward: bool) -> f64 {
    let omega = speed_rpm * PI / 30.0;
    let r = 0.5 * DIAMETER;
    let area = PI * r * r;
    let inertia = PI * r.powi(4) / 4.0;
    let kgs = BETA * E / (2.0 * (1.0 + NU)) * area;
    let k = n as f64 * PI / LENGTH;
    let s = if forward { 1.0 } else { -1.0 };
    let det = |w: f64| {
        (kgs * k * k - RHO * area * w * w)
            * (E * inertia * k * k + kgs - RHO * inertia * w * w
                + s * RHO * 2.0 * inertia * omega * w)
            - (kgs * k).powi(2)
    };
    // det(0) > 0; march up to the first sign change, then bisect.
    let rayleigh = (E * inertia * k.powi(4) / (RHO * area + RHO * inertia * k * k)).sqrt();
    let step = 1e-3 * rayleigh;
    let mut a = 0.0;
    while det(a + step) > 0.0 {
        a += step;
    }
    let mut b = a + step;
    for _ in 0..100 {
        let m = 0.5 * (a + b);
        if det(m) > 0.0 {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b) / (2.0 * PI)
}

/// The pipeline and the Campbell diagram of the case.
fn solve() -> (Analysis, Campbell) {
    let analysis = common::analysis("spinning_shaft_whirl.toml", &case_text());
    let campbell = common::campbell(&analysis);
    (analysis, campbell)
}

/// The two tracks of the bending pair at rest frequency `f0`: (forward, backward), the
/// forward being the higher one at the last speed.
fn pair_tracks(c: &Campbell, f0: f64) -> (usize, usize) {
    common::pair_tracks(c, f0, 1e-6, c.speeds.len() - 1)
}

/// (forward, backward) orbit amplitudes `|U ± i V| / 2` at node `node` of a mode shape.
fn orbit_amplitudes(shape: &[c64], node: usize) -> (f64, f64) {
    let (u, v) = (shape[6 * node], shape[6 * node + 1]);
    let i = c64::new(0.0, 1.0);
    (0.5 * (u + i * v).norm(), 0.5 * (u - i * v).norm())
}

#[test]
fn whirl_frequencies_split_into_forward_and_backward_as_the_timoshenko_closed_form() {
    let (analysis, c) = solve();
    let (model, basis) = (&analysis.model, &analysis.basis);
    let rest = basis.frequencies_hz();
    let kinds: Vec<Kind> = basis.kinds.iter().map(|k| k.kind).collect();
    println!("basis at rest: {rest:.4?}\n               {kinds:?}");

    for (n, first) in [(1usize, 0usize), (2, 2)] {
        // At rest the two copies coincide.
        let (f0, twin) = (rest[first], rest[first + 1]);
        assert_eq!(
            (kinds[first], kinds[first + 1]),
            (Kind::Flexural, Kind::Flexural)
        );
        assert!((f0 - twin).abs() < 1e-9 * f0, "mode {n}: {f0} vs {twin}");
        let exact_0 = exact_whirl_hz(n, 0.0, true);
        println!(
            "mode {n}: f0 = {f0:.5} Hz (exact {exact_0:.5} Hz, {:+.2e})",
            common::relative_error(f0, exact_0)
        );
        assert!(common::relative_error(f0, exact_0).abs() < 5e-4);

        let (fw, bw) = pair_tracks(&c, f0);
        let mut previous: Option<(f64, f64)> = None;
        for s in &c.speeds {
            let (f_fw, f_bw) = (s.modes[fw].frequency_hz, s.modes[bw].frequency_hz);
            assert_eq!(s.modes[fw].kind.kind, Kind::Flexural);
            assert_eq!(s.modes[bw].kind.kind, Kind::Flexural);
            let (e_fw, e_bw) = (
                exact_whirl_hz(n, s.speed_rpm, true),
                exact_whirl_hz(n, s.speed_rpm, false),
            );
            let split = f_fw - f_bw;
            let exact_split = e_fw - e_bw;
            println!(
                "mode {n} {:6.0} rpm: bw {f_bw:9.4} ({:+.1e})  fw {f_fw:9.4} ({:+.1e})  \
                 split {split:8.4} (exact {exact_split:8.4}, {:+.1e})  asymmetry {:+.2e}",
                s.speed_rpm,
                common::relative_error(f_bw, e_bw),
                common::relative_error(f_fw, e_fw),
                if exact_split > 0.0 {
                    common::relative_error(split, exact_split)
                } else {
                    0.0
                },
                if split > 0.0 {
                    ((f_fw - f0) - (f0 - f_bw)) / split
                } else {
                    0.0
                }
            );
            assert!(
                common::relative_error(f_fw, e_fw).abs() < 5e-4,
                "mode {n} forward at {}",
                s.speed_rpm
            );
            assert!(
                common::relative_error(f_bw, e_bw).abs() < 5e-4,
                "mode {n} backward at {}",
                s.speed_rpm
            );
            if s.speed_rpm >= 10000.0 {
                assert!(
                    common::relative_error(split, exact_split).abs() < 1e-3,
                    "mode {n} split at {}",
                    s.speed_rpm
                );
            }
            if s.speed_rpm == 2000.0 {
                let asymmetry = (f_fw - f0) - (f0 - f_bw);
                assert!(
                    asymmetry.abs() < 2e-3 * split,
                    "mode {n}: asymmetry {asymmetry}"
                );
            }
            if let Some((p_fw, p_bw)) = previous {
                // Forward rises, backward falls, the split grows.
                assert!(f_fw > p_fw, "mode {n} forward at {}", s.speed_rpm);
                assert!(f_bw < p_bw, "mode {n} backward at {}", s.speed_rpm);
                assert!(split > p_fw - p_bw, "mode {n} split at {}", s.speed_rpm);
            }
            previous = Some((f_fw, f_bw));
        }

        // The rising mode whirls with the spin, the falling one against it.
        let at = c
            .speeds
            .iter()
            .position(|s| s.speed_rpm == 30000.0)
            .expect("30000 rpm on the grid");
        // A quarter of the span: away from the nodes of modes 1 and 2.
        let quarter = model.mesh.nodes.len() / 4;
        for (track, forward) in [(fw, true), (bw, false)] {
            let mode = &c.speeds[at].modes[track];
            let shape = campbell::physical_shape(model, basis, mode);
            let (a_fw, a_bw) = orbit_amplitudes(&shape, quarter);
            println!(
                "mode {n} track {track} at 30000 rpm, node {quarter}, {:.4} Hz: forward amplitude {a_fw:.3e}, \
                 backward {a_bw:.3e}",
                mode.frequency_hz
            );
            if forward {
                assert!(
                    a_fw > 100.0 * a_bw,
                    "mode {n}: the rising mode must whirl forward"
                );
            } else {
                assert!(
                    a_bw > 100.0 * a_fw,
                    "mode {n}: the falling mode must whirl backward"
                );
            }
        }
    }
}

#[test]
fn an_undamped_spinning_shaft_is_not_reported_unstable() {
    let (_, c) = solve();
    let mut worst = 0.0f64;
    for s in &c.speeds {
        for m in &s.modes {
            worst = worst.max(m.growth_rate.abs());
            assert!(
                m.growth_rate.abs() < 1e-8 * m.frequency_hz,
                "{} rpm, {} Hz: alpha {}",
                s.speed_rpm,
                m.frequency_hz,
                m.growth_rate
            );
        }
    }
    let flagged = c
        .speeds
        .iter()
        .flat_map(|s| &s.modes)
        .filter(|m| !m.stable())
        .count();
    println!(
        "largest |alpha| {worst:.2e} 1/s; grid points flagged unstable: {flagged}; \
         instability ranges reported: {}",
        c.instabilities.len()
    );
    assert!(
        c.instabilities.is_empty(),
        "a conservative rotor is reported unstable: {} ranges, onset {:?} rpm, first {:?}",
        c.instabilities.len(),
        c.instability_onset_rpm(),
        c.instabilities.first()
    );
}

//! # Time domain: a Jeffcott rotor rubbing in a clearance (dry-friction backward whirl)
//!
//! **Reference.** A disk of radius `R = d/2` on a shaft of stiffness `k`, mass `M`,
//! damping `c`, spinning at Ω inside a rigid ring of radius `R + c0` (`D = d + 2 c0`):
//! when the disk rolls on the ring without slip its centre whirls backward at
//! `ω_w = −Ω R / c0 = −Ω d / (D − d)` (MODEL.md §13; Black, "Interaction of a whirling
//! rotor with a vibrating stator across a clearance annulus", J. Mech. Eng. Sci. 10,
//! 1968; Crandall, "From whirl to whip in rotordynamics", IFToMM 1990; Childs & Bhattacharya,
//! "Prediction of dry-friction whirl and whip between a rotor and a stator", J. Vib.
//! Acoust. 129, 2007). On the circle of radius `c0` the wall must push inward with
//! `N = (M ω_w² − k) c0` (so `|ω_w| > ω_n`) and friction must carry the damping's
//! tangential force `c |ω_w| c0`: rolling needs `μ ≥ μ_roll = c |ω_w| / (M ω_w² − k)`
//! (the classical dry-whirl condition, Black 1968, with a rigid stator).
//!
//! **Goal.** The wall in the time domain (dynamics::wall): the contact law on the actual
//! gap, friction of the contact point's sliding velocity `Ω R + (u', v')·e_t` with the
//! regularized Coulomb law; step halving through the impacts.
//!
//! **Case.** `common::jeffcott` (M = 20 kg, k = 3.0758e6 N/m, ω_n = 392.16 rad/s, ζ = 0.02:
//! c = 313.7 N·s/m), shaft d = 0.05 m, 2 elements (the disk node alone is free laterally),
//! in a hole D = 0.07 m (c0 = 0.01 m), contact on with k_c = 1e10 N/m (the penetration
//! `N / k_c` is 4e-4 of c0), λ = 7e7 1/m, friction μ_s = μ_d = μ (the section's),
//! Stribeck velocity 0.05 m/s, regularization 1e-3 m/s; Ω = 2400 rpm, the disk's spin
//! held at Ω by the drive (`rz` constrained there: the classical model's constant
//! speed); a thin disk's inertias (J = M R²/2); kicked at the disk with 20 m/s onto the
//! wall; 0.6 s in steps of 1e-4 s (100 a whirl period, halved through the impacts),
//! outputs every 2e-4 s. μ from 0 to 0.3.
//!
//! **Expected numbers.** ω_w = −628.32 rad/s, −100.00 Hz (`|ω_w| / ω_n` = 1.60);
//! N = (20 × 628.32² − 3.0758e6) × 0.01 = 48.2 kN; μ_roll = 313.7 × 628.32 / 4.82e6 = 0.041.
//!
//! **Tolerances and why.** 2 % (the brief's) on the whirl frequency over the last half of
//! the run at μ = 0.3. What moves it from the rigid-ring value: the penetration (the orbit
//! radius is `c0 + N/k_c`: −4.8e-4 on ω_w) and the slip of the regularized law (the
//! tangential force `c |ω_w| c0` = 2 kN needs `mu(v) N` of it: `v ≈ v_e atanh(0.14)` =
//! 1.4e-4 m/s against `Ω R` = 6.3 m/s); the step's error is checked in
//! `simulate_step_convergence.rs`. μ = 0: no backward whirl (frictionless contact
//! cannot drive the disk backward), and below the threshold no rolling at the end (the
//! contact lost, the disk left in its free whirl at ω_n); the threshold observed from
//! this kick against μ_roll.
//!
//! **Measured.** μ = 0.05, 0.1, 0.3: rolling at −99.90, −99.94, −99.94 Hz (−9.9e-4,
//! −6.3e-4, −5.7e-4), N = 48.1, 48.1, 48.6 kN; μ = 0.02, 0.03: the contact lost, a
//! decaying backward whirl at ω_n (62.4 Hz); μ = 0: no whirl. The rolling threshold from
//! this kick lies between 0.03 and 0.05, around μ_roll = 0.041 of the dry-whirl
//! condition. With the disk's spin left free on the light shaft (the last test) the disk
//! does not roll from this kick: it leaves the wall and whirls at its natural frequency.

use crate::common::jeffcott::{self, natural, stiffness, MASS, ZETA};
use drillstring::case::Case;
use drillstring::dynamics::probes::WhirlKind;
use drillstring::dynamics::Simulation;
use drillstring::Run;
use std::path::Path;

pub const RPM: f64 = 2400.0;
pub const HOLE: f64 = 0.07;

/// The case with friction `mu` and step `h`.
pub fn case(mu: f64, h: f64, duration: f64) -> Case {
    case_with(mu, h, duration, "")
}

/// [`case`] with more lines in its `[simulate]` table.
pub fn case_with(mu: f64, h: f64, duration: f64, simulate: &str) -> Case {
    rotor(mu, h, duration, simulate, true)
}

/// The rubbing rotor, its disk's spin held at Ω by the drive (`spin_held`) or free on the
/// shaft's torsion.
pub fn rotor(mu: f64, h: f64, duration: f64, simulate: &str, spin_held: bool) -> Case {
    let tables = format!(
        "[simulate]\nduration = {duration:e}\ntime_step = {h:e}\noutput_interval = 2e-4\n\
         speed_rpm = {RPM:?}\nprobes = [0.5]\nkick = {{ at = 0.5, velocity = 20.0 }}\n{simulate}"
    );
    let text = jeffcott::case_text("rubbing_rotor", 2, 2.0 * ZETA * natural(), &tables)
        .replace(
            "diameter = 1.0\nfriction = 0.0",
            &format!("diameter = {HOLE}\nfriction = {mu:?}"),
        )
        .replace(
            "[contact]\nenabled = false",
            "[contact]\nstiffness = 1e10\nregularization = 7e7",
        );
    // A thin disk of the shaft's radius: J = M R²/2, I_d = M R²/4.
    let text = text.replace(
        "mass = 20",
        "polar_inertia = 6.25e-3\ndiametral_inertia = 3.125e-3\nmass = 20",
    );
    // The drive holds the disk's spin at Ω (the classical rubbing rotor's assumption).
    let text = if spin_held {
        text.replace(
            "[[disks]]",
            "[[constraints]]\nat = 0.5\ndofs = [\"rz\"]\n[[disks]]",
        )
    } else {
        text
    };
    let text = text.replace("[[excitations]]", "[[dropped]]");
    let text: String = {
        // No unbalance: the kick alone.
        let mut out = String::new();
        let mut skip = false;
        for line in text.lines() {
            if line.starts_with('[') {
                skip = line.trim() == "[[dropped]]";
            }
            if !skip {
                out.push_str(line);
                out.push('\n');
            }
        }
        out
    };
    Case::from_str_in(&text, Path::new("rubbing_rotor.toml"), Path::new(".")).expect("case")
}

pub fn simulate(mu: f64, h: f64, duration: f64) -> Simulation {
    let mut run = Run::new(case(mu, h, duration)).expect("run");
    run.simulate(&|_, _, _| {}).expect("simulate").clone()
}

/// `ω_w = −Ω d / (D − d)` in Hz.
pub fn rolling_whirl_hz() -> f64 {
    -RPM / 60.0 * jeffcott::D / (HOLE - jeffcott::D)
}

#[test]
fn with_friction_the_disk_rolls_backward_at_omega_d_over_clearance() {
    let expected = rolling_whirl_hz();
    let w = 2.0 * std::f64::consts::PI * expected;
    let c = 2.0 * ZETA * natural() * MASS;
    let mu_roll = c * w.abs() / (MASS * w * w - stiffness());
    println!("rolling whirl {expected:.3} Hz, mu_roll = {mu_roll:.4}");
    for mu in [0.0, 0.02, 0.03, 0.05, 0.1, 0.3] {
        let sim = simulate(mu, 1e-4, 0.6);
        let wh = &sim.whirl[0];
        let p = &sim.probes[0];
        let last = p.radius.len() - 1;
        println!(
            "mu = {mu:4}: whirl {:?} at {:.3} Hz ({:+.2e}), radius {:.5} m, contact force {:.0} N, \
             {} steps, {} halvings",
            wh.kind,
            wh.frequency_hz,
            wh.frequency_hz / expected - 1.0,
            p.radius[last],
            p.contact_force[last],
            sim.steps,
            sim.halvings
        );
        let rolling_force = (MASS * w * w - stiffness()) * (HOLE - jeffcott::D) / 2.0;
        if mu >= 0.05 {
            assert_eq!(wh.kind, WhirlKind::Backward);
            assert!((wh.frequency_hz / expected - 1.0).abs() < 0.02);
            assert!((p.contact_force[last] / rolling_force - 1.0).abs() < 0.02);
        } else {
            assert_eq!(p.contact_force[last], 0.0, "mu = {mu}: still touching");
        }
        if mu == 0.0 {
            assert_ne!(wh.kind, WhirlKind::Backward);
        }
    }
}

/// The disk's spin free on the shaft's torsion (the `rz` constraint left out; the thin
/// disk's J = M R²/2 = 6.25e-3 kg·m²), μ = 0.1, the same kick. What used to give a
/// backward whirl at −318 Hz (four times the rolling speed, 73 MN contact forces) at
/// h = 1e-4 s was the step: the impacts of the kick (8 MN, the contact's half-period
/// `π sqrt(M/k_c)` = 1.4e-4 s) are not resolved at 1e-4 s, and at 1e-4 and 5e-5 s the
/// outcome still depends on the step (rolling at −99.9 Hz or not). From 2.5e-5 s on,
/// every step gives the same: the light disk's spin takes up the friction impulse, the
/// disk leaves the wall and whirls backward at its natural frequency `ω_n / 2π` =
/// 62.41 Hz, decaying (ζ = 0.02), its contact force 0 at the end (docs/time-domain.md).
/// Tolerance: 1 % between h = 2.5e-5 and 1.25e-5 s, and 1 % on `ω_n` (the whirl is
/// measured over the last half of the run, the orbit's radius decaying by `e^{−ζ ω_n t}`:
/// the frequency of the damped whirl is `ω_n sqrt(1 − ζ²)`, −2e-4 from `ω_n`).
#[test]
fn with_the_disk_spin_free_the_disk_leaves_the_wall_and_whirls_at_its_natural_frequency() {
    let run = |h: f64| {
        let mut run = Run::new(rotor(0.1, h, 0.6, "", false)).expect("run");
        run.simulate(&|_, _, _| {}).expect("simulate").clone()
    };
    let (coarse, fine) = (run(2.5e-5), run(1.25e-5));
    let expected = -natural() / (2.0 * std::f64::consts::PI);
    let (wc, wf) = (coarse.whirl[0].frequency_hz, fine.whirl[0].frequency_hz);
    let last = fine.probes[0].contact_force.len() - 1;
    println!(
        "spin free, mu = 0.1: whirl {:?} {wc:.3} Hz at 2.5e-5 s, {:?} {wf:.3} Hz at 1.25e-5 s \
         (omega_n {expected:.3} Hz); final contact force {:.1} N; max {:.3e} N",
        coarse.whirl[0].kind,
        fine.whirl[0].kind,
        fine.probes[0].contact_force[last],
        fine.max_contact_force
    );
    assert_eq!(fine.whirl[0].kind, WhirlKind::Backward);
    assert!((wf / wc - 1.0).abs() < 0.01);
    assert!((wf / expected - 1.0).abs() < 0.01);
    assert_eq!(fine.probes[0].contact_force[last], 0.0);
}

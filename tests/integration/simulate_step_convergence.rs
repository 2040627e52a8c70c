//! # Time domain: convergence in the time step of a rolling whirl
//!
//! **Reference.** The run itself at half the step (a convergence check, as the brief
//! asks): the rubbing rotor of `simulate_rubbing_rotor.rs` (μ = 0.3, rolling backward at
//! `−Ω d / (D − d)` = −100 Hz) at h = 1e-4 s and 5e-5 s.
//!
//! **Goal.** Halving the step moves the whirl frequency and the contact force of the
//! rolling state by less than 1 %.
//!
//! **Tolerances and why.** 1 % (the brief's) on the whirl frequency and on the mean
//! contact force of the rolling state (the last half of the run). NOT met by the largest
//! contact force, which is asserted nowhere: the impact's peak (8.1 MN at 1e-4 s, 8.2 MN
//! at 5e-5 s, 8.4 MN at 2.5e-5 s: +1.8 % and +2.4 % a halving) and the largest force of
//! the rolling state (55, 58, 68 kN) come from the chatter of the undamped contact at
//! `sqrt(k_c / M)` = 3.6 kHz, which the steps do not resolve and ρ∞ = 0.9 damps a
//! little less at each halving (docs/time-domain.md). Measured: whirl −1.1e-5, mean
//! contact force +1.7e-4.
//!
//! **With contact damping** (`restitution = 0.8`, a normal dashpot `c = 2 ζ sqrt(k_c m)`,
//! docs/model-notes.md) the chatter is damped and the peaks converge: the impact's peak at
//! h = 2.5e-5 s and 1.25e-5 s (the contact's half-period `π sqrt(M / k_c)` = 1.4e-4 s
//! spans 6 and 11 steps; the second-order method's error `(ω h)²/12` is then 2.6e-2 and
//! 6.5e-3, and the change between them below 1 % is what the brief asks), and the
//! largest force of the rolling state at 1e-4 s and 5e-5 s, both within 1 %. Measured:
//! impact 7.792 and 7.800 MN (+1.0e-3; 7.800 MN at 6.25e-6 s); at 1e-4 and 5e-5 s the
//! impact's peak still moves by 1.5 % (the contact unresolved). With `restitution = 0.5`
//! the impact peak has not converged at 6.25e-6 s (−2.4 % a halving: the dashpot's force
//! `c v` = 3.8 MN at the first touch must be resolved over the law's 1/λ = 14 nm), while
//! the rolling state's force does (+4e-6).

use super::simulate_rubbing_rotor::{case_with, simulate};
use drillstring::dynamics::Simulation;
use drillstring::Run;

#[test]
fn halving_the_step_moves_the_rolling_whirl_and_its_mean_contact_force_by_less_than_one_percent() {
    let coarse = simulate(0.3, 1e-4, 0.6);
    let fine = simulate(0.3, 5e-5, 0.6);
    let (wc, wf) = (coarse.whirl[0].frequency_hz, fine.whirl[0].frequency_hz);
    let (fc, ff) = (coarse.max_contact_force, fine.max_contact_force);
    // The largest and the mean contact force of the rolling state (the last half).
    let window = |s: &drillstring::dynamics::Simulation| {
        let p = &s.probes[0];
        let first = s.time.partition_point(|&t| t < 0.3);
        let f = &p.contact_force[first..];
        (
            f.iter().fold(0.0f64, |m, &x| m.max(x)),
            f.iter().sum::<f64>() / f.len() as f64,
        )
    };
    let ((sc, mc), (sf, mf)) = (window(&coarse), window(&fine));
    println!(
        "h = 1e-4: whirl {wc:.4} Hz, impact peak {fc:.1} N, rolling max {sc:.1} N, mean {mc:.1} N; \
         h = 5e-5: {wf:.4} Hz, {ff:.1} N, {sf:.1} N, {mf:.1} N; changes {:+.2e}, {:+.2e}, \
         {:+.2e}, {:+.2e}",
        wf / wc - 1.0,
        ff / fc - 1.0,
        sf / sc - 1.0,
        mf / mc - 1.0
    );
    assert!((wf / wc - 1.0).abs() < 0.01);
    assert!((mf / mc - 1.0).abs() < 0.01);
}

fn damped(h: f64, duration: f64) -> Simulation {
    let mut run = Run::new(case_with(0.3, h, duration, "restitution = 0.8\n")).expect("run");
    run.simulate(&|_, _, _| {}).expect("simulate").clone()
}

/// The largest contact force of the last half of a run.
fn rolling_max(s: &Simulation) -> f64 {
    let first = s
        .time
        .partition_point(|&t| t < 0.5 * s.time.last().copied().unwrap_or(0.0));
    s.probes[0].contact_force[first..]
        .iter()
        .fold(0.0f64, |m, &x| m.max(x))
}

#[test]
fn with_contact_damping_the_peak_contact_forces_converge_in_the_step() {
    // The impact: the first 20 ms.
    let (ic, if_) = (
        damped(2.5e-5, 0.02).max_contact_force,
        damped(1.25e-5, 0.02).max_contact_force,
    );
    // The rolling state.
    let (coarse, fine) = (damped(1e-4, 0.6), damped(5e-5, 0.6));
    let (rc, rf) = (rolling_max(&coarse), rolling_max(&fine));
    println!(
        "restitution 0.8: impact peak {ic:.1} N at 2.5e-5 s, {if_:.1} N at 1.25e-5 s ({:+.2e}); \
         rolling max {rc:.1} N at 1e-4 s, {rf:.1} N at 5e-5 s ({:+.2e}); whirl {:.4} Hz",
        if_ / ic - 1.0,
        rf / rc - 1.0,
        fine.whirl[0].frequency_hz
    );
    assert!((if_ / ic - 1.0).abs() < 0.01);
    assert!((rf / rc - 1.0).abs() < 0.01);
    // Still the rolling whirl (the dashpot does no work on a steady orbit).
    let expected = super::simulate_rubbing_rotor::rolling_whirl_hz();
    assert!((fine.whirl[0].frequency_hz / expected - 1.0).abs() < 0.02);
}

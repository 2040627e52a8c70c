//! # Time domain: energy of an undamped spinning rotor
//!
//! **Reference.** With no damping, no fluid, no friction and no contact, and a symmetric
//! stiffness (no prestress), `M x'' + Ω G x' + K x = 0` with `G` skew keeps
//! `E = ½ x'ᵀ M x' + ½ xᵀ K x` (the gyroscopic force does no work: `x'ᵀ G x' = 0`).
//! The generalized-alpha method with ρ∞ = 1 is the trapezoidal rule, which keeps this
//! quadratic invariant exactly for a linear system (Hughes, *The Finite Element Method*,
//! §9.3.2: the average-acceleration Newmark method conserves energy; the skew term drops
//! out of the discrete energy balance for the same reason as in the continuous one), so
//! the drift is round-off; with ρ∞ < 1 the method dissipates (Chung & Hulbert 1993) and
//! the energy never grows.
//!
//! **Goal.** The integrator's stated drift (docs/time-domain.md): `|E(t)/E(0) − 1|` below
//! 1e-7 over 1000 periods of the first mode at ρ∞ = 1, and E non-increasing at ρ∞ = 0.8.
//!
//! **Case.** `common::jeffcott` without damping (10 elements, disk M = 20 kg with polar
//! inertia 0.5 kg·m² and diametral 0.25 kg·m²: a gyroscopic disk), no excitation, at
//! 3000 rpm, kicked at the disk with 0.1 m/s; 1000 periods of the first mode
//! (`2 pi / ω_n` = 16 ms: 16 s), 40 steps a period.
//!
//! **Tolerances and why.** 1e-7: on a linear problem the step is accepted after one solve
//! with the exact tangent (Newton's stop is on the residual, which that solve leaves at
//! round-off: docs/time-domain.md), so each step carries that solve's forward error,
//! about `cond(J) ε |δ|` with `δ` the predictor's error (a few 1e-3 of the increment here)
//! and `cond(J)` up to 1e6 for this disk on a light shaft: at most about 1e-12 of the
//! energy a step, 4e-8 summed over 4e4 steps if every error had the same sign (measured:
//! 6.7e-9; 3.5e-13 when every step also made a second, refining solve). A method error of
//! the lowest order the step allows, `(ω h)²` = 2.5e-2, would be five orders above it. At ρ∞ = 0.8, E may not grow by
//! more than round-off (1e-12 relative) from one output to the next.

use crate::common::jeffcott;
use drillstring::case::Case;
use drillstring::Run;
use std::path::Path;

fn energies(rho: f64) -> (Vec<f64>, Vec<f64>) {
    let period = 2.0 * std::f64::consts::PI / jeffcott::natural();
    let duration = 1000.0 * period;
    let h = period / 40.0;
    let tables = format!(
        "[simulate]\nduration = {duration:e}\ntime_step = {h:e}\noutput_interval = {:e}\n\
         speed_rpm = 3000.0\nprobes = [0.5]\nkick = {{ at = 0.5, velocity = 0.1 }}\n\
         spectral_radius = {rho}\n",
        40.0 * h
    );
    let text = jeffcott::case_text("jeffcott_energy", 10, 0.0, &tables)
        // No excitation: the kick alone.
        .replace("[[excitations]]", "[[ignored]]")
        .replace(
            "mass = 20",
            "polar_inertia = 0.5\ndiametral_inertia = 0.25\nmass = 20",
        );
    let text = remove_table(&text, "[[ignored]]");
    let case =
        Case::from_str_in(&text, Path::new("jeffcott_energy.toml"), Path::new(".")).expect("case");
    let mut run = Run::new(case).expect("run");
    let sim = run.simulate(&|_, _, _| {}).expect("simulate");
    (sim.time.clone(), sim.energy.clone())
}

/// The text without the table that starts with `header` (up to the next table).
fn remove_table(text: &str, header: &str) -> String {
    let mut out = String::new();
    let mut skipping = false;
    for line in text.lines() {
        if line.starts_with('[') {
            skipping = line.trim() == header;
        }
        if !skipping {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

#[test]
fn trapezoidal_rule_keeps_the_energy_and_dissipative_rule_never_adds_any() {
    let (time, e) = energies(1.0);
    let e0 = e[1];
    assert!(e0 > 0.0);
    let drift = e
        .iter()
        .skip(1)
        .map(|v| (v / e0 - 1.0).abs())
        .fold(0.0, f64::max);
    println!(
        "rho = 1: E(0+) = {e0:.9e} J over {:.2} s ({} outputs): largest drift {drift:.2e}",
        time.last().copied().unwrap_or(0.0),
        e.len()
    );
    assert!(drift < 1e-7, "drift {drift:e}");
    let (_, e) = energies(0.8);
    let mut worst_rise = 0.0f64;
    for w in e.windows(2).skip(1) {
        worst_rise = worst_rise.max((w[1] - w[0]) / e[1]);
    }
    println!(
        "rho = 0.8: E from {:.6e} to {:.6e} J; largest rise between outputs {worst_rise:.2e}",
        e[1],
        e.last().copied().unwrap_or(0.0)
    );
    assert!(worst_rise < 1e-12);
    assert!(e.last().copied().unwrap_or(f64::INFINITY) < e[1]);
}

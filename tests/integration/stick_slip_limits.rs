//! # Stick-slip, limits: the top's inertia torque and steady drilling in closed form
//!
//! **References.**
//! (a) Newton's second law for a rigid body: a string off bottom, with no friction,
//!     turned at a constant angular acceleration `Omega'` from the top, carries at MD s
//!     the torque `J Omega' (1 − s/L)`, `J = rho I_p L` its polar mass moment (the
//!     torsional waves oscillate about that value). `surface_torque` is the top
//!     element's torque, at its middle: `s = L / (2 n)` for n elements.
//! (b) Richard, Germay & Detournay (2007), J. Sound Vib. 305, 432–456, Eq. 1–4 (MODEL.md
//!     §13): steady drilling under a WOB `W` above the wear flats' force `a l sigma` has
//!     the depth of cut per revolution `d = (W − a l sigma) / (zeta a eps)`, the ROP
//!     `V = d Omega / 2 pi` and the torque `T = ½ a² eps d + ½ mu gamma a (a l sigma)`.
//!
//! **Goal.** (a) The top's torque of the time domain (the spin inertia of the reference
//! rotation, the mass matrix's rotary inertia, the surface torque from the top element).
//! (b) The bit law with its state-dependent delay, the constant hook load (`bit.mode =
//! "wob"`, the top freed axially) and the measures `mean_rop` and MSE: after a change of
//! speed the delay must follow the bit's own rotation for the ROP to move to the new
//! `d Omega / 2 pi` at the same WOB.
//!
//! **Cases.** (a) 100 m of 5 in pipe (0.127 x 0.1086 m, steel), vertical, gravity 0, no
//! contact, off bottom (`operation = "rotating_off_bottom"`, `bit.mode = "off_bottom"`),
//! 20 elements, turned from 0 to 60 rpm in 4 s at a constant rate (`Omega' = pi/2`), steps
//! of 1 ms, stiffness-proportional damping c_K = 1e-3 s (2.5 % of critical on the first
//! torsional mode; none on the rigid rotation, `K r = 0`, nor on the quasi-static twist,
//! constant in the reference frame). (b) 10 m of 6½ in collar (0.1651 x 0.0714 m) with a 50 t, 10 kg m² BHA mass at
//! the bit, vertical, gravity 0, WOB 100 kN, the issue's bit (a = 0.108 m, eps = 60 MPa,
//! zeta = 0.6, sigma = 60 MPa, l = 11 mm, mu = 0.6, gamma = 1), 8 blades, c_K = 1e-4 s;
//! 150 rpm, raised to 200 rpm between 1 and 1.5 s, 6 s, steps of 1 ms.
//!
//! **Expected numbers.** (a) `J = 7860 x 1.1884e-5 x 100 = 9.341 kg m²`, `J Omega'` =
//! 14.672 N m, at the top element's middle 14.306 N m.
//! (b) `d = 7.3868 mm`, `V = 0.024623 m/s` at 200 rpm, `T = 4894.27 N m`, MSE
//! `W/A + 2 pi T / (A d)` = 116.34 MPa.
//!
//! **Tolerances and why.** (a) 0.5 %: the mean over 2–4 s of the surface torque; the
//! string's first torsional mode (fixed–free, 8.0 Hz) rings about the quasi-static
//! torque with the amplitude of the start of the ramp, damped to e^{−2.5} of it by 2 s,
//! and the mean of what is left over 16 of its periods is below 0.1 % of it; the time
//! integration's error on a constant acceleration is none (Newmark is exact for it).
//! (b) 0.1 % on the ROP and the torque and 0.5 % on the MSE over the last half (3–6 s):
//! with a stiff string and `W` constant the steady state is exact up to the decay of the
//! transient of the speed change (the axial root with the delay is damped at about
//! `Omega tau / 2` = 0.7 of critical here, gone within the first second), the rows'
//! linear interpolation in the delay (1 ms steps: `(h Omega)²` = 4e-4 of a step's angle,
//! nothing on a steady state) and the regularized rotation's sign `tanh(Phi'/omega_r)`
//! (1 − 1e-300 at 200 rpm).

use crate::common::{self, StraightPipe};
use drillstring::Run;
use std::f64::consts::PI;

#[test]
fn off_bottom_top_torque_is_inertia_times_acceleration() {
    let text = StraightPipe {
        name: "stick_slip_inertia",
        length: 100.0,
        hole: 0.2159,
        od: 0.127,
        id: 0.1086,
        elements: 20,
        extra: r#"
[static]
operation = "rotating_off_bottom"

[damping]
mass = 0.0
stiffness = 1e-3

[simulate]
duration = 4.0
time_step = 1e-3
output_interval = 1e-2
speed_rpm = { time = [0.0, 4.0], rpm = [0.0, 60.0] }
bit = { mode = "off_bottom" }
"#,
        ..StraightPipe::STEEL
    }
    .toml();
    let mut run = Run::new(common::case_from_toml("stick_slip_inertia.toml", &text)).expect("run");
    let sim = run.simulate(&|_, _, _| {}).expect("simulate");
    let ip = PI / 32.0 * (0.127f64.powi(4) - 0.1086f64.powi(4));
    let j = 7860.0 * ip * 100.0;
    let expected = j * (2.0 * PI) / 4.0 * (1.0 - 1.0 / 40.0);
    let rows: Vec<f64> = sim
        .time
        .iter()
        .zip(&sim.surface_torque)
        .filter(|(t, _)| **t >= 2.0)
        .map(|(_, q)| *q)
        .collect();
    let mean = rows.iter().sum::<f64>() / rows.len() as f64;
    let (lo, hi) = rows
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &q| {
            (a.min(q), b.max(q))
        });
    println!(
        "J = {j:.4} kg m2, expected {expected:.4} N m; mean over 2-4 s {mean:.4} ({:+.2e}), range {lo:.3}..{hi:.3}",
        mean / expected - 1.0
    );
    assert!((mean / expected - 1.0).abs() < 5e-3, "{mean} vs {expected}");
    assert!(!sim.stick_slip.stick_slip);
    assert!(sim.stick_slip.mean_rop.is_none(), "no bit law off bottom");
}

/// The steady-drilling case of (b).
pub fn steady_case(name: &str, speed: &str, duration: f64, step: f64) -> String {
    let extra = format!(
        r#"
[damping]
mass = 0.0
stiffness = 1e-4

[[disks]]
at = "bit"
mass = 50000.0
polar_inertia = 10.0

[simulate]
duration = {duration:?}
time_step = {step:?}
output_interval = 1e-2
speed_rpm = {speed}
bit = {{ mode = "wob", radius = 0.108, blades = 8, epsilon = 60e6, zeta = 0.6, sigma = 60e6, wear_length = 0.011, mu = 0.6, gamma = 1.0 }}
"#
    );
    StraightPipe {
        name,
        length: 10.0,
        hole: 0.2159,
        od: 0.1651,
        id: 0.0714,
        elements: 10,
        loads: "wob = 100000.0\ntob = 4894.272",
        extra: &extra,
        ..StraightPipe::STEEL
    }
    .toml()
}

#[test]
fn steady_drilling_at_the_closed_form_rop() {
    let text = steady_case(
        "stick_slip_steady",
        "{ time = [0.0, 1.0, 1.5], rpm = [150.0, 150.0, 200.0] }",
        6.0,
        1e-3,
    );
    let mut run = Run::new(common::case_from_toml("stick_slip_steady.toml", &text)).expect("run");
    let sim = run.simulate(&|_, _, _| {}).expect("simulate");
    let (a, eps, zeta, sigma, l, mu, gamma) = (0.108, 60e6, 0.6, 60e6, 0.011, 0.6, 1.0);
    let wob = 1e5;
    let wf = a * l * sigma;
    let d = (wob - wf) / (zeta * a * eps);
    let omega = 200.0 * PI / 30.0;
    let rop = d * omega / (2.0 * PI);
    let torque = 0.5 * a * a * eps * d + 0.5 * mu * gamma * a * wf;
    let area = PI * a * a;
    let mse = wob / area + 2.0 * PI * torque / (area * d);
    let m = &sim.stick_slip;
    let got_rop = m.mean_rop.expect("a ROP on bottom");
    let got_mse = m.mse.expect("an MSE");
    let last = sim.time.len() - 1;
    let first = sim.time.partition_point(|&t| t < 3.0);
    let tob = sim.bit_torque[first..].iter().sum::<f64>() / (last + 1 - first) as f64;
    println!(
        "d = {d:.6e} m, ROP {rop:.6e} m/s: got {got_rop:.6e} ({:+.2e}); TOB {torque:.3} N m: got {tob:.3} ({:+.2e}); MSE {mse:.5e} Pa: got {got_mse:.5e} ({:+.2e}); severity {:.2e}, bounce {}",
        got_rop / rop - 1.0,
        tob / torque - 1.0,
        got_mse / mse - 1.0,
        m.severity,
        m.bit_bounce
    );
    assert!((got_rop / rop - 1.0).abs() < 1e-3, "ROP {got_rop} vs {rop}");
    assert!((tob / torque - 1.0).abs() < 1e-3, "TOB {tob} vs {torque}");
    assert!((got_mse / mse - 1.0).abs() < 5e-3, "MSE {got_mse} vs {mse}");
    assert!(!m.stick_slip && !m.bit_bounce);
    assert!(m.severity < 1e-3, "steady: severity {}", m.severity);
}

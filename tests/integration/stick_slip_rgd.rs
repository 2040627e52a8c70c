//! # Stick-slip: the Richard–Germay–Detournay discrete model
//!
//! **Reference.** Richard, Germay & Detournay (2007), "A simplified model to explore the
//! root cause of stick–slip vibrations in drilling systems with drag bits", J. Sound
//! Vib. 305, 432–456: a torsional pendulum (inertia `I` on a spring `C` turned at the
//! set-point from the top) and an axial mass `M` under a constant hook load, coupled
//! through the bit–rock law with its state-dependent delay (their Eq. 1–8; MODEL.md §13
//! and `dynamics::bit` for the form used, the same regularized sign and contact switch):
//! `I Phi'' = C (theta_sp − Phi) + T_0 − T(d, Phi')`, `M U'' = W_0 − W(d)`,
//! `d = N (U(t) − U(t − t_N))`, `Phi(t) − Phi(t − t_N) = 2 pi / N`. The test integrates
//! these two equations on its own (classical RK4, steps of 0.1 ms, the history kept at
//! every step and interpolated linearly in the angle): an independent implementation of
//! the published model, not the program's output.
//!
//! **Goal.** The full model reduced to the same two degrees of freedom gives the same
//! onset and limit cycle: a stiff string (10 m of 6½ in collar: first torsional and
//! axial modes above 70 Hz) carrying a BHA mass at the bit, the top freed axially under
//! the static hook load (`bit.mode = "wob"`: the whole string is the axial mass) and
//! the torsional spring the top drive's integral gain (`top.mode = "pi"`, `ki = C`,
//! `kp = 0`, a 1 kg m² top drive: the PI's `ki` is a spring to the set-point's rotation,
//! `dynamics::top`).
//!
//! **Case.** The bit of the issue, from Aarsnes & van de Wouw's parameter file as the
//! issue quotes it: a = 0.108 m, eps = 60 MPa, zeta = 0.6, sigma = 60 MPa, l = 11 mm,
//! gamma = 1, mu = 0.6, 4 blades. The pendulum and the mass are this test's choice (no
//! paper's): C = 1000 N m/rad, I = 100 kg m² in all (BHA 93.4 plus the collar's 5.63 and
//! the top drive's 1), M = 200 t in all (the collar's 1.37 t and the BHA's), W_0 = 100 kN;
//! the run starts from steady drilling at 60 rpm and the set-point moves to the test's
//! speed between 1 and 1.5 s; 20 s; friction regularization 0.01 m/s (omega_r = 0.093
//! rad/s, on both sides); steps of 1 ms.
//!
//! **Expected numbers.** From the reference integration (printed): at 100 and 200 rpm a
//! stick-slip limit cycle, severity 0.932 and 0.950, period 1.760 and 1.907 s, mean ROP
//! 1.194e-2 and 2.563e-2 m/s over 10–20 s. With these numbers RGD's steady drilling is
//! unstable at every speed tried (40 to 300 rpm: their paper's finding that the delay
//! coupling alone destabilizes it), so this case has no onset speed to compare; a run
//! left at the steady state with no change of speed stays there to round-off on both
//! sides (60 rpm: severity 0).
//!
//! **Tolerances and why.** On the limit cycle over 10–20 s: severity within 0.02
//! absolute, the period and the mean ROP within 1 %: the full model adds the string's
//! own high modes (above 70 Hz, far from the 0.5 Hz pendulum) and integrates with
//! generalized-alpha at 1 ms; the stick phases end on the regularized sign, where both
//! integrations resolve the slip-off to a step (1 ms of a 1.8 s period). Measured:
//! severity +0.8e-3 and −1.0e-3, period +0.09 % and +0.10 %, ROP −0.09 % and +0.07 %;
//! the reference at twice its step moves by less than 1e-4 in severity. The step
//! convergence of the full model's severity is `severity_converges_in_the_step`.

use crate::common::{self, StraightPipe};
use drillstring::Run;
use std::f64::consts::PI;

const A: f64 = 0.108;
const EPS: f64 = 60e6;
const ZETA: f64 = 0.6;
const SIGMA: f64 = 60e6;
const WEAR: f64 = 0.011;
const MU: f64 = 0.6;
const GAMMA: f64 = 1.0;
const BLADES: f64 = 4.0;
const C: f64 = 1000.0;
const W0: f64 = 1e5;
const REG: f64 = 0.01;
const RPM0: f64 = 60.0;

/// Steel collar: 10 m of 0.1651 x 0.0714 m, 7860 kg/m³.
fn collar() -> (f64, f64) {
    let area = PI / 4.0 * (0.1651f64.powi(2) - 0.0714f64.powi(2));
    let ip = PI / 32.0 * (0.1651f64.powi(4) - 0.0714f64.powi(4));
    (7860.0 * area * 10.0, 7860.0 * ip * 10.0)
}

const I_TOTAL: f64 = 100.0;
const M_TOTAL: f64 = 2e5;
const J_TOP: f64 = 1.0;

fn set_point(t: f64, rpm1: f64) -> (f64, f64) {
    // (speed rad/s, angle rad) of the set-point: RPM0 to rpm1 between 1 and 1.5 s.
    let (w0, w1) = (RPM0 * PI / 30.0, rpm1 * PI / 30.0);
    if t <= 1.0 {
        (w0, w0 * t)
    } else if t <= 1.5 {
        let s = t - 1.0;
        (
            w0 + (w1 - w0) * s / 0.5,
            w0 + w0 * s + 0.5 * (w1 - w0) / 0.5 * s * s,
        )
    } else {
        (w1, w0 + 0.5 * (w0 + w1) * 0.5 + w1 * (t - 1.5))
    }
}

struct Limit {
    severity: f64,
    period: Option<f64>,
    rop: f64,
    stick: bool,
}

fn limit(time: &[f64], rpm: &[f64], pos: &[f64], top_mean: f64) -> Limit {
    let first = time.partition_point(|&t| t < 10.0);
    let (t, r, p) = (&time[first..], &rpm[first..], &pos[first..]);
    let mean = r.iter().sum::<f64>() / r.len() as f64;
    let (lo, hi) = r
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    Limit {
        severity: (hi - lo) / (2.0 * mean),
        period: drillstring::dynamics::measures::crossing_period(t, r, mean),
        rop: (p[p.len() - 1] - p[0]) / (t[t.len() - 1] - t[0]),
        stick: lo < 0.02 * top_mean,
    }
}

/// RGD's two equations, RK4 at step `h`, rows every 10 ms: (time, bit rpm, U).
fn reference(rpm1: f64, h: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let wf = A * WEAR * SIGMA;
    let tf = 0.5 * MU * GAMMA * A * wf;
    let om0 = RPM0 * PI / 30.0;
    let d0 = (W0 - wf) / (ZETA * A * EPS);
    let v0 = d0 * om0 / (2.0 * PI);
    let t0 = 0.5 * A * A * EPS * d0 + tf;
    let dr = 0.01 * d0;
    let wr = REG / A;
    let mut hp: Vec<f64> = vec![0.0];
    let mut hu: Vec<f64> = vec![0.0];
    let back = |hp: &[f64], hu: &[f64], target: f64, phi: f64, u: f64| -> f64 {
        let n = hp.len();
        if target >= hp[n - 1] {
            let span = phi - hp[n - 1];
            let s = if span > 0.0 {
                ((target - hp[n - 1]) / span).clamp(0.0, 1.0)
            } else {
                0.0
            };
            return hu[n - 1] + s * (u - hu[n - 1]);
        }
        for k in (0..n - 1).rev() {
            let (p0, p1) = (hp[k], hp[k + 1]);
            if (p0 - target) * (p1 - target) <= 0.0 && p0 != p1 {
                return hu[k] + (target - p0) / (p1 - p0) * (hu[k + 1] - hu[k]);
            }
        }
        hu[0] + v0 * (target - hp[0]) / om0
    };
    let rhs = |hp: &[f64], hu: &[f64], t: f64, y: [f64; 4]| -> [f64; 4] {
        let [phi, w, u, v] = y;
        let d = BLADES * (u - back(hp, hu, phi - 2.0 * PI / BLADES, phi, u));
        let hh = if d <= 0.0 {
            0.0
        } else if d >= dr {
            1.0
        } else {
            let s = d / dr;
            s * s * (3.0 - 2.0 * s)
        };
        let psi = (w / wr).tanh();
        let wob = ZETA * A * EPS * d.max(0.0) * hh + wf * hh;
        let tob = 0.5 * A * A * EPS * d.max(0.0) * hh * psi.max(0.0) + tf * hh * psi;
        let (_, th) = set_point(t, rpm1);
        [
            w,
            (C * (th - phi) + t0 - tob) / I_TOTAL,
            v,
            (W0 - wob) / M_TOTAL,
        ]
    };
    let mut y = [0.0, om0, 0.0, v0];
    let mut t = 0.0;
    let (mut time, mut rpm, mut pos) = (vec![0.0], vec![RPM0], vec![0.0]);
    let every = (0.01 / h).round() as usize;
    let steps = (20.0 / h).round() as usize;
    for k in 1..=steps {
        let k1 = rhs(&hp, &hu, t, y);
        let y2: [f64; 4] = std::array::from_fn(|i| y[i] + 0.5 * h * k1[i]);
        let k2 = rhs(&hp, &hu, t + 0.5 * h, y2);
        let y3: [f64; 4] = std::array::from_fn(|i| y[i] + 0.5 * h * k2[i]);
        let k3 = rhs(&hp, &hu, t + 0.5 * h, y3);
        let y4: [f64; 4] = std::array::from_fn(|i| y[i] + h * k3[i]);
        let k4 = rhs(&hp, &hu, t + h, y4);
        y = std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        t = k as f64 * h;
        hp.push(y[0]);
        hu.push(y[2]);
        if k % every == 0 {
            time.push(t);
            rpm.push(y[1] * 30.0 / PI);
            pos.push(y[2]);
        }
    }
    (time, rpm, pos)
}

fn case(rpm1: f64) -> String {
    let (m_collar, j_collar) = collar();
    let extra = format!(
        r#"
[[disks]]
at = "bit"
mass = {:?}
polar_inertia = {:?}

[simulate]
duration = 20.0
time_step = 1e-3
output_interval = 1e-2
speed_rpm = {{ time = [0.0, 1.0, 1.5], rpm = [{RPM0:?}, {RPM0:?}, {rpm1:?}] }}
top = {{ mode = "pi", inertia = {J_TOP:?}, kp = 0.0, ki = {C:?} }}
bit = {{ mode = "wob", radius = {A:?}, blades = {BLADES:?}, epsilon = {EPS:?}, zeta = {ZETA:?}, sigma = {SIGMA:?}, wear_length = {WEAR:?}, mu = {MU:?}, gamma = {GAMMA:?} }}
friction = {{ regularization = {REG:?} }}
"#,
        M_TOTAL - m_collar,
        I_TOTAL - j_collar - J_TOP
    );
    let wf = A * WEAR * SIGMA;
    let d0 = (W0 - wf) / (ZETA * A * EPS);
    let t0 = 0.5 * A * A * EPS * d0 + 0.5 * MU * GAMMA * A * wf;
    let loads = format!("wob = {W0:?}\ntob = {t0:?}");
    StraightPipe {
        name: "stick_slip_rgd",
        length: 10.0,
        hole: 0.2159,
        od: 0.1651,
        id: 0.0714,
        elements: 10,
        loads: &loads,
        extra: &extra,
        ..StraightPipe::STEEL
    }
    .toml()
}

fn compare(rpm1: f64, step: f64) -> (Limit, Limit) {
    let (t, r, p) = reference(rpm1, 1e-4);
    let reference_limit = limit(&t, &r, &p, rpm1);
    let (t2, r2, p2) = reference(rpm1, 2e-4);
    let coarse = limit(&t2, &r2, &p2, rpm1);
    let text = case(rpm1).replace("time_step = 1e-3", &format!("time_step = {step:?}"));
    let mut run = Run::new(common::case_from_toml("stick_slip_rgd.toml", &text)).expect("run");
    let sim = run.simulate(&|_, _, _| {}).expect("simulate");
    let ours = limit(&sim.time, &sim.bit_rpm, &sim.bit_position, rpm1);
    println!(
        "{rpm1} rpm: reference severity {:.4} (2e-4 s: {:.4}), period {:?} ({:?}), ROP {:.5e} ({:.5e}), stick {}; \
         full model severity {:.4}, period {:?}, ROP {:.5e}, stick {}; summary severity {:.4}, period {:?}",
        reference_limit.severity,
        coarse.severity,
        reference_limit.period,
        coarse.period,
        reference_limit.rop,
        coarse.rop,
        reference_limit.stick,
        ours.severity,
        ours.period,
        ours.rop,
        ours.stick,
        sim.stick_slip.severity,
        sim.stick_slip.period_s,
    );
    (reference_limit, ours)
}

#[test]
fn limit_cycle_against_the_two_equations() {
    for rpm in [100.0, 200.0] {
        let (r, o) = compare(rpm, 1e-3);
        assert!(r.stick && o.stick, "{rpm} rpm: stick-slip on both sides");
        assert!(
            (o.severity - r.severity).abs() < 0.02,
            "{rpm} rpm: severity {} vs {}",
            o.severity,
            r.severity
        );
        let (Some(pr), Some(po)) = (r.period, o.period) else {
            panic!("{rpm} rpm: a period on both sides");
        };
        assert!(
            (po / pr - 1.0).abs() < 0.01,
            "{rpm} rpm: period {po} vs {pr}"
        );
        assert!(
            (o.rop / r.rop - 1.0).abs() < 0.01,
            "{rpm} rpm: ROP {} vs {}",
            o.rop,
            r.rop
        );
    }
}

/// The severity index at 200 rpm with steps of 2, 1 and 0.5 ms: the differences shrink
/// (generalized-alpha is second order away from the stick–slip switches, first order
/// through them).
#[test]
fn severity_converges_in_the_step() {
    let severity = |h: f64| {
        let text = case(200.0).replace("time_step = 1e-3", &format!("time_step = {h:?}"));
        let mut run = Run::new(common::case_from_toml("stick_slip_rgd.toml", &text)).expect("run");
        let sim = run.simulate(&|_, _, _| {}).expect("simulate");
        sim.stick_slip.severity
    };
    let (s2, s1, s05) = (severity(2e-3), severity(1e-3), severity(5e-4));
    println!(
        "severity at 2, 1, 0.5 ms: {s2:.5}, {s1:.5}, {s05:.5}; differences {:.2e}, {:.2e}",
        s1 - s2,
        s05 - s1
    );
    assert!(
        (s05 - s1).abs() < 0.01,
        "severity not converged: {s1} vs {s05}"
    );
    assert!((s05 - s1).abs() <= (s1 - s2).abs() + 1e-3);
}

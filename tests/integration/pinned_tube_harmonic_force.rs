//! # A pinned–pinned tube under a harmonic lateral force at mid-span
//!
//! **Reference.** The exact steady-state solution of a uniform beam under a harmonic point
//! force, by the dynamic-stiffness (exact shape function) method: the beam equation with
//! rotary inertia (Rayleigh beam; S. S. Rao, *Vibration of Continuous Systems*, 2nd ed.,
//! Wiley 2019, §11.4 and §11.9),
//!
//! `EI w'''' + ρ I_ω ω² w'' − ρ A ω² w = F δ(x − L/2)`,
//!
//! solved on each half with `w = A sin βx + B sinh αx` (pinned end: `w = w'' = 0`),
//! `w'(L/2) = 0` by symmetry and the shear jump `EI [w'''] = F` under the force, where
//! `α², −β²` are the roots of `EI s⁴ + ρ I_ω ω² s² − ρ A ω² = 0`. Then
//!
//! `w(L/2) = F / (2 EI (α² + β²)) · (tan(βL/2)/β − tanh(αL/2)/α)`,
//! `M(L/2) = EI w''(L/2) = −F / (2 (α² + β²)) · (β tan(βL/2) + α tanh(αL/2))`,
//!
//! which reduce to `F L³/(48 EI)` and `−F L/4` at ω → 0. `I_ω = I (1 − 2Ω/ω)` is the
//! diametral inertia less the gyroscopic effect of the spin Ω for a forward whirl
//! (`Ip = 2I`); with order 1000 it changes the answer by < 1e-6.
//!
//! **Goal.** The forced response on the full banded model for a distributed-mass beam:
//! the load of a rotating lateral force (`bit_lateral` placed at mid-span with `at`), the
//! complex band LU away from resonance, the orbit's semi-axis and the bending moment from
//! the element end forces (MODEL.md §12), against the exact solution, below the first
//! resonance and between resonances, with mesh convergence.
//!
//! **Sketch** (straight vertical "well" 10 m wide; gravity 0; no contact, fluid, damping):
//!
//! ```text
//!   o   top, MD 0: u = v = w = rz = 0 (pinned)
//!   |
//!   |   drill-pipe tube OD 0.127 m, ID 0.1086 m, L = 10 m, N elements
//!   o-> F = 1000 N rotating forward at ω = 1000 Ω, at MD 5 m
//!   |
//!   o   bit, MD 10 m: u = v = 0 (pinned)
//! ```
//!
//! **Parameters.** Steel E = 2.1e11 Pa, ρ = 7860 kg/m³, ν = 0.3. Shear switched off with
//! a shear factor of 1e6 (the Timoshenko element then is the Euler–Bernoulli element with
//! rotary inertia: the Rayleigh beam above). First frequency f₁ ≈ 3.39 Hz; the force at
//! mid-span drives the odd modes only (f₁, 9 f₁, 25 f₁ ...).
//! Frequencies tested: 0.5 f₁ (below the first resonance), 2.5 f₁ and 6.5 f₁ (between
//! the first and third), 12.5 f₁ (between the third and fifth), with f₁ = (π/L)² √(EI/ρA)/2π.
//!
//! **Expected numbers.** Printed by the test for each mesh (the closed form above is
//! evaluated in the test, independently of the program).
//!
//! **Tolerances and why.** The cubic Hermite element's displacements converge as h⁴;
//! the moment from `K_e x_e` (MODEL.md §12) leaves out the element's own inertia forces,
//! an O(h²) error. The moment error is measured against the static moment `F L/4`
//! (2500 N·m), not against the local value, which passes near zero between resonances
//! (24.8 N·m at 12.5 f₁). Measured (printed): amplitude error falls by 16 and moment error
//! by 4 on each halving of h; on 64 elements they are at most 4.4e-6 and 4.3e-4 F L/4, on 128 elements 2.1e-7
//! and 1.1e-4 F L/4.
//! Asserted on 128 elements: amplitude 1e-6 relative, moment 2.5e-4 F L/4; and each
//! halving of h divides the amplitude error by more than 12 and, from 32 elements on, the
//! moment error by more than 3.5 (16 elements are pre-asymptotic at 6.5 f₁: ratio 2.9),
//! while the finer error is above the rounding floor (1e-7 for the amplitude).

use drillstring::case::{Case, ResponseModel};
use drillstring::response;
use drillstring::Analysis;
use std::f64::consts::PI;
use std::path::Path;

const L: f64 = 10.0;
const OD: f64 = 0.127;
const ID: f64 = 0.1086;
const E: f64 = 2.1e11;
const RHO: f64 = 7860.0;
const F: f64 = 1000.0;
const ORDER: f64 = 1000.0;
const RATIOS: [f64; 4] = [0.5, 2.5, 6.5, 12.5];

fn area() -> f64 {
    PI * (OD * OD - ID * ID) / 4.0
}

fn inertia() -> f64 {
    PI * (OD.powi(4) - ID.powi(4)) / 64.0
}

fn first_frequency_hz() -> f64 {
    (PI / L).powi(2) * (E * inertia() / (RHO * area())).sqrt() / (2.0 * PI)
}

/// The exact mid-span amplitude and moment at excitation `omega`, spin `spin` (rad/s).
fn exact(omega: f64, spin: f64) -> (f64, f64) {
    let ei = E * inertia();
    let p = RHO * inertia() * (omega * omega - 2.0 * spin * omega) / ei;
    let q = RHO * area() * omega * omega / ei;
    let root = (p * p + 4.0 * q).sqrt();
    let alpha = ((root - p) / 2.0).sqrt();
    let beta = ((root + p) / 2.0).sqrt();
    let s = alpha * alpha + beta * beta;
    let x = L / 2.0;
    let w = F / (2.0 * ei * s) * ((beta * x).tan() / beta - (alpha * x).tanh() / alpha);
    let m = -F / (2.0 * s) * (beta * (beta * x).tan() + alpha * (alpha * x).tanh());
    (w.abs(), m.abs())
}

fn speeds_rpm() -> Vec<f64> {
    RATIOS
        .iter()
        .map(|r| r * first_frequency_hz() * 60.0 / ORDER)
        .collect()
}

fn tube(elements: usize) -> Case {
    let speeds: Vec<String> = speeds_rpm().iter().map(|s| format!("{s:?}")).collect();
    let text = format!(
        r#"
name = "pinned_tube"
[well]
stations = [[0.0, 0.0, 0.0], [{L:?}, 0.0, 0.0]]
[[well.sections]]
bottom_md = {L:?}
diameter = 10.0
friction = 0.0
[materials.steel]
density = {RHO:?}
young_modulus = {E:e}
poisson_ratio = 0.3
shear_factor = 1e6
[contact]
enabled = false
[loads]
gravity = 0.0
[[string]]
type = "pipe"
length = {L:?}
od = {OD}
id = {ID}
elements = {elements}
[[constraints]]
at = "top"
dofs = ["u", "v", "w", "rz"]
[[constraints]]
at = "bit"
dofs = ["u", "v"]
[[excitations]]
name = "mid-span force"
kind = "bit_lateral"
at = 5.0
order = {ORDER:?}
amplitude = {F:?}
[response]
probes = [5.0]
[campbell]
speeds_rpm = [{}]
modes = 4
"#,
        speeds.join(", ")
    );
    Case::from_str_in(&text, Path::new("pinned_tube.toml"), Path::new(".")).expect("valid case")
}

/// (amplitude error, moment error) at each tested frequency on `elements` elements.
fn errors(elements: usize) -> Vec<(f64, f64)> {
    let a = Analysis::new(tube(elements)).expect("analysis");
    let r = response::respond(
        &a.model,
        &a.system,
        &a.basis,
        &a.reduced,
        None,
        ResponseModel::Full,
        2,
    )
    .expect("response");
    let node = r.probe_nodes[0];
    assert!((a.model.mesh.nodes[node].md - 5.0).abs() < 1e-12);
    r.speeds_rpm
        .iter()
        .enumerate()
        .map(|(s, &rpm)| {
            let spin = rpm * PI / 30.0;
            let (w, m) = exact(ORDER * spin, spin);
            let h = &r.harmonics[s][0].amplitudes;
            let (ew, em) = (h.lateral[node] / w - 1.0, h.bending_moment[node] / m - 1.0);
            println!(
                "N = {elements:3}, f/f1 = {:5.2}: |w| = {w:.6e} m (error {ew:+.2e}), |M| = {m:.6e} N·m (error {em:+.2e}, {:.2e} F L/4)",
                RATIOS[s],
                (h.bending_moment[node] - m).abs() / (F * L / 4.0)
            );
            // The moment error against the static moment F L / 4 (see the header).
            let em_static = (h.bending_moment[node] - m).abs() / (F * L / 4.0);
            (ew.abs(), em_static)
        })
        .collect()
}

#[test]
fn mid_span_amplitude_and_moment_converge_to_the_exact_beam_solution() {
    let meshes = [16, 32, 64, 128];
    let all: Vec<Vec<(f64, f64)>> = meshes.iter().map(|&n| errors(n)).collect();
    let fine = &all[meshes.len() - 1];
    for (k, &(ew, em)) in fine.iter().enumerate() {
        assert!(ew < 1e-6, "f/f1 = {}: amplitude error {ew:e}", RATIOS[k]);
        assert!(
            em < 2.5e-4,
            "f/f1 = {}: moment error {em:e} F L/4",
            RATIOS[k]
        );
    }
    for (j, pair) in all.windows(2).enumerate() {
        for (k, (coarse, finer)) in pair[0].iter().zip(&pair[1]).enumerate() {
            println!(
                "f/f1 = {:5.2}: error ratios on halving h: amplitude {:.2}, moment {:.2}",
                RATIOS[k],
                coarse.0 / finer.0,
                coarse.1 / finer.1
            );
            // Below 1e-7 the amplitude error is at the rounding floor of the solve (5e-9 at
            // 0.5 f1 on 128 elements).
            if finer.0 > 1e-7 {
                assert!(
                    coarse.0 / finer.0 > 12.0,
                    "f/f1 = {}: amplitude {:e} -> {:e}",
                    RATIOS[k],
                    coarse.0,
                    finer.0
                );
            }
            // 16 elements are not yet in the asymptotic range at 6.5 f1 (ratio 2.9).
            if finer.1 > 1e-9 && j > 0 {
                assert!(
                    coarse.1 / finer.1 > 3.5,
                    "f/f1 = {}: moment {:e} -> {:e}",
                    RATIOS[k],
                    coarse.1,
                    finer.1
                );
            }
        }
    }
}

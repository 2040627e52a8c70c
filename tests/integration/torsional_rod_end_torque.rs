//! # A fixed–free shaft under a harmonic torque at its free end
//!
//! **Reference.** Forced torsional vibration of a uniform shaft, clamped at `x = 0`, a
//! harmonic torque `T cos ωt` at the free end `x = L`: the wave equation
//! `ρ J θ_tt = G J θ_xx` with `θ(0) = 0`, `G J θ_x(L) = T` gives `θ = Θ sin(kx)` with
//! `G J k Θ cos(kL) = T`, so the end twist is
//!
//! `θ(L) = T tan(kL) / (G J k)`,  `k = ω / c`,  `c = √(G/ρ)`
//!
//! (S. S. Rao, *Vibration of Continuous Systems*, 2nd ed., Wiley 2019, §10.2 and §10.6,
//! forced response of shafts; it tends to the static `T L / (G J)` as ω → 0).
//!
//! **Goal.** A `bit_torsional` excitation: its torque on `rz` of the bit node, the full
//! banded solve and the `bit_torsional_rad` amplitude, below the first resonance and
//! between resonances, with mesh convergence.
//!
//! **Sketch** (straight vertical "well" 10 m wide; gravity 0; no contact, fluid, damping):
//!
//! ```text
//!   ///////  top, MD 0: all six dofs fixed (clamped)
//!      |
//!      |     solid steel shaft D = 0.2 m, L = 5 m, N equal elements
//!      |
//!      o     bit, MD 5 m: free; torque T = 500 N·m at ω
//! ```
//!
//! **Parameters.** E = 2.1e11 Pa, ν = 0.3 (G = 8.0769e10 Pa), ρ = 7860 kg/m³,
//! J = Ip = π D⁴/32; c = 3205.60 m/s; the resonances are at `kL = (2n − 1) π/2`,
//! f₁ = c/(4L) = 160.28 Hz. Excitation at order 1, at f = 0.5 f₁, 2.2 f₁ and 4.3 f₁
//! (`kL` = 0.785, 3.456, 6.754: below f₁, between f₁ and f₂ = 3 f₁, between f₂ and
//! f₃ = 5 f₁).
//!
//! **Expected numbers.** `θ(L)` = 2.5089e-4 rad (0.5 f₁; static `T L/(G J)` = 1.9705e-4),
//! 1.8527e-5 rad (2.2 f₁), 1.4865e-5 rad (4.3 f₁) (evaluated in the test from the
//! closed form).
//!
//! **Tolerances and why.** Torsion of a straight shaft is uncoupled from bending and
//! stretching, and the spin does not enter it (no fluid, no damping), so the only error is
//! the mesh's: linear elements with consistent inertia, O((kh)²), largest at the highest
//! frequency. Measured (printed): the error falls by 4.0 on each halving of h; on 160
//! elements it is −5.7e-7, −2.1e-4 and −1.2e-3 at the three frequencies. Asserted: below
//! 2e-3 on 160 elements at every frequency, and a ratio above 3.5 between successive
//! meshes (the h² rate itself).

use drillstring::case::{Case, ResponseModel};
use drillstring::response;
use drillstring::Analysis;
use std::f64::consts::PI;
use std::path::Path;

const L: f64 = 5.0;
const D: f64 = 0.2;
const E: f64 = 2.1e11;
const NU: f64 = 0.3;
const RHO: f64 = 7860.0;
const T: f64 = 500.0;
const RATIOS: [f64; 3] = [0.5, 2.2, 4.3];

fn shear_modulus() -> f64 {
    E / (2.0 * (1.0 + NU))
}

fn wave_speed() -> f64 {
    (shear_modulus() / RHO).sqrt()
}

fn exact(omega: f64) -> f64 {
    let j = PI * D.powi(4) / 32.0;
    let k = omega / wave_speed();
    (T * (k * L).tan() / (shear_modulus() * j * k)).abs()
}

fn shaft(elements: usize) -> Case {
    let f1 = wave_speed() / (4.0 * L);
    let speeds: Vec<String> = RATIOS
        .iter()
        .map(|r| format!("{:?}", r * f1 * 60.0))
        .collect();
    let text = format!(
        r#"
name = "torsional_rod_end_torque"
[well]
stations = [[0.0, 0.0, 0.0], [{L:?}, 0.0, 0.0]]
[[well.sections]]
bottom_md = {L:?}
diameter = 10.0
friction = 0.0
[materials.steel]
density = {RHO:?}
young_modulus = {E:e}
poisson_ratio = {NU}
[contact]
enabled = false
[loads]
gravity = 0.0
[[string]]
type = "pipe"
length = {L:?}
od = {D}
id = 0.0
elements = {elements}
[[constraints]]
at = "top"
dofs = ["u", "v", "w", "rx", "ry", "rz"]
[[excitations]]
kind = "bit_torsional"
order = 1
amplitude = {T:?}
[campbell]
speeds_rpm = [{}]
modes = 4
"#,
        speeds.join(", ")
    );
    Case::from_str_in(
        &text,
        Path::new("torsional_rod_end_torque.toml"),
        Path::new("."),
    )
    .expect("valid case")
}

fn errors(elements: usize) -> Vec<f64> {
    let a = Analysis::new(shaft(elements)).expect("analysis");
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
    r.speeds_rpm
        .iter()
        .enumerate()
        .map(|(s, &rpm)| {
            let theta = exact(rpm * PI / 30.0);
            let found = r.harmonics[s][0].amplitudes.bit_torsional;
            let e = found / theta - 1.0;
            println!(
                "N = {elements:3}, f/f1 = {}: θ(L) = {theta:.6e} rad, model {found:.6e} ({e:+.2e})",
                RATIOS[s]
            );
            e.abs()
        })
        .collect()
}

#[test]
fn end_twist_converges_to_the_closed_form() {
    let meshes = [20, 40, 80, 160];
    let all: Vec<Vec<f64>> = meshes.iter().map(|&n| errors(n)).collect();
    for (k, e) in all[meshes.len() - 1].iter().enumerate() {
        assert!(
            *e < 2e-3,
            "f/f1 = {}: error {e:e} on 160 elements",
            RATIOS[k]
        );
    }
    for pair in all.windows(2) {
        for (k, (coarse, fine)) in pair[0].iter().zip(&pair[1]).enumerate() {
            let ratio = coarse / fine;
            println!("f/f1 = {}: error ratio on halving h {ratio:.3}", RATIOS[k]);
            assert!(ratio > 3.5, "f/f1 = {}: {coarse:e} -> {fine:e}", RATIOS[k]);
        }
    }
}

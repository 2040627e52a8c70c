//! # The reduced forced response converges to the full one as the basis grows
//!
//! **Reference.** The full banded solve of `(−ω² M + iω C(Ω) + K(Ω)) x = F` on the same
//! model (MODEL.md §12), itself checked against closed forms in
//! `tests/integration/jeffcott_unbalance_response.rs`, `tests/integration/pinned_tube_harmonic_force.rs` and
//! `tests/integration/torsional_rod_end_torque.rs`. The reduced solve projects the same equation on
//! the lowest `n` modes of the prestressed basis (Eq. 17), `x = Φ q`; by the Galerkin
//! property its error vanishes as the basis spans the response, i.e. as `n` grows.
//!
//! **Goal.** Measure and show (the table printed, reproduced in docs/forced-response.md)
//! how the reduced response approaches the full one with the basis size, on a case with
//! every speed-dependent term: fluid inside and outside (added mass, fluid damping and
//! circulatory stiffness), viscous fluid damping at the excitation frequency, Rayleigh
//! damping, gyroscopic terms, a forward unbalance and a backward lateral force.
//!
//! **Sketch** (straight vertical hole 0.2159 m, contact off, gravity on):
//!
//! ```text
//!   ///////  top, MD 0: all six dofs fixed (clamped)
//!      |
//!      |     drill collar OD 0.1588 m, ID 0.0714 m, L = 30 m, 60 elements, hanging
//!      #     MD 15 m: unbalance m e = 0.01 kg·m (order 1)
//!      #     MD 20 m: lateral force 500 N, order −2 (backward)
//!      o     bit, MD 30 m: u = v = 0 (pinned laterally)
//! ```
//!
//! **Parameters.** Steel (7860 kg/m³, 2.1e11 Pa, ν 0.3); mud 1200 kg/m³, f_f = 0.013,
//! η = 1e-6 m²/s; c_M = 0.03 1/s; speeds 50 to 300 rpm by 50.
//!
//! **Expected.** The largest relative difference (over speeds, excitations and nodes, of
//! the lateral amplitude and the bending stress, against the full solution's largest
//! value) decreases at every doubling of the basis. Measured:
//!
//! | basis modes | lateral amplitude | bending stress |
//! |---:|---:|---:|
//! | 4 | 9.97e-1 | 9.98e-1 |
//! | 8 | 7.89e-1 | 8.86e-1 |
//! | 16 | 5.90e-2 | 4.09e-1 |
//! | 32 | 1.22e-2 | 2.28e-1 |
//! | 64 | 1.91e-3 | 1.02e-1 |
//! | 128 | 2.74e-4 | 2.96e-2 |
//!
//! The displacements converge fast; the stresses slowly: under a point force the moment
//! has a kink (a jump of the shear force) that only high modes represent, the classical
//! weakness of modal superposition for internal forces (a static correction, the mode
//! acceleration method, would remove it; not done). This is why the full model is the
//! default.
//!
//! **Tolerances and why.** Each doubling of the basis must divide both differences by more
//! than 1.1 (the smallest measured factor is 1.13, the stress from 4 to 8 modes);
//! with 128 modes the lateral difference must be below 1e-3 (measured 2.7e-4) and the
//! stress difference below 6e-2 (measured 3.0e-2).

use drillstring::case::{Case, ResponseModel};
use drillstring::response::{self, Response};
use drillstring::Analysis;
use std::path::Path;

fn collar(modes: usize) -> Case {
    let text = format!(
        r#"
name = "reduced_response"
[well]
stations = [[0.0, 0.0, 0.0], [30.0, 0.0, 0.0]]
[[well.sections]]
bottom_md = 30.0
diameter = 0.2159
friction = 0.0
[materials.steel]
density = 7860.0
young_modulus = 2.1e11
poisson_ratio = 0.3
[fluid]
density = 1200.0
friction_factor = 0.013
kinematic_viscosity = 1e-6
[contact]
enabled = false
[damping]
mass = 0.03
[[string]]
type = "collar"
length = 30.0
od = 0.1588
id = 0.0714
elements = 60
[[constraints]]
at = "top"
dofs = ["u", "v", "w", "rx", "ry", "rz"]
[[constraints]]
at = "bit"
dofs = ["u", "v"]
[[excitations]]
name = "unbalance"
kind = "unbalance"
at = 15.0
mass_eccentricity = 0.01
[[excitations]]
name = "backward force"
kind = "bit_lateral"
at = 20.0
order = -2
amplitude = 500.0
[campbell]
speeds_rpm = {{ from = 50.0, to = 300.0, step = 50.0 }}
modes = {modes}
"#
    );
    Case::from_str_in(&text, Path::new("reduced_response.toml"), Path::new("."))
        .expect("valid case")
}

fn run(modes: usize, how: ResponseModel) -> Response {
    let a = Analysis::new(collar(modes)).expect("analysis");
    response::respond(&a.model, &a.system, &a.basis, &a.reduced, None, how, 2).expect("response")
}

/// Largest difference of lateral amplitude and of bending stress against the full
/// solution's largest value, over speeds, excitations and nodes.
fn difference(full: &Response, reduced: &Response) -> (f64, f64) {
    let mut out = (0.0f64, 0.0f64);
    for (hf, hr) in full
        .harmonics
        .iter()
        .flatten()
        .zip(reduced.harmonics.iter().flatten())
    {
        let (f, r) = (&hf.amplitudes, &hr.amplitudes);
        let scale = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
        let diff = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max)
                / scale(a)
        };
        out.0 = out.0.max(diff(&f.lateral, &r.lateral));
        out.1 = out.1.max(diff(&f.bending_stress, &r.bending_stress));
    }
    out
}

#[test]
fn the_reduced_response_converges_to_the_full_one() {
    let full = run(4, ResponseModel::Full);
    // The full solve does not depend on the basis.
    assert_eq!(run(8, ResponseModel::Full).harmonics, full.harmonics);
    let sizes = [4, 8, 16, 32, 64, 128];
    let mut previous: Option<(f64, f64)> = None;
    println!("| basis modes | lateral amplitude | bending stress |");
    println!("|---:|---:|---:|");
    let mut last = (0.0, 0.0);
    for &n in &sizes {
        let reduced = run(n, ResponseModel::Reduced);
        let d = difference(&full, &reduced);
        println!("| {n} | {:.2e} | {:.2e} |", d.0, d.1);
        if let Some(p) = previous {
            assert!(
                d.0 < p.0 / 1.1 && d.1 < p.1 / 1.1,
                "{n} modes: {d:?} after {p:?}"
            );
        }
        previous = Some(d);
        last = d;
    }
    assert!(last.0 < 1e-3 && last.1 < 0.06, "128 modes: {last:?}");
}

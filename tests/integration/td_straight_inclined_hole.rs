//! # Pick-up and slack-off of a pipe lying in a straight inclined hole
//!
//! **Source.** The soft-string torque-and-drag model of C. A. Johancsik, D. B. Friesen and
//! R. Dawson, "Torque and drag in directional wells — prediction and measurement",
//! J. Pet. Tech. 36(6), 1984 (SPE 11380), Eq. 1–2: in a straight hole of inclination θ
//! the pipe lies on the low side with the normal force `w sin θ` per metre and the axial
//! friction `mu w sin θ` opposes the motion, so at the hook
//! - pick-up (tripping out): `H = w L (cos θ + mu sin θ)`,
//! - slack-off (tripping in): `H = w L (cos θ - mu sin θ)`,
//!
//! exact for the soft string in a straight hole (no curvature, the normal force is the
//! weight's lateral component alone).
//!
//! **Problem.** Survey `[[0, 60, 0], [2000, 60, 0]]`, one open-hole section 0.2159 m,
//! mu = 0.3; pipe OD 0.127 m, ID 0.1086 m, L = 2000 m, 1000 elements of 2 m, steel
//! 7860 kg/m³, E 2.1e11 Pa, nu 0.3; mud 1200 kg/m³; no WOB, no TOB; the top node clamped
//! on the hole axis (six dofs), the bit free (it lies on the low side like the rest).
//! `w = 9.81 (7860 - 1200) pi (0.0635² - 0.0543²) = 222.447 N/m`.
//!
//! **Expected.** `w L cos θ = 222 447 N`, `mu w L sin θ = 115 586 N`:
//! pick-up `H = 338 033 N`, slack-off `H = 106 861 N`; torque zero everywhere.
//!
//! **Tolerances.**
//! - Soft string: 1e-9 relative (it integrates the same equations; only rounding).
//! - Stiff string: 1 % (the issue's). The stiff string is exact in its own balance:
//!   along the string the hook load is `w L cos θ ± mu Σ N` with `Σ N` the contact
//!   normal forces it finds, checked to 1e-6 (the Newton residual is < 1e-7 of the loads).
//!   `Σ N` falls short of `W_lat = w L sin θ` by what the clamp at the top carries: a
//!   span of string hangs from the clamp on the axis to its touch-down on the wall,
//!   about `sqrt(2 T j0 / (w sin θ))` = 10 m at T = 338 kN, j0 = 0.0445 m (see
//!   tests/integration/inclined_hole_soft_string.rs for the same effect at 1000 m), so the friction
//!   is short by `mu w sin θ × 10 m ≈ 0.6 kN`: 0.2 % of the pick-up load, 0.6 % of the
//!   slack-off load (whose friction term is subtracted).
//!
//! **Measured** (`cargo test --release --test integration td_straight_inclined_hole:: -- --nocapture`):
//! soft string 2e-14 (both); stiff string pick-up 337 202.7 N (−0.25 %), slack-off
//! 107 456.3 N (+0.56 %), 12 Newton iterations each, 0.11 s; `Σ N` = 0.9928 and 0.9948
//! `W_lat`, and the hook load equals `w L cos θ ± mu Σ N` to rounding.

use crate::common;

use drillstring::case::Operation;
use drillstring::torque_drag::{self, soft_string};
use drillstring::{statics, Model};

const THETA_DEG: f64 = 60.0;
const LENGTH: f64 = 2000.0;
const MU: f64 = 0.3;

fn case_text(operation: &str) -> String {
    format!(
        r#"
name = "td_straight_inclined_hole"

[well]
stations = [[0.0, {THETA_DEG:.1}, 0.0], [{LENGTH:.1}, {THETA_DEG:.1}, 0.0]]

[[well.sections]]
name = "open hole"
bottom_md = {LENGTH:.1}
diameter = 0.2159
friction = {MU}

[materials.steel]
density = 7860.0
young_modulus = 2.1e11
poisson_ratio = 0.3

[fluid]
density = 1200.0

[loads]
gravity = 9.81
wob = 50000.0
tob = 4000.0

[[string]]
type = "pipe"
name = "5 in pipe"
length = {LENGTH:.1}
od = 0.127
id = 0.1086
elements = 1000

[[constraints]]
at = "top"
dofs = ["u", "v", "w", "rx", "ry", "rz"]

[static]
operation = "{operation}"
"#
    )
}

fn weight_per_metre() -> f64 {
    let pi = std::f64::consts::PI;
    9.81 * (7860.0 - 1200.0) * pi * (0.0635f64.powi(2) - 0.0543f64.powi(2))
}

#[test]
fn pick_up_and_slack_off_in_a_straight_inclined_hole() {
    let w = weight_per_metre();
    let th = THETA_DEG.to_radians();
    for (name, sign) in [("tripping_out", 1.0), ("tripping_in", -1.0)] {
        let expected = w * LENGTH * (th.cos() + sign * MU * th.sin());
        let model = Model::new(common::case_from_toml(
            "td_straight_inclined_hole.toml",
            &case_text(name),
        ))
        .expect("mesh");
        assert_eq!(
            model.case.statics.operation,
            Operation::from_name(name).unwrap()
        );
        // The loads of the operation: no WOB, no TOB, whatever [loads] says.
        assert_eq!(model.case.statics.bit_loads(&model.case.loads), (0.0, 0.0));

        let soft = soft_string::solve(&model.case, &model.well, &model.mesh);
        let soft_err = (soft.hook_load - expected).abs() / expected;
        println!(
            "{name}: expected {expected:.1} N, soft {:.3} N (rel {soft_err:.2e})",
            soft.hook_load
        );
        assert!(
            soft_err < 1e-9,
            "{name}: soft {} vs {expected}",
            soft.hook_load
        );
        assert!(soft.node_torque.iter().all(|&t| t == 0.0));

        let clock = std::time::Instant::now();
        let st = statics::solve(&model.case, &model.mesh, &model.dofs).expect("converges");
        let seconds = clock.elapsed().as_secs_f64();
        let normal: f64 = st.contacts.iter().map(|c| c.normal_force).sum();
        let axial_friction: f64 = st.contacts.iter().map(|c| c.axial_friction).sum();
        let balance = w * LENGTH * th.cos() + sign * MU * normal;
        let stiff_err = (st.hook_load - expected) / expected;
        println!(
            "{name}: stiff {:.1} N (rel {stiff_err:+.3e}), {} iterations, {seconds:.2} s; \
             sum N {normal:.1} N = {:.5} W_lat; w L cos + mu sum N = {balance:.1} N; \
             surface torque {:.3e} N.m",
            st.hook_load,
            st.iterations,
            normal / (w * LENGTH * th.sin()),
            st.surface_torque
        );
        // Each contact's friction is mu N along the string, opposing the motion.
        assert!((axial_friction - sign * MU * normal).abs() < 1e-9 * normal);
        assert!(
            (st.hook_load - balance).abs() < 1e-6 * expected,
            "{name}: stiff {} vs its own balance {balance}",
            st.hook_load
        );
        assert!(
            stiff_err.abs() < 0.01,
            "{name}: stiff {} vs {expected}",
            st.hook_load
        );
        // No rotation, no TOB: no torque anywhere.
        assert!(st.surface_torque.abs() < 1e-6);
        assert!(st.torque.iter().all(|t| t.abs() < 1e-6));

        // The operation table reuses the solve and agrees with it.
        let td = torque_drag::analyse(&model, Some(&st));
        assert_eq!(td.len(), 1);
        let stiff = td[0].stiff.as_ref().expect("stiff");
        assert_eq!(stiff.hook_load, st.hook_load);
    }
}

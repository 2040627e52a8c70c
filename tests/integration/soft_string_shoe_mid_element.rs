//! # The soft string with a casing shoe inside an element
//!
//! **Source.** Johancsik, Friesen and Dawson, "Torque and drag in directional wells —
//! prediction and measurement", J. Pet. Tech. 36(6), 1984 (SPE 11380), Eq. 1–2, in a
//! straight hole of inclination θ: the normal force is `w sin θ` per metre, so with the
//! friction factor `mu_1` above the shoe (MD `s`) and `mu_2` below, over a string of
//! length L,
//! - pick-up: `H = w L cos θ + w sin θ (mu_1 s + mu_2 (L − s))`,
//! - slack-off: `H = w L cos θ − w sin θ (mu_1 s + mu_2 (L − s))`,
//! - rotating off bottom: `H = w L cos θ`, `M = r w sin θ (mu_1 s + mu_2 (L − s))`.
//!
//! **Problem.** Survey `[[0, 60, 0], [2000, 60, 0]]`; casing 0.2245 m to the shoe at
//! s = 1005.5 m, mu_1 = 0.2, open hole 0.2159 m below, mu_2 = 0.35; 2000 m of plain pipe
//! OD 0.127 m, ID 0.1086 m (r = 0.0635 m), 200 elements of 10 m, so the shoe lies inside
//! the element 1000–1010 m, and inside a Runge–Kutta step of that element (1 m steps);
//! steel 7860 kg/m³, mud 1200 kg/m³, `w = 9.81 (7860 − 1200) π (0.0635² − 0.0543²)`; the
//! top clamped.
//!
//! **Tolerance.** 1e-12 relative: the right-hand side is constant on each side of the
//! shoe, so each RK4 step is exact and only the rounding of about 2000 additions stays
//! (a few 1e-14). Before the integration was split at section boundaries inside an element,
//! the step 1005–1006 m (its midpoint is the shoe) took the casing's 0.2 for its whole
//! metre: `(mu_2 − mu_1) w sin θ × 0.5 m` = 14.4 N, 4.4e-5 of the pick-up load.
//!
//! **Measured** (`cargo test --release --test integration soft_string_shoe_mid_element:: -- --nocapture`):
//! pick-up +5.9e-15, slack-off +1.8e-14, rotating off bottom hook load +2.9e-14 and
//! surface torque +5.0e-14.

use crate::common;

use drillstring::torque_drag::soft_string;
use drillstring::Model;
use std::f64::consts::PI;

const SHOE: f64 = 1005.5;
const LENGTH: f64 = 2000.0;
const MU_CASING: f64 = 0.2;
const MU_HOLE: f64 = 0.35;

fn case_text(operation: &str) -> String {
    format!(
        r#"
name = "soft_string_shoe_mid_element"

[well]
stations = [[0.0, 60.0, 0.0], [{LENGTH:.1}, 60.0, 0.0]]

[[well.sections]]
name = "casing"
bottom_md = {SHOE}
diameter = 0.2245
friction = {MU_CASING}

[[well.sections]]
name = "open hole"
bottom_md = {LENGTH:.1}
diameter = 0.2159
friction = {MU_HOLE}

[materials.steel]
density = 7860.0
young_modulus = 2.1e11
poisson_ratio = 0.3

[fluid]
density = 1200.0

[[string]]
type = "pipe"
length = {LENGTH:.1}
od = 0.127
id = 0.1086
elements = 200

[[constraints]]
at = "top"
dofs = ["u", "v", "w", "rx", "ry", "rz"]

[static]
operation = "{operation}"
"#
    )
}

#[test]
fn shoe_inside_an_element() {
    let w = 9.81 * (7860.0 - 1200.0) * PI * (0.0635f64.powi(2) - 0.0543f64.powi(2));
    let th = 60f64.to_radians();
    let axial = w * LENGTH * th.cos();
    let friction = w * th.sin() * (MU_CASING * SHOE + MU_HOLE * (LENGTH - SHOE));
    for (operation, hook, torque) in [
        ("tripping_out", axial + friction, 0.0),
        ("tripping_in", axial - friction, 0.0),
        ("rotating_off_bottom", axial, 0.0635 * friction),
    ] {
        let model = Model::new(common::case_from_toml(
            "soft_string_shoe_mid_element.toml",
            &case_text(operation),
        ))
        .expect("mesh");
        // The shoe is inside an element, not on a node.
        assert!(model.mesh.nodes.iter().all(|n| (n.md - SHOE).abs() > 1.0));
        let soft = soft_string::solve(&model.case, &model.well, &model.mesh);
        let hook_error = (soft.hook_load - hook) / hook;
        println!(
            "{operation}: hook {:.6} N against {hook:.6} N ({hook_error:+.2e}); torque {:.6} \
             N.m against {torque:.6}",
            soft.hook_load, soft.surface_torque
        );
        assert!(
            hook_error.abs() < 1e-12,
            "{operation}: hook {hook_error:+.3e}"
        );
        if torque > 0.0 {
            let torque_error = (soft.surface_torque - torque) / torque;
            println!("    torque {torque_error:+.2e}");
            assert!(
                torque_error.abs() < 1e-12,
                "{operation}: torque {torque_error:+.3e}"
            );
        } else {
            assert_eq!(soft.surface_torque, 0.0);
        }
    }
}

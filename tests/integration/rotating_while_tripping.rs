//! # Rotating while tripping: the friction split by the contact point's velocity
//!
//! **Source.** Coulomb friction opposes the velocity of the contact point relative to
//! the wall (the kinematic model of T&D programs for reaming and back-reaming; e.g.
//! Aadnøy, *Modern Well Design*, 2nd ed., 2010, §11 "combined motion": the friction
//! force `mu N` is shared between axial drag and torque in the ratio of the axial speed
//! `v` to the pipe's surface speed `Ω r`). With the velocity `v e_z + Ω r e_t`, the
//! friction force on the string is `-mu N (v e_z + Ω r e_t) / sqrt(v² + (Ω r)²)`:
//! axial share `a = -v / sqrt(v² + (Ω r)²)`, circumferential share
//! `c = Ω r / sqrt(v² + (Ω r)²)`, `a² + c² = 1`.
//!
//! **Problem.** The straight inclined hole of td_straight_inclined_hole.rs (60°, 2000 m
//! of 5 in pipe in a 0.2159 m hole, mu = 0.3, w = 222.447 N/m, top clamped, bit free),
//! operation `rotating_while_tripping`, 60 rpm, `trip_speed` −0.3 m/s (pulling out
//! while rotating, back-reaming): Ω r = 2π × 0.0635 = 0.398982 m/s, so
//! `c = 0.799265`, `a = 0.600978` (a > 0: friction downhole against the upward motion).
//!
//! **Expected.**
//! - At every contact node: axial friction `a mu f`, friction torque `-c mu f r` (exact,
//!   1e-12 relative).
//! - Lateral balance: only the circumferential friction is lateral, so away from the ends
//!   the contact point climbs by `atan(c mu)` and `N = w l sin θ / sqrt(1 + (c mu)²)`
//!   per node (MODEL.md §5 with `c mu` for `mu`): `Σ N` within 1 % of
//!   `W_lat / sqrt(1 + (c mu)²)` (the clamp carries the hanging span at the top, 0.7 %
//!   in td_straight_inclined_hole.rs).
//! - Hook load `w L cos θ + a mu Σ N` and surface torque `c mu r Σ N` to 1e-6 of the hook
//!   load and of the torque (the axial and torsional balances of the stiff string; the
//!   Newton residual is below 1e-7 of the loads).
//! - Soft string: `H = w L (cos θ + a mu sin θ)`, `M = c mu r w L sin θ` (exact: 1e-9).
//! - Limits: `trip_speed = 0` gives exactly `rotating_off_bottom` (today's friction, the
//!   same torque and hook load, 1e-12), `rpm = 0` exactly `tripping_out` (no torque,
//!   the full drag).
//!
//! **Measured** (`cargo test --release --test integration rotating_while_tripping:: -- --nocapture`):
//! 999 contacts, 13 Newton iterations; `Σ N` = 0.99322 `W_lat / sqrt(1 + (c mu)²)`;
//! hook load 289 539.0 N and surface torque 5 666.017 N.m, equal to their balances to
//! rounding; soft string 291 911.955 N and 5 866.416 N.m, equal to the closed form.
//! Limits: `trip_speed = 0` and `rotating_off_bottom` both give 222 446.833 N and
//! 6 986.719 N.m; `rpm = 0` and `tripping_out` both 337 202.656 N with no torque.

use crate::common;

use drillstring::torque_drag::soft_string;
use drillstring::{statics, Model};

const THETA_DEG: f64 = 60.0;
const LENGTH: f64 = 2000.0;
const MU: f64 = 0.3;
const RE: f64 = 0.0635;

fn case_text(operation: &str, rpm: f64, trip_speed: f64) -> String {
    format!(
        r#"
name = "rotating_while_tripping"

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
rpm = {rpm:.3}
trip_speed = {trip_speed:.3}
"#
    )
}

fn solve(operation: &str, rpm: f64, trip_speed: f64) -> (Model, statics::StaticSolution) {
    common::statics_of(
        "rotating_while_tripping.toml",
        &case_text(operation, rpm, trip_speed),
    )
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn friction_split_follows_the_speed_ratio() {
    let (rpm, v) = (60.0, -0.3);
    let surface = rpm * std::f64::consts::PI / 30.0 * RE;
    let speed = surface.hypot(v);
    let (c, a) = (surface / speed, -v / speed);
    let pi = std::f64::consts::PI;
    let w = 9.81 * (7860.0 - 1200.0) * pi * (0.0635f64.powi(2) - 0.0543f64.powi(2));
    let th = THETA_DEG.to_radians();
    let w_lat = w * LENGTH * th.sin();

    let (model, st) = solve("rotating_while_tripping", rpm, v);
    let split = model.case.statics.friction_split(RE);
    assert!(rel(split.circumferential, c) < 1e-15 && rel(split.axial, a) < 1e-15);
    let mut in_contact = 0;
    for (k, n) in st.contacts.iter().enumerate() {
        if n.normal_force <= 0.0 {
            continue;
        }
        in_contact += 1;
        let r = model.mesh.nodes[k].outer_radius;
        assert!(
            rel(n.axial_friction, a * MU * n.normal_force) < 1e-12,
            "node {k}"
        );
        assert!(
            rel(-n.friction_torque, c * MU * n.normal_force * r) < 1e-12,
            "node {k}"
        );
    }
    let normal: f64 = st.contacts.iter().map(|n| n.normal_force).sum();
    let climbed = w_lat / (1.0 + (c * MU).powi(2)).sqrt();
    let hook = w * LENGTH * th.cos() + a * MU * normal;
    let torque = c * MU * RE * normal;
    println!(
        "c {c:.6}, a {a:.6}; {in_contact} contacts; sum N {normal:.1} N = {:.5} x W_lat/sqrt(1+(c mu)^2); \
         hook {:.1} N (balance {hook:.1}), torque {:.3} N.m (balance {torque:.3}), {} iterations",
        normal / climbed,
        st.hook_load,
        st.surface_torque,
        st.iterations
    );
    assert!(rel(normal, climbed) < 0.01);
    assert!(rel(st.hook_load, hook) < 1e-6);
    assert!(rel(st.surface_torque, torque) < 1e-6);

    // The soft string, exact in a straight hole.
    let soft = soft_string::solve(&model.case, &model.well, &model.mesh);
    let soft_hook = w * LENGTH * (th.cos() + a * MU * th.sin());
    let soft_torque = c * MU * RE * w_lat;
    println!(
        "soft: hook {:.3} N (closed form {soft_hook:.3}), torque {:.4} N.m ({soft_torque:.4})",
        soft.hook_load, soft.surface_torque
    );
    assert!(rel(soft.hook_load, soft_hook) < 1e-9);
    assert!(rel(soft.surface_torque, soft_torque) < 1e-9);
}

#[test]
fn pure_rotation_and_pure_tripping_are_the_limits() {
    // No axial speed: today's circumferential friction, identical to rotating off bottom.
    let (_, rotating) = solve("rotating_while_tripping", 60.0, 0.0);
    let (_, off_bottom) = solve("rotating_off_bottom", 60.0, 0.0);
    println!(
        "trip_speed 0: hook {:.3} N, torque {:.4} N.m; rotating_off_bottom: {:.3} N, {:.4} N.m",
        rotating.hook_load,
        rotating.surface_torque,
        off_bottom.hook_load,
        off_bottom.surface_torque
    );
    assert!(rel(rotating.hook_load, off_bottom.hook_load) < 1e-12);
    assert!(rel(rotating.surface_torque, off_bottom.surface_torque) < 1e-12);
    assert!(rotating.contacts.iter().all(|c| c.axial_friction == 0.0));
    // No rotation: no torque, the full drag of tripping out.
    let (_, tripping) = solve("rotating_while_tripping", 0.0, -0.3);
    let (_, pick_up) = solve("tripping_out", 0.0, 0.0);
    println!(
        "rpm 0: hook {:.3} N, torque {:.3e} N.m; tripping_out: {:.3} N",
        tripping.hook_load, tripping.surface_torque, pick_up.hook_load
    );
    assert!(rel(tripping.hook_load, pick_up.hook_load) < 1e-12);
    assert!(tripping.surface_torque.abs() < 1e-9);
    assert!(tripping.contacts.iter().all(|c| c.friction_torque == 0.0));
}

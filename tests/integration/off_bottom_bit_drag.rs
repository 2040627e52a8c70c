//! # Pick-up and slack-off with a full-gauge bit off bottom in a straight 45° hole
//!
//! **Source.** The soft-string torque-and-drag model of C. A. Johancsik, D. B. Friesen and
//! R. Dawson, "Torque and drag in directional wells — prediction and measurement",
//! J. Pet. Tech. 36(6), 1984 (SPE 11380), Eq. 1–2: a string lying on the low side of a
//! straight hole of inclination I presses on the wall with its lateral weight, and the
//! axial friction `mu N` opposes the motion, so at the hook
//! - pick-up (tripping out): `H = W (cos I + mu sin I)`,
//! - slack-off (tripping in): `H = W (cos I - mu sin I)`,
//!
//! `W = Σ w_i L_i` the buoyed weight of the string; the drag `|H - W cos I| = mu W sin I`.
//!
//! **What is tested.** Off bottom the bit is not pinned at the hole's centre: with the
//! default constraints its `u, v` are free in `tripping_out` and `tripping_in`, and a
//! full-gauge bit meets the wall through the contact law at its face (the bit node) like
//! any node, carrying its share of the lateral weight with its friction. Before, the bit
//! node was held on the axis in every operation and the bit's top node had the bit's
//! zero clearance too: the bit was clamped by a couple at two nodes 0.3 m apart, whose
//! normal forces carry friction (60 m below: `Σ N` = 2.05 `W sin I`, the drag +105 %).
//!
//! **Problem.** Survey `[[0, 45, 0], [L, 45, 0]]`, one open-hole section 0.2159 m,
//! mu = 0.3; mud 1200 kg/m³; steel 7860 kg/m³, E 2.1e11 Pa; a bit of 0.3 m, ID 0.05 m and
//! OD from the hole's (full gauge) to 1 % under it; 5 in pipe (OD 0.127 m, ID 0.1086 m) to
//! the surface; no WOB, no TOB.
//! - `short_string`: L = 60 m (the issue's case). The top is held axially and in spin
//!   (`w`, `rz`) and laterally by two springs of 1 N/m (top and mid-string, against the
//!   rigid lateral motions): the whole string lies on the wall as the soft string does,
//!   and the springs carry at most 1 N/m × 0.0445 m = 0.04 N.
//! - `longer_string_default_constraints`: L = 1000 m with the default constraints (the
//!   top clamped on the hole's axis, the bit's default constraint dropped off bottom).
//!
//! **Tolerances.**
//! - Hook load 1 % and drag 2 % of the closed form (the issue's), for every bit gauge.
//! - Exact balances of the stiff string, 1e-6: `H = W cos I ± mu Σ N` (every node's
//!   friction, the bit's and the top's included, reaches the hook), and in the short
//!   string `Σ N = W sin I` to the springs' 0.1 N (lateral equilibrium of a straight
//!   string whose only lateral supports are the wall and the springs).
//! - The clamp of the longer string holds the top span off the wall (from the axis to its
//!   touch-down, about `sqrt(2 H j0 / (w sin I))` = 11 m at H = 240 kN, j0 = 0.0445 m: see
//!   tests/integration/td_straight_inclined_hole.rs), whose lateral weight it carries without
//!   friction: the drag is about 1.1 % short there, the hook load 0.3 % (pick-up) and
//!   0.6 % (slack-off). That is the physics of the clamp, not of the bit, and is why the
//!   short string is held by springs.
//! - Mesh convergence: the short string on 1 m and 0.25 m elements agree to 1e-5 of the
//!   drag (checked below to 1e-4), the longer string on 2 m and 1 m elements to 2e-4
//!   (checked to 1e-3): the tolerances above are not a discretization error.
//!
//! **Measured** (`cargo test --release --test integration off_bottom_bit_drag:: -- --nocapture`): short
//! string, every gauge, hook load within 4e-6 and drag within 1e-5 of the closed form,
//! `Σ N / (W sin I)` = 0.99999 (the springs' 0.09 N), the same on 1 m and 0.25 m
//! elements; longer string: drag −1.32 % (pick-up) and −1.11 % (slack-off), hook load
//! −0.30 % and +0.48 %, for every gauge, 2e-5 apart on 2 m and 1 m elements. With the bit
//! held on the axis (the code before) the bit is no contact node and the test fails; with
//! the bit freed but its top node at the bit's zero clearance (the clamp by a couple), the
//! 60 m string's drag was +105 % and the 1000 m string's +10 %.

use crate::common;

use drillstring::model::dofs::DofMap;
use drillstring::torque_drag;
use drillstring::{statics, Model};
use std::f64::consts::PI;

const HOLE: f64 = 0.2159;
const MU: f64 = 0.3;
const INC_DEG: f64 = 45.0;
const BIT_LENGTH: f64 = 0.3;

/// Constraints of the short string: the top held axially and in spin, two soft lateral
/// springs against the rigid lateral motions.
fn soft_top(length: f64) -> String {
    format!(
        r#"
[[constraints]]
at = "top"
dofs = ["w", "rz"]

[[supports]]
at = "top"
kxx = 1.0
kyy = 1.0

[[supports]]
at = {:.1}
kxx = 1.0
kyy = 1.0
"#,
        0.5 * length
    )
}

fn case_text(operation: &str, length: f64, elements: usize, bit_od: f64, extra: &str) -> String {
    format!(
        r#"
name = "off_bottom_bit_drag"

[well]
stations = [[0.0, {INC_DEG:.1}, 0.0], [{length:.1}, {INC_DEG:.1}, 0.0]]

[[well.sections]]
name = "open hole"
bottom_md = {length:.1}
diameter = {HOLE}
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
type = "bit"
length = {BIT_LENGTH}
od = {bit_od:?}
id = 0.05
elements = 1

[[string]]
type = "pipe"
length = {pipe:.1}
od = 0.127
id = 0.1086
elements = {elements}
{extra}
[static]
operation = "{operation}"
"#,
        pipe = length - BIT_LENGTH
    )
}

/// Buoyed weight per metre of a tube (N/m): `g (rho_s - rho_f) pi (Re² - Ri²)`.
fn weight(od: f64, id: f64) -> f64 {
    9.81 * (7860.0 - 1200.0) * PI * (0.25 * od * od - 0.25 * id * id)
}

/// Buoyed weight of the string (N).
fn string_weight(length: f64, bit_od: f64) -> f64 {
    weight(0.127, 0.1086) * (length - BIT_LENGTH) + weight(bit_od, 0.05) * BIT_LENGTH
}

/// (hook load, drag) of the stiff string, after checking its balances; `sign` +1 for
/// pick-up, −1 for slack-off.
fn stiff(
    operation: &str,
    length: f64,
    elements: usize,
    bit_od: f64,
    extra: &str,
    sign: f64,
) -> (f64, f64) {
    let text = case_text(operation, length, elements, bit_od, extra);
    let model =
        Model::new(common::case_from_toml("off_bottom_bit_drag.toml", &text)).expect("mesh");
    let bit = model.mesh.bit_node;
    // Off bottom the bit's lateral dofs are free and its face is a contact node.
    assert!(model.dofs.is_free(bit, 0) && model.dofs.is_free(bit, 1));
    let st = statics::solve(&model.case, &model.mesh, &model.dofs).expect("converges");
    assert!(st.contact_candidates[bit]);
    let w = string_weight(length, bit_od);
    let inc = INC_DEG.to_radians();
    let normal: f64 = st.contacts.iter().map(|c| c.normal_force).sum();
    let balance = w * inc.cos() + sign * MU * normal;
    assert!(
        (st.hook_load - balance).abs() < 1e-6 * st.hook_load,
        "{operation} L {length}: hook {} against its own balance {balance}",
        st.hook_load
    );
    let drag = sign * (st.hook_load - w * inc.cos());
    println!(
        "L {length} m, {elements} elements, bit OD {bit_od:.5} m, {operation}: hook {:.2} N, \
         drag {drag:.2} N, sum N / W sin I = {:.6}, bit contact {:.1} N, {} iterations",
        st.hook_load,
        normal / (w * inc.sin()),
        st.contacts[bit].normal_force,
        st.iterations
    );
    if extra.contains("[[supports]]") {
        assert!(
            (normal - w * inc.sin()).abs() < 0.1,
            "{operation}: sum N {normal} against the lateral weight {}",
            w * inc.sin()
        );
    }
    (st.hook_load, drag)
}

/// Checks against the closed form; returns the drags per gauge and operation.
fn against_closed_form(length: f64, elements: usize, extra: &str) -> Vec<f64> {
    let inc = INC_DEG.to_radians();
    let mut drags = Vec::new();
    for bit_od in [HOLE, HOLE * 0.995, HOLE * 0.99] {
        let w = string_weight(length, bit_od);
        for (operation, sign) in [("tripping_out", 1.0), ("tripping_in", -1.0)] {
            let expected_hook = w * (inc.cos() + sign * MU * inc.sin());
            let expected_drag = MU * w * inc.sin();
            let (hook, drag) = stiff(operation, length, elements, bit_od, extra, sign);
            let hook_error = (hook - expected_hook) / expected_hook;
            let drag_error = (drag - expected_drag) / expected_drag;
            println!(
                "    closed form: hook {expected_hook:.2} N ({hook_error:+.2e}), drag \
                 {expected_drag:.2} N ({drag_error:+.2e})"
            );
            assert!(
                hook_error.abs() < 0.01,
                "{operation} bit {bit_od}: hook {hook_error:+.3e}"
            );
            assert!(
                drag_error.abs() < 0.02,
                "{operation} bit {bit_od}: drag {drag_error:+.3e}"
            );
            drags.push(drag);
        }
    }
    drags
}

#[test]
fn short_string() {
    let extra = soft_top(60.0);
    let coarse = against_closed_form(60.0, 60, &extra);
    let fine = against_closed_form(60.0, 240, &extra);
    for (a, b) in coarse.iter().zip(&fine) {
        assert!((a - b).abs() < 1e-4 * b, "mesh: {a} against {b}");
    }
}

#[test]
fn longer_string_default_constraints() {
    let coarse = against_closed_form(1000.0, 500, "");
    let fine = against_closed_form(1000.0, 1000, "");
    for (a, b) in coarse.iter().zip(&fine) {
        assert!((a - b).abs() < 1e-3 * b, "mesh: {a} against {b}");
    }
}

/// On bottom the default constraint holds the bit on the axis; a constraint the case
/// lists at the bit holds in every operation; the operations of the torque-and-drag
/// table each get their own (`torque_drag::solve_operation`).
#[test]
fn bit_constraint_by_operation() {
    let held = |text: &str| {
        let model =
            Model::new(common::case_from_toml("off_bottom_bit_drag.toml", text)).expect("mesh");
        let bit = model.mesh.bit_node;
        !model.dofs.is_free(bit, 0) && !model.dofs.is_free(bit, 1)
    };
    for (operation, on_bottom) in [
        ("rotating_on_bottom", true),
        ("sliding", true),
        ("rotating_off_bottom", false),
        ("tripping_out", false),
        ("tripping_in", false),
    ] {
        assert_eq!(
            held(&case_text(operation, 60.0, 60, HOLE, "")),
            on_bottom,
            "{operation}"
        );
    }
    // The bit's top node: at the bit's clearance on bottom (the face holds the bit's
    // tilt), at the pipe's off bottom (the bit touches the wall at its face only).
    let top_clearance = |operation: &str| {
        let text = case_text(operation, 60.0, 60, HOLE, "");
        let model =
            Model::new(common::case_from_toml("off_bottom_bit_drag.toml", &text)).expect("mesh");
        model.mesh.nodes[model.mesh.bit_node - 1].clearance
    };
    assert_eq!(top_clearance("rotating_on_bottom"), 0.0);
    assert!((top_clearance("tripping_out") - 0.5 * (HOLE - 0.127)).abs() < 1e-12);
    // Sliding with no WOB is a slack-off: off bottom.
    let no_wob = case_text("sliding", 60.0, 60, HOLE, "").replace("wob = 50000.0", "wob = 0.0");
    assert!(!held(&no_wob));
    // An explicit bit constraint stays off bottom.
    let pinned = r#"
[[constraints]]
at = "top"
dofs = ["u", "v", "w", "rx", "ry", "rz"]

[[constraints]]
at = "bit"
dofs = ["u", "v"]
"#;
    assert!(held(&case_text("tripping_out", 60.0, 60, HOLE, pinned)));

    // The table's operations: the case's own (on bottom) holds the bit, pick-up does not.
    let text = case_text("rotating_on_bottom", 60.0, 60, HOLE, "").replace(
        "operation = \"rotating_on_bottom\"",
        "operations = [\"rotating_on_bottom\", \"tripping_out\"]",
    );
    let model =
        Model::new(common::case_from_toml("off_bottom_bit_drag.toml", &text)).expect("mesh");
    let pick_up = torque_drag::case_for(&model.case, drillstring::case::Operation::TrippingOut);
    let dofs = DofMap::new(&pick_up, &model.mesh);
    assert!(dofs.is_free(model.mesh.bit_node, 0));
    let td = torque_drag::analyse(&model, None);
    let up = td[1].stiff.as_ref().expect("pick-up converges");
    // Its solve started from the previous operation's solution (a warm start) finds the
    // equilibrium of a cold start, to the Newton tolerance.
    let direct = torque_drag::solve_operation(&pick_up, &model.mesh).expect("converges");
    assert!((up.hook_load - direct.hook_load).abs() < 1e-7 * direct.hook_load);
}

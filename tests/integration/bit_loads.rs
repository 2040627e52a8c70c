//! # Weight and torque on bit carried up a curved string
//!
//! **Source.** Statics of a rod (equilibrium of a cut): MODEL.md §4 (the bit loads
//! `-WOB` on the bit node's axial dof and `-TOB` about its axis) and §6 (the
//! axis-following torsion requirement: "without friction the torque must be the same,
//! −TOB, in every element, however the well curves; with friction it grows by the friction
//! torques and nothing else"). With friction this is the torque balance of the
//! torque-and-drag model: C. A. Johancsik, D. B. Friesen and R. Dawson, "Torque and drag in
//! directional wells — prediction and measurement", J. Pet. Tech. 36(6), 1984 (SPE 11380),
//! `dT = mu N Re` per contact, summed from the bit up.
//!
//! **Goal.** Three checks on one string in one build-and-hold well, with contacts:
//! 1. the bit element carries the weight on bit: `F0 = -WOB` (plus half the bit's own
//!    axial weight, see below);
//! 2. `[static] friction = false`: the torque is `-TOB` in every element, through the
//!    build (where the string touches the wall), and the surface torque is TOB;
//! 3. friction on: the surface torque minus TOB is the sum of the nodal friction torques,
//!    and the torque of every element is `-TOB` plus the friction torques below it.
//!
//! **Sketch** (vertical section, North to the right).
//!
//! ```text
//!   MD 0     ###   clamped (six dofs)
//!             |    casing 9 5/8 in (0.2224 m), mu 0.2, down to MD 400
//!   MD 200    *    kick-off
//!              \   build 5 deg/30 m, azimuth North
//!   MD 440      *  inclination 40 deg
//!                \       open hole 8 1/2 in (0.2159 m), mu 0.3
//!                 \      hold 40 deg
//!   MD 1000        o  bit on bottom: u = v = 0, WOB = 20 kN, TOB = 2 kN.m
//! ```
//!
//! **Boundary conditions.** The paper's defaults (no `[[constraints]]`): all six dofs of
//! the surface node, `u, v` of the bit node.
//!
//! **Parameters.** The string of `cases/vertical_pipe_in_mud.toml`: PDC bit 0.3 m
//! (OD 0.2159 m, ID 0.0714 m, 1 element), 3 drill collars of 9.14 m (OD 0.1588 m,
//! ID 0.0714 m, 10 elements each), 5 in drill pipe (OD 0.127 m, ID 0.1086 m, 9.5 m joints,
//! body in 5 elements, tool joints 0.3 m, OD 0.162 m, ID 0.095 m) up to the surface.
//! Steel 7860 kg/m³, E 2.1e11 Pa, nu 0.3; mud 1200 kg/m³; contact kc 1e7 N/m,
//! lambda 7e7 1/m.
//!
//! **Expected numbers.**
//! 1. The bit element's axial force. The bit node's axial equation is
//!    `E S (w_bit - w_top) / l = -WOB + q t_z l / 2`: the element's own consistent axial
//!    weight load (q its buoyed weight per metre, `t_z = cos 40°` the TVD component of its
//!    axis) sits on the same node as WOB. The bit node's frame is the bit element's own
//!    frame and its only other loads, the `u, v` reactions, are perpendicular to the axis,
//!    so `F0_bit = -WOB + q t_z l / 2` holds to rounding: with q = 2130 N/m (the full-gauge
//!    bit), that is `-20000 + 245 N`: `F0 = -WOB` within 1.3 %, and exactly the expression
//!    within 1e-9 relative (of WOB).
//! 2. Friction off: `T0 = -TOB = -2000 N.m` in every element, and surface torque
//!    2000 N.m, within 1e-8 relative. With axis-following torsion the spin `rz` of a node is
//!    shared by its two elements without projection into their bending rotations, and no
//!    static load other than TOB has a moment about the string axis (the normal contact
//!    force is radial, the weight's consistent moments are bending moments), so the torsion
//!    chain carries TOB alone: exact to rounding. The rounding is not 1e-16, though: an
//!    element torque is `G Ip (rz2 - rz1) / l`, the difference of two spins of about 2 rad
//!    (the whole string twists by `TOB L / (G Ip)`) that differ by ~4e-3 rad, so each
//!    torque loses ~3 digits to cancellation (measured: 3.8e-11 relative). A model that
//!    projects the spin through the kinks (the paper's linear pre-curved model) fails this
//!    by tens of per cent, so 1e-8 loses nothing.
//! 3. Friction on, nodal torque balance of the torsion chain `T(k-1) - T(k) = t_k`
//!    (t_k = `st.contacts[k].friction_torque`, negative): `T(e) = -TOB + sum_{k > e} t_k`
//!    for every element e (k over the nodes below e's top node), and
//!    `surface torque = TOB + |sum_k t_k|`. Exact up to the Newton residual on the `rz`
//!    dofs: the solver stops at `|R| < 1e-7 |F_s|` (|F_s| ~ 50 kN here) and in practice
//!    much lower after the final quadratic steps; 1e-6 relative of the friction torque
//!    sum (4.1 kN.m) is 4 mN.m, well above the measured mismatch.
//!
//! **Measured** (749 nodes; 19 Newton iterations without friction, 24–25 with; relative
//! residual 1.6e-10 and 1.4e-10; no lambda continuation; 248 and 249 contact nodes, 63 of
//! them in the build): bit element `F0 = -19755.217 N` = `-WOB + 244.78 N` to 1e-12;
//! friction off, largest `|T0 + TOB|` = 7.6e-8 N.m; friction on, surface torque
//! 6115.866 N.m, `surface torque - TOB = |sum t_k| = 4115.866 N.m` to 2.7e-11 relative,
//! and every element's torque matches the nodal balance to 1.4e-7 N.m.

use crate::common;

use drillstring::{statics, Model};

const WOB: f64 = 20000.0;
const TOB: f64 = 2000.0;

fn case_text(friction: bool) -> String {
    format!(
        r#"
name = "bit_loads"

[well]
stations = [[0.0, 0.0, 0.0], [200.0, 0.0, 0.0], [440.0, 40.0, 0.0], [1000.0, 40.0, 0.0]]

[[well.sections]]
name = "casing"
bottom_md = 400.0
diameter = 0.2224
friction = 0.2

[[well.sections]]
name = "open hole"
bottom_md = 1000.0
diameter = 0.2159
friction = 0.3

[materials.steel]
density = 7860.0
young_modulus = 2.1e11
poisson_ratio = 0.3

[fluid]
density = 1200.0

[loads]
gravity = 9.81
wob = {WOB:.1}
tob = {TOB:.1}

[[string]]
type = "bit"
length = 0.3
od = 0.2159
id = 0.0714
elements = 1

[[string]]
type = "collar"
count = 3
length = 9.14
od = 0.1588
id = 0.0714
elements = 10

[[string]]
type = "drill_pipe"
length = 9.5
od = 0.127
id = 0.1086
elements = 5
tool_joint = {{ length = 0.3, od = 0.162, id = 0.095 }}

[static]
friction = {friction}
"#
    )
}

fn solve(friction: bool) -> (Model, statics::StaticSolution) {
    let (model, st) = common::statics_of("bit_loads.toml", &case_text(friction));
    println!(
        "friction {friction}: {} nodes, {} iterations, residual {:.3e}, lambda stages {:?}, \
         {} contact nodes, hook load {:.1} N, surface torque {:.4} N.m",
        model.mesh.nodes.len(),
        st.iterations,
        st.residual,
        st.lambda_stages,
        st.contact_count(),
        st.hook_load,
        st.surface_torque
    );
    (model, st)
}

/// Contact nodes in the build section (MD 200 to 440 m).
fn contacts_in_build(model: &Model, st: &statics::StaticSolution) -> usize {
    (0..model.mesh.nodes.len())
        .filter(|&k| {
            let md = model.mesh.nodes[k].md;
            (200.0..=440.0).contains(&md) && st.contacts[k].gap > 0.0
        })
        .count()
}

#[test]
fn weight_on_bit_is_the_axial_force_of_the_bit_element() {
    for friction in [false, true] {
        let (model, st) = solve(friction);
        let e = model.mesh.elements.len() - 1;
        let el = &model.mesh.elements[e];
        let q = statics::buoyed_weight(&model.case, &el.section);
        let t_z = el.frame[2][2];
        let expected = -WOB + 0.5 * q * t_z * el.length;
        let f0 = st.axial_force[e];
        println!(
            "friction {friction}: bit element F0 = {f0:.6} N, -WOB + q t_z l / 2 = {expected:.6} N \
             (q = {q:.2} N/m, t_z = {t_z:.6}, l = {} m)",
            el.length
        );
        assert!((f0 - expected).abs() < 1e-9 * WOB, "F0 {f0} vs {expected}");
        assert!((f0 + WOB).abs() < 0.013 * WOB, "F0 {f0} vs -WOB");
        // The bit element carries TOB too (no friction at the bit node: u, v held).
        assert!((st.torque[e] + TOB).abs() < 1e-8 * TOB);
    }
}

#[test]
fn without_friction_the_torque_is_tob_in_every_element() {
    let (model, st) = solve(false);
    let in_build = contacts_in_build(&model, &st);
    println!("contact nodes in the build: {in_build}");
    assert!(
        st.contact_count() > 0 && in_build > 0,
        "the string must touch the wall in the build"
    );
    let mut worst: (f64, usize) = (0.0, 0);
    for (e, &t) in st.torque.iter().enumerate() {
        let err = (t + TOB).abs();
        if err > worst.0 {
            worst = (err, e);
        }
    }
    let el = &model.mesh.elements[worst.1];
    println!(
        "largest |T0 + TOB| = {:.3e} N.m at element {} (MD {:.1} m)",
        worst.0, worst.1, el.md_top
    );
    assert!(
        worst.0 < 1e-8 * TOB,
        "torque is not -TOB everywhere: {:?}",
        worst
    );
    assert!((st.surface_torque - TOB).abs() < 1e-8 * TOB);
    // No friction: no friction torques.
    assert!(st.contacts.iter().all(|c| c.friction_torque == 0.0));
}

#[test]
fn with_friction_the_torque_grows_by_the_friction_torques_only() {
    let (model, st) = solve(true);
    assert!(contacts_in_build(&model, &st) > 0);
    let n = model.mesh.nodes.len();
    let friction_sum: f64 = st.contacts.iter().map(|c| c.friction_torque).sum();
    assert!(friction_sum < 0.0, "friction torques oppose the rotation");
    let picked_up = st.surface_torque - TOB;
    let rel = (picked_up - friction_sum.abs()).abs() / friction_sum.abs();
    println!(
        "surface torque - TOB = {picked_up:.6} N.m, |sum of friction torques| = {:.6} N.m, \
         relative difference {rel:.3e}",
        friction_sum.abs()
    );
    assert!(rel < 1e-6);
    // Element by element: T(e) = -TOB + sum of the friction torques of the nodes below
    // the element's top node.
    let mut below = 0.0;
    let mut worst: f64 = 0.0;
    for e in (0..n - 1).rev() {
        below += st.contacts[e + 1].friction_torque;
        let expected = -TOB + below;
        worst = worst.max((st.torque[e] - expected).abs());
    }
    println!("largest |T(e) - (-TOB + friction torques below)| = {worst:.3e} N.m");
    assert!(worst < 1e-6 * friction_sum.abs());
}

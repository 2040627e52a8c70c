//! # Strings in compression against the wall: no false buckling, full friction in the helix
//!
//! **Reference.** Issue 25 and MODEL.md §12–13.
//!
//! 1. *A straight 45° hole* (the issue's case): 2000 m of 5 in pipe (OD 0.127, ID 0.1086 m,
//!    steel 7850 kg/m³, E 2.1e11 Pa) in an 8½ in hole, mud 1200 kg/m³, μ 0.25, WOB 50 kN,
//!    TOB 3 kN·m, rotating on bottom. The pipe lies on the low side, turned by the rotating
//!    friction; its compression (at most the WOB) is far below Dawson–Paslay's
//!    `F_DP = 2 sqrt(EI w sin I / r)` = 132.8 kN (w = 222.2 N/m buoyed, r = 0.04445 m).
//!    Before the fix Newton crept from the hole's axis (895 iterations) and the case was
//!    reported "BUCKLED" over its whole length. Now: stable, not buckled, no element
//!    buckled, under 50 Newton iterations. The critical WOB is the end mode of the pinned
//!    bit (the last metres lifted off the wall, held by the constraint instead of the wall
//!    as in `critical_wob_horizontal.rs`, where the end mode is 0.8–0.95 `F_DP`): within
//!    10 % of `F_DP` (the issue's bound).
//! 2. *A vertical string at 25 times its critical WOB, rotating*: 1500 m of the same pipe,
//!    μ 0.25, WOB 150 kN, TOB 3 kN·m. The neutral point is `WOB / w` = 675 m above the bit
//!    (MD 825 m). The straight string is unstable; the buckled one lies in a helix against
//!    the wall. In a vertical hole nothing holds the lateral push of the rotating friction
//!    on a helix, so the statics keeps its torque and leaves out only that push (MODEL.md
//!    §13): the surface torque is `TOB + Σ μ N Re` over the contacts with the case's μ,
//!    exact to round-off (to 1e-6 here), each node's friction torque `μ N Re` with the full
//!    μ (no friction fraction); no element in tension is buckled; the buckled range runs
//!    from the bit up to a point between where the compression falls below the helical
//!    critical force and the neutral point.

use crate::common;

use std::f64::consts::PI;

fn pipe_case(name: &str, well: &str, length: f64, elements: usize, wob: f64) -> String {
    format!(
        r#"
name = "{name}"

[well]
stations = {well}

[[well.sections]]
bottom_md = {length:?}
diameter = 0.2159
friction = 0.25

[materials.steel]
density = 7850.0
young_modulus = 2.1e11
poisson_ratio = 0.3

[fluid]
density = 1200.0
friction_factor = 0.013
kinematic_viscosity = 1.0e-6

[loads]
wob = {wob:?}
tob = 3000.0

[[string]]
type = "pipe"
length = {length:?}
od = 0.127
id = 0.1086
elements = {elements}
"#
    )
}

/// Buoyed weight per length of the pipe (N/m).
fn buoyed_weight() -> f64 {
    let (od, id) = (0.127_f64, 0.1086_f64);
    9.81 * (7850.0 * PI / 4.0 * (od * od - id * id) + 1200.0 * PI / 4.0 * id * id
        - 1200.0 * PI / 4.0 * od * od)
}

#[test]
fn a_pipe_on_the_low_side_of_a_45_degree_hole_is_not_buckled() {
    let text = pipe_case(
        "incl45",
        "[[0.0, 45.0, 0.0], [2000.0, 45.0, 0.0]]",
        2000.0,
        1000,
        50e3,
    );
    let (model, st) = common::statics_of("incl45.toml", &text);
    println!("{} Newton iterations", st.iterations);
    assert!(st.iterations < 50, "{} Newton iterations", st.iterations);
    assert!(!st.stability.is_unstable(), "unstable");
    assert!(!st.stability.buckled, "buckled");
    assert!(st.stability.straight_found);
    let b = drillstring::buckling::analyse(&model, &st);
    assert!(b.buckled_ranges.is_empty(), "{:?}", b.buckled_ranges);
    assert!(
        b.elements
            .iter()
            .all(|e| e.state == drillstring::buckling::criteria::State::None),
        "an element is flagged buckled"
    );
    let ei = 2.1e11 * common::tube_inertia(0.127, 0.1086);
    let r = 0.5 * (0.2159 - 0.127);
    let dawson_paslay = 2.0 * (ei * buoyed_weight() * (PI / 4.0).sin() / r).sqrt();
    let critical = b.critical.value.expect("critical WOB");
    println!(
        "critical WOB {:.1} kN = {:.3} F_DP (mode at MD {:?})",
        critical / 1e3,
        critical / dawson_paslay,
        b.critical.mode_md
    );
    assert!(
        (critical / dawson_paslay - 1.0).abs() < 0.10,
        "critical WOB {critical} against Dawson-Paslay {dawson_paslay}"
    );
}

#[test]
fn a_rotating_helix_in_a_vertical_hole_keeps_its_torque() {
    let length = 1500.0;
    let wob = 150e3;
    let text = pipe_case(
        "vertical_helix",
        "[[0.0, 0.0, 0.0], [1500.0, 0.0, 0.0]]",
        length,
        750,
        wob,
    );
    let (model, st) = common::statics_of("vertical_helix.toml", &text);
    assert!(st.stability.buckled, "not buckled");
    assert!(
        !st.stability.is_unstable(),
        "the buckled equilibrium is unstable"
    );
    // Torque: TOB plus the friction torques of every contact, with the case's mu.
    let mut friction_torque = 0.0;
    for (k, c) in st.contacts.iter().enumerate() {
        let node = &model.mesh.nodes[k];
        let expected = -0.25 * c.normal_force * node.outer_radius;
        assert!(
            (c.friction_torque - expected).abs() <= 1e-9 * expected.abs().max(1.0),
            "node {k}: friction torque {} against mu N Re {expected}",
            c.friction_torque
        );
        friction_torque += c.friction_torque;
    }
    let expected = 3000.0 - friction_torque;
    println!(
        "surface torque {:.3} N.m, TOB + sum mu N Re {expected:.3} N.m",
        st.surface_torque
    );
    assert!(friction_torque < -100.0, "no friction torque");
    assert!((st.surface_torque - expected).abs() < 1e-6 * expected);

    let b = drillstring::buckling::analyse(&model, &st);
    for e in &b.elements {
        assert!(
            e.axial_force < 0.0 || e.state == drillstring::buckling::criteria::State::None,
            "element {} in tension ({} N) flagged {:?}",
            e.element,
            e.axial_force,
            e.state
        );
    }
    // From the bit up to between the helical limit and the neutral point.
    let neutral_md = length - wob / buoyed_weight();
    let helical_md = b
        .elements
        .iter()
        .filter(|e| -e.axial_force > e.f_helical)
        .map(|e| e.md_top)
        .fold(f64::INFINITY, f64::min);
    println!(
        "buckled {:?}; neutral point MD {neutral_md:.1} m, helical limit from MD {helical_md:.1} m",
        b.buckled_ranges
    );
    assert_eq!(b.buckled_ranges.len(), 1, "{:?}", b.buckled_ranges);
    let (top, bottom) = b.buckled_ranges[0];
    assert!(
        bottom > length - 5.0,
        "the range ends above the bit: {bottom}"
    );
    assert!(
        top >= neutral_md - 1.0 && top <= helical_md + 1.0,
        "the range starts at {top}, outside [{neutral_md}, {helical_md}]"
    );
}

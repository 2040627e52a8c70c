//! # Slack-off and sliding in a horizontal well: the pipe buckled above the kick-off
//!
//! **Reference.** Issue 25 ("Slack-off and sliding fail in ordinary horizontal wells";
//! "every operation of a horizontal well (build to 90°, 1200 m lateral) converges or
//! reports lock-up"); the soft-string model of Johancsik, Friesen & Dawson (JPT 36(6),
//! 1984, SPE 11380) as the peer for the hook load; MODEL.md §13 (full friction in a
//! buckled section).
//!
//! **Problem.** The shipped `cases/horizontal_td.toml` (vertical to 1000 m, 9°/30 m to
//! 90° at 1300 m, 1200 m lateral, 9⅝ in casing to 1300 m then 8½ in hole, the paper's BHA
//! and 5 in pipe with tool joints, μ 0.2 / 0.3) in `tripping_in` and `sliding`. The
//! lateral's drag (about 110 kN) puts the pipe above the kick-off in compression far
//! above the helical load of a vertical 9⅝ in casing (`5.55 (EI w²)^(1/3)` ≈ 23 kN):
//! the stiff string is helically buckled there. Before the fix the buckled search
//! descended without the axial drag, which is what compresses the pipe, found it
//! unbuckled, and the continuation stopped at 53–57 % of the friction ("lock-up, or the
//! solver stalled").
//!
//! **Expected.**
//! - both operations converge (no lock-up) with the case's friction: at every node in contact the
//!   axial friction is `μ N` (the section's μ, the whole of it axial when tripping or
//!   sliding) to 1e-12 relative;
//! - the stiff hook load within 5 % of the soft string's. The soft string has no bending
//!   stiffness and no helix: the helical contact force `r F² / (4 EI)` (Mitchell) of the
//!   buckled pipe above the kick-off, about 60 N/m at 80 kN over a few hundred metres
//!   with μ 0.2, adds a few kN of drag the soft string does not have, and the stiff pipe
//!   carries the build's bend partly by its stiffness (measured: +2.6 % tripping in,
//!   +3.6 % sliding, against the soft string's 146.6 and 119.2 kN);
//! - a buckled range ends at the kick-off (1000 m, within the first 50 m of the build,
//!   under 1.5° of inclination; measured 998 m tripping in, 1009 m sliding) and spans the
//!   compressed pipe above it; no element in tension is buckled.

use crate::common;
use drillstring::buckling::criteria::State;
use drillstring::torque_drag::soft_string;

fn case_with(operation: &str) -> String {
    let text = std::fs::read_to_string("cases/horizontal_td.toml").expect("shipped case");
    text.lines()
        .map(|l| {
            if l.starts_with("operations = ") {
                format!("operation = \"{operation}\"")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn check(operation: &str) {
    let (model, st) = common::statics_of("horizontal_td.toml", &case_with(operation));
    let soft = soft_string::solve(&model.case, &model.well, &model.mesh);
    let relative = (st.hook_load - soft.hook_load) / soft.hook_load;
    println!(
        "{operation}: stiff {:.1} kN, soft {:.1} kN ({:+.2} %), {} iterations, buckled {}",
        st.hook_load / 1e3,
        soft.hook_load / 1e3,
        100.0 * relative,
        st.iterations,
        st.stability.buckled
    );
    assert!(
        relative.abs() < 0.05,
        "{operation}: stiff vs soft {relative:e}"
    );
    let mut in_contact = 0;
    for (k, c) in st.contacts.iter().enumerate() {
        if c.normal_force <= 0.0 || !st.contact_candidates[k] {
            continue;
        }
        in_contact += 1;
        let mu = model.mesh.nodes[k].friction;
        let full = mu * c.normal_force;
        assert!(
            (c.axial_friction.abs() - full).abs() <= 1e-12 * full.max(1e-30),
            "{operation}: node {k} (MD {:.1}) axial friction {} against mu N {full}",
            model.mesh.nodes[k].md,
            c.axial_friction
        );
    }
    assert!(
        in_contact > 100,
        "{operation}: {in_contact} nodes in contact"
    );
    // Buckled above the kick-off, never in tension (buckling.csv's states).
    assert!(
        st.stability.buckled,
        "{operation}: the pipe above the kick-off buckles"
    );
    let buckling = drillstring::buckling::analyse(&model, &st);
    for e in &buckling.elements {
        if e.state != State::None {
            assert!(
                e.axial_force < 0.0,
                "{operation}: element {} in tension is {:?}",
                e.element,
                e.state
            );
        }
    }
    let above_kick_off = buckling
        .buckled_ranges
        .iter()
        .any(|&(top, bottom)| top < 1000.0 && bottom > 900.0 && bottom < 1050.0);
    assert!(
        above_kick_off,
        "{operation}: buckled ranges {:?}",
        buckling.buckled_ranges
    );
}

#[test]
fn tripping_in_converges_with_full_friction() {
    check("tripping_in");
}

#[test]
fn sliding_converges_with_full_friction() {
    check("sliding");
}

//! # A vertical string past buckling: solved buckled in contact, with no critical speed at rest
//!
//! **Case** (the buckling issue's): three 6¼ in collars and 5 in drill pipe in a 1500 m
//! vertical hole with a WOB of 200 kN (`cases/vertical_pipe_in_mud.toml` deepened), about
//! ten times the critical WOB of the string (19.7 kN, the collars' weight being 28 kN).
//!
//! **Checks.** The straight equilibrium Newton finds first is unstable (negative
//! eigenvalues of the static tangent, MODEL.md §12); the statics goes on to the buckled
//! equilibrium in contact with the wall (`statics::buckled`; before: the straight string,
//! with no contact, was the result): stable (no negative eigenvalue), the compressed drill
//! pipe against the wall (lateral displacement = the clearance of its tool joints or of its
//! body) over most of the length past the neutral point, `buckled` and a warning naming the
//! critical WOB, which is below the WOB; the closed-form states mark the compressed drill
//! pipe helical (its compression is far above `5.55 (EI w²)^(1/3)`). In a vertical hole
//! the circumferential friction of the rotating string turns the helix about the hole with
//! nothing to hold it: the buckled equilibrium holds only with less friction, and a
//! warning says with how much. The prestressed modal basis of the buckled string has
//! positive eigenvalues, the Campbell diagram does not flag it buckled at rest and lists
//! no critical speed at 0 rpm (before: all basis eigenvalues negative, six critical speeds
//! at 0 rpm).

use crate::common;

use drillstring::buckling::criteria::State;

fn case() -> String {
    let text = std::fs::read_to_string("cases/vertical_pipe_in_mud.toml").expect("shipped case");
    text.replace("[500.0, 0.0, 0.0]", "[1500.0, 0.0, 0.0]")
        .replace("bottom_md = 500.0", "bottom_md = 1500.0")
        .replace("wob = 20000.0", "wob = 200000.0")
}

#[test]
fn buckled_string_is_flagged_and_has_no_critical_speed_at_rest() {
    let mut run =
        drillstring::Run::new(common::case_from_toml("buckled.toml", &case())).expect("model");
    let st = run.statics().expect("statics").clone();
    assert!(st.stability.buckled, "solved buckled");
    assert_eq!(
        st.stability.negative,
        Some(0),
        "the buckled equilibrium is stable"
    );
    let b = run.buckling.clone().expect("buckling stage");
    assert!(b.buckled && !b.unstable);
    let critical = b.critical.value.expect("a critical WOB");
    assert!(critical < 200e3 && critical > 5e3, "{critical}");
    assert!(run
        .warnings
        .iter()
        .any(|w| w.si().starts_with("BUCKLED") && w.si().contains("critical WOB")));
    // Against the wall: the tool joints touch it, and the pipe body between them bows out
    // at least as far: the nodes of the drill pipe below 1000 m (well past the neutral
    // point, about 900 m up from the bit here) at least 95 % of the tool joints'
    // clearance from the axis.
    let nodes = &run.model.mesh.nodes;
    let deep: Vec<usize> = (0..nodes.len())
        .filter(|&k| (1000.0..1470.0).contains(&nodes[k].md))
        .collect();
    let joint_clearance = deep
        .iter()
        .map(|&k| nodes[k].clearance)
        .fold(f64::INFINITY, f64::min);
    let on_wall = deep
        .iter()
        .filter(|&&k| {
            let r = st.displacements[6 * k].hypot(st.displacements[6 * k + 1]);
            r > 0.95 * joint_clearance
        })
        .count();
    assert!(
        on_wall * 10 >= deep.len() * 9,
        "{on_wall} of {} nodes on the wall",
        deep.len()
    );
    assert!(st.contact_count() > 100, "{} contacts", st.contact_count());
    assert!(
        b.buckled_ranges
            .iter()
            .any(|r| r.0 < 1100.0 && r.1 > 1400.0),
        "{:?}",
        b.buckled_ranges
    );
    let helical = b
        .elements
        .iter()
        .filter(|e| e.state == State::Helical)
        .count();
    assert!(helical > 100, "{helical} helical elements");
    let c = run
        .campbell(Some(common::THREADS), &|_, _| {})
        .expect("campbell")
        .clone();
    let basis = run.basis.as_ref().expect("basis");
    assert!(
        basis.eigenvalues.iter().all(|&l| l > 0.0),
        "{:?}",
        basis.eigenvalues
    );
    assert!(!c.buckled_at_rest);
    assert!(
        c.critical_speeds.iter().all(|s| s.speed_rpm > 1e-3),
        "{:?}",
        c.critical_speeds
    );
}

//! # A vertical string past buckling: flagged, with no critical speed at rest
//!
//! **Case** (the buckling issue's): three 6¼ in collars and 5 in drill pipe in a 1500 m
//! vertical hole with a WOB of 200 kN (`cases/vertical_pipe_in_mud.toml` deepened), about
//! ten times the critical WOB of the string (19.7 kN, the collars' weight being 28 kN).
//!
//! **Checks.** The straight equilibrium Newton finds is unstable (negative eigenvalues of
//! the static tangent, MODEL.md §12) and says so: `buckled`, a warning naming the critical
//! WOB; the critical WOB is below the WOB; the closed-form states mark the compressed drill
//! pipe helical (its compression is far above `5.55 (EI w²)^(1/3)`); the Campbell diagram
//! flags the real roots at rest as buckling (`buckled_at_rest`, before: false, the double
//! real roots came out as pairs `a ± 1e-7 i`) and lists no critical speed at 0 rpm (before:
//! six, one per real root).

mod common;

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
    run.statics().expect("statics");
    let b = run.buckling.clone().expect("buckling stage");
    assert!(b.unstable, "the straight string is unstable");
    let critical = b.critical.value.expect("a critical WOB");
    assert!(critical < 200e3 && critical > 5e3, "{critical}");
    assert!(run
        .warnings
        .iter()
        .any(|w| w.starts_with("BUCKLED") && w.contains("critical WOB")));
    let helical = b
        .elements
        .iter()
        .filter(|e| e.state == State::Helical)
        .count();
    assert!(helical > 100, "{helical} helical elements");
    assert!(!b.buckled_ranges.is_empty());
    let c = run
        .campbell(Some(common::THREADS), &|_, _| {})
        .expect("campbell");
    assert!(c.buckled_at_rest);
    assert!(
        c.critical_speeds.iter().all(|s| s.speed_rpm > 1e-3),
        "{:?}",
        c.critical_speeds
    );
}

//! # An onset where a backward whirl's frequency passes through zero, near rest
//!
//! **Reference.** Issue 13, item 1 ("where a backward branch passes near f = 0 inside the
//! interval"), robustness seed 17 (`tests/cases/weightless_j_well_onset_near_rest.toml`):
//! a weightless, tensionless 1140 m string in a J well (pinned top, bit u, v), TOB
//! 290 N.m, mud of 1960 kg/m3, contact disabled, 2 modes, 0–230 rpm. Without tension
//! only EI holds it: its first bending pair is at 1.10e-4 and 1.18e-4 Hz at rest, both
//! stable (alpha = -3.5e-5 and -4.7e-5 1/s: not buckled at rest). With rotation the
//! rotating mud turns one root of the pair into a backward whirl whose frequency falls to
//! zero at about 0.018 rpm, where its growth rate crosses zero (a divergence), and it
//! stays unstable up to 230 rpm (measured on a list of speeds 0, 0.005 ... 0.1 rpm:
//! alpha -7.0e-6 at 0.015 rpm, +1.2e-5 at 0.02 rpm).
//!
//! Before the fix the onset was 1.0000 rpm on the case's 5 rpm grid and 0.3125 rpm on
//! 2.5 rpm: following the unstable root down from 1 rpm in one step to 0 rpm, the
//! refinement landed on the other root of the near-double rest pair (its NC2O cannot tell
//! the two apart there) and bisected towards the unstable end.
//!
//! **Goal.** The onset is the same on grids of 5, 2.5 and 1 rpm, to 1e-3 rpm (each is
//! refined to a bracket of 1e-4 rpm or less), and it is a zero of the growth rate: every
//! non-rigid root is stable 1e-3 rpm below it, one is unstable 1e-3 rpm above.

use crate::common;

use common::{case_from_toml, checked_onset, unstable_roots};
use drillstring::Analysis;

const FILE: &str = "tests/cases/weightless_j_well_onset_near_rest.toml";

fn onset(step: f64) -> f64 {
    let text = std::fs::read_to_string(FILE).expect("case file").replace(
        "speeds_rpm = { from = 0.0, to = 230.0, step = 5.0 }",
        &format!("speeds_rpm = {{ from = 0.0, to = 230.0, step = {step} }}"),
    );
    let a = Analysis::new(case_from_toml(FILE, &text)).expect("analysis");
    assert_eq!(unstable_roots(&a, 0.0), 0, "unstable at rest");
    checked_onset(&a, &format!("{step} rpm grid"))
}

#[test]
fn onset_near_rest_is_the_same_on_every_grid() {
    let found: Vec<f64> = [5.0, 2.5, 1.0].iter().map(|&s| onset(s)).collect();
    for o in &found {
        assert!((o - found[2]).abs() < 1e-3, "onsets {found:?}");
        assert!(*o > 0.01 && *o < 0.03, "onset {o} rpm");
    }
}

//! # Critical speeds where two roots veer: the same set on every grid
//!
//! **Reference.** A critical speed is a speed Ω where a root of the reduced system
//! (MODEL.md §8) has the frequency of an excitation line, `f(Ω) = k Ω / 60` (§10). The
//! reduced system does not depend on the speed grid, so neither does the set of pairs
//! (order, Ω): on any grid over one range it is the same, one to one, and each Ω is a
//! root of a dense solve there (`solve_speed`, independent of the walks). No value is
//! taken from the program.
//!
//! **The case.** Robustness seed 37 (`tests/cases/build_turn_near_critical_wob_no_contact.toml`:
//! a 3400 m build-and-turn well, contact disabled, 39 modes from 0.005 to 0.15 Hz, all its
//! 78 crossings of orders 1 and 3 below 11 rpm), over 0–50 rpm. Its bending roots come in
//! near-double pairs that split into forward and backward whirls within the first rpm, and
//! the backward whirl of one pair veers with the forward whirl of the next (at 0.94 rpm,
//! 0.566 rad/s, the roots 1.2e-3 rad/s apart). The walk of each root from 0 rpm is limited
//! by the gap between roots measured at the grid speeds, floored at 1e-3 of the line's
//! frequency at the interval's end: on a 50 rpm grid that floor let one walk step over the
//! veering onto its neighbour's root, so two walks ended on one root and the crossing of
//! the other (order 3 at 1.8721 rpm) was lost: 78 critical speeds there, 79 on 25 and
//! 10 rpm grids (issue 26 item 2; the robustness suite's `GridIndependentCriticalSpeeds`
//! on seed 37). The walks of one interval now check that they hold distinct roots at
//! their common checkpoints and are made again with a smaller gap where two meet
//! (`campbell/critical.rs`).
//!
//! **Goal.** The same (order, rpm) on grids of 50, 25 and 10 rpm, one to one, to 1e-6 rpm
//! (the requirement; each crossing is refined by Brent's method to `|h| <= 1e-11 f`
//! on its root, so grids agree to about 1e-11 rpm); each on its line by its own numbers
//! to 1e-9 f, and a root of that frequency in a dense solve at its speed to 1e-8 of it
//! (the two eigensolvers agree to their rounding, about 1e-13 of f; 1e-8 leaves room for
//! the conditioning of low roots in a basis of three decades). The track labels are not
//! compared: a label is the grid tracker's, and at a veering it depends on the grid.

use crate::common;

const FILE: &str = "tests/cases/build_turn_near_critical_wob_no_contact.toml";
const ORIGINAL: &str = "speeds_rpm = { from = 0.0, to = 450.0, step = 50.0 }";

/// The critical speeds (order, rpm) of the case on `0..50` rpm in steps of `step`, sorted,
/// each checked on its line and against a dense solve.
fn critical_speeds(step: f64) -> Vec<(f64, f64)> {
    let grid = format!("speeds_rpm = {{ from = 0.0, to = 50.0, step = {step:.1} }}");
    let mut list: Vec<(f64, f64)> = common::critical_speeds_on_a_grid(FILE, ORIGINAL, &grid)
        .iter()
        .map(|x| (x.order, x.speed_rpm))
        .collect();
    list.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    list
}

#[test]
fn crossings_next_to_a_veering_on_every_grid_seed37() {
    let finest = critical_speeds(10.0);
    for step in [50.0, 25.0] {
        let list = critical_speeds(step);
        let unmatched: Vec<String> = list
            .iter()
            .filter(|x| {
                !finest
                    .iter()
                    .any(|y| x.0 == y.0 && (x.1 - y.1).abs() < 1e-6)
            })
            .chain(
                finest
                    .iter()
                    .filter(|y| !list.iter().any(|x| x.0 == y.0 && (x.1 - y.1).abs() < 1e-6)),
            )
            .map(|(order, rpm)| format!("{rpm:.6} rpm x{order}"))
            .collect();
        assert!(
            list.len() == finest.len() && unmatched.is_empty(),
            "step {step}: {} critical speeds against {} on the 10 rpm grid; on one grid only: {}",
            list.len(),
            finest.len(),
            unmatched.join(", ")
        );
    }
}

//! # Divergence windows inside one grid interval: the onset on every grid
//!
//! **Reference.** Issue 13, item 1 ("where a backward branch passes near f = 0 inside the
//! interval"); robustness seeds 169 and 395 of the 500-case suite (session 7), whose onset
//! moved with the grid:
//!
//! - seed 169 (`tests/cases/j_well_divergence_window_seed169.toml`, 380 m J well, 2 modes,
//!   0-580 rpm): the second bending track is a backward whirl whose frequency falls from
//!   0.075 Hz at rest to zero at 12.7 rpm, stays zero (a real pair, one root positive: a
//!   divergence) to 14.1 rpm, and rises to 0.080 Hz at 20 rpm. On the case's 20 rpm grid
//!   both grid speeds look alike (0.075 and 0.080 Hz, both stable) and the window was not
//!   searched: onset 18.66 rpm there, 12.72 rpm on 10, 5, 2 and 1 rpm grids. The test for
//!   "may pass through zero" now also compares the frequency with the interval in Hz (a
//!   whirl pair splits by about the speed), as the range-end refinement already did.
//! - seed 395 (`tests/cases/j_well_window_below_onset_seed395.toml`, 334 m J well, 9
//!   modes, 0-330 rpm): track 8 is a divergence window at 20.03-22.0 rpm and unstable
//!   again from 26.89 rpm, both inside the 20-30 rpm interval of the case's 10 rpm grid.
//!   Only the unstable grid speed at 30 rpm was followed down (to 26.89 rpm): onset 26.89
//!   on the 10 rpm grid, 20.03 on 5, 2 and 1 rpm. The part of an interval between a
//!   refined range end and the stable grid speed beyond it is now searched as well. Its
//!   window sits where the pair is real: the search also checks the other real root of
//!   the pair (inverse iteration may land on the negative one).
//!
//! The expected onsets are not the program's: each is checked to be a zero of the growth
//! rate by full solves of the reduced system 1e-3 rpm on either side of it (every
//! non-rigid root stable below, one unstable above).
//!
//! **Goal.** The same onset to 1e-3 rpm on every grid (each is refined to a bracket of
//! 1e-5 rpm; the 1e-3 leaves room for the mode followed landing on either root of a
//! near-double pair, as in `onset_through_zero_frequency.rs`), on the case's grid and on
//! grids two, four and ten times finer.

mod common;

use common::{case_from_toml, checked_onset};
use drillstring::Analysis;

/// The onset of `file` with its speeds `grid` (a template whose `STEP` is the case's
/// `case_step`) on a grid of `step` rpm.
fn onset(file: &str, grid: &str, case_step: f64, step: f64) -> f64 {
    let original = grid.replace("STEP", &format!("{case_step:.1}"));
    let text = std::fs::read_to_string(file).expect("case file");
    assert!(text.contains(&original), "{file}: no {original}");
    let text = text.replace(&original, &grid.replace("STEP", &format!("{step:.1}")));
    let a = Analysis::new(case_from_toml(file, &text)).expect("analysis");
    checked_onset(&a, &format!("{file}: {step} rpm grid"))
}

fn same_on_every_grid(file: &str, grid: &str, steps: &[f64], within: (f64, f64)) {
    let found: Vec<f64> = steps
        .iter()
        .map(|&s| onset(file, grid, steps[0], s))
        .collect();
    let finest = found[found.len() - 1];
    for o in &found {
        assert!((o - finest).abs() < 1e-3, "onsets {found:?}");
        assert!(*o > within.0 && *o < within.1, "onset {o} rpm");
    }
}

#[test]
fn a_backward_whirl_through_zero_inside_the_first_interval() {
    same_on_every_grid(
        "tests/cases/j_well_divergence_window_seed169.toml",
        "speeds_rpm = { from = 0.0, to = 580.0, step = STEP }",
        &[20.0, 10.0, 5.0, 2.0],
        (12.6, 12.8),
    );
}

#[test]
fn a_window_below_the_onset_of_a_range_in_the_same_interval() {
    same_on_every_grid(
        "tests/cases/j_well_window_below_onset_seed395.toml",
        "speeds_rpm = { from = 0.0, to = 330.0, step = STEP }",
        &[10.0, 5.0, 2.0, 1.0],
        (19.9, 20.1),
    );
}

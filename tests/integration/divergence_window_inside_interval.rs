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
//! - seeds 222, 105 and 411 (the three left at the end of session 7; the search above
//!   samples an interval at eight sub-speeds and looks around the lowest frequency, and
//!   these windows fell between its samples):
//!   - 222 (`j_well_divergence_next_to_grid_speed_seed222.toml`, 530 m J well, 8 modes,
//!     10 rpm grid): a divergence window at 19.34-19.74 rpm, just below the grid speed
//!     20 where the pair is real and both roots stable. Onset 24.40 rpm on the 10 rpm
//!     grid, 19.34 on 5, 2 and 1.
//!   - 105 (`3d_well_divergence_near_rest_seed105.toml`, 2320 m 3D well, contact off, 34
//!     modes, 25 rpm grid): a window at 1.127-1.262 rpm in the first interval. Onset 1.527
//!     rpm on the 25 rpm grid, 1.127 on 12.5, 5 and 1.
//!   - 411 (`j_well_divergence_in_wide_interval_seed411.toml`, 258 m J well, 40 modes, 50
//!     rpm grid): a window at 22.11-23.29 rpm. Onset 28.79 rpm on the 50 rpm grid, 22.11
//!     on 25, 10, 5 and 2.
//!
//!   The window is now found without sampling: every speed where a root of the reduced
//!   system is zero is a real solution of `det k(Omega) = 0`, all computed at once
//!   (`campbell::divergence`, a quadratic eigenproblem in the speed), and each is looked
//!   at on both sides.
//!
//! The expected onsets are not the program's: each is checked to be a zero of the growth
//! rate by full solves of the reduced system 1e-3 rpm on either side of it (every
//! non-rigid root stable below, one unstable above).
//!
//! **Goal.** The same onset to 1e-3 rpm on every grid (each is refined to a bracket of
//! 1e-5 rpm; the 1e-3 leaves room for the mode followed landing on either root of a
//! near-double pair, as in `onset_through_zero_frequency.rs`), on the case's grid and on
//! grids two, four and ten times finer.

use crate::common;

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

#[test]
fn a_window_just_below_a_grid_speed_where_the_pair_is_real() {
    same_on_every_grid(
        "tests/cases/j_well_divergence_next_to_grid_speed_seed222.toml",
        "speeds_rpm = { from = 0.0, to = 310.0, step = STEP }",
        &[10.0, 5.0, 2.0, 1.0],
        (19.3, 19.4),
    );
}

#[test]
fn a_window_near_rest_in_a_wide_first_interval() {
    same_on_every_grid(
        "tests/cases/3d_well_divergence_near_rest_seed105.toml",
        "speeds_rpm = { from = 0.0, to = 500.0, step = STEP }",
        &[25.0, 12.5, 5.0],
        (1.12, 1.13),
    );
}

#[test]
fn a_narrow_window_inside_a_50_rpm_interval() {
    same_on_every_grid(
        "tests/cases/j_well_divergence_in_wide_interval_seed411.toml",
        "speeds_rpm = { from = 0.0, to = 550.0, step = STEP }",
        &[50.0, 25.0, 10.0, 5.0],
        (22.1, 22.2),
    );
}

//! # Every critical speed on its line, the same on every speed grid
//!
//! **Reference.** A critical speed is a speed Ω where a root of the reduced system
//! (MODEL.md §8) has the frequency of an excitation line, `f(Ω) = k Ω / 60` (§10). Two
//! properties follow from that definition alone, without any value taken from the program:
//!
//! 1. *on its line*: the row's own numbers satisfy `|f − k rpm / 60| < 1e-9 f`, and a dense
//!    solve of the reduced system at the row's speed (`solve_speed`, independent of the
//!    refinement) has a root of that frequency, to 1e-8 of it;
//! 2. *grid-independent*: the reduced system does not depend on the speed grid, so the
//!    list (track, order, rpm) is the same on grids of 10, 5, 2 and 1 rpm over one range,
//!    to 1e-6 rpm.
//!
//! Issue 26 found both broken. The cases:
//!
//! - `cases/paper_s_well.toml` over 0–40 rpm (its ten crossings lie below 11 rpm). Before
//!   the fix the rows were up to 9.7e-4 of f off their line and moved with the grid by up
//!   to 3.9e-3 rpm (track 4: 6.648604 rpm on 10 rpm, 6.644701 on 1 rpm);
//! - robustness seed 9 (`tests/cases/critical_speed_off_its_line_seed9.toml`, a 278 m
//!   vertical string, 5 modes): on a 5 rpm grid track 3 was listed at 4.9998 rpm with
//!   f = 0.1220 Hz (7.32 rpm / 60, 32 % off its line: the regula falsi had followed
//!   another root), and tracks 4 and 5 both at 3.754 rpm (one root reached from two
//!   tracks), where the 10 rpm grid had track 3 at 4.8833 and track 5 at 2.3146 rpm.
//!
//! **Tolerances.** Each crossing is refined by Brent's method on one root followed
//! continuously until `|h| <= 1e-11 f` (Hz), so the row's residual is well inside 1e-9 and
//! two grids that follow the same root agree to about 1e-11 rpm; 1e-6 rpm is the issue's
//! requirement. The dense solve and the inverse iteration of the refinement agree to the
//! eigensolvers' rounding (about 1e-13 of f here); 1e-8 leaves room for the conditioning of
//! a low root in a basis spanning a few decades.

use crate::common;

use drillstring::campbell::CriticalSpeed;

/// The same list (track, order, rpm to 1e-6) on every grid of `steps`.
fn same_on_every_grid(file: &str, template: &str, case_step: &str, steps: &[&str]) {
    let original = template.replace("STEP", case_step);
    let lists: Vec<Vec<CriticalSpeed>> = steps
        .iter()
        .map(|s| common::critical_speeds_on_a_grid(file, &original, &template.replace("STEP", s)))
        .collect();
    let describe = |l: &[CriticalSpeed]| -> Vec<String> {
        l.iter()
            .map(|x| format!("{}@{:.6}x{}", x.track, x.speed_rpm, x.order))
            .collect()
    };
    let finest = &lists[lists.len() - 1];
    for (step, list) in steps.iter().zip(&lists) {
        let same = list.len() == finest.len()
            && list.iter().zip(finest).all(|(a, b)| {
                a.track == b.track && a.order == b.order && (a.speed_rpm - b.speed_rpm).abs() < 1e-6
            });
        assert!(
            same,
            "{file}: on a {step} rpm grid {:?}, on the finest {:?}",
            describe(list),
            describe(finest)
        );
    }
}

#[test]
fn paper_s_well_critical_speeds_on_every_grid() {
    same_on_every_grid(
        "cases/paper_s_well.toml",
        "speeds_rpm = { from = 0.0, to = STEP }",
        "600.0, step = 10.0",
        &[
            "40.0, step = 10.0",
            "40.0, step = 5.0",
            "40.0, step = 2.0",
            "40.0, step = 1.0",
        ],
    );
}

#[test]
fn a_crossing_off_its_line_and_two_tracks_on_one_root_seed9() {
    same_on_every_grid(
        "tests/cases/critical_speed_off_its_line_seed9.toml",
        "speeds_rpm = { from = 0.0, to = 220.0, step = STEP }",
        "10.0",
        &["10.0", "5.0", "2.0", "1.0"],
    );
}

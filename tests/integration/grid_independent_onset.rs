//! # The instability onset does not depend on the speed grid
//!
//! **Reference.** The symptom of issue 13, item 1: the onset of instability
//! (`instability_onset_rpm`, the lowest speed at which any non-rigid mode has alpha > 0)
//! moved with the speed grid, because the refinement only bracketed sign changes of the
//! growth rate between consecutive grid speeds and followed the root by regula falsi in
//! steps as long as the grid interval: where two roots veer, or a backward whirl passes
//! near f = 0, it followed another root and landed just below the first unstable grid
//! speed. The onset is a property of the reduced system (MODEL.md §8–§10), not of the
//! grid: the growth rate of one root crosses zero there. Two strings like the issue's:
//!
//! - a vertical 1000 m string in mud (`cases/vertical_pipe_in_mud.toml` deepened to
//!   1000 m, WOB 10 kN, 10 modes), 0–200 rpm. Before the fix its onset was 9.9946 rpm on a
//!   10 rpm grid, 4.9997 on 5 rpm, 3.9994 on 2 rpm, 3.36854 on 1 rpm, 3.36851 on 0.25 rpm:
//!   its fourth backward whirl pair is unstable from 3.3685 rpm on, and on the coarse grids
//!   the track seen stable at the previous grid speed is another root;
//! - a 3000 m build-and-hold well (vertical to 500 m, build to 30 deg at 1400 m, hold),
//!   same string. Before the fix: 22.2282 / 22.2259 / 22.2258 / 22.2258 rpm on 10 / 5 / 2 /
//!   1 rpm grids (within the tolerance already; it guards the hold well's path).
//!
//! **Goal.** On grids of 10, 5, 2 and 1 rpm (and 0.25 rpm for the vertical string) over
//! the same range the onsets agree to 0.01 rpm, and the onset is a zero of the growth
//! rate: solving the reduced system at onset − 0.005 rpm every non-rigid root is stable,
//! at onset + 0.005 rpm at least one is unstable.
//!
//! **Tolerance.** Each onset is the alpha = 0 crossing of one root followed continuously,
//! refined by regula falsi to a bracket of 1e-5 rpm, so two grids that follow the same
//! root agree to about 1e-5 rpm; 0.01 rpm is well below the grid effects of the issue
//! (0.6 to 6.6 rpm here) and matches the ± 0.005 rpm check on both sides. After the fix
//! every grid gives 3.368513 rpm (vertical) and 22.225793 rpm (build and hold).

use crate::common;

use common::{case_from_toml, THREADS};
use drillstring::campbell::solve_speed;
use drillstring::Analysis;

const VERTICAL_WELL: &str = r#"
[well]
stations = [[0.0, 0.0, 0.0], [1000.0, 0.0, 0.0]]

[[well.sections]]
name = "open hole"
bottom_md = 1000.0
diameter = 0.2159
friction = 0.3
"#;

const BUILD_AND_HOLD_WELL: &str = r#"
[well]
stations = [[0.0, 0.0, 0.0], [500.0, 0.0, 0.0], [1400.0, 30.0, 0.0], [3000.0, 30.0, 0.0]]

[[well.sections]]
name = "open hole"
bottom_md = 3000.0
diameter = 0.2159
friction = 0.3
"#;

/// `cases/vertical_pipe_in_mud.toml` without its well and speeds, WOB 10 kN.
const STRING_IN_MUD: &str = r#"
[materials.steel]
density = 7860.0
young_modulus = 2.1e11
poisson_ratio = 0.3

[fluid]
density = 1200.0
friction_factor = 0.013
kinematic_viscosity = 1.0e-6

[damping]
mass = 0.03

[loads]
wob = 10000.0
tob = 2000.0

[[string]]
type = "bit"
name = "PDC bit"
length = 0.3
od = 0.2159
id = 0.0714
elements = 1

[[string]]
type = "collar"
name = "drill collars"
count = 3
length = 9.14
od = 0.1588
id = 0.0714
elements = 10

[[string]]
type = "drill_pipe"
name = "5 in drill pipe"
length = 9.5
od = 0.127
id = 0.1086
elements = 5
tool_joint = { length = 0.3, od = 0.162, id = 0.095 }
"#;

fn analysis(well: &str, step: f64) -> Analysis {
    let text = format!(
        "name = \"grid_independent_onset\"\n{well}\n{STRING_IN_MUD}\n[campbell]\n\
         speeds_rpm = {{ from = 0.0, to = 200.0, step = {step} }}\nmodes = 10\n"
    );
    Analysis::new(case_from_toml("grid_independent_onset.toml", &text)).expect("analysis")
}

/// The onset on each grid, checked against the reduced system on both sides of it.
fn onsets(name: &str, well: &str, steps: &[f64]) -> Vec<f64> {
    steps
        .iter()
        .map(|&step| {
            let a = analysis(well, step);
            let c = a.campbell(THREADS).expect("campbell");
            let onset = c.instability_onset_rpm().expect("an unstable range");
            println!("{name}, {step} rpm grid: onset {onset:.6} rpm");
            let unstable = |rpm: f64| {
                solve_speed(&a.reduced, &a.basis.energy, rpm)
                    .expect("solve")
                    .modes
                    .iter()
                    .filter(|m| !m.stable())
                    .count()
            };
            assert_eq!(
                unstable(onset - 0.005),
                0,
                "{name}, {step} rpm grid: unstable just below the onset {onset}"
            );
            assert!(
                unstable(onset + 0.005) > 0,
                "{name}, {step} rpm grid: stable just above the onset {onset}"
            );
            onset
        })
        .collect()
}

fn assert_agree(name: &str, steps: &[f64], onsets: &[f64]) {
    let finest = onsets[onsets.len() - 1];
    for (step, onset) in steps.iter().zip(onsets) {
        assert!(
            (onset - finest).abs() < 1e-2,
            "{name}: onset {onset} rpm on a {step} rpm grid, {finest} rpm on the finest"
        );
    }
}

#[test]
fn vertical_string_onset_is_the_same_on_every_grid() {
    let steps = [10.0, 5.0, 2.0, 1.0, 0.25];
    let found = onsets("vertical 1000 m", VERTICAL_WELL, &steps);
    assert_agree("vertical 1000 m", &steps, &found);
}

#[test]
fn build_and_hold_onset_is_the_same_on_every_grid() {
    let steps = [10.0, 5.0, 2.0, 1.0];
    let found = onsets("build and hold 3000 m", BUILD_AND_HOLD_WELL, &steps);
    assert_agree("build and hold 3000 m", &steps, &found);
}

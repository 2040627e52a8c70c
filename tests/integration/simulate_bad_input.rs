//! # `[simulate]`: input errors and the commands that ignore the table
//!
//! **Reference.** The contract of `docs/case-format.md` (`[simulate]`): `check`
//! validates the table and refuses a bad value with one line naming the file and the
//! key; `static` and `campbell` do not read it (a valid table changes none of their
//! files).
//!
//! **Case.** `common::jeffcott` with a `[simulate]` table, each test changing one key.

use crate::common::{self, expect_check_error, jeffcott};

fn case(simulate: &str) -> String {
    jeffcott::case_text(
        "simulate_bad_input",
        2,
        0.0,
        &format!("[simulate]\n{simulate}\n"),
    )
}

#[test]
fn check_refuses_bad_simulate_values_naming_the_key() {
    let good = "duration = 0.1\ntime_step = 1e-3\noutput_interval = 1e-2\nspeed_rpm = 100.0";
    let (code, stderr) = common::run_check("simulate_good", &case(good), "");
    assert_eq!(code, 0, "{stderr}");
    for (name, text, words) in [
        (
            "duration",
            "duration = -1.0\nspeed_rpm = 100.0",
            &["simulate.duration"][..],
        ),
        (
            "no speed",
            "duration = 0.1",
            &["simulate.speed_rpm", "missing"][..],
        ),
        (
            "multiple",
            "duration = 0.1\ntime_step = 3e-3\noutput_interval = 1e-2\nspeed_rpm = 100.0",
            &["simulate.output_interval", "multiple"][..],
        ),
        (
            "radius",
            "duration = 0.1\nspeed_rpm = 100.0\nspectral_radius = 1.5",
            &["simulate.spectral_radius"][..],
        ),
        (
            "restitution",
            "duration = 0.1\nspeed_rpm = 100.0\nrestitution = 0.0",
            &["simulate.restitution", "restitution"][..],
        ),
        (
            "restitution above 1",
            "duration = 0.1\nspeed_rpm = 100.0\nrestitution = 1.2",
            &["simulate.restitution"][..],
        ),
        (
            "table",
            "duration = 0.1\nspeed_rpm = { time = [0.0, 0.0], rpm = [0.0, 60.0] }",
            &["simulate.speed_rpm.time[2]", "increasing"][..],
        ),
        (
            "initial",
            "duration = 0.1\nspeed_rpm = 100.0\ninitial = \"rest\"",
            &["simulate.initial"][..],
        ),
        (
            "friction",
            "duration = 0.1\nspeed_rpm = 100.0\nfriction = { static = -0.1 }",
            &["simulate.friction.static"][..],
        ),
    ] {
        expect_check_error(name, &case(text), "", words);
    }
}

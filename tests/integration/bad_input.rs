//! Bad input: every kind of mistake in a case file makes the CLI exit with status 1 and
//! a one-line message that names the file and the key, never a panic.
//!
//! Reference: the contract of `shared/CASE_FORMAT.md` ("Exit status 0 on success, 1 when
//! the case is invalid or a solver fails (message on stderr naming the file, key or
//! node), never a panic") and the developers' guide ("string component 3 'drill collar':
//! inner diameter 0.2 m is not smaller than outer diameter 0.16 m").
//!
//! Each test writes a small valid case with one mistake into a temporary directory, runs
//! `drillstring check` on it and checks the exit status and the words of the message.

use crate::common;
use common::{expect_check_error as expect_error, run_check};

const VALID: &str = r#"
name = "bad input base"

[well]
survey = "survey.csv"

[[well.sections]]
name = "open hole"
bottom_md = 200.0
diameter = 0.2159
friction = 0.3

[materials.steel]
density = 7860.0
young_modulus = 2.1e11
poisson_ratio = 0.3

[[string]]
type = "collar"
name = "drill collar"
length = 9.0
od = 0.16
id = 0.07
elements = 6

[[string]]
type = "drill_pipe"
length = 9.5
od = 0.127
id = 0.1086
elements = 3
tool_joint = { length = 0.3, od = 0.162, id = 0.095 }
"#;

const SURVEY: &str = "md,inc,azi\n0,0,0\n100,0,0\n200,10,0\n";

#[test]
fn the_valid_base_case_passes() {
    let (code, stderr) = run_check("valid", VALID, SURVEY);
    assert_eq!(code, 0, "{stderr}");
}

#[test]
fn inner_diameter_not_smaller_than_outer() {
    let case = VALID.replace("od = 0.16\nid = 0.07", "od = 0.16\nid = 0.2");
    expect_error(
        "id_ge_od",
        &case,
        SURVEY,
        &[
            "string[1] 'drill collar'",
            ".id",
            "inner diameter 0.2 m is not smaller than outer diameter 0.16 m",
        ],
    );
}

#[test]
fn negative_length() {
    let case = VALID.replace("length = 9.0", "length = -9.0");
    expect_error(
        "negative_length",
        &case,
        SURVEY,
        &["string[1] 'drill collar'.length", "positive"],
    );
}

#[test]
fn survey_md_not_increasing() {
    let survey = "md,inc,azi\n0,0,0\n100,0,0\n90,5,0\n200,10,0\n";
    expect_error(
        "survey_order",
        VALID,
        survey,
        &["well.survey", "not increasing", "90"],
    );
}

/// Issue 13, item 4: a survey turning from 0 to 180 deg between two stations 5 m apart
/// was accepted and gave nodes 30 m apart for 5 m of MD.
#[test]
fn survey_turning_back_on_itself() {
    let survey = "md,inc,azi\n0,0,0\n100,0,0\n105,180,0\n200,180,0\n";
    expect_error(
        "survey_reversal",
        VALID,
        survey,
        &[
            "well.survey",
            "station 3",
            "dogleg of 180.0 deg",
            "add stations",
        ],
    );
}

#[test]
fn survey_value_not_a_number() {
    let survey = "md,inc,azi\n0,0,0\n100,abc,0\n200,10,0\n";
    expect_error("survey_nan", VALID, survey, &["well.survey", "inc", "abc"]);
}

#[test]
fn missing_section_below_the_bit() {
    // A hanging string (no drill pipe) reaching below the last section.
    let case = VALID
        .split("[[string]]\ntype = \"drill_pipe\"")
        .next()
        .expect("split")
        .replace("length = 9.0", "length = 150.0")
        .replace("bottom_md = 200.0", "bottom_md = 100.0");
    expect_error(
        "missing_section",
        &case,
        SURVEY,
        &["well.sections", "missing section below MD 100"],
    );
}

#[test]
fn drill_pipe_length_left_over_with_no_drill_pipe_to_take_it() {
    // Issue 13, item 4: the BHA ends 1 cm below the surface. The 1 cm of drill pipe, less
    // than 5 % of its first element (a 0.3 m tool joint), must not be added silently to
    // the collar's top element, leaving the drill pipe with no element at all.
    let case = VALID.replace("length = 9.0", "length = 199.99");
    expect_error(
        "leftover_length",
        &case,
        SURVEY,
        &[
            "string[2] 'drill_pipe'",
            "0.010000 m of the 200 m well are left over",
            "BHA (199.990000 m)",
            "0 whole joint(s) of 9.5 m",
        ],
    );
}

#[test]
fn unknown_key() {
    let case = VALID.replace("friction = 0.3", "friction = 0.3\nfricton = 0.2");
    expect_error("unknown_key", &case, SURVEY, &["fricton"]);
}

#[test]
fn unknown_key_in_the_speed_range() {
    let case = format!(
        "{VALID}\n[campbell]\nspeeds_rpm = {{ from = 0.0, to = 100.0, step = 10.0, stpe = 5.0 }}\n"
    );
    expect_error("unknown_speed_key", &case, SURVEY, &["stpe"]);
}

/// `campbell.speeds_rpm` holds at most 100 000 speeds (docs/case-format.md), counted as
/// speeds, not as steps: a range of 100 001 speeds and a list of as many are refused,
/// naming the key; a range of exactly 100 000 passes `check` (issue 26, item 5: the
/// 100 001 speeds of 0–100 000 rpm by 1 rpm passed before, the limit counting steps).
#[test]
fn more_speeds_than_the_limit() {
    let range =
        format!("{VALID}\n[campbell]\nspeeds_rpm = {{ from = 0.0, to = 100000.0, step = 1.0 }}\n");
    expect_error(
        "speeds_range_over_limit",
        &range,
        SURVEY,
        &["campbell.speeds_rpm", "more than 100000 speeds"],
    );
    let speeds: Vec<String> = (0..=100_000).map(|k| format!("{k}.0")).collect();
    let list = format!(
        "{VALID}\n[campbell]\nspeeds_rpm = [{}]\n",
        speeds.join(", ")
    );
    expect_error(
        "speeds_list_over_limit",
        &list,
        SURVEY,
        &["campbell.speeds_rpm", "more than 100000 speeds"],
    );
    let at_limit =
        format!("{VALID}\n[campbell]\nspeeds_rpm = {{ from = 0.0, to = 99999.0, step = 1.0 }}\n");
    let (code, stderr) = run_check("speeds_at_limit", &at_limit, SURVEY);
    assert_eq!(code, 0, "100 000 speeds: {stderr}");
}

#[test]
fn string_longer_than_the_well() {
    let case = VALID
        .split("[[string]]\ntype = \"drill_pipe\"")
        .next()
        .expect("split")
        .replace("length = 9.0", "length = 250.0");
    expect_error(
        "too_long",
        &case,
        SURVEY,
        &["string", "longer than the well"],
    );
}

#[test]
fn component_wider_than_the_hole() {
    let case = VALID.replace("od = 0.16\nid = 0.07", "od = 0.25\nid = 0.07");
    expect_error(
        "too_wide",
        &case,
        SURVEY,
        &["drill collar", "wider than the hole", "open hole"],
    );
}

#[test]
fn missing_survey_file() {
    let case = VALID.replace("survey.csv", "no_such_survey.csv");
    expect_error(
        "no_survey",
        &case,
        SURVEY,
        &["well.survey", "no_such_survey.csv"],
    );
}

#[test]
fn unknown_material() {
    let case = VALID.replace("elements = 6", "elements = 6\nmaterial = \"titanium\"");
    expect_error("material", &case, SURVEY, &["material", "titanium"]);
}

#[test]
fn missing_case_file() {
    let out = common::run_drillstring(["check", "/nonexistent/case.toml"]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("/nonexistent/case.toml"), "{stderr}");
}

//! Bad units: every kind of unit mistake in a case file makes `drillstring check` exit
//! with status 1 and one line naming the file, the key, the value as written and what
//! was expected; never a panic, never a value read in the wrong unit.
//!
//! Reference: issue 17, item 3 ("an unknown unit, a unit of the wrong dimension
//! (`wob = "5 ft"`), or a bare number where the system is ambiguous, is one line naming
//! the key, the value and what was expected"; "at least 8 kinds of mistake"), and the
//! contract of `shared/CASE_FORMAT.md` (exit status 1, message naming the file and key).
//!
//! Each test writes a small valid case (below, in oilfield units, with its survey in ft)
//! with one mistake into a temporary directory and checks the exit status and the words
//! of the message. `valid_base_case_is_accepted` checks that the base itself is valid,
//! so that each error is the one mistake's. Kinds covered (14):
//! unknown unit, wrong dimension, malformed value string, unit on a pure number, unknown
//! system, `[units]` not a table, override of an unknown quantity, override with a unit
//! of the wrong dimension, override with an unknown unit, override not a string, bare
//! number where the system is ambiguous (oilfield force: lbf or klbf), ambiguous `lb`,
//! numeric key of unknown unit outside SI, survey header with an unknown unit, survey
//! header with a unit of the wrong dimension.

use crate::common;
use common::{expect_check_error as expect_error, run_check};

const VALID: &str = r#"
name = "bad units base"

[units]
system = "oilfield"
force = "klbf"

[well]
survey = "survey.csv"

[[well.sections]]
name = "open hole"
bottom_md = 656.0
diameter = 8.5
friction = 0.3

[materials.steel]
density = 490.7
young_modulus = 30.0e6
poisson_ratio = 0.3

[loads]
wob = 10.0
tob = "2 kft.lbf"

[[string]]
type = "collar"
name = "drill collar"
length = 30.0
od = "6.25 in"
id = 2.8125
elements = 6

[[string]]
type = "drill_pipe"
length = 31.0
od = 5.0
id = 4.276
elements = 3
tool_joint = { length = 1.0, od = 6.375, id = 3.75 }
"#;

const SURVEY: &str = "md [ft],inc,azi\n0,0,0\n330,0,0\n660,10,0\n";

/// The base case with `from` replaced by `to` (which must occur).
fn with(from: &str, to: &str) -> String {
    assert!(VALID.contains(from), "{from} not in the base case");
    VALID.replacen(from, to, 1)
}

#[test]
fn valid_base_case_is_accepted() {
    let (code, stderr) = run_check("valid", VALID, SURVEY);
    assert_eq!(code, 0, "the base case is rejected: {stderr}");
}

#[test]
fn unknown_unit() {
    expect_error(
        "unknown_unit",
        &with(r#"od = "6.25 in""#, r#"od = "6.25 inch""#),
        SURVEY,
        &["string[1].od", "unknown unit", "6.25 inch"],
    );
}

#[test]
fn unit_of_the_wrong_dimension() {
    expect_error(
        "wrong_dimension",
        &with("wob = 10.0", r#"wob = "5 ft""#),
        SURVEY,
        &["loads.wob", "\"5 ft\"", "not a unit of force", "klbf"],
    );
}

#[test]
fn malformed_value_string() {
    expect_error(
        "malformed",
        &with(r#"od = "6.25 in""#, r#"od = "6,25 in""#),
        SURVEY,
        &["string[1].od", "6,25 in", "not a number followed by a unit"],
    );
}

#[test]
fn unit_on_a_pure_number() {
    expect_error(
        "unit_on_pure_number",
        &with("friction = 0.3", r#"friction = "0.3 deg""#),
        SURVEY,
        &["well.sections[1].friction", "0.3 deg", "takes no unit"],
    );
}

#[test]
fn unknown_system() {
    expect_error(
        "unknown_system",
        &with(r#"system = "oilfield""#, r#"system = "imperial""#),
        SURVEY,
        &["units.system", "imperial", "si, metric or oilfield"],
    );
}

#[test]
fn units_not_a_table() {
    let case = VALID.replacen(
        "[units]\nsystem = \"oilfield\"\nforce = \"klbf\"\n",
        "units = \"oilfield\"\n",
        1,
    );
    assert_ne!(case, VALID);
    expect_error(
        "units_not_a_table",
        &case,
        SURVEY,
        &["units", "must be a table"],
    );
}

#[test]
fn override_of_an_unknown_quantity() {
    expect_error(
        "unknown_quantity",
        &with(r#"force = "klbf""#, "force = \"klbf\"\nlenght = \"ft\""),
        SURVEY,
        &["units.lenght", "unknown quantity", "depth"],
    );
}

#[test]
fn override_with_a_unit_of_the_wrong_dimension() {
    expect_error(
        "override_wrong_dimension",
        &with(r#"force = "klbf""#, r#"force = "kft.lbf""#),
        SURVEY,
        &["units.force", "kft.lbf", "not a unit of force"],
    );
}

#[test]
fn override_with_an_unknown_unit() {
    expect_error(
        "override_unknown_unit",
        &with(
            r#"force = "klbf""#,
            "force = \"klbf\"\ndiameter = \"inches\"",
        ),
        SURVEY,
        &["units.diameter", "unknown unit", "inches"],
    );
}

#[test]
fn override_not_a_string() {
    expect_error(
        "override_not_a_string",
        &with(r#"force = "klbf""#, "force = 1000"),
        SURVEY,
        &["units.force", "1000", "in quotes"],
    );
}

#[test]
fn bare_number_where_the_system_is_ambiguous() {
    // Oilfield torque is ft.lbf or kft.lbf: a bare TOB needs a unit or an override.
    expect_error(
        "ambiguous_bare_number",
        &with(r#"tob = "2 kft.lbf""#, "tob = 2.0"),
        SURVEY,
        &[
            "loads.tob",
            "2",
            "ambiguous",
            "ft.lbf or kft.lbf",
            "[units]",
        ],
    );
}

#[test]
fn ambiguous_pound() {
    expect_error(
        "ambiguous_pound",
        &with("density = 490.7", r#"density = "490.7 lb/ft3""#),
        SURVEY,
        &["materials.steel.density", "lb/ft3", "lbm", "lbf"],
    );
}

#[test]
fn numeric_key_of_unknown_unit_outside_si() {
    // A misspelt key in an oilfield case: its unit is unknown, so its number cannot be
    // converted (in SI the serde check names it as an unknown key).
    expect_error(
        "unknown_key_outside_si",
        &with("tob = ", "tobb = 3.0\ntob = "),
        SURVEY,
        &["loads.tobb", "3", "not known"],
    );
}

#[test]
fn survey_header_with_an_unknown_unit() {
    expect_error(
        "survey_unknown_unit",
        VALID,
        &SURVEY.replacen("md [ft]", "md_feet", 1),
        &["well.survey", "md_feet", "unknown unit", "feet"],
    );
}

#[test]
fn survey_header_with_a_unit_of_the_wrong_dimension() {
    expect_error(
        "survey_wrong_dimension",
        VALID,
        &SURVEY.replacen("inc", "inc [ft]", 1),
        &["well.survey", "inc [ft]", "not a unit of angle"],
    );
}

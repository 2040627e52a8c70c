//! `drillstring check` describes the string as it is meshed: the drill pipe as the number
//! of joints that fill the hole to the surface, with the top joint's cut length, and
//! every line ends with a newline.
//!
//! Reference: issue 13, item 6 ("check prints 'drill_pipe 5 in drill pipe 1 x 9.500 m …
//! 1400 elements' for 200 joints"). The expected counts are hand arithmetic on the case
//! files: the paper S well has 2000 m of string with a 100 m BHA, so 1900 m of 9.5 m
//! joints = 200 whole joints; the 10 km string has 9900 m of drill pipe above its 100 m
//! BHA, 9900 / 9.5 = 1042 whole joints (9899 m) and a top joint cut to 1.000 m.

use crate::common;

fn check(case: &str) -> String {
    let out = common::run_drillstring(["check", case]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).to_string()
}

#[test]
fn drill_pipe_is_counted_in_joints() {
    let paper = check("cases/paper_s_well.toml");
    assert!(
        paper.contains("5 in drill pipe      200 joints x 9.500 m,"),
        "{paper}"
    );
    let long = check("cases/extended_reach_10km.toml");
    assert!(
        long.contains("1043 joints (1042 x 9.500 m, the top one cut to 1.000 m)"),
        "{long}"
    );
}

#[test]
fn every_line_ends_with_a_newline() {
    for case in ["cases/paper_s_well.toml", "cases/friswell_5_9_1.toml"] {
        let text = check(case);
        assert!(text.ends_with('\n'), "{case}: {text:?}");
        assert!(text.contains("constraints "), "{case}: {text}");
    }
}

/// `check` solves the statics for the critical WOB (the buckling issue: "`critical_wob`
/// in … `check`/`static` output") and says whether the equilibrium is stable.
#[test]
fn check_prints_the_critical_wob() {
    let text = check("cases/vertical_pipe_in_mud.toml");
    let line = text
        .lines()
        .find(|l| l.starts_with("buckling   critical WOB "))
        .unwrap_or_else(|| panic!("{text}"));
    assert!(line.ends_with("static equilibrium stable"), "{line}");
}

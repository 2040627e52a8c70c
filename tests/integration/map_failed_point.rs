//! # A map point that fails is a row with its reason; the others are computed
//!
//! **Reference.** The operating map's contract (`../shared/CASE_FORMAT.md`, third round:
//! `map.csv` gains `status` = `ok` | `failed` and `message`; issue 25: "`map` with one WOB
//! above lock-up writes every other point"). Each good point is the single run with its
//! WOB (tests/integration/operating_map.rs), so the good rows of a map with a failing WOB among them
//! equal, exactly, the rows of the map without it.
//!
//! **Case.** 60 m of 5 in pipe on a full-gauge bit, on bottom (pinned), in a straight 45°
//! hole of 0.2159 m with mu 0.3, the paper's contact law (critical WOB about 11 kN);
//! `[map] wob = [0, 5 kN, 1e200 N]`: 1e200 N is a load no static equilibrium carries and
//! no arithmetic either (the geometric stiffness of that compression swamps the elastic
//! one, and the static stiffness is singular in floating point); the two others are
//! ordinary. (Today a WOB of 1e9 N still gives an unstable straight equilibrium: the
//! statics fails only where nothing can be computed.)
//!
//! **Expected.** `operating_map` returns the 2 × 3 rows of the two good WOB values, equal
//! to those of the map of `[0, 5 kN]` alone, and one row for 1e200 N with its reason;
//! `drillstring map` writes `map.csv` with 6 rows `ok` and that row `failed` with a
//! non-empty message, and `map.svg`, and exits 0.

use crate::common;

use drillstring::case::Case;
use drillstring::map;
use std::path::Path;

fn case_text(wob: &str) -> String {
    format!(
        r#"
name = "map_failed_point"

[well]
stations = [[0.0, 45.0, 0.0], [60.0, 45.0, 0.0]]

[[well.sections]]
name = "open hole"
bottom_md = 60.0
diameter = 0.2159
friction = 0.3

[materials.steel]
density = 7860.0
young_modulus = 2.1e11
poisson_ratio = 0.3

[[string]]
type = "bit"
length = 0.3
od = 0.2159
id = 0.05
elements = 1

[[string]]
type = "pipe"
length = 59.7
od = 0.127
id = 0.1086
elements = 60

[campbell]
speeds_rpm = [0.0, 60.0, 120.0]
modes = 4

[map]
wob = {wob}
"#
    )
}

const FAILING: f64 = 1e200;

#[test]
fn a_failing_wob_is_a_row_and_the_others_are_computed() {
    let case = |wob: &str| {
        Case::from_str_in(
            &case_text(wob),
            Path::new("map_failed_point.toml"),
            Path::new("."),
        )
        .expect("valid case")
    };
    let with = map::operating_map(&case("[0.0, 5000.0, 1.0e200]"), 2).expect("map");
    let without = map::operating_map(&case("[0.0, 5000.0]"), 2).expect("map");
    let failures: Vec<_> = with.failures().collect();
    for (wob, message) in &failures {
        println!("failed: WOB {wob} N: {message}");
    }
    assert_eq!(failures.len(), 1);
    assert_eq!(failures[0].0, FAILING);
    assert!(!failures[0].1.is_empty());
    let good: Vec<_> = with
        .rows
        .iter()
        .filter(|r| r.failure.is_none())
        .cloned()
        .collect();
    assert_eq!(good.len(), 6);
    assert_eq!(good, without.rows);
    assert_eq!(with.critical_speeds, without.critical_speeds);

    // The CLI writes every row and the figure.
    let dir = common::temp_dir("map_failed_point");
    let file = dir.join("map_failed_point.toml");
    std::fs::write(&file, case_text("[0.0, 5000.0, 1.0e200]")).expect("case file");
    let out = common::run_drillstring([
        "map".as_ref(),
        file.as_os_str(),
        "-o".as_ref(),
        dir.as_os_str(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "map failed: {stderr}");
    assert!(
        stderr.contains("failed"),
        "no warning of the failed point: {stderr}"
    );
    let text = std::fs::read_to_string(dir.join("map.csv")).expect("map.csv");
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header: Vec<String> = reader
        .headers()
        .expect("header")
        .iter()
        .map(String::from)
        .collect();
    let at = |name: &str| header.iter().position(|h| h == name).expect(name);
    let (status, message, wob) = (at("status"), at("message"), at("wob"));
    let rows: Vec<csv::StringRecord> = reader.records().map(|r| r.expect("row")).collect();
    assert_eq!(rows.len(), 7);
    let failed: Vec<_> = rows.iter().filter(|r| &r[status] == "failed").collect();
    assert_eq!(failed.len(), 1);
    assert_eq!(failed[0][wob].parse::<f64>().expect("wob"), FAILING);
    assert!(!failed[0][message].is_empty());
    assert_eq!(
        rows.iter()
            .filter(|r| &r[status] == "ok" && r[message].is_empty())
            .count(),
        6
    );
    assert!(dir.join("map.svg").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

//! # Warnings in the case's units
//!
//! **Source.** Issue 17, item 2: "the terminal summary, the plots' axes and the report
//! use the case's system; `summary.json` and the CSV files stay SI by default, with
//! `--output-units case` writing them in the case's units". A warning keeps its
//! quantities typed (`case::Warning`) and each output formats it once.
//!
//! **Problems.**
//! - `cases/paper_s_well.toml` and its oilfield copy `cases/paper_s_well_oilfield.toml`
//!   (the same well to rounding, `tests/integration/field_units_paper_s_well.rs`): one element near
//!   the bit is above its closed-form sinusoidal critical force, and the buckling stage
//!   warns with the MD range of it.
//! - The vertical string past buckling of `tests/integration/buckled_vertical_string.rs` (1500 m,
//!   WOB 200 kN), whose `BUCKLED` warning names the critical WOB and the buckled MD
//!   ranges; read once in SI and once shown in oilfield units (`Case::units` set to the
//!   oilfield system with `force = "klbf"`; the warnings depend on the units only
//!   through it).
//!
//! **Expected** (independent hand conversion with the exact factors of NIST SP 811, 2008,
//! Appendix B.8: 1 ft = 0.3048 m, 1 klbf = 4448.2216152605 N): in SI the MD range reads
//! `{top:.1}-{bottom:.1} m` and the critical WOB `{wob / 1000:.1} kN`, as before typed
//! warnings; in oilfield the range reads `{top / 0.3048:.1}-{bottom / 0.3048:.1} ft`
//! (0.1 ft is no coarser than 0.1 m) and the WOB `{wob / 4448.2216152605:.2} klbf`
//! (0.01 klbf = 44 N, no coarser than 0.1 kN), with no `kN` nor ` m` left. Through the
//! CLI: the terminal of `static` and `report.html` show the oilfield text;
//! `summary.json` shows the SI text, and the oilfield text with `--output-units case`.

use crate::common;

use drillstring::case::units::{Quantity, System, Unit, UnitSystem};
use drillstring::case::Case;
use drillstring::Run;
use std::path::Path;

const FT: f64 = 0.3048;
const KLBF: f64 = 4448.2216152605;

fn run_statics(case: Case) -> Run {
    let mut run = Run::new(case).expect("model");
    run.statics().expect("statics");
    run
}

/// The buckling stage's warning that starts with `start`, shown in the case's units.
fn warning(run: &Run, start: &str) -> String {
    let units = &run.model.case.units;
    run.warnings
        .iter()
        .map(|w| w.show(units))
        .find(|w| w.starts_with(start))
        .unwrap_or_else(|| panic!("no warning starting {start:?} in {:?}", run.warnings))
}

/// No SI unit left in an oilfield text.
fn assert_no_si(text: &str) {
    for si in [" kN", " m ", " m,", " m)", "N.m"] {
        assert!(!text.contains(si), "{si:?} in {text:?}");
    }
}

#[test]
fn the_paper_s_well_warns_in_its_own_units() {
    let si = run_statics(Case::from_file(Path::new("cases/paper_s_well.toml")).expect("case"));
    let of = run_statics(
        Case::from_file(Path::new("cases/paper_s_well_oilfield.toml")).expect("oilfield case"),
    );
    let start = "compression above the closed-form critical force";
    let (w_si, w_of) = (warning(&si, start), warning(&of, start));
    println!("SI:       {w_si}\noilfield: {w_of}");
    let ranges = &si.buckling.as_ref().expect("buckling").buckled_ranges;
    assert!(!ranges.is_empty());
    let (top, bottom) = ranges[0];
    assert!(
        w_si.contains(&format!("MD {top:.1}-{bottom:.1} m (buckling.csv)")),
        "{w_si}"
    );
    let of_ranges = &of.buckling.as_ref().expect("buckling").buckled_ranges;
    let (top_of, bottom_of) = of_ranges[0];
    // The oilfield case's own range (its statics agree with the SI case to 1e-9).
    assert!((top_of - top).abs() < 1e-6 && (bottom_of - bottom).abs() < 1e-6);
    let expected = format!(
        "MD {:.1}-{:.1} ft (buckling.csv)",
        top_of / FT,
        bottom_of / FT
    );
    assert!(w_of.contains(&expected), "{w_of} lacks {expected}");
    assert_no_si(&w_of);
}

#[test]
fn a_buckled_string_names_its_critical_wob_in_klbf_and_its_ranges_in_ft() {
    let text = std::fs::read_to_string("cases/vertical_pipe_in_mud.toml").expect("shipped case");
    let text = text
        .replace("[500.0, 0.0, 0.0]", "[1500.0, 0.0, 0.0]")
        .replace("bottom_md = 500.0", "bottom_md = 1500.0")
        .replace("wob = 20000.0", "wob = 200000.0");
    let si_case = common::case_from_toml("buckled.toml", &text);
    let mut of_case = si_case.clone();
    let mut oilfield = UnitSystem::new(System::Oilfield);
    oilfield.set(Quantity::Force, Unit::parse("klbf").expect("klbf"));
    of_case.units = oilfield;

    let si = run_statics(si_case);
    let of = run_statics(of_case);
    let b = si.buckling.as_ref().expect("buckling");
    assert!(b.buckled, "the case is past buckling");
    let wob = b.critical.value.expect("a critical WOB");
    let (top, bottom) = b.buckled_ranges[0];
    let (w_si, w_of) = (warning(&si, "BUCKLED"), warning(&of, "BUCKLED"));
    println!("SI:       {w_si}\noilfield: {w_of}");
    assert!(
        w_si.contains(&format!("(critical WOB {:.1} kN)", wob / 1000.0)),
        "{w_si}"
    );
    assert!(
        w_si.contains(&format!("MD {top:.1}-{bottom:.1} m")),
        "{w_si}"
    );
    let wob_of = format!("(critical WOB {:.2} klbf)", wob / KLBF);
    let md_of = format!("MD {:.1}-{:.1} ft", top / FT, bottom / FT);
    assert!(w_of.contains(&wob_of), "{w_of} lacks {wob_of}");
    assert!(w_of.contains(&md_of), "{w_of} lacks {md_of}");
    assert_no_si(&w_of);
    // The SI text is the oilfield run's too, read in SI (the machine contract).
    let si_of: Vec<String> = of.warnings.iter().map(|w| w.si()).collect();
    let si_si: Vec<String> = si.warnings.iter().map(|w| w.si()).collect();
    assert_eq!(si_of, si_si);
}

#[test]
fn the_terminal_and_the_report_show_the_case_units_and_summary_json_follows_output_units() {
    let start = "compression above the closed-form critical force";
    let json_warnings = |dir: &Path| -> Vec<String> {
        let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
        let v: serde_json::Value = serde_json::from_str(&text).expect("json");
        v["warnings"]
            .as_array()
            .expect("warnings")
            .iter()
            .map(|w| w.as_str().expect("text").to_string())
            .collect()
    };
    // The range of the SI statics, converted by hand.
    let si = run_statics(Case::from_file(Path::new("cases/paper_s_well.toml")).expect("case"));
    let (top, bottom) = si.buckling.as_ref().expect("buckling").buckled_ranges[0];
    let in_ft = format!("MD {:.1}-{:.1} ft", top / FT, bottom / FT);
    let in_m = format!("MD {top:.1}-{bottom:.1} m");

    let dir = common::temp_dir("warning_units_static");
    let out = common::run_drillstring([
        "static",
        "cases/paper_s_well_oilfield.toml",
        "-o",
        dir.to_str().expect("path"),
        "--no-plots",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let terminal = String::from_utf8_lossy(&out.stdout);
    let line = terminal
        .lines()
        .find(|l| l.starts_with(&format!("warning: {start}")))
        .unwrap_or_else(|| panic!("no warning in {terminal}"));
    assert!(line.contains(&in_ft), "{line} lacks {in_ft}");
    assert_no_si(line);
    let w = json_warnings(&dir);
    let w = w
        .iter()
        .find(|w| w.starts_with(start))
        .expect("in summary.json");
    assert!(w.contains(&in_m), "summary.json (SI): {w} lacks {in_m}");

    let dir_case = common::temp_dir("warning_units_static_case");
    let out = common::run_drillstring([
        "static",
        "cases/paper_s_well_oilfield.toml",
        "-o",
        dir_case.to_str().expect("path"),
        "--no-plots",
        "--output-units",
        "case",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let w = json_warnings(&dir_case);
    let w = w
        .iter()
        .find(|w| w.starts_with(start))
        .expect("in summary.json");
    assert!(w.contains(&in_ft), "summary.json (case): {w} lacks {in_ft}");

    let dir_report = common::temp_dir("warning_units_report");
    let out = common::run_drillstring([
        "report",
        "cases/paper_s_well_oilfield.toml",
        "-o",
        dir_report.to_str().expect("path"),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let html = std::fs::read_to_string(dir_report.join("report.html")).expect("report.html");
    let li = html
        .lines()
        .find(|l| l.starts_with("<li>") && l.contains(start))
        .expect("the warning in the report");
    assert!(li.contains(&in_ft), "{li} lacks {in_ft}");
    assert_no_si(li);
    for d in [dir, dir_case, dir_report] {
        std::fs::remove_dir_all(d).ok();
    }
}

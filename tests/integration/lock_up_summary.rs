//! # Lock-up is an answer: one line, `summary.json`'s `lock_up`, and a WOB that holds
//!
//! **Reference.** The contract of issue 25 and `../shared/CASE_FORMAT.md` (third round):
//! where the surface cannot push the asked WOB to the bit, the run says so in one line
//! naming `loads.wob` and the largest WOB reached, and `summary.json` gains `lock_up` =
//! `{ max_wob, surface_load, md }` (N, N, m); `null` when the statics converged. MODEL.md
//! §13: the continuation reaches the case's friction first, then the WOB, so that the
//! largest WOB is one the case's friction lets through.
//!
//! **Case.** 200 m of 5 in pipe in a horizontal 8½ in hole, μ 0.2, sliding with a WOB of
//! 4 MN (tests/integration/helix_friction_horizontal.rs at 485.4 kN converges). Mitchell's
//! drag `dF/ds = μ r F²/(4 EI)` in a weightless helix locks up at `F0 = 4 EI / (μ r L)`,
//! 2.8 MN here with an unbounded push at the top; the continuation stops near 0.54 MN, so
//! what it reports is Newton's stall in the helix near the clamped top, which the line says
//! it cannot tell from lock-up ("lock-up, or the solver stalled"). What is checked is the
//! contract, not the value: exit status 1 and one line naming `loads.wob`; `lock_up` in
//! `summary.json` below the WOB asked, with the surface load pushing (negative) and an MD on
//! the string; the statics at that largest WOB converges (an equilibrium exists there).
//! With `[static] operations` the torque-and-drag table carries the lock-up of the
//! operation that locked up (`td_operations.sliding.lock_up`, the stiff columns empty with
//! the reason) and its figure marks it at that MD ("sliding: lock-up at MD … m").

use crate::common;

use std::ffi::OsStr;

fn case(wob: f64) -> String {
    case_with(wob, "operation = \"sliding\"")
}

fn case_with(wob: f64, operations: &str) -> String {
    format!(
        r#"
name = "lock_up_summary"

[well]
stations = [[0.0, 90.0, 0.0], [200.0, 90.0, 0.0]]

[[well.sections]]
bottom_md = 200.0
diameter = 0.2159
friction = 0.2

[materials.steel]
density = 7850.0
young_modulus = 2.1e11
poisson_ratio = 0.3

[loads]
gravity = 9.81
wob = {wob:?}
tob = 0.0

[static]
friction = true
{operations}

[[string]]
type = "pipe"
length = 200.0
od = 0.127
id = 0.1086
elements = 400
"#
    )
}

fn summary(dir: &std::path::Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json written");
    serde_json::from_str(&text).expect("summary.json parses")
}

#[test]
fn a_wob_above_lock_up_is_one_line_and_a_summary_key() {
    let dir = common::temp_dir("lock_up");
    let path = dir.join("case.toml");
    std::fs::write(&path, case(4.0e6)).expect("write case");
    let out_dir = dir.join("out");
    let out = common::run_drillstring([
        OsStr::new("static"),
        path.as_os_str(),
        OsStr::new("--no-plots"),
        OsStr::new("-o"),
        out_dir.as_os_str(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    let errors: Vec<&str> = stderr.lines().filter(|l| l.starts_with("error")).collect();
    assert_eq!(errors.len(), 1, "{stderr}");
    assert!(
        errors[0].contains("loads.wob") && errors[0].contains("lock-up"),
        "{}",
        errors[0]
    );
    let s = summary(&out_dir);
    let lock = &s["lock_up"];
    let max_wob = lock["max_wob"].as_f64().expect("lock_up.max_wob");
    let surface = lock["surface_load"].as_f64().expect("lock_up.surface_load");
    let md = lock["md"].as_f64().expect("lock_up.md");
    assert!(max_wob > 0.0 && max_wob < 4.0e6, "{max_wob}");
    assert!(
        surface < -max_wob,
        "the top pushes more than the WOB: {surface}"
    );
    assert!((0.0..=200.0).contains(&md), "{md}");
    // The largest WOB reported holds: the case at that WOB converges.
    let mut run = drillstring::Run::new(common::case_from_toml("at_max.toml", &case(max_wob)))
        .expect("model");
    let st = run
        .statics()
        .expect("an equilibrium at the largest WOB reported");
    assert!(st.hook_load < 0.0, "{}", st.hook_load);
}

#[test]
fn a_converged_statics_writes_a_null_lock_up() {
    let dir = common::temp_dir("no_lock_up");
    let out = common::run_drillstring([
        OsStr::new("static"),
        OsStr::new("cases/paper_s_well.toml"),
        OsStr::new("--no-plots"),
        OsStr::new("-o"),
        dir.as_os_str(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s = summary(&dir);
    assert!(s.get("lock_up").is_some_and(|v| v.is_null()), "{s}");
}

#[test]
fn the_td_figure_marks_the_operation_that_locks_up() {
    let dir = common::temp_dir("lock_up_td");
    let path = dir.join("case.toml");
    let text = case_with(4.0e6, r#"operations = ["tripping_out", "sliding"]"#);
    std::fs::write(&path, text).expect("write case");
    let out_dir = dir.join("out");
    let out = common::run_drillstring([
        OsStr::new("static"),
        path.as_os_str(),
        OsStr::new("-o"),
        out_dir.as_os_str(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    // The case's own operation (the first) converges: the run succeeds.
    assert!(out.status.success(), "{stderr}");
    let s = summary(&out_dir);
    let sliding = &s["td_operations"]["sliding"];
    let md = sliding["lock_up"]["md"]
        .as_f64()
        .expect("sliding lock_up.md");
    assert!(sliding["hook_load"].is_null(), "{sliding}");
    assert!(
        s["td_operations"]["tripping_out"]["lock_up"].is_null(),
        "{s}"
    );
    let svg = std::fs::read_to_string(out_dir.join("torque_drag.svg")).expect("figure");
    let label = format!("sliding: lock-up at MD {md:.0} m");
    assert!(svg.contains(&label), "no \"{label}\" in torque_drag.svg");
}

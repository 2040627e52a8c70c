//! Positions and numbers off the string are errors, never snapped: a constraint, disk or
//! support at an MD beyond the bit, `--section-md` off the string, `--speed` not a finite
//! speed >= 0, `--threads 0`, `campbell.modes = 0` through the library.
//!
//! Reference: issue 13 ("Input accepted that is wrong": a constraint at MD 500 m on a
//! 50 m string ran and exited 0; `--section-md 1e9` was snapped; `--speed NaN` reached
//! the eigensolver; `campbell.modes = 0` from the library panicked) and the contract of
//! `shared/CASE_FORMAT.md`: exit status 1 with one line naming the file or option and the
//! key, never a panic.
//!
//! The case: a 60 m vertical string (collar and drill pipe) in a 60 m hole; every test
//! adds one mistake and checks the exit status, that the message is one line and the
//! words it must hold. Before the fix, the first four exited 0.

use crate::common;

use drillstring::pipeline::Run;

const CASE: &str = r#"
name = "positions"

[well]
stations = [[0.0, 0.0, 0.0], [60.0, 0.0, 0.0]]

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

[campbell]
modes = 4
speeds_rpm = { from = 0.0, to = 60.0, step = 30.0 }
"#;

/// Runs the CLI on `case` with `args` after the case path; returns (status, stderr).
fn run(name: &str, case: &str, command: &str, args: &[&str]) -> (i32, String) {
    let dir = common::temp_dir(&format!("positions_{name}"));
    let path = dir.join("case.toml");
    std::fs::write(&path, case).expect("write case");
    let out_dir = dir.join("out");
    let mut all = vec![
        command.to_string(),
        path.display().to_string(),
        "-o".into(),
        out_dir.display().to_string(),
    ];
    all.extend(args.iter().map(|a| a.to_string()));
    let out = common::run_drillstring(&all);
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(!stderr.contains("panicked"), "{name}: panicked: {stderr}");
    (out.status.code().unwrap_or(-1), stderr)
}

fn expect_error(name: &str, case: &str, command: &str, args: &[&str], words: &[&str]) {
    let (code, stderr) = run(name, case, command, args);
    assert_eq!(code, 1, "{name}: exit status {code}, stderr: {stderr}");
    assert_eq!(
        stderr.trim().lines().count(),
        1,
        "{name}: not one line: {stderr}"
    );
    for w in words {
        assert!(stderr.contains(w), "{name}: '{w}' missing from: {stderr}");
    }
}

#[test]
fn the_valid_case_runs() {
    let (code, stderr) = run(
        "valid",
        CASE,
        "campbell",
        &["--mode-shapes", "0", "--speed", "30"],
    );
    assert_eq!(code, 0, "{stderr}");
}

#[test]
fn a_constraint_beyond_the_bit() {
    let case = format!("{CASE}\n[[constraints]]\nat = 500.0\ndofs = [\"u\", \"v\"]\n[[constraints]]\nat = \"top\"\ndofs = [\"u\", \"v\", \"w\", \"rx\", \"ry\", \"rz\"]\n");
    expect_error(
        "constraint",
        &case,
        "static",
        &["--no-plots"],
        &[
            "case.toml",
            "constraints[1].at",
            "MD 500 m",
            "beyond the string",
        ],
    );
}

#[test]
fn a_disk_beyond_the_bit() {
    let case = format!(
        "{CASE}\n[[disks]]\nname = \"sleeve\"\nat = 61.0\nmass = 10.0\npolar_inertia = 0.1\ndiametral_inertia = 0.05\n"
    );
    expect_error(
        "disk",
        &case,
        "static",
        &["--no-plots"],
        &["disks[1] 'sleeve'.at", "MD 61 m"],
    );
}

#[test]
fn a_support_beyond_the_bit() {
    let case =
        format!("{CASE}\n[[supports]]\nname = \"bearing\"\nat = 75.0\nkxx = 1e7\nkyy = 1e7\n");
    expect_error(
        "support",
        &case,
        "static",
        &["--no-plots"],
        &["supports[1] 'bearing'.at", "MD 75 m"],
    );
}

#[test]
fn a_cross_section_off_the_string() {
    expect_error(
        "section_md",
        CASE,
        "static",
        &["--section-md", "1e9"],
        &["--section-md", "not on the string"],
    );
}

#[test]
fn a_mode_shape_speed_that_is_not_a_speed() {
    for speed in ["--speed=NaN", "--speed=-10", "--speed=inf"] {
        expect_error(
            "speed",
            CASE,
            "campbell",
            &["--mode-shapes", "0", speed],
            &["--speed", "finite number of rpm >= 0"],
        );
    }
}

#[test]
fn no_worker_thread() {
    expect_error(
        "threads",
        CASE,
        "campbell",
        &["--no-plots", "--threads", "0"],
        &["at least 1 thread"],
    );
}

#[test]
fn no_mode_through_the_library() {
    let mut case = common::case_from_toml("positions.toml", CASE);
    case.campbell.modes = 0;
    let mut run = Run::new(case).expect("model");
    let e = run.modal().expect_err("no mode is an error");
    assert!(e.to_string().contains("campbell.modes"), "{e}");
}

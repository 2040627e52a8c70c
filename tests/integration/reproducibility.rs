//! # Same case, same bytes
//!
//! **Reference.** The output contract of docs/case-format.md ("Output files") and of
//! src/report/csv.rs and src/report/json.rs: numbers are written with Rust's shortest
//! round-trip formatting, so the same case gives the same bytes on every run. Everything
//! upstream is meant to be deterministic: fixed start vectors in the eigensolver
//! (`Lcg` in src/linalg/eigen/krylov.rs), a sweep whose
//! speeds are solved independently and put back in grid order whatever the number of
//! worker threads, refinements collected in bracket order.
//!
//! **Goal.** Run the command-line program twice on the paper's S well,
//! `drillstring campbell cases/paper_s_well.toml -o DIR --no-plots`, into two fresh
//! temporary directories, and compare every CSV byte for byte: mesh_nodes.csv,
//! static_nodes.csv, static_elements.csv, modes.csv, campbell.csv, critical_speeds.csv,
//! instability.csv. A second test does the same with one worker thread against three:
//! the thread count must not change a single byte. summary.json is not compared: it
//! holds the run's timings.
//!
//! **Case.** cases/paper_s_well.toml as shipped (MODEL.md §11): 1812 nodes, 1811
//! elements, static equilibrium with 310 contacts and friction, 10-mode basis, 61 speeds
//! from 0 to 600 rpm, critical speeds and instability ranges refined.
//!
//! **Expected.** Identical files (tolerance: none). Each file must also be non-trivial
//! (a header and at least one data row), so that two empty outputs cannot pass.

use crate::common;

use std::ffi::OsStr;
use std::path::Path;

const CSV_FILES: [&str; 7] = [
    "campbell.csv",
    "critical_speeds.csv",
    "instability.csv",
    "modes.csv",
    "static_nodes.csv",
    "static_elements.csv",
    "mesh_nodes.csv",
];

/// Runs `drillstring campbell` on the S well into `dir`, with extra arguments.
fn run_campbell(dir: &Path, extra: &[&str]) {
    let mut args: Vec<&OsStr> = ["campbell", "cases/paper_s_well.toml", "-o"]
        .map(OsStr::new)
        .to_vec();
    args.push(dir.as_os_str());
    args.push(OsStr::new("--no-plots"));
    args.extend(extra.iter().map(OsStr::new));
    let output = common::run_drillstring(args);
    assert!(
        output.status.success(),
        "drillstring campbell failed ({}):\n{}",
        output.status,
        String::from_utf8_lossy(&output.stderr)
    );
}

/// Compares every CSV of two output directories byte for byte.
fn assert_same_csv(a: &Path, b: &Path) {
    for name in CSV_FILES {
        let (x, y) = (
            std::fs::read(a.join(name))
                .unwrap_or_else(|e| panic!("{name} in {}: {e}", a.display())),
            std::fs::read(b.join(name))
                .unwrap_or_else(|e| panic!("{name} in {}: {e}", b.display())),
        );
        let rows = x.iter().filter(|&&c| c == b'\n').count();
        assert!(
            rows >= 2,
            "{name}: {rows} lines, expected a header and data"
        );
        if x != y {
            let first = x
                .split(|&c| c == b'\n')
                .zip(y.split(|&c| c == b'\n'))
                .position(|(p, q)| p != q);
            panic!(
                "{name} differs between {} and {} (first differing line: {first:?})",
                a.display(),
                b.display()
            );
        }
        println!("{name}: {} bytes, {rows} lines, identical", x.len());
    }
}

fn remove(dirs: &[&Path]) {
    for d in dirs {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn two_runs_of_the_s_well_write_identical_csv_files() {
    let (a, b) = (common::temp_dir("a"), common::temp_dir("b"));
    run_campbell(&a, &[]);
    run_campbell(&b, &[]);
    assert_same_csv(&a, &b);
    remove(&[&a, &b]);
}

#[test]
fn the_number_of_threads_does_not_change_the_csv_files() {
    let (a, b) = (
        common::temp_dir("one-thread"),
        common::temp_dir("three-threads"),
    );
    run_campbell(&a, &["--threads", "1"]);
    run_campbell(&b, &["--threads", "3"]);
    assert_same_csv(&a, &b);
    remove(&[&a, &b]);
}

//! Friswell, Penny, Garvey and Lees, *Dynamics of Rotating Machines* (Cambridge University
//! Press, 2010), Example 5.9.1, p. 206: the two-disk rotor on isotropic bearings that
//! rotordynamics codes check themselves against.
//!
//! Goal: disks (mass, diametral and polar inertia from their geometry, gyroscopic `Ip
//! Omega`), spring supports, a rotor with no constraint at all (free axially and in
//! torsion: two rigid-body modes), against the book's natural frequencies at 0 and
//! 4000 rev/min.
//!
//! ```text
//!        disk 1 (D 280 mm)   disk 2 (D 350 mm), both 70 mm wide, bore 50 mm
//!   |------|------[]------|------[]------|------|      shaft: 1.5 m, D 50 mm, 6 elements
//!   0             0.5             1.0           1.5 m
//!   ^ 1 MN/m (x and y)                          ^ 1 MN/m (x and y); no damping
//! ```
//!
//! Material: E = 211 GPa, G = 81.2 GPa, rho = 7810 kg/m³. The shipped case
//! `cases/friswell_5_9_1.toml` is this rotor.
//!
//! Expected whirl frequencies (rad/s), the book's values as its six-element model gives
//! them (also the values of ROSS's test suite for this example, `ross/tests`, which it
//! checks to 1e-3):
//! - 0 rev/min: 86.66, 86.66, 274.31, 274.31, 716.78, 716.78;
//! - 4000 rev/min: 85.39, 87.80, 251.78, 294.71, 600.18, 827.08.
//!
//! Tolerance 1e-3 relative, as the reference gives 4 digits. With every elastic mode in
//! the basis (36 of the 40), the pseudo-modal reduction is exact and the comparison is of
//! the finite-element models only (same Timoshenko element, Cowper's shear factor here).

use crate::common;

use drillstring::model::dofs::Kind;

const CASE: &str = include_str!("../../cases/friswell_5_9_1.toml");

fn case_text(modes: usize) -> String {
    CASE.replace("modes = 8", &format!("modes = {modes}"))
}

fn assert_close(found: &[f64], expected: &[f64], label: &str) {
    assert_eq!(found.len(), expected.len(), "{label}: {found:?}");
    for (f, e) in found.iter().zip(expected) {
        assert!(
            (f - e).abs() <= 1e-3 * e,
            "{label}: {found:?} vs {expected:?}"
        );
    }
}

#[test]
fn natural_frequencies_at_rest_match_the_book() {
    let a = common::analysis("friswell_5_9_1.toml", &case_text(36));
    let basis = &a.basis;
    // Two rigid-body modes, axial and torsional, decoupled from everything: 0 Hz.
    let mut rigid: Vec<Kind> = basis.rigid_modes.iter().map(|r| r.kind.kind).collect();
    rigid.sort();
    assert_eq!(rigid, vec![Kind::Torsional, Kind::Longitudinal]);
    assert!(basis.rigid.iter().all(|&r| !r));
    let flexural: Vec<f64> = common::frequencies_of_kind(basis, Kind::Flexural)
        .iter()
        .take(6)
        .map(|f| f * 2.0 * std::f64::consts::PI)
        .collect();
    assert_close(
        &flexural,
        &[86.66, 86.66, 274.31, 274.31, 716.78, 716.78],
        "0 rev/min",
    );
}

#[test]
fn whirl_frequencies_at_4000_rpm_match_the_book_and_rigid_modes_stay_out() {
    let a = common::analysis("friswell_5_9_1.toml", &case_text(36));
    let c = common::campbell(&a);
    let at = c
        .speeds
        .iter()
        .find(|s| s.speed_rpm == 4000.0)
        .expect("4000 rpm is on the grid");
    let mut flexural: Vec<f64> = at
        .modes
        .iter()
        .filter(|m| m.kind.kind == Kind::Flexural)
        .map(|m| m.frequency_hz * 2.0 * std::f64::consts::PI)
        .collect();
    flexural.sort_by(f64::total_cmp);
    assert_close(
        &flexural[..6],
        &[85.39, 87.80, 251.78, 294.71, 600.18, 827.08],
        "4000 rev/min",
    );
    // The decoupled rigid-body modes are not tracks: no zero-frequency root, no
    // critical speed at 0 rpm, no instability (the rotor is conservative).
    assert!(at.modes.iter().all(|m| m.frequency_hz > 1.0 && !m.rigid));
    assert!(c.critical_speeds.iter().all(|x| x.speed_rpm > 100.0));
    assert!(c.instabilities.is_empty(), "{:?}", c.instabilities);
}

#[test]
fn the_shipped_case_runs_from_the_command_line() {
    let dir = common::temp_dir("friswell_cli");
    let out = common::run_drillstring([
        "campbell",
        "cases/friswell_5_9_1.toml",
        "-o",
        dir.to_str().expect("utf-8 path"),
        "--no-plots",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("rigid-body modes: 2 at 0 Hz (L, T)"),
        "{stdout}"
    );
    let modes = std::fs::read_to_string(dir.join("modes.csv")).expect("modes.csv");
    let mut lines = modes.lines();
    assert_eq!(
        lines.next(),
        Some("mode,frequency_hz,kind,n_f,n_t,n_l,rigid")
    );
    let first: Vec<&str> = lines.next().expect("a mode").split(',').collect();
    assert_eq!((first[1], first[6]), ("0", "1"));
}

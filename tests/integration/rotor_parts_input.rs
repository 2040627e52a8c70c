//! Bad `[[disks]]`, `[[supports]]` and stabilizer stiffness input: one clear message
//! naming the file and the key, never a panic.

use drillstring::case::Case;
use std::path::Path;

const BASE: &str = r#"
name = "parts"
[well]
stations = [[0.0, 0.0, 0.0], [10.0, 0.0, 0.0]]
[[well.sections]]
bottom_md = 10.0
diameter = 1.0
friction = 0.0
[materials.steel]
density = 7860.0
young_modulus = 2.1e11
poisson_ratio = 0.3
[[string]]
type = "collar"
name = "shaft"
length = 2.0
od = 0.1
id = 0.0
"#;

/// The message of the case `text`, which must be rejected.
fn rejected(text: &str) -> String {
    match Case::from_str_in(text, Path::new("parts.toml"), Path::new(".")) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

fn error_of(extra: &str) -> String {
    rejected(&format!("{BASE}{extra}"))
}

#[test]
fn disk_with_both_mass_and_geometry() {
    let e = error_of(
        "[[disks]]\nname = \"rotor\"\nat = 1.0\nmass = 3.0\nouter_diameter = 0.3\nwidth = 0.1\n",
    );
    assert!(e.starts_with("parts.toml: disks[1] 'rotor'"), "{e}");
    assert!(e.contains("not both"), "{e}");
}

#[test]
fn disk_bore_not_smaller_than_diameter() {
    let e = error_of("[[disks]]\nat = \"bit\"\nouter_diameter = 0.3\nbore = 0.3\nwidth = 0.1\n");
    assert!(e.contains("disks[1] 'disk 1'.bore"), "{e}");
}

#[test]
fn disk_at_an_unknown_place() {
    let e = error_of("[[disks]]\nat = \"middle\"\nmass = 1.0\n");
    assert!(e.contains("disks[1] 'disk 1'.at"), "{e}");
}

#[test]
fn support_with_nothing_in_it() {
    let e = error_of("[[supports]]\nname = \"b1\"\nat = \"top\"\n");
    assert!(
        e.contains("supports[1] 'b1'") && e.contains("no stiffness"),
        "{e}"
    );
}

#[test]
fn negative_direct_support_stiffness() {
    let e = error_of("[[supports]]\nat = \"top\"\nkxx = -1.0\n");
    assert!(e.contains("supports[1] 'support 1'.kxx"), "{e}");
}

#[test]
fn unknown_support_key() {
    let e = error_of("[[supports]]\nat = \"top\"\nkx = 1.0\n");
    assert!(e.contains("kx"), "{e}");
}

#[test]
fn stiffness_on_a_collar() {
    let e = rejected(&BASE.replace("id = 0.0\n", "id = 0.0\nstiffness = 1e6\n"));
    assert!(e.contains("string[1] 'shaft'.stiffness"), "{e}");
}

#[test]
fn disk_inertias_from_geometry() {
    // m = rho pi w (D² - d²) / 4, Ip = m (D² + d²) / 8, Id = Ip / 2 + m w² / 12.
    let (m, ip, id) = drillstring::case::disk_inertias(7810.0, 0.35, 0.05, 0.07);
    let m_exact = 7810.0 * std::f64::consts::PI * 0.07 * (0.35f64.powi(2) - 0.05f64.powi(2)) / 4.0;
    assert!((m - m_exact).abs() < 1e-12 * m_exact);
    assert!((m - 51.52).abs() < 0.01, "{m}");
    assert!((ip - m * (0.35f64.powi(2) + 0.05f64.powi(2)) / 8.0).abs() < 1e-12);
    assert!((id - (ip / 2.0 + m * 0.07 * 0.07 / 12.0)).abs() < 1e-12);
}

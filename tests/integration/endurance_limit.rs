//! # The stress limit of the safe speeds from each material's endurance limit
//!
//! **Reference.** The Jeffcott rotor of `tests/integration/jeffcott_unbalance_response.rs` (Friswell
//! et al., *Dynamics of Rotating Machines*, CUP 2010, §3.2, §3.7): a disk of mass `M` at
//! the middle of a massless pinned–pinned shaft, unbalance `m e`, viscous damping `c`:
//! the disk's orbit is a circle of radius `|Z|`, `Z = m e Ω² / (k − M Ω² + i c Ω)`. The
//! shaft carries the force `k Z` at mid-span between two pins, so (statics of a simply
//! supported beam under a central load) the bending moment at mid-span is
//! `M_mid = k |Z| L / 4` and the stress there `σ_mid = M_mid (D/2) / I`; the moment falls
//! linearly to 0 at the pins, so `σ_mid` is the largest along the shaft.
//!
//! **Goal.** Issue 15's `[response] stress_limit` default, "the material's
//! endurance_limit, else 1e8": the shaft is two components of two materials, identical
//! but for `endurance_limit` (upper half `a` = 2e7 Pa, lower half `b` = 4e7 Pa). Each
//! node is judged against its own material's limit (the smaller of the two at the node
//! where they meet, the disk's); a speed is safe when the largest ratio stress / limit
//! stays below 1. Expected: limits 2e7 on the upper nodes and at mid-span, 4e7 below it;
//! the safe speeds are exactly those with `σ_mid(Ω) < 2e7` (the lower half's stress is at
//! most σ_mid against a limit twice as large). An explicit `stress_limit = 5e7` wins over
//! both materials (safe ⟺ `σ_mid < 5e7`); with neither, 1e8 everywhere. Bad values are
//! rejected naming `materials.<name>.endurance_limit`; `"3 ksi"` is converted.
//!
//! **Parameters.** L = 1 m, D = 0.05 m solid, E = 2.1e11 Pa, ν = 0.3, κ = 0.9, shaft
//! density 1e-3 kg/m³, M = 20 kg, m e = 1e-3 kg·m, ζ = 0.02 (`c_M = 2 ζ ω_n`);
//! `k = 1/(L³/(48EI) + L/(4κGA))` = 3.07584e6 N/m, `ω_n` = 3744.9 rpm; σ_mid runs from
//! 2.4e5 Pa at 1000 rpm to 7.8e7 Pa at the critical speed. Speeds 0–7500 rpm by 250.
//!
//! **Tolerances and why.** The model's stress at mid-span matches σ_mid to 1e-5 (the
//! Jeffcott test's bound: exact statics of the two-node element, the shaft's mass 1e-7 of
//! the disk's amplified at most 25 times); the test asserts it, and that no speed has σ_mid
//! within 1e-3 of a limit, so the safe flags compare exactly.

use crate::common::jeffcott::{inertia, natural, stiffness, D, E, KAPPA, L, MASS, ME, NU, ZETA};
use drillstring::case::{Case, ResponseModel};
use drillstring::response::{self, Response};
use drillstring::Analysis;
use faer::c64;
use std::f64::consts::PI;
use std::path::Path;

const LIMIT_A: f64 = 2e7;
const LIMIT_B: f64 = 4e7;

/// σ_mid at `rpm` (closed form).
fn mid_stress(rpm: f64) -> f64 {
    let (k, c) = (stiffness(), 2.0 * ZETA * natural() * MASS);
    let w = rpm * PI / 30.0;
    let z = c64::new(ME * w * w, 0.0) / c64::new(k - MASS * w * w, c * w);
    k * z.norm() * L / 4.0 * (D / 2.0) / inertia()
}

/// The case: `a` and `b` are extra lines of the two materials, `response` of `[response]`.
fn case_text(a: &str, b: &str, response: &str) -> String {
    let c_m = 2.0 * ZETA * natural();
    let speeds: Vec<String> = (0..=30)
        .map(|k| format!("{:?}", 250.0 * k as f64))
        .collect();
    format!(
        r#"
name = "endurance"
[well]
stations = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]
[[well.sections]]
bottom_md = 1.0
diameter = 1.0
friction = 0.0
[materials.a]
density = 1e-3
young_modulus = {E:e}
poisson_ratio = {NU}
shear_factor = {KAPPA}
{a}
[materials.b]
density = 1e-3
young_modulus = {E:e}
poisson_ratio = {NU}
shear_factor = {KAPPA}
{b}
[contact]
enabled = false
[damping]
mass = {c_m:e}
[loads]
gravity = 0.0
[[string]]
type = "pipe"
length = 0.5
od = {D}
id = 0.0
elements = 5
material = "b"
[[string]]
type = "pipe"
length = 0.5
od = {D}
id = 0.0
elements = 5
material = "a"
[[constraints]]
at = "top"
dofs = ["u", "v", "w", "rz"]
[[constraints]]
at = "bit"
dofs = ["u", "v"]
[[disks]]
at = 0.5
mass = {MASS}
[[excitations]]
kind = "unbalance"
at = 0.5
mass_eccentricity = {ME:e}
{response}
[campbell]
speeds_rpm = [{}]
modes = 4
"#,
        speeds.join(", ")
    )
}

fn parse(text: &str) -> Result<Case, String> {
    Case::from_str_in(text, Path::new("endurance.toml"), Path::new(".")).map_err(|e| e.to_string())
}

fn respond(text: &str) -> (Analysis, Response) {
    let a = Analysis::new(parse(text).expect("valid")).expect("analysis");
    let r = response::respond(
        &a.model,
        &a.system,
        &a.basis,
        &a.reduced,
        None,
        ResponseModel::Full,
        2,
    )
    .expect("response");
    (a, r)
}

/// Checks the model's mid-span stress against σ_mid and the safe flags against
/// `σ_mid < limit`.
fn check_safe_speeds(a: &Analysis, r: &Response, limit: f64) {
    let mid = a.model.mesh.node_nearest(0.5);
    assert!((a.model.mesh.nodes[mid].md - 0.5).abs() < 1e-12);
    let mut safe_count = 0;
    for (s, &rpm) in r.speeds_rpm.iter().enumerate() {
        let expected = mid_stress(rpm);
        let model = r.harmonics[s][0].amplitudes.bending_stress[mid];
        if rpm > 0.0 {
            assert!(
                (model / expected - 1.0).abs() < 1e-5,
                "{rpm} rpm: {model} vs {expected}"
            );
        }
        assert!(
            (expected / limit - 1.0).abs() > 1e-3,
            "{rpm} rpm is at the limit"
        );
        assert_eq!(
            r.safe[s],
            expected < limit,
            "{rpm} rpm: σ_mid {expected:.4e}"
        );
        safe_count += r.safe[s] as usize;
    }
    println!(
        "limit {limit:.1e} Pa: {safe_count} of {} speeds safe",
        r.speeds_rpm.len()
    );
    assert!(safe_count > 0 && safe_count < r.speeds_rpm.len());
}

#[test]
fn each_node_is_judged_against_its_own_material_endurance_limit() {
    let (a, r) = respond(&case_text(
        &format!("endurance_limit = {LIMIT_A:e}"),
        &format!("endurance_limit = {LIMIT_B:e}"),
        "",
    ));
    for (n, node) in a.model.mesh.nodes.iter().enumerate() {
        let expected = if node.md <= 0.5 + 1e-9 {
            LIMIT_A
        } else {
            LIMIT_B
        };
        assert_eq!(r.node_limits[n], expected, "node {n} at MD {}", node.md);
    }
    assert_eq!(r.stress_limit, LIMIT_A);
    check_safe_speeds(&a, &r, LIMIT_A);
}

#[test]
fn an_explicit_stress_limit_wins_over_the_materials() {
    let (a, r) = respond(&case_text(
        &format!("endurance_limit = {LIMIT_A:e}"),
        &format!("endurance_limit = {LIMIT_B:e}"),
        "[response]\nstress_limit = 5.0e7",
    ));
    assert!(r.node_limits.iter().all(|&l| l == 5.0e7));
    check_safe_speeds(&a, &r, 5.0e7);
}

#[test]
fn without_either_the_limit_is_1e8_and_a_material_without_one_takes_it() {
    let (_, r) = respond(&case_text("", "", ""));
    assert!(r.node_limits.iter().all(|&l| l == 1.0e8));
    // Only the lower material has a limit: the upper nodes fall back to 1e8, the mid-span
    // node takes the smaller of its two elements'.
    let (a, r) = respond(&case_text(
        "",
        &format!("endurance_limit = {LIMIT_B:e}"),
        "",
    ));
    for (n, node) in a.model.mesh.nodes.iter().enumerate() {
        let expected = if node.md < 0.5 - 1e-9 { 1.0e8 } else { LIMIT_B };
        assert_eq!(r.node_limits[n], expected, "node {n} at MD {}", node.md);
    }
}

#[test]
fn bad_endurance_limits_are_one_line_naming_the_key() {
    for bad in ["-1.0", "0.0", "nan", "inf", "\"20 m\""] {
        let err = parse(&case_text(&format!("endurance_limit = {bad}"), "", "")).expect_err(bad);
        assert!(err.starts_with("endurance.toml: "), "{err}");
        assert!(err.contains("materials.a.endurance_limit"), "{bad}: {err}");
        assert!(!err.contains('\n'), "{err}");
    }
    // A stress with its unit: 3 ksi = 3 × 6894757.29 Pa.
    let case = parse(&case_text("endurance_limit = \"3 ksi\"", "", "")).expect("valid");
    let a = case.components[1].material.endurance_limit.expect("given");
    assert!(
        (a / (3.0 * 6_894_757.293_168_361) - 1.0).abs() < 1e-12,
        "{a}"
    );
}

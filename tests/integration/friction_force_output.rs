//! # `friction_force` of `static_nodes.csv` carries the axial friction of tripping
//!
//! **Reference.** Coulomb friction at each contact, `|F_friction| = mu N` opposing the
//! contact point's velocity, split between the axial and circumferential directions by the
//! operation (docs/torque-drag.md, "Friction model"; Johancsik, Friesen and Dawson, SPE
//! 11380, 1984, Eq. 1–2), and the axial equilibrium of a string in a straight hole of
//! inclination I: with only axial friction (pick-up, slack-off, sliding) every contact's
//! friction lies along the string, so the hook load is `H = W cos I ± Σ mu N` and the
//! hook-load drag `|H − W cos I|` is the sum of the friction forces. With the split of
//! rotating while tripping, the axial part of each is `a mu N` (`a = v / sqrt(v² + (Ω r)²)`).
//!
//! **Problem.** Straight 45° hole, 0.2159 m, mu 0.3; mud 1200 kg/m³; a 0.3 m bit of the
//! hole's diameter (free off bottom, docs/torque-drag.md) on 600 m of 5 in pipe
//! (0.127 × 0.1086 m, 300 elements), steel 7860 kg/m³; the default constraints (top
//! clamped).
//!
//! **Expected.** In every operation each node's `friction_force` = `mu N` (1e-12 relative:
//! one product); pick-up and slack-off: the column of `static_nodes.csv` sums to the
//! stiff hook-load drag `|H − W cos I|` (1e-6: the Newton residual is below 1e-7 of the
//! loads); rotating while tripping (60 rpm, 0.3 m/s out of the hole): the friction force
//! is still `mu N`, and `H − W cos I` = `Σ a mu N`, to 1e-6. Before this change the column
//! held only the circumferential part, `c mu N`: 0 for tripping (the issue: a sum of 0
//! with `Σ N` = 96 kN).

use crate::common;

use drillstring::report;
use drillstring::{statics, Model};
use std::f64::consts::PI;

const MU: f64 = 0.3;
const LENGTH: f64 = 600.0;

fn case_text(operation: &str) -> String {
    format!(
        r#"
name = "friction_force_output"

[well]
stations = [[0.0, 45.0, 0.0], [{LENGTH:.1}, 45.0, 0.0]]

[[well.sections]]
name = "open hole"
bottom_md = {LENGTH:.1}
diameter = 0.2159
friction = {MU}

[materials.steel]
density = 7860.0
young_modulus = 2.1e11
poisson_ratio = 0.3

[fluid]
density = 1200.0

[[string]]
type = "bit"
length = 0.3
od = 0.2159
id = 0.05
elements = 1

[[string]]
type = "pipe"
length = {pipe:.1}
od = 0.127
id = 0.1086
elements = 300

[static]
operation = "{operation}"
rpm = 60.0
trip_speed = -0.3
"#,
        pipe = LENGTH - 0.3
    )
}

/// The buoyed weight of the string (N): `g (rho_s − rho_f) pi (Re² − Ri²) L` per part.
fn string_weight() -> f64 {
    let w =
        |od: f64, id: f64, l: f64| 9.81 * (7860.0 - 1200.0) * PI * 0.25 * (od * od - id * id) * l;
    w(0.127, 0.1086, LENGTH - 0.3) + w(0.2159, 0.05, 0.3)
}

/// The `friction_force` column of `static_nodes.csv`.
fn friction_column(text: &str) -> Vec<f64> {
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let column = reader
        .headers()
        .expect("header")
        .iter()
        .position(|h| h == "friction_force")
        .expect("friction_force column");
    reader
        .records()
        .map(|r| r.expect("row")[column].parse::<f64>().expect("number"))
        .collect()
}

#[test]
fn friction_force_is_mu_n_and_sums_to_the_drag() {
    let axial_weight = string_weight() * 45f64.to_radians().cos();
    for operation in ["tripping_out", "tripping_in", "rotating_while_tripping"] {
        let model = Model::new(common::case_from_toml(
            "friction_force_output.toml",
            &case_text(operation),
        ))
        .expect("mesh");
        let st = statics::solve(&model.case, &model.mesh, &model.dofs).expect("converges");
        let normal: f64 = st.contacts.iter().map(|c| c.normal_force).sum();
        for (k, c) in st.contacts.iter().enumerate() {
            let expected = MU * c.normal_force;
            assert!(
                (c.friction_force - expected).abs() <= 1e-12 * expected.max(1e-300),
                "{operation} node {k}: friction {} against mu N {expected}",
                c.friction_force
            );
        }
        let column = friction_column(&report::csv::static_nodes(&model, &st));
        assert_eq!(column.len(), model.mesh.nodes.len());
        let sum: f64 = column.iter().sum();
        let axial: f64 = st.contacts.iter().map(|c| c.axial_friction).sum();
        let drag = st.hook_load - axial_weight;
        println!(
            "{operation}: sum N {normal:.1} N, sum friction_force {sum:.1} N, sum axial \
             friction {axial:.1} N, H - W cos I = {drag:.1} N"
        );
        assert!((sum - MU * normal).abs() < 1e-9 * sum, "{operation}: {sum}");
        if operation == "rotating_while_tripping" {
            assert!(axial.abs() < sum, "the axial part is a share");
            assert!(
                (drag - axial).abs() < 1e-6 * st.hook_load,
                "{operation}: H - W cos I {drag} against sum a mu N {axial}"
            );
        } else {
            assert!(
                (drag.abs() - sum).abs() < 1e-6 * st.hook_load,
                "{operation}: drag {drag} against sum friction_force {sum}"
            );
        }
    }
}

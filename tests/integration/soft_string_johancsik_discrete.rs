//! # The soft string against an independent implementation of Johancsik's discrete model
//!
//! **Source.** C. A. Johancsik, D. B. Friesen and R. Dawson, "Torque and drag in
//! directional wells — prediction and measurement", J. Pet. Tech. 36(6), 1984
//! (SPE 11380), Eq. 1–3: the string cut into short segments, each carried from its
//! bottom tension `F` to its top by
//! `N = sqrt((F Δα sin θ̄)² + (F Δθ - W sin θ̄)²)`, `ΔF = W cos θ̄ ± mu N`,
//! `ΔM = mu N r`, with `W = w Δs`, θ̄ the segment's mean inclination, Δθ and Δα its
//! changes of inclination and azimuth (downhole; the paper writes `F Δθ + W sin θ̄`
//! with Δθ counted uphole). Written here from those equations alone: the survey is read
//! from the CSV (the well is planar, azimuth 0, so on each minimum-curvature arc the
//! inclination is linear in MD and is interpolated linearly), the buoyed weight and the
//! section friction are computed in the test; nothing of the crate but the case reader.
//!
//! **Problem.** The paper S well's trajectory (cases/paper_s_well_survey.csv: vertical to
//! 300 m, build 3°/30 m to 30° at 600 m, hold to 1100 m, drop 2°/30 m to vertical at
//! 1550 m, vertical to 2000 m) and sections (friction 0.2 to 1200 m, 0.3 below), with a
//! uniform 5 in pipe (OD 0.127, ID 0.1086 m, steel 7860 kg/m³, mud 1200 kg/m³,
//! w = 222.447 N/m, r = 0.0635 m) of 2000 m in 1000 elements; WOB 49 050 N and
//! TOB 4 905 N.m on bottom.
//!
//! **Expected.** Hook load of tripping out, tripping in, rotating on bottom and sliding,
//! and the surface torque on bottom, from the discrete model with Δs = 0.5 m and
//! 0.25 m. Johancsik's scheme takes the friction with the tension at the segment's
//! bottom (explicit Euler in F): its error is first order in Δs, so halving Δs halves
//! the distance to the exact solution.
//!
//! **Tolerance.** Our soft string (RK4, exact to ~1e-12 on these arcs, see
//! soft_string_build_capstan.rs) must lie within 2e-4 relative of the discrete model at
//! Δs = 0.25 m, and the discrete model's distance to it must shrink by a factor between
//! 1.8 and 2.2 from Δs = 0.5 m to 0.25 m (first-order convergence to our solution, not
//! a coincidence at one step); by 3.6 to 4.4 for the rotating hook load, where no axial
//! friction enters the tension and the scheme is the midpoint rule of `w cos θ`
//! (second order).
//!
//! **Measured** (`cargo test --release --test integration soft_string_johancsik_discrete:: -- --nocapture`):
//! ours / discrete at Δs = 0.25 m (relative distance, ratio of the distances at 0.5 and
//! 0.25 m): tripping out 499 768.3 / 499 757.7 N (2.1e-5, 2.000); tripping in
//! 359 778.3 / 359 782.2 N (1.1e-5, 2.001); rotating on bottom 373 423.238 /
//! 373 423.238 N (2.3e-9, 4.000) and 8 537.58 / 8 537.16 N.m (5.0e-5, 2.000); sliding
//! 321 584.4 / 321 588.7 N (1.4e-5, 2.000).

use crate::common;

use drillstring::torque_drag::soft_string;
use drillstring::Model;

const WOB: f64 = 49050.0;
const TOB: f64 = 4905.0;

fn case_text(operation: &str) -> String {
    let survey = concat!(env!("CARGO_MANIFEST_DIR"), "/cases/paper_s_well_survey.csv");
    format!(
        r#"
name = "soft_string_johancsik_discrete"

[well]
survey = "{survey}"

[[well.sections]]
name = "casing 1"
bottom_md = 300.0
diameter = 0.4510
friction = 0.2

[[well.sections]]
name = "casing 2"
bottom_md = 1200.0
diameter = 0.2224
friction = 0.2

[[well.sections]]
name = "open hole"
bottom_md = 2000.0
diameter = 0.2159
friction = 0.3

[materials.steel]
density = 7860.0
young_modulus = 2.1e11
poisson_ratio = 0.3

[fluid]
density = 1200.0

[loads]
wob = {WOB:.1}
tob = {TOB:.1}

[[string]]
type = "pipe"
name = "5 in pipe"
length = 2000.0
od = 0.127
id = 0.1086
elements = 1000

[static]
operation = "{operation}"
"#
    )
}

/// Survey (md, inclination rad) read from the CSV.
fn survey() -> Vec<(f64, f64)> {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/cases/paper_s_well_survey.csv"
    ))
    .expect("survey");
    text.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.trim().parse().unwrap()).collect();
            assert_eq!(v[2], 0.0, "a planar well");
            (v[0], v[1].to_radians())
        })
        .collect()
}

fn inclination(s: &[(f64, f64)], md: f64) -> f64 {
    let k = s
        .iter()
        .position(|p| p.0 >= md)
        .unwrap_or(s.len() - 1)
        .max(1);
    let (a, b) = (s[k - 1], s[k]);
    a.1 + (b.1 - a.1) * (md - a.0) / (b.0 - a.0)
}

/// Johancsik's discrete model bottom up: (hook load, surface torque) for axial share
/// `a` (+1 pick-up, -1 slack-off, 0 rotating) and rotation on/off.
fn johancsik(ds: f64, a: f64, rotating: bool, wob: f64, tob: f64) -> (f64, f64) {
    let s = survey();
    let pi = std::f64::consts::PI;
    let w = 9.81 * (7860.0 - 1200.0) * pi * (0.0635f64.powi(2) - 0.0543f64.powi(2));
    let r = 0.0635;
    let n = (2000.0 / ds).round() as usize;
    let (mut f, mut m) = (-wob, tob);
    for k in (0..n).rev() {
        let (top, bottom) = (k as f64 * ds, (k + 1) as f64 * ds);
        let (t1, t2) = (inclination(&s, top), inclination(&s, bottom));
        let mean = 0.5 * (t1 + t2);
        let mu = if 0.5 * (top + bottom) <= 1200.0 {
            0.2
        } else {
            0.3
        };
        let weight = w * ds;
        // Azimuth constant: the Δα term is zero.
        let normal = (f * (t2 - t1) - weight * mean.sin()).abs();
        f += weight * mean.cos() + a * mu * normal;
        if rotating {
            m += mu * normal * r;
        }
    }
    (f, m)
}

fn soft(operation: &str) -> (f64, f64) {
    let m = Model::new(common::case_from_toml(
        "soft_string_johancsik_discrete.toml",
        &case_text(operation),
    ))
    .expect("mesh");
    let s = soft_string::solve(&m.case, &m.well, &m.mesh);
    (s.hook_load, s.surface_torque)
}

#[test]
fn johancsik_discrete_model_converges_to_the_soft_string() {
    let cases = [
        ("tripping_out", 1.0, false, 0.0, 0.0),
        ("tripping_in", -1.0, false, 0.0, 0.0),
        ("rotating_on_bottom", 0.0, true, WOB, TOB),
        ("sliding", -1.0, false, WOB, 0.0),
    ];
    for (name, a, rotating, wob, tob) in cases {
        let ours = soft(name);
        let coarse = johancsik(0.5, a, rotating, wob, tob);
        let fine = johancsik(0.25, a, rotating, wob, tob);
        let mut quantities = vec![("hook load", ours.0, coarse.0, fine.0)];
        if rotating {
            quantities.push(("surface torque", ours.1, coarse.1, fine.1));
        } else {
            assert_eq!(ours.1, 0.0, "{name}: no torque without rotation");
        }
        for (what, x, c, f) in quantities {
            let (ec, ef) = ((c - x).abs() / x.abs(), (f - x).abs() / x.abs());
            println!(
                "{name} {what}: ours {x:.3}, Johancsik ds 0.5 m {c:.3} ({ec:.2e}), ds 0.25 m {f:.3} \
                 ({ef:.2e}), ratio {:.3}",
                ec / ef
            );
            assert!(ef < 2e-4, "{name} {what}: {ef:e}");
            // First order where the axial friction enters the tension; second order (the
            // midpoint rule of `W cos θ̄`) where it does not (the rotating hook load).
            let order = if what == "hook load" && a == 0.0 {
                4.0
            } else {
                2.0
            };
            assert!(
                (0.9 * order..1.1 * order).contains(&(ec / ef)),
                "{name} {what}: ratio {} (expected {order})",
                ec / ef
            );
        }
    }
}

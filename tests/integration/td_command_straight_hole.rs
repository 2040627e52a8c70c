//! # `drillstring td` on a straight inclined hole: broomstick, fit, td.csv, summary.json
//!
//! **Source.** The straight-hole soft-string closed form (Johancsik et al., SPE 11380,
//! 1984; see td_straight_inclined_hole.rs): a string of length D in a hole of
//! inclination θ has at the hook `H = w D (cos θ + s mu sin θ)`, s = +1 pick-up, −1
//! slack-off, 0 rotating off bottom. Shortening the string from the top as the bit rises
//! (the broomstick plot) gives the same formula at every bit depth D.
//!
//! **Problem.** Survey `[[0, 60, 0], [1000, 60, 0]]`, open hole 0.2159 m; 1000 m of 5 in
//! pipe (OD 0.127, ID 0.1086 m) in 500 elements, steel 7860 kg/m³ with
//! `yield_strength = 517 MPa` (grade E-75), mud 1200 kg/m³ (w = 222.447 N/m); top
//! clamped, bit free. `[td] bit_depths = {from = 200, to = 1000, step = 200}`,
//! `friction_factors = [0.1, 0.3]`, and rig readings generated here from the closed form
//! of pick-up with mu = 0.23 at D = 300, 500, 700, 900 m.
//!
//! **Expected.**
//! - broomstick.csv: every soft-string point equals `w D (cos θ + s mu sin θ)` (1e-9);
//!   every stiff point within `mu w sin θ × 20 m` of it: the stiff string loses the
//!   friction of the span hanging from the clamp at the top (10 m at 338 kN in
//!   td_straight_inclined_hole.rs, shorter for the shorter strings) and of a few metres
//!   held by bending at the bit.
//! - The fitted friction factor is 0.23 (1e-6: the readings are exact and the model is
//!   the same formula; the golden section ends on a bracket below 1e-9). On the stiff
//!   string's curves (interpolated between mu 0.1 and 0.3, linear in mu here, and between
//!   depths) within 0.005 of 0.23: its contacts carry 1 to 2 % less than `W_lat` on
//!   these shorter strings (the clamp's span), so its drag at a given mu is that much
//!   lower and the fitted mu that much higher. Measured: 0.23354 (+1.5 %).
//! - td.csv: 5 operations × 500 elements; the soft-string axial force of the top element
//!   in pick-up is its mean tension `w (D - l/2) (cos θ + mu sin θ)`, l = 2 m, mu = 0.3
//!   of the case (1e-9); the tension yield under no torque is `Ym A` (1e-12).
//! - summary.json holds `td_operations.tripping_out.soft_hook_load` = `w L (cos θ + mu sin θ)`
//!   and `broomstick.fitted_friction_factor`.

use crate::common;

const W_OD: f64 = 0.127;
const W_ID: f64 = 0.1086;
const YIELD: f64 = 517.0e6;

fn w() -> f64 {
    let pi = std::f64::consts::PI;
    9.81 * (7860.0 - 1200.0) * pi * ((W_OD / 2.0f64).powi(2) - (W_ID / 2.0f64).powi(2))
}

fn closed_form(d: f64, s: f64, mu: f64) -> f64 {
    let th = 60f64.to_radians();
    w() * d * (th.cos() + s * mu * th.sin())
}

const CASE: &str = r#"
name = "td_command_straight_hole"

[well]
stations = [[0.0, 60.0, 0.0], [1000.0, 60.0, 0.0]]

[[well.sections]]
name = "open hole"
bottom_md = 1000.0
diameter = 0.2159
friction = 0.3

[materials.steel]
density = 7860.0
young_modulus = 2.1e11
poisson_ratio = 0.3
yield_strength = 517.0e6

[fluid]
density = 1200.0

[loads]
wob = 20000.0
tob = 2000.0

[[string]]
type = "pipe"
name = "5 in pipe"
length = 1000.0
od = 0.127
id = 0.1086
elements = 500

[[constraints]]
at = "top"
dofs = ["u", "v", "w", "rx", "ry", "rz"]

[td]
bit_depths = { from = 200.0, to = 1000.0, step = 200.0 }
friction_factors = [0.1, 0.3]
hook_load_readings = "readings.csv"
"#;

#[test]
fn td_command_writes_the_broomstick_the_fit_and_the_table() {
    let dir = common::temp_dir("td_command");
    let mut readings = String::from("md,hook_load\n");
    for d in [300.0, 500.0, 700.0, 900.0] {
        readings.push_str(&format!("{d},{}\n", closed_form(d, 1.0, 0.23)));
    }
    std::fs::write(dir.join("readings.csv"), readings).unwrap();
    let case = dir.join("case.toml");
    std::fs::write(&case, CASE).unwrap();
    let out = dir.join("out");
    let run = common::run_drillstring([
        "td".as_ref(),
        case.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
    ]);
    let stdout = String::from_utf8_lossy(&run.stdout);
    println!("{stdout}{}", String::from_utf8_lossy(&run.stderr));
    assert!(run.status.success());
    assert!(stdout.contains("friction factor fitted to 4 tripping_out readings: 0.230"));

    // broomstick.csv
    let text = std::fs::read_to_string(out.join("broomstick.csv")).unwrap();
    let mut rows = 0;
    let mut worst = 0.0f64;
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let s = match f[0] {
            "tripping_out" => 1.0,
            "tripping_in" => -1.0,
            "rotating_off_bottom" => 0.0,
            other => panic!("operation {other}"),
        };
        let mu: f64 = f[1].parse().unwrap();
        let d: f64 = f[2].parse().unwrap();
        let soft: f64 = f[3].parse().unwrap();
        let stiff: f64 = f[4].parse().unwrap();
        let expected = closed_form(d, s, mu);
        assert!(
            (soft - expected).abs() < 1e-9 * expected,
            "{line}: {expected}"
        );
        let allowance = mu * w() * 60f64.to_radians().sin() * 20.0;
        worst = worst.max((stiff - expected).abs() / allowance.max(1e-9));
        if s != 0.0 {
            assert!((stiff - expected).abs() < allowance, "{line}: {expected}");
        } else {
            // Rotating: no axial friction, the hook load is the weight's axial part.
            assert!(
                (stiff - expected).abs() < 1e-6 * expected,
                "{line}: {expected}"
            );
        }
        rows += 1;
    }
    println!("stiff points: largest |stiff - closed form| = {worst:.3} of the allowance");
    assert_eq!(rows, 5 * 2 * 3);

    // summary.json
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let fitted = summary["broomstick"]["fitted_friction_factor"]
        .as_f64()
        .unwrap();
    println!("fitted friction factor {fitted}");
    assert!((fitted - 0.23).abs() < 1e-6);
    let stiff_fit = summary["broomstick"]["fitted_friction_factor_stiff"]
        .as_f64()
        .unwrap();
    println!("fitted on the stiff string {stiff_fit}");
    assert!((stiff_fit - 0.23).abs() < 0.005);
    let soft = summary["td_operations"]["tripping_out"]["soft_hook_load"]
        .as_f64()
        .unwrap();
    assert!((soft - closed_form(1000.0, 1.0, 0.3)).abs() < 1e-9 * soft);

    // td.csv
    let text = std::fs::read_to_string(out.join("td.csv")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 1 + 5 * 500);
    let top = lines
        .iter()
        .find(|l| l.starts_with("tripping_out,0,"))
        .unwrap();
    let f: Vec<f64> = top.split(',').skip(1).map(|x| x.parse().unwrap()).collect();
    // element, md_top, md_bottom, F stiff, T stiff, F soft, T soft, tension yield, torsional yield
    assert!((f[5] - closed_form(999.0, 1.0, 0.3)).abs() < 1e-9 * f[5]);
    let area = std::f64::consts::PI / 4.0 * (W_OD * W_OD - W_ID * W_ID);
    assert!((f[7] - YIELD * area).abs() < 1e-12 * YIELD * area);
    for svg in ["broomstick.svg", "torque_drag.svg"] {
        let s = std::fs::read_to_string(out.join(svg)).unwrap();
        assert!(s.contains("<svg") && s.len() > 10_000, "{svg}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

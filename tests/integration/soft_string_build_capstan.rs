//! # Tension and torque through a constant-curvature build under high tension
//!
//! **Source.** The soft-string equations of Johancsik, Friesen and Dawson (SPE 11380,
//! 1984) in their differential form (Aadnøy, Fazaelizadeh and Hareland, "A 3D analytical
//! model for wellbore friction", J. Can. Pet. Tech. 49(10), 2010, Eq. 3–5): in a vertical
//! plane, with θ the inclination, s the MD (downhole) and a straight build `dθ/ds = 1/R`,
//! `dT/ds = -w cos θ - a mu |T dθ/ds - w sin θ|` (a = +1 pick-up, -1 slack-off), and for
//! a rotating string `dM/ds = -mu r |T/R - w sin θ|`. Under high tension
//! (`T/R > w sin θ` everywhere) the absolute value is its argument and the equation is
//! linear in θ: `dT/dθ + a mu T = w R (a mu sin θ - cos θ)`, integrated exactly:
//! `T(θ) = A cos θ + B sin θ + C e^{-a mu θ}` with `A = -2 a mu w R / (1 + mu²)`,
//! `B = w R (mu² - 1) / (1 + mu²)`, C from the tension at the bottom of the build
//! (the capstan equation with the weight). Rotating (no axial friction):
//! `T = T_b + w R (sin θ2 - sin θ)` and
//! `M_top = M_b + mu r [(T_b + w R sin θ2) θ2 - 2 w R (1 - cos θ2)]`.
//! The tangent section below is the straight-hole case: `T_b = w L_t (cos θ2 + a mu sin θ2)`,
//! `M_b = mu r w L_t sin θ2` (no TOB off bottom).
//!
//! **Problem.** Survey `[[0, 0, 0], [300, 30, 0], [2300, 30, 0]]`: a build of 3°/30 m
//! (R = 572.958 m) from the surface to 30°, then a 2000 m tangent; hole 0.2159 m,
//! mu = 0.25; pipe OD 0.127 m, ID 0.1086 m, 2300 m in 1150 elements, steel 7860 kg/m³,
//! E 2.1e11, nu 0.3; mud 1200 kg/m³ (w = 222.447 N/m); top clamped, bit free; r = 0.0635 m.
//! `T/R` ≥ 300 kN / 573 m = 520 N/m against `w sin θ` ≤ 111 N/m: high tension throughout.
//!
//! **Expected numbers** (the closed form, evaluated in the test): pick-up hook load
//! 565 884.19 N, slack-off 352 966.60 N, rotating off bottom 449 015.54 N with a surface
//! torque of 6 721.475 N.m.
//!
//! **Tolerances.**
//! - Soft string against the closed form: 1e-6 relative (the issue's). The soft string
//!   integrates the same equations by RK4 with 1 m steps, whose error is
//!   `~ (h/R)⁴ / 180` ~ 1e-13 on the arc; what remains is rounding.
//! - Stiff string against the closed form: hook loads 2 %, torque 4 % once divided by
//!   `sqrt(1 + mu²)`. The stiff string differs by (i) bending: at each end of the arc the
//!   pipe, which cannot follow the kink of curvature, leaves the wall over a few metres
//!   and bears on it harder nearby; (ii) the clamp at the top holds the string on the
//!   hole axis where the build starts, and under tension T the string reaches the high
//!   side only after `x = sqrt(2 R j0)` = 7.1 m (j0 = 0.0445 m): the clamp carries the
//!   lateral load `T x / R` of that span, ~7 kN at pick-up, whose friction (`mu` × 7 kN
//!   = 1.7 kN) the soft string counts; (iii) for the rotating string the contact point
//!   climbs the wall by atan(mu), so the normal force is the lateral load over
//!   `sqrt(1 + mu²)` = 1.0308 (MODEL.md §5), which the comparison divides out.
//!   Measured (`cargo test --release --test integration soft_string_build_capstan:: -- --nocapture`):
//!   soft string 3e-14, 4e-14, 3e-14 and 8e-15 (torque); stiff string pick-up −0.75 %,
//!   slack-off +0.59 %, rotating hook load −0.09 %, torque −2.8 % after the
//!   `sqrt(1 + mu²)` factor (the friction lost to the clamp and the arc ends: 190 N.m is
//!   `mu r` × 12 kN of normal force).
//!   The tolerances (2 % and 4 %) leave a margin of about 2.5 and 1.4 over these.

use crate::common;

use drillstring::torque_drag::soft_string;
use drillstring::{statics, Model};

const MU: f64 = 0.25;
const BUILD: f64 = 300.0;
const TANGENT: f64 = 2000.0;
const THETA2_DEG: f64 = 30.0;

fn case_text(operation: &str) -> String {
    let total = BUILD + TANGENT;
    format!(
        r#"
name = "soft_string_build_capstan"

[well]
stations = [[0.0, 0.0, 0.0], [{BUILD:.1}, {THETA2_DEG:.1}, 0.0], [{total:.1}, {THETA2_DEG:.1}, 0.0]]

[[well.sections]]
name = "open hole"
bottom_md = {total:.1}
diameter = 0.2159
friction = {MU}

[materials.steel]
density = 7860.0
young_modulus = 2.1e11
poisson_ratio = 0.3

[fluid]
density = 1200.0

[[string]]
type = "pipe"
name = "5 in pipe"
length = {total:.1}
od = 0.127
id = 0.1086
elements = 1150

[[constraints]]
at = "top"
dofs = ["u", "v", "w", "rx", "ry", "rz"]

[static]
operation = "{operation}"
"#
    )
}

fn w() -> f64 {
    let pi = std::f64::consts::PI;
    9.81 * (7860.0 - 1200.0) * pi * (0.0635f64.powi(2) - 0.0543f64.powi(2))
}

/// The closed-form hook load: pick-up (a = 1) or slack-off (a = -1).
fn hook_load(a: f64) -> f64 {
    let (w, th2) = (w(), THETA2_DEG.to_radians());
    let r = BUILD / th2;
    let tb = w * TANGENT * (th2.cos() + a * MU * th2.sin());
    let den = 1.0 + MU * MU;
    let (ca, cb) = (-2.0 * a * MU * w * r / den, w * r * (MU * MU - 1.0) / den);
    let tp = |th: f64| ca * th.cos() + cb * th.sin();
    let tension = |th: f64| tp(th) + (tb - tp(th2)) * (a * MU * (th2 - th)).exp();
    // High tension on the whole arc: the closed form's assumption.
    for k in 0..=100 {
        let th = th2 * k as f64 / 100.0;
        assert!(tension(th) / r > w * th.sin());
    }
    tension(0.0)
}

/// The closed form rotating off bottom: hook load and surface torque.
fn rotating() -> (f64, f64) {
    let (w, th2, re) = (w(), THETA2_DEG.to_radians(), 0.0635);
    let r = BUILD / th2;
    let tb = w * TANGENT * th2.cos();
    let mb = MU * re * w * TANGENT * th2.sin();
    let hook = tb + w * r * th2.sin();
    let torque = mb + MU * re * ((tb + w * r * th2.sin()) * th2 - 2.0 * w * r * (1.0 - th2.cos()));
    (hook, torque)
}

fn model(operation: &str) -> Model {
    Model::new(common::case_from_toml(
        "soft_string_build_capstan.toml",
        &case_text(operation),
    ))
    .expect("mesh")
}

#[test]
fn soft_and_stiff_string_through_a_build_against_the_capstan_closed_form() {
    for (name, a) in [("tripping_out", 1.0), ("tripping_in", -1.0)] {
        let expected = hook_load(a);
        let m = model(name);
        let soft = soft_string::solve(&m.case, &m.well, &m.mesh);
        let e_soft = (soft.hook_load - expected) / expected;
        let st = statics::solve(&m.case, &m.mesh, &m.dofs).expect("converges");
        let e_stiff = (st.hook_load - expected) / expected;
        println!(
            "{name}: closed form {expected:.2} N, soft {:.2} N ({e_soft:+.2e}), stiff {:.2} N \
             ({e_stiff:+.3e}, {} iterations)",
            soft.hook_load, st.hook_load, st.iterations
        );
        assert!(e_soft.abs() < 1e-6, "{name}: soft {e_soft:e}");
        assert!(e_stiff.abs() < 0.02, "{name}: stiff {e_stiff:e}");
    }
    let (hook, torque) = rotating();
    let m = model("rotating_off_bottom");
    let soft = soft_string::solve(&m.case, &m.well, &m.mesh);
    let st = statics::solve(&m.case, &m.mesh, &m.dofs).expect("converges");
    let climb = (1.0 + MU * MU).sqrt();
    let (eh, et) = (
        (soft.hook_load - hook) / hook,
        (soft.surface_torque - torque) / torque,
    );
    let (sh, stq) = (
        (st.hook_load - hook) / hook,
        (st.surface_torque * climb - torque) / torque,
    );
    println!(
        "rotating_off_bottom: closed form hook {hook:.2} N, torque {torque:.3} N.m; soft {:.2} N \
         ({eh:+.2e}), {:.3} N.m ({et:+.2e}); stiff {:.2} N ({sh:+.3e}), {:.3} N.m \
         (x sqrt(1+mu²): {stq:+.3e})",
        soft.hook_load, soft.surface_torque, st.hook_load, st.surface_torque
    );
    assert!(eh.abs() < 1e-6 && et.abs() < 1e-6);
    assert!(sh.abs() < 0.02, "stiff hook load {sh:e}");
    assert!(stq.abs() < 0.04, "stiff torque {stq:e}");
}

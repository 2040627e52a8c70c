//! # Critical WOB of a string hanging in a vertical hole, against the heavy column
//!
//! **Reference.** The planar heavy column `(EI y'')'' − (N y')' = 0`, `N(x) = w x − WOB`
//! (x from the bit up, tension positive), bit laterally pinned (`y = y'' = 0`), top
//! clamped (`y = y' = 0`), solved independently of the crate by compound-matrix shooting
//! (`tests/common/heavy_column.rs`, converged to 1e-9, its own checks in
//! `tests/integration/heavy_column_reference.rs`: Euler's 20.19 EI/L² without weight, the buckling
//! issue's 2.15 / 1.75 / 1.63 w·m for 100 / 300 / 600 m of 6¼ in collars). MODEL.md §12
//! writes the equation `EI y'''' + ((w x − WOB) y')' = 0`; with tension positive the sign
//! of the second term is the other one (`docs/buckling.md`), which is what the reference
//! solves and what the finite elements do (`K_GF` of a compression softens).
//!
//! **Goal.** `critical_wob` (MODEL.md §12): the smallest λ with
//! `K_a + K_GF(F_dead + λ F_unit) + K_b` singular, bracketed by the inertia of the
//! static tangent (`linalg::eigen::Pencil::critical_search`, `buckling::critical`).
//!
//! **Cases.** 6¼ in collars (OD 0.15875 m, ID 0.0714375 m, E 2.07e11 Pa, 7850 kg/m³) in
//! 1200 kg/m³ mud, g 9.81: EI 6.18886e6 N m², w 1029.8 N/m, m = (EI/w)^(1/3) 18.18 m;
//! 100 m and 300 m of collars alone, and 100 m of collars under 400 m of 5 in pipe
//! (OD 0.127, ID 0.1086). Hole 0.5 m (no contact), top clamped, bit u, v held, a WOB of
//! half the expected critical one (the static state is stable), no TOB.
//!
//! **Tolerance.** 1 % (the issue's). The elements are Timoshenko beams (shear factor
//! Cowper's), the reference Euler–Bernoulli: the difference is of order (r_g / m)² ≈
//! 1e-5. Mesh convergence is shown: at 2 m and 1 m elements the error falls (cubic
//! Hermite bending, error ∝ h²: a factor of about 4), and the 1 m result is within 0.1 %.

use crate::common;

use common::heavy_column::{self, Segment, TopEnd};

const E: f64 = 2.07e11;
const STEEL: f64 = 7850.0;
const MUD: f64 = 1200.0;
const G: f64 = 9.81;
const COLLAR: (f64, f64) = (0.15875, 0.0714375);
const PIPE: (f64, f64) = (0.127, 0.1086);

fn segment(length: f64, (od, id): (f64, f64)) -> Segment {
    Segment {
        length,
        ei: E * common::tube_inertia(od, id),
        w: (STEEL - MUD) * G * common::tube_area(od, id),
    }
}

/// The case: `collars` m of collars at the bottom, `pipe` m of pipe above, elements of
/// `h` m, the given WOB.
fn case(collars: f64, pipe: f64, h: f64, wob: f64) -> String {
    let length = collars + pipe;
    let component = |name: &str, l: f64, (od, id): (f64, f64)| {
        format!(
            "[[string]]\ntype = \"pipe\"\nname = \"{name}\"\nlength = {l:?}\nod = {od:?}\nid = {id:?}\nelements = {}\n",
            (l / h).round() as usize
        )
    };
    let mut string = component("collars", collars, COLLAR);
    if pipe > 0.0 {
        string.push_str(&component("pipe", pipe, PIPE));
    }
    format!(
        r#"
name = "critical_wob_vertical"

[well]
stations = [[0.0, 0.0, 0.0], [{length:?}, 0.0, 0.0]]

[[well.sections]]
bottom_md = {length:?}
diameter = 0.5
friction = 0.0

[materials.steel]
density = {STEEL:?}
young_modulus = {E:?}
poisson_ratio = 0.3

[fluid]
density = {MUD:?}
friction_factor = 0.0
kinematic_viscosity = 0.0

[loads]
gravity = {G:?}
wob = {wob:?}
tob = 0.0

{string}
[[constraints]]
at = "top"
dofs = ["u", "v", "w", "rx", "ry", "rz"]

[[constraints]]
at = "bit"
dofs = ["u", "v"]
"#
    )
}

/// `critical_wob` of the program for the case.
fn program(collars: f64, pipe: f64, h: f64, expected: f64) -> f64 {
    let (model, st) = common::statics_of(
        "critical_wob_vertical.toml",
        &case(collars, pipe, h, 0.5 * expected),
    );
    assert!(
        !st.stability.is_unstable(),
        "half the critical WOB is stable"
    );
    let b = drillstring::buckling::analyse(&model, &st);
    b.critical
        .value
        .unwrap_or_else(|| panic!("no critical WOB: {:?}", b.critical.reason))
}

fn check(collars: f64, pipe: f64) {
    let mut segments = vec![segment(collars, COLLAR)];
    if pipe > 0.0 {
        segments.push(segment(pipe, PIPE));
    }
    let expected = heavy_column::critical_wob_of(&segments, TopEnd::Clamped);
    let coarse = program(collars, pipe, 2.0, expected);
    let fine = program(collars, pipe, 1.0, expected);
    let (ec, ef) = (
        (coarse - expected).abs() / expected,
        (fine - expected).abs() / expected,
    );
    println!(
        "{collars} m collars + {pipe} m pipe: reference {expected:.1} N, program {coarse:.1} (h 2 m, {ec:.2e}), {fine:.1} (h 1 m, {ef:.2e})"
    );
    assert!(ef < 0.01, "1 m elements: {fine} vs {expected} ({ef:.2e})");
    assert!(ef < 1e-3, "1 m elements converged: {ef:.2e}");
    assert!(
        ef <= ec + 1e-6,
        "the error falls with the mesh: {ec:.2e} -> {ef:.2e}"
    );
}

#[test]
fn collars_100_m() {
    check(100.0, 0.0);
}

#[test]
fn collars_300_m() {
    check(300.0, 0.0);
}

#[test]
fn collars_under_drill_pipe() {
    check(100.0, 400.0);
}

/// Without weight the critical WOB is Euler's clamped–pinned load 20.19 EI/L²: the
/// unit-WOB forces and the search alone, with no weight in the prestress.
#[test]
fn weightless_column_is_euler_clamped_pinned() {
    let length = 30.0;
    let ei = E * common::tube_inertia(COLLAR.0, COLLAR.1);
    // The root of tan(x) = x: 4.493409457909064, squared.
    let expected = 4.493409457909064f64.powi(2) * ei / (length * length);
    let text = case(length, 0.0, 0.25, 0.5 * expected)
        .replace(&format!("gravity = {G:?}"), "gravity = 0.0");
    let (model, st) = common::statics_of("weightless.toml", &text);
    let b = drillstring::buckling::analyse(&model, &st);
    let value = b.critical.value.expect("critical WOB");
    assert!(
        (value - expected).abs() < 1e-3 * expected,
        "{value} vs {expected}"
    );
}

//! # Critical WOB of a pipe lying in a horizontal hole, against Dawson–Paslay
//!
//! **Reference.** Dawson & Paslay (1984, JPT 36(10)): a pipe lying on the low side of a
//! straight inclined hole buckles sinusoidally under a compression
//! `F_s = 2 sqrt(EI w sin(inc) / r)`, `w` the buoyed weight per length, `r` the radial
//! clearance: the pipe is a beam on an elastic foundation of stiffness `w / r` (the weight
//! holds it at the bottom of a cylinder of radius `r`: the linearized contact's tangential
//! stiffness `N / r` of MODEL.md §5), whose infinite-length critical load is
//! `2 sqrt(k EI)` (Hetényi, *Beams on Elastic Foundation*, 1946, §§ on axial load).
//!
//! **Ends.** Top clamped at the hole centre and bit pinned there (the default
//! constraints): the last metres at each end are lifted off the wall, held by the
//! constraint instead of the foundation, and the end modes buckle first, below `F_s`
//! (the buckling issue measured about 0.88 `F_s` for 5 in pipe in an 8½ in hole with an
//! independent implementation). So the check is on the modes whose largest lateral
//! motion lies in the middle half of the string: the first of them within 2 % of `F_s`
//! (mesh: 1 m elements against a half wavelength `π (EI r / w)^(1/4)` = 12.1 m, cubic
//! bending, error about 0.1 %; the regularized wall's penetration `w h / k_c` = 26 µm
//! changes `r` by 0.06 %). The smallest root, `critical_wob_linearized`, is an end mode, at
//! 0.8–0.95 `F_s`.
//!
//! **At its own state** (MODEL.md §13, issue 25). `critical_wob` is the WOB whose own
//! equilibrium loses stability: the fixed point of the search above about the equilibrium
//! at each WOB. From a case WOB of 10 kN the linearized value is the end mode (0.88 `F_s`);
//! as the WOB grows the compressed end span is pressed onto the wall, the end mode
//! stiffens past the wall mode, and the fixed point is Dawson–Paslay's: within 2 % (the
//! issue's tolerance; measured 0.01 %, the iteration stopping 10 % below the value with the
//! value flat in the WOB there).
//!
//! **Case.** 600 m of 5 in pipe (OD 0.127, ID 0.1086 m, steel 7850 kg/m³, E 2.1e11 Pa) in an
//! 8½ in (0.2159 m) horizontal hole from the surface, no fluid, no friction, a WOB of
//! 50 kN (stable). EI = 1.2478e6 N m², w = 262.19 N/m, r = 0.04445 m: `F_s` = 171.6 kN.

use crate::common;

use drillstring::linalg::eigen;
use drillstring::statics;
use std::f64::consts::PI;

const LENGTH: f64 = 600.0;

fn case() -> String {
    case_at(50_000.0)
}

fn case_at(wob: f64) -> String {
    format!(
        r#"
name = "critical_wob_horizontal"

[well]
stations = [[0.0, 90.0, 0.0], [{LENGTH:?}, 90.0, 0.0]]

[[well.sections]]
bottom_md = {LENGTH:?}
diameter = 0.2159
friction = 0.0

[materials.steel]
density = 7850.0
young_modulus = 2.1e11
poisson_ratio = 0.3

[loads]
gravity = 9.81
wob = {wob:?}
tob = 0.0

[static]
friction = false

[[string]]
type = "pipe"
length = {LENGTH:?}
od = 0.127
id = 0.1086
elements = 600
"#
    )
}

#[test]
fn end_modes_first_then_dawson_paslay_on_the_wall() {
    let (model, st) = common::statics_of("critical_wob_horizontal.toml", &case());
    assert!(!st.stability.is_unstable());
    let ei = 2.1e11 * common::tube_inertia(0.127, 0.1086);
    let w = 7850.0 * 9.81 * common::tube_area(0.127, 0.1086);
    let r = 0.5 * (0.2159 - 0.127);
    let dawson_paslay = 2.0 * (ei * w / r).sqrt();

    let unit = st.stability.unit_wob_axial_force.clone().expect("unit WOB");
    let wob = model.case.loads.wob;
    let dead: Vec<f64> = st
        .axial_force
        .iter()
        .zip(&unit)
        .map(|(f, u)| f - wob * u)
        .collect();
    let t = &st.stability.tangent;
    let roots = t
        .pencil(&dead, &unit)
        .critical_factors(2.0 * dawson_paslay, 12);
    assert!(!roots.is_empty());
    let peak = |lambda: f64| {
        let axial: Vec<f64> = dead
            .iter()
            .zip(&unit)
            .map(|(d, u)| d + lambda * u)
            .collect();
        let phi = eigen::null_vector(&t.at(&axial)).expect("mode");
        statics::peak_lateral_md(&model.mesh, &model.dofs, &phi)
    };
    let modes: Vec<(f64, f64)> = roots.iter().map(|&l| (l, peak(l))).collect();
    for (l, md) in &modes {
        println!(
            "root {:.1} kN = {:.4} F_s, mode largest at MD {md:.1} m",
            l / 1e3,
            l / dawson_paslay
        );
    }
    // The value linearized about the case's state is the smallest root, an end mode.
    let b = drillstring::buckling::analyse(&model, &st);
    let critical = b.critical.linearized.expect("linearized critical WOB");
    assert!((critical - roots[0]).abs() < 1e-6 * critical);
    let (first, first_md) = modes[0];
    assert!(
        !(0.1 * LENGTH..=0.9 * LENGTH).contains(&first_md),
        "the first mode is an end mode (MD {first_md})"
    );
    let ratio = first / dawson_paslay;
    assert!((0.8..0.95).contains(&ratio), "end mode at {ratio} F_s");
    // The first mode on the wall away from the ends.
    let (interior, md) = modes
        .iter()
        .copied()
        .find(|&(_, md)| (0.25 * LENGTH..0.75 * LENGTH).contains(&md))
        .expect("an interior mode among the first roots");
    let error = (interior - dawson_paslay).abs() / dawson_paslay;
    println!(
        "interior mode at MD {md:.1} m: {:.1} kN against F_s {:.1} kN ({error:.2e})",
        interior / 1e3,
        dawson_paslay / 1e3
    );
    assert!(error < 0.02, "interior mode {interior} vs {dawson_paslay}");
    // The half wavelength of Dawson–Paslay's mode, for the header's mesh argument.
    assert!(PI * (ei * r / w).powf(0.25) > 10.0);
}

#[test]
fn at_its_own_state_the_critical_wob_is_dawson_paslay() {
    let (model, st) = common::statics_of("critical_wob_own_state.toml", &case_at(10_000.0));
    let ei = 2.1e11 * common::tube_inertia(0.127, 0.1086);
    let w = 7850.0 * 9.81 * common::tube_area(0.127, 0.1086);
    let r = 0.5 * (0.2159 - 0.127);
    let dawson_paslay = 2.0 * (ei * w / r).sqrt();
    let b = drillstring::buckling::analyse(&model, &st);
    let linearized = b.critical.linearized.expect("linearized value");
    assert!(
        linearized / dawson_paslay < 0.95,
        "about the 10 kN state: the end mode, {:.4} F_s",
        linearized / dawson_paslay
    );
    let own = b.critical.value.expect("critical WOB at its own state");
    let error = (own - dawson_paslay).abs() / dawson_paslay;
    assert!(
        error < 0.02,
        "{:.1} kN against Dawson–Paslay {:.1} kN",
        own / 1e3,
        dawson_paslay / 1e3
    );
    assert!(b.critical.reason.is_none(), "{:?}", b.critical.reason);
}

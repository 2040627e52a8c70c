//! # The forced response's, the operating map's and the torque and drag figures in the case's units
//!
//! **Source.** Issue 17, item 2: "the plots' axes ... use the case's system". Exact
//! factors (NIST SP 811, 2008, Appendix B.8): 1 ft = 0.3048 m, 1 in = 0.0254 m,
//! 1 lbf = 4.4482216152605 N, so 1 psi = 4.4482216152605 / 0.0254² Pa =
//! 6894.757293168361 Pa and 1 klbf = 4448.2216152605 N.
//!
//! **Problem.** The Jeffcott rotor of `tests/integration/operating_map.rs` (20 kg disk at mid-span
//! of a pinned–pinned shaft D = 0.05 m, L = 1 m, unbalance 1e-3 kg·m, stress limit
//! 30 MPa, `[map] wob = [0, 2e5, 4e5]` N), twice: as written (SI), and the same numbers
//! each written with its SI unit (`"0.05 m"`, `"2e5 N"`) under `[units] system =
//! "oilfield"` with `force = "klbf"`, `torque = "kft.lbf"`: the same inputs exactly, shown
//! in oilfield units.
//!
//! **Expected.**
//! - SI figures as before: stress on the log scale in Pa, along the string in MPa, the
//!   orbit in mm, MD in m, WOB and axial force in kN, torque in kN.m; the stress limit
//!   `limit 30 MPa`; the worst stress `{stress / 1e6:.1} MPa at MD {md:.1} m`.
//! - Oilfield figures: psi, in, ft, klbf, kft.lbf and none of the SI labels; the limit
//!   `limit {3e7 / 6894.757293168361:.0} psi` = `limit 4351 psi`; the worst stress
//!   `{stress / 6894.757293168361:.0} psi at MD {md / 0.3048:.1} ft` (1 psi is no coarser
//!   than 0.1 MPa, 0.1 ft than 0.1 m), the SI numbers converted by hand here.
//!
//! The map's cells are checked by their axis label only (the SVG holds them as pixels).

use drillstring::case::Case;
use drillstring::report::plot;
use drillstring::Run;
use std::path::Path;

const PSI: f64 = 6894.757293168361;
const FT: f64 = 0.3048;

/// The case with each dimensional value `v(si, unit)`, and `units` as its `[units]`.
fn case_text(units: &str, v: &dyn Fn(&str, &str) -> String) -> String {
    format!(
        r#"
name = "jeffcott_units"
{units}
[well]
stations = [[{md0}, 0.0, 0.0], [{md1}, 0.0, 0.0]]
[[well.sections]]
bottom_md = {md1}
diameter = {hole}
friction = 0.0
[materials.steel]
density = {rho}
young_modulus = {e}
poisson_ratio = 0.3
shear_factor = 0.9
[contact]
enabled = false
[damping]
mass = {cm}
[loads]
gravity = {g}
[[string]]
type = "pipe"
length = {md1}
od = {od}
id = {id}
elements = 10
[[constraints]]
at = "top"
dofs = ["u", "v", "w", "rz"]
[[constraints]]
at = "bit"
dofs = ["u", "v"]
[[disks]]
name = "disk"
at = {mid}
mass = {mass}
[[excitations]]
name = "disk unbalance"
kind = "unbalance"
at = {mid}
mass_eccentricity = {ecc}
[response]
stress_limit = {limit}
[campbell]
speeds_rpm = {{ from = 0.0, to = 6000.0, step = 200.0 }}
modes = 4
[map]
wob = [{w0}, {w1}, {w2}]
"#,
        md0 = v("0.0", "m"),
        md1 = v("1.0", "m"),
        hole = v("1.0", "m"),
        rho = v("1e-3", "kg/m3"),
        e = v("2.1e11", "Pa"),
        cm = v("15.69", "1/s"),
        g = v("0.0", "m/s2"),
        od = v("0.05", "m"),
        id = v("0.0", "m"),
        mid = v("0.5", "m"),
        mass = v("20.0", "kg"),
        ecc = v("1e-3", "kg.m"),
        limit = v("3.0e7", "Pa"),
        w0 = v("0.0", "N"),
        w1 = v("2.0e5", "N"),
        w2 = v("4.0e5", "N"),
    )
}

fn case(oilfield: bool) -> Case {
    let text = if oilfield {
        case_text(
            "[units]\nsystem = \"oilfield\"\nforce = \"klbf\"\ntorque = \"kft.lbf\"",
            &|x, unit| format!("\"{x} {unit}\""),
        )
    } else {
        case_text("", &|x, _| x.to_string())
    };
    Case::from_str_in(&text, Path::new("jeffcott_units.toml"), Path::new(".")).expect("valid")
}

/// Every figure of the case drawn into a fresh directory: (response, stress, map,
/// torque and drag) SVG texts, the worst stress (Pa) and its MD (m).
fn figures(case: Case, label: &str) -> ([String; 4], f64, f64) {
    let map = drillstring::map::operating_map(&case, 2).expect("map");
    let mut run = Run::new(case).expect("model");
    run.response(Some(2))
        .expect("response")
        .expect("excitations");
    run.torque_drag(None).expect("torque and drag");
    let dir = std::env::temp_dir().join(format!(
        "drillstring-figure-units-{}-{label}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).expect("dir");
    let r = run.response.as_ref().expect("response");
    let m = &run.model;
    plot::response_vs_speed(m, r, run.campbell.as_ref(), &dir.join("response.svg"))
        .expect("response figure");
    plot::stress_profile(m, r, &dir.join("stress.svg")).expect("stress figure");
    plot::operating_map(&m.case, &map, &dir.join("map.svg")).expect("map figure");
    let ops = run.torque_drag.as_deref().expect("operations");
    plot::torque_drag_profiles(m, ops, run.buckling.as_ref(), &dir.join("td.svg"))
        .expect("T&D figure");
    let read = |name: &str| std::fs::read_to_string(dir.join(name)).expect(name);
    let svgs = [
        read("response.svg"),
        read("stress.svg"),
        read("map.svg"),
        read("td.svg"),
    ];
    std::fs::remove_dir_all(&dir).ok();
    let w = r.worst.expect("a worst stress");
    (svgs, w.stress_pa, w.md)
}

fn assert_has(svg: &str, what: &str, name: &str) {
    assert!(svg.contains(what), "{name}: no {what:?}");
}

fn assert_lacks(svg: &str, what: &str, name: &str) {
    assert!(!svg.contains(what), "{name}: {what:?} found");
}

#[test]
fn response_map_and_td_figures_are_drawn_in_the_case_units() {
    let ([response, stress, map, td], stress_pa, md) = figures(case(false), "si");
    println!("SI: worst {stress_pa:.6e} Pa at MD {md} m");
    assert_has(&response, "alternating bending stress (Pa)", "SI response");
    assert_has(&response, "limit 30 MPa", "SI response");
    let worst = format!("worst {:.1} MPa at MD {md:.1} m", stress_pa / 1e6);
    assert_has(&stress, &worst, "SI stress");
    assert_has(&stress, "stress (MPa)", "SI stress");
    assert_has(&stress, "amplitude (mm)", "SI stress");
    assert_has(&stress, "from the surface (m)", "SI stress");
    assert_has(&map, "weight on bit (kN)", "SI map");
    assert_has(&td, "axial force (kN)", "SI T&D");
    assert_has(&td, "torque (kN.m)", "SI T&D");
    for (svg, name) in [
        (&response, "SI response"),
        (&stress, "SI stress"),
        (&map, "SI map"),
    ] {
        for field in ["psi", "klbf", "(ft)", "(in)"] {
            assert_lacks(svg, field, name);
        }
    }

    let ([response, stress, map, td], stress_of, md_of) = figures(case(true), "oilfield");
    // The same inputs exactly: the same results.
    assert_eq!((stress_of, md_of), (stress_pa, md));
    assert_has(
        &response,
        "alternating bending stress (psi)",
        "oilfield response",
    );
    let limit = format!("limit {:.0} psi", 3.0e7 / PSI);
    assert_eq!(limit, "limit 4351 psi");
    assert_has(&response, &limit, "oilfield response");
    let worst = format!("worst {:.0} psi at MD {:.1} ft", stress_pa / PSI, md / FT);
    println!("oilfield: {worst}");
    assert_has(&stress, &worst, "oilfield stress");
    assert_has(&stress, "stress (psi)", "oilfield stress");
    assert_has(&stress, "amplitude (in)", "oilfield stress");
    assert_has(&stress, "from the surface (ft)", "oilfield stress");
    assert_has(&map, "weight on bit (klbf)", "oilfield map");
    assert_has(&td, "axial force (klbf)", "oilfield T&D");
    assert_has(&td, "torque (kft.lbf)", "oilfield T&D");
    for (svg, name) in [
        (&response, "oilfield response"),
        (&stress, "oilfield stress"),
        (&map, "oilfield map"),
        (&td, "oilfield T&D"),
    ] {
        for si in ["(Pa)", "MPa", "(mm)", "(m)", "(kN)", "(kN.m)", " m<", " m)"] {
            assert_lacks(svg, si, name);
        }
    }
}

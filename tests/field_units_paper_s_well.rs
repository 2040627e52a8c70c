//! # The paper's S well in field units gives the SI case's results
//!
//! **Source.** Issue 17 ("the paper S well written entirely in oilfield units, and once
//! with mixed per-value units, gives the same results as the SI case to 1e-9
//! relative"); the unit factors are the exact ones of NIST SP 811 (2008), Appendix B:
//! 1 ft = 0.3048 m, 1 in = 0.0254 m, 1 lbm = 0.45359237 kg, 1 lbf = 4.4482216152605 N,
//! 1 US gal = 3.785411784e-3 m³.
//!
//! **Problem.** `cases/paper_s_well.toml` (SI, MODEL.md §11: 2000 m string, 1811
//! elements, WOB 49050 N, TOB 4905 N.m, mud 1200 kg/m³), and two copies written by
//! `scripts/make_unit_cases.py`, each number the SI value over its unit's exact factor:
//! - `cases/paper_s_well_oilfield.toml`: `[units] system = "oilfield"` with
//!   `force = "klbf"`, `torque = "kft.lbf"`; survey in ft (`md_ft` header); e.g.
//!   collar OD 6.251968503937008 in, mud 10.014485342423198 ppg, steel
//!   490.6837701284967 lbm/ft³, E 30457924.923343938 psi, WOB 11.0268786590408 klbf;
//! - `tests/cases/paper_s_well_mixed_units.toml`: no `[units]`, every dimensional value a
//!   string with its own unit, mixing `ft`, `m`, `in`, `mm`, `kN`, `kft.lbf`, `ppg`,
//!   `GPa`, `kN/m`, `1/ft`, `cSt`.
//!
//! **Expected.**
//! - The validated cases agree with the SI case value by value to 1e-14 relative: a
//!   number written with 16–17 significant digits, multiplied by an exact factor, is the
//!   SI value to a few units in the last place (2.2e-16 each); 1e-14 leaves room for the
//!   two roundings of a compound factor (`lbm/ft3`, `psi`) and none for a wrong factor
//!   (the smallest difference between the units used, e.g. 1 ppg against 1 lbm/ft³, is a
//!   factor 7.5).
//! - The static results (hook load, surface torque, every element's axial force and
//!   torque against the largest along the string) agree to 1e-9 relative, the issue's
//!   bound. Measured: 4.0e-10 (hook load), 3.6e-10 (surface torque).
//! - The 10 basis frequencies and the critical speeds on a coarse grid (0–600 rpm by
//!   200) agree to 2e-8 relative, **not the 1e-9**, and the reason is measured
//!   here, not assumed: a control run of the SI case itself with WOB and one collar OD
//!   moved by one unit in the last place (2.2e-16) moves the first basis frequency
//!   (0.0219 Hz, a slack lateral mode of the long vertical sections) by 4.2e-9 and the
//!   lowest critical speeds by 2.2e-9; the field-unit copies move every input by up to
//!   3.5e-16 (station MDs, diameters, densities at once) and their slack modes by up to
//!   5.1e-9 (mode 1) and their lowest critical speeds (1.06 and 1.57 rpm) by up to
//!   1.4e-8. The static Newton iteration stops at its round-off floor (a tolerance of
//!   1e-12 instead of the case's 1e-8 gives the same digits), and these modes amplify
//!   that floor ~1e7 times. The stiffer modes (3 to 10) agree to 1.5e-9 or better. A
//!   wrong unit factor would move every result by O(1), six orders above these bounds.
//!   The differences, and the control's, are printed (`-- --nocapture`).

use drillstring::case::Case;
use drillstring::Analysis;
use std::path::Path;

fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}

fn load(file: &str) -> Case {
    let mut case = Case::from_file(Path::new(file)).unwrap_or_else(|e| panic!("{e}"));
    case.campbell.speeds_rpm = vec![0.0, 200.0, 400.0, 600.0];
    case
}

/// Relative bound on the static results (the issue's).
const STATIC_BOUND: f64 = 1e-9;
/// Relative bound on frequencies and critical speeds: the round-off floor of the slack
/// lateral modes (see the header), not a property of the units.
const DYNAMIC_BOUND: f64 = 2e-8;

/// Every number of the validated case, named, for a value-by-value comparison.
fn numbers(c: &Case) -> Vec<(String, f64)> {
    let mut v: Vec<(String, f64)> = Vec::new();
    for (i, s) in c.stations.iter().enumerate() {
        v.push((format!("station {i} md"), s.md));
        v.push((format!("station {i} inc"), s.inc_deg));
        v.push((format!("station {i} azi"), s.azi_deg));
    }
    for s in &c.sections {
        v.push((format!("{} bottom_md", s.name), s.bottom_md));
        v.push((format!("{} diameter", s.name), s.diameter));
        v.push((format!("{} friction", s.name), s.friction));
    }
    for (i, k) in c.components.iter().enumerate() {
        v.push((format!("string {i} length"), k.length));
        v.push((format!("string {i} od"), k.od));
        v.push((format!("string {i} id"), k.id));
        v.push((format!("string {i} density"), k.material.density));
        v.push((format!("string {i} E"), k.material.young_modulus));
        v.push((format!("string {i} nu"), k.material.poisson_ratio));
        if let Some(tj) = k.tool_joint {
            v.push((format!("string {i} tj length"), tj.length));
            v.push((format!("string {i} tj od"), tj.od));
            v.push((format!("string {i} tj id"), tj.id));
        }
    }
    let f = c.fluid.expect("the paper case has mud");
    v.push(("fluid density".into(), f.density));
    v.push(("fluid friction_factor".into(), f.friction_factor));
    v.push(("fluid viscosity".into(), f.kinematic_viscosity));
    v.push(("contact stiffness".into(), c.contact.stiffness));
    v.push(("contact regularization".into(), c.contact.regularization));
    v.push(("damping mass".into(), c.damping.mass));
    v.push(("damping stiffness".into(), c.damping.stiffness));
    v.push(("gravity".into(), c.loads.gravity));
    v.push(("wob".into(), c.loads.wob));
    v.push(("tob".into(), c.loads.tob));
    v
}

#[test]
fn field_unit_copies_of_the_paper_s_well_give_the_si_results() {
    let si_case = load("cases/paper_s_well.toml");
    let si = Analysis::new(si_case.clone()).expect("SI case");
    let si_campbell = si.campbell(2).expect("SI Campbell");
    // Control: the SI case with WOB and collar OD moved by one unit in the last place,
    // to show how far round-off alone moves the results (printed, not asserted).
    let mut failures: Vec<String> = Vec::new();
    let mut control = si_case.clone();
    control.loads.wob *= 1.0 + f64::EPSILON;
    control.components[2].od *= 1.0 + f64::EPSILON;
    for (file, case) in [
        (
            "cases/paper_s_well_oilfield.toml",
            load("cases/paper_s_well_oilfield.toml"),
        ),
        (
            "tests/cases/paper_s_well_mixed_units.toml",
            load("tests/cases/paper_s_well_mixed_units.toml"),
        ),
        ("control: SI case moved by 1 ulp", control),
    ] {
        // Inputs, value by value.
        let (a, b) = (numbers(&si_case), numbers(&case));
        assert_eq!(a.len(), b.len(), "{file}: not the same structure");
        let mut worst = (0.0, String::new());
        for ((name, x), (_, y)) in a.iter().zip(&b) {
            let r = rel(*x, *y);
            assert!(r <= 1e-14, "{file}: {name}: {y} against SI {x} ({r:.1e})");
            if r > worst.0 {
                worst = (r, name.clone());
            }
        }
        println!("{file}: inputs agree, worst {:.1e} ({})", worst.0, worst.1);

        // Results.
        let run = Analysis::new(case).expect("field-unit case");
        let (s0, s1) = (&si.statics, &run.statics);
        assert_eq!(s0.iterations, s1.iterations, "{file}: Newton path differs");
        assert_eq!(s0.contact_count(), s1.contact_count(), "{file}: contacts");
        let mut checks: Vec<(String, f64, f64, f64)> = vec![
            ("hook load".into(), s0.hook_load, s1.hook_load, STATIC_BOUND),
            (
                "surface torque".into(),
                s0.surface_torque,
                s1.surface_torque,
                STATIC_BOUND,
            ),
        ];
        // Axial force and torque of every element: compared against the largest
        // magnitude along the string (a value crossing zero has no relative digits).
        let fmax = s0.axial_force.iter().fold(0.0f64, |m, f| m.max(f.abs()));
        let tmax = s0.torque.iter().fold(0.0f64, |m, t| m.max(t.abs()));
        let df = s0
            .axial_force
            .iter()
            .zip(&s1.axial_force)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        let dt = s0
            .torque
            .iter()
            .zip(&s1.torque)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        checks.push((
            "axial force (max over elements)".into(),
            fmax,
            fmax + df,
            STATIC_BOUND,
        ));
        checks.push((
            "torque (max over elements)".into(),
            tmax,
            tmax + dt,
            STATIC_BOUND,
        ));
        let (f0, f1) = (si.basis.frequencies_hz(), run.basis.frequencies_hz());
        assert_eq!(f0.len(), f1.len(), "{file}: basis size");
        for (k, (a, b)) in f0.iter().zip(&f1).enumerate() {
            checks.push((format!("basis mode {} (Hz)", k + 1), *a, *b, DYNAMIC_BOUND));
        }
        let c1 = run.campbell(2).expect("field-unit Campbell");
        assert_eq!(
            si_campbell.critical_speeds.len(),
            c1.critical_speeds.len(),
            "{file}: critical speeds"
        );
        assert!(!c1.critical_speeds.is_empty(), "{file}: no critical speed");
        for (a, b) in si_campbell.critical_speeds.iter().zip(&c1.critical_speeds) {
            assert_eq!(
                (a.track, a.kind),
                (b.track, b.kind),
                "{file}: critical speed"
            );
            checks.push((
                format!("critical speed track {} (rpm)", a.track),
                a.speed_rpm,
                b.speed_rpm,
                DYNAMIC_BOUND,
            ));
        }
        for (name, a, b, bound) in &checks {
            let r = rel(*a, *b);
            println!("  {name}: SI {a:.10e}, {file} {b:.10e}, relative {r:.1e}");
            if r > *bound && !file.starts_with("control") {
                failures.push(format!("{file}: {name}: {b} against SI {a} ({r:.1e})"));
            }
        }
        // The case remembers its units for the outputs.
        if file.contains("oilfield") {
            assert_eq!(
                run.model
                    .case
                    .units
                    .label(drillstring::case::units::Quantity::Force),
                "klbf"
            );
            assert_eq!(
                run.model
                    .case
                    .units
                    .label(drillstring::case::units::Quantity::Depth),
                "ft"
            );
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

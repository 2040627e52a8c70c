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
//!   200) agree to the issue's 1e-9, or to twice their **round-off floor** where that is
//!   larger: the largest relative change of the result over three copies of the SI case
//!   with every input moved by one unit in the last place (`ulp_copy`, what a unit
//!   conversion does), measured here on every run. The bound is then 1.1e-8 for mode 1,
//!   4.4e-9 to 8.2e-9 for modes 2–8, 1.1e-9 to 1.2e-9 for modes 9–10, 1.6e-8 to 1.7e-8
//!   for the critical speeds of the two slack tracks (1.06 and 1.57 rpm), 1.1e-9 to
//!   4.9e-9 for the others (all below the former blanket 2e-8). Measured (oilfield / mixed): mode 1
//!   4.8e-9 / 5.1e-9, mode 3 1.5e-9 / 7.9e-10, the others 7.6e-10 or less; critical
//!   speeds of the slack tracks 1.4e-8 / 6.8e-9, the others 6.8e-10 or less. A wrong
//!   unit factor would move every result by O(1).
//!
//! **Why 1e-9 is out of reach of double precision here** (measured with a probe on this
//! case, docs/case-format.md "Round trip"):
//! - not a solver tolerance: the Krylov eigensolver's residual tolerance taken from 1e-6
//!   to 1e-10 (attained operator residual 1.6e-10, then 7e-12) leaves every eigenvalue of
//!   the SI case the same to 16 digits, and the SI/oilfield difference the same; the
//!   static Newton at a step tolerance of 1e-13 instead of 1e-8 gives the same hook load
//!   to 17 digits (it stops at its round-off floor); the regula falsi of the critical
//!   speeds run to a bracket of 1e-9 rpm leaves the SI/oilfield difference at 1.4e-8;
//! - the conditioning of the problem: the eigenvalues' condition number with respect to
//!   the entries of the stiffness, `kappa = phi^T |K| phi / (lambda phi^T M phi)`, is
//!   6.0e9 for modes 1–2 (slack lateral modes of the long string, whose `w²` is ten
//!   decades below its axial stiffness), 6.4e8 for 3–4, 2e8 for 5–6, 1.5e8 for 7–8,
//!   2.4e7 for 9–10; a random half-ulp change of every entry of K (one rounding) moves
//!   the frequency of mode 1 by 7e-9 and of mode 2 by 2.3e-8. The statics too: each group
//!   of inputs (survey, sections, components, loads) moved by an ulp moves the hook load
//!   by 4e-11 to 2.4e-10; all at once by up to 9.5e-10 (the controls).
//!
//! So two SI cases an ulp apart already differ by 5.6e-9 in mode 1 and 8.7e-9 in the
//! lowest critical speed: the field-unit copies, inside that spread, are as close to the
//! SI case as the arithmetic allows. The differences and the controls are printed
//! (`-- --nocapture`).
//!
//! A control keeps a component as wide as a hole section exactly as wide (the bit, 8½ in
//! in the 8½ in hole): the bit OD one ulp smaller than the hole (a clearance of 3e-17 m
//! instead of 0) turns the Campbell diagram "buckled at rest" with every frequency 0 at
//! rest, a change of contact state, not a rounding (the unit copies write both 8.5 in).

use drillstring::campbell::Campbell;
use drillstring::case::units::Quantity;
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

/// The issue's relative bound.
const ISSUE_BOUND: f64 = 1e-9;
/// Copies of the SI case with every input moved by an ulp, for the round-off floor.
const CONTROLS: u64 = 3;
/// A frequency or critical speed may differ from the SI case's by this many times the
/// largest change the controls show, where that is above the issue's bound: the unit
/// copies are one more draw of the same ulp-level input changes, and a wrong factor
/// would move the result by O(1).
const FLOOR_FACTOR: f64 = 2.0;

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

/// Every number of `numbers` moved by `f(x)`, in the same order.
fn perturb(c: &mut Case, f: &mut dyn FnMut(f64) -> f64) {
    for s in &mut c.stations {
        (s.md, s.inc_deg, s.azi_deg) = (f(s.md), f(s.inc_deg), f(s.azi_deg));
    }
    for s in &mut c.sections {
        (s.bottom_md, s.diameter) = (f(s.bottom_md), f(s.diameter));
    }
    for k in &mut c.components {
        (k.length, k.od, k.id) = (f(k.length), f(k.od), f(k.id));
        k.material.density = f(k.material.density);
        k.material.young_modulus = f(k.material.young_modulus);
        if let Some(tj) = &mut k.tool_joint {
            (tj.length, tj.od, tj.id) = (f(tj.length), f(tj.od), f(tj.id));
        }
    }
    if let Some(fl) = &mut c.fluid {
        fl.density = f(fl.density);
        fl.kinematic_viscosity = f(fl.kinematic_viscosity);
    }
    c.contact.stiffness = f(c.contact.stiffness);
    c.contact.regularization = f(c.contact.regularization);
    c.loads.gravity = f(c.loads.gravity);
    c.loads.wob = f(c.loads.wob);
    c.loads.tob = f(c.loads.tob);
}

/// The SI case with every dimensional input moved by one unit in the last place up or
/// down, or left, pseudo-randomly (`seed`): what a unit conversion does to the inputs
/// (the field-unit copies differ from the SI case by up to 1.6 units in the last place).
/// A component as wide as a hole section (the 8½ in bit in the 8½ in hole: zero
/// clearance) stays exactly as wide as it, as in the unit copies (both 8.5 in): a
/// clearance of 1e-17 m instead of 0 is another contact state, not a rounding.
fn ulp_copy(c: &Case, seed: u64) -> Case {
    let mut out = c.clone();
    let mut state = seed;
    perturb(&mut out, &mut |x| {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        match (state >> 33) % 3 {
            0 => x * (1.0 - f64::EPSILON / 2.0),
            1 => x,
            _ => x * (1.0 + f64::EPSILON),
        }
    });
    for (k, component) in c.components.iter().enumerate() {
        if let Some(s) = c.sections.iter().position(|s| s.diameter == component.od) {
            out.components[k].od = out.sections[s].diameter;
        }
    }
    out
}

/// Results with their names.
type Named = Vec<(String, f64)>;

/// The results compared, named: static ones (hook load, surface torque, the largest
/// axial force and torque difference along the string), then the basis frequencies and
/// the critical speeds.
fn results(a: &Analysis, c: &Campbell) -> (Named, Named) {
    let s = &a.statics;
    let fmax = s.axial_force.iter().fold(0.0f64, |m, f| m.max(f.abs()));
    let tmax = s.torque.iter().fold(0.0f64, |m, t| m.max(t.abs()));
    let statics = vec![
        ("hook load".to_string(), s.hook_load),
        ("surface torque".to_string(), s.surface_torque),
        ("axial force scale".to_string(), fmax),
        ("torque scale".to_string(), tmax),
    ];
    let mut dynamics: Vec<(String, f64)> = a
        .basis
        .frequencies_hz()
        .iter()
        .enumerate()
        .map(|(k, f)| (format!("basis mode {} (Hz)", k + 1), *f))
        .collect();
    for s in &c.critical_speeds {
        dynamics.push((
            format!("critical speed track {} (rpm)", s.track),
            s.speed_rpm,
        ));
    }
    (statics, dynamics)
}

#[test]
fn field_unit_copies_of_the_paper_s_well_give_the_si_results() {
    let si_case = load("cases/paper_s_well.toml");
    let si = Analysis::new(si_case.clone()).expect("SI case");
    let si_campbell = si.campbell(2).expect("SI Campbell");
    let (_, si_dynamic) = results(&si, &si_campbell);

    // The round-off floor of each frequency and critical speed: its largest relative
    // change over copies of the SI case with every input moved by an ulp.
    let mut floor = vec![0.0f64; si_dynamic.len()];
    for seed in 1..=CONTROLS {
        let control = Analysis::new(ulp_copy(&si_case, seed)).expect("control");
        let c = control.campbell(2).expect("control Campbell");
        let (statics, dynamic) = results(&control, &c);
        let names = |v: &Named| v.iter().map(|r| r.0.clone()).collect::<Vec<_>>();
        assert_eq!(
            names(&dynamic),
            names(&si_dynamic),
            "control {seed}: not the same results"
        );
        println!(
            "control {seed} (every input moved by an ulp): hook load {:.1e}",
            rel(statics[0].1, si.statics.hook_load)
        );
        for (k, ((name, x), (_, y))) in si_dynamic.iter().zip(&dynamic).enumerate() {
            let r = rel(*x, *y);
            println!("  {name}: relative {r:.1e}");
            floor[k] = floor[k].max(r);
        }
    }

    let mut failures: Vec<String> = Vec::new();
    for file in [
        "cases/paper_s_well_oilfield.toml",
        "tests/cases/paper_s_well_mixed_units.toml",
    ] {
        let case = load(file);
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

        // Static results, to the issue's bound.
        let run = Analysis::new(case).expect("field-unit case");
        let (s0, s1) = (&si.statics, &run.statics);
        assert_eq!(s0.iterations, s1.iterations, "{file}: Newton path differs");
        assert_eq!(s0.contact_count(), s1.contact_count(), "{file}: contacts");
        let mut checks: Vec<(String, f64, f64, f64)> = vec![
            ("hook load".into(), s0.hook_load, s1.hook_load, ISSUE_BOUND),
            (
                "surface torque".into(),
                s0.surface_torque,
                s1.surface_torque,
                ISSUE_BOUND,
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
            ISSUE_BOUND,
        ));
        checks.push((
            "torque (max over elements)".into(),
            tmax,
            tmax + dt,
            ISSUE_BOUND,
        ));

        // Frequencies and critical speeds: the issue's bound, or the round-off floor of
        // the result (times FLOOR_FACTOR) where that is larger.
        let c1 = run.campbell(2).expect("field-unit Campbell");
        assert!(!c1.critical_speeds.is_empty(), "{file}: no critical speed");
        assert_eq!(
            si_campbell.critical_speeds.len(),
            c1.critical_speeds.len(),
            "{file}: critical speeds"
        );
        for (a, b) in si_campbell.critical_speeds.iter().zip(&c1.critical_speeds) {
            assert_eq!(
                (a.track, a.kind),
                (b.track, b.kind),
                "{file}: critical speed"
            );
        }
        let (_, dynamic) = results(&run, &c1);
        assert_eq!(dynamic.len(), si_dynamic.len(), "{file}: basis size");
        for (k, ((name, a), (_, b))) in si_dynamic.iter().zip(&dynamic).enumerate() {
            let bound = ISSUE_BOUND.max(FLOOR_FACTOR * floor[k]);
            checks.push((name.clone(), *a, *b, bound));
        }
        for (name, a, b, bound) in &checks {
            let r = rel(*a, *b);
            println!(
                "  {name}: SI {a:.10e}, {file} {b:.10e}, relative {r:.1e} (bound {bound:.1e})"
            );
            if r > *bound {
                failures.push(format!(
                    "{file}: {name}: {b} against SI {a} ({r:.1e} > {bound:.1e})"
                ));
            }
        }
        // The case remembers its units for the outputs.
        if file.contains("oilfield") {
            assert_eq!(run.model.case.units.label(Quantity::Force), "klbf");
            assert_eq!(run.model.case.units.label(Quantity::Depth), "ft");
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

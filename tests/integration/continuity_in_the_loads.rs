//! # Speed-dependent loads: the results continuous in the load tables (issue 26 item 3)
//!
//! **Reference.** Two inputs that describe the same loads must give the same results to
//! a few times the solvers' tolerances: the S well example
//! (`cases/paper_s_well_speed_loads.toml`, WOB and TOB tables against rpm) with its tables
//! written in SI and again in oilfield units (`klbf`, `kft.lbf`: the values converted back
//! to newtons differ from the SI ones by an ulp, e.g. TOB 3000.0000000000005 N.m), and with
//! one WOB knot moved by one unit in the last place (49050 → 49050.00000000001 N). Both are
//! the same physical case; the statics of each knot is converged to its round-off floor
//! (displacements about 1e-9 relative apart between the twins, contact forces 3e-7).
//!
//! **Goal.** The critical speeds and basis frequencies of the twins agree to 1e-8 of their
//! values (issue 26: on main they were 6.7e-7 and 1.9e-6 apart here, and 5.7e-5 on a case
//! of the issue's campaign). The cause (docs/speed-dependent-loads.md, "Continuity in the
//! loads"): the common basis kept directions that are the difference of two knots' modes
//! down to 1e-6 of a mode (`DEPENDENCE_TOLERANCE`); a direction whose M-norm is `σ` of
//! its mode carries the knots' round-off as `noise / σ`, and at `σ` = 2e-5 the Ritz values
//! on it moved by 1e-5. The common basis now keeps a difference only when it is at least
//! `DEPENDENCE_TOLERANCE` = 5e-3 of its mode.
//!
//! **What the change costs** (second test). A knot's own mode `φ` is no longer exactly in
//! the common basis: the part of it left out is below 5e-3 of its M-norm, and its Ritz
//! value on the basis lies above its eigenvalue by that part's share of the energy, second
//! order: `(5e-3)²` times the ratio of the part's Rayleigh quotient to the mode's (up to
//! about 7 here: stiff local shapes near the bit). Measured on the S well: the ten lowest
//! frequencies of each knot's `sym(K1)` on the common basis against the knot's own
//! eigensolve: 2.0e-8 at 0 rpm (the knot whose modes are kept whole: the eigensolver's
//! own accuracy), 2.4e-5 at 300 rpm and 1.65e-4 at 600 rpm (2.7e-8 at worst with the
//! old 1e-6; 1.4e-4 and 4.5e-4 with 1e-2); bound 2.5e-4. The Campbell diagram's own truncation
//! to ten modes a knot is larger (1e-3 at 300 rpm against 60 modes), and where a contact
//! changes inside an interval the interpolation error is 0.43
//! (docs/speed-dependent-loads.md).

use drillstring::case::Case;
use drillstring::linalg::projection::RowBasis;
use drillstring::modal::basis::ModalBasis;
use drillstring::modal::system::SystemMatrices;
use drillstring::Run;
use faer::{Mat, Side};
use std::path::Path;

const LBF: f64 = 4.4482216152605;
const FOOT: f64 = 0.3048;
const SI_WOB: &str = "value = [60000.0, 49050.0, 30000.0]";
const SI_TOB: &str = "value = [3000.0, 7000.0]";

fn example_text() -> String {
    std::fs::read_to_string("cases/paper_s_well_speed_loads.toml").expect("the example case")
}

/// The example with its tables replaced.
fn with_tables(wob: &str, tob: &str) -> Case {
    let text = example_text();
    assert!(text.contains(SI_WOB) && text.contains(SI_TOB));
    let text = text.replace(SI_WOB, wob).replace(SI_TOB, tob);
    Case::from_str_in(&text, Path::new("cases/twin.toml"), Path::new("cases")).expect("valid case")
}

/// The tables in oilfield units: each SI value over the unit's factor, written with
/// every digit (as `scripts/make_unit_cases.py` writes the oilfield cases).
fn oilfield() -> Case {
    let list = |values: &[f64], factor: f64, unit: &str| {
        let v: Vec<String> = values
            .iter()
            .map(|x| format!("\"{:?} {unit}\"", x / factor))
            .collect();
        format!("value = [{}]", v.join(", "))
    };
    with_tables(
        &list(&[60000.0, 49050.0, 30000.0], 1e3 * LBF, "klbf"),
        &list(&[3000.0, 7000.0], 1e3 * LBF * FOOT, "kft.lbf"),
    )
}

fn one_ulp() -> Case {
    let up = f64::from_bits(49050.0f64.to_bits() + 1);
    with_tables(&format!("value = [60000.0, {up:?}, 30000.0]"), SI_TOB)
}

struct Results {
    basis_hz: Vec<f64>,
    critical: Vec<(f64, f64)>,
    tracks: usize,
}

fn results(case: Case) -> Results {
    let mut run = Run::new(case).expect("model");
    run.campbell(Some(1), &|_, _| {}).expect("campbell");
    let basis = run.basis.as_ref().expect("basis");
    let c = run.campbell.as_ref().expect("campbell");
    Results {
        basis_hz: basis.frequencies_hz(),
        critical: c
            .critical_speeds
            .iter()
            .map(|s| (s.order, s.speed_rpm))
            .collect(),
        tracks: c.track_count(),
    }
}

/// The largest relative difference between the twins' results (asserting the same
/// counts first).
fn worst(a: &Results, b: &Results) -> (f64, f64) {
    assert_eq!(a.tracks, b.tracks, "track counts");
    assert_eq!(a.basis_hz.len(), b.basis_hz.len(), "basis sizes");
    assert_eq!(a.critical.len(), b.critical.len(), "critical speed counts");
    let rel = |x: f64, y: f64| (x - y).abs() / x.abs().max(y.abs());
    let basis = a
        .basis_hz
        .iter()
        .zip(&b.basis_hz)
        .map(|(&x, &y)| rel(x, y))
        .fold(0.0, f64::max);
    let critical = a
        .critical
        .iter()
        .zip(&b.critical)
        .map(|(x, y)| {
            assert_eq!(x.0, y.0, "orders");
            rel(x.1, y.1)
        })
        .fold(0.0, f64::max);
    (basis, critical)
}

#[test]
fn twins_in_si_and_oilfield_units_and_one_ulp_apart_agree_to_1e_8() {
    let si = results(with_tables(SI_WOB, SI_TOB));
    for (name, twin) in [("oilfield", oilfield()), ("one ulp", one_ulp())] {
        let other = results(twin);
        let (basis, critical) = worst(&si, &other);
        println!(
            "{name}: {} tracks, {} critical speeds; basis frequencies {basis:.2e}, \
             critical speeds {critical:.2e} apart (relative)",
            si.tracks,
            si.critical.len()
        );
        assert!(basis < 1e-8, "{name}: basis frequencies {basis:e} apart");
        assert!(
            critical < 1e-8,
            "{name}: critical speeds {critical:e} apart"
        );
    }
}

#[test]
fn each_knot_modes_are_kept_by_the_common_basis_to_2_5e_4() {
    let case = with_tables(SI_WOB, SI_TOB);
    let speed_loads = case.speed_loads.clone().expect("tables");
    let mut run = Run::new(case).expect("model");
    run.modal().expect("modal");
    let basis = run.basis.as_ref().expect("basis");
    let rows = RowBasis::new(&basis.vectors);
    let n = basis.vectors.len();
    for knot in &speed_loads.knots {
        let mut at = run.model.case.clone();
        at.loads.wob = knot.wob;
        at.loads.tob = knot.tob;
        let st =
            drillstring::statics::solve(&at, &run.model.mesh, &run.model.dofs).expect("statics");
        let system = SystemMatrices::new(&run.model, &st);
        let own = ModalBasis::new(&run.model, &system).expect("knot basis");
        let k = rows.project(&system.stiffness.symmetric_part());
        let k = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (k[(i, j)] + k[(j, i)]));
        let eig = k.self_adjoint_eigen(Side::Lower).expect("eigen");
        let hz = |l: f64| l.abs().sqrt() / (2.0 * std::f64::consts::PI);
        let errors: Vec<f64> = own
            .eigenvalues
            .iter()
            .enumerate()
            .map(|(j, &l)| (hz(eig.S()[j]) / hz(l) - 1.0).abs())
            .collect();
        let worst = errors.iter().cloned().fold(0.0, f64::max);
        println!(
            "knot {} rpm: {} modes, Ritz frequencies on the common basis ({n} vectors) above \
             the knot's own by at most {worst:.2e} ({})",
            knot.rpm,
            errors.len(),
            errors
                .iter()
                .map(|e| format!("{e:.1e}"))
                .collect::<Vec<_>>()
                .join(" ")
        );
        assert!(worst < 2.5e-4, "knot {} rpm: {worst:e}", knot.rpm);
    }
}

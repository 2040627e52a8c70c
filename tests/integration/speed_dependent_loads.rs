//! # Speed-dependent WOB and TOB: a pinned–pinned column whose compression grows with rpm
//!
//! **Reference.** The axially loaded simply supported beam (S. S. Rao, *Vibration of
//! Continuous Systems*, 2nd ed., Wiley 2019, §11.10; Timoshenko, Young & Weaver,
//! *Vibration Problems in Engineering*, 4th ed., §5.11): `EI w'''' + P w'' + ρS w_tt = 0`
//! with pinned ends keeps the modes `sin(nπz/L)` for every P and
//! `f_1(P) = f_1(0) sqrt(1 − P/P_E)`, `P_E = π² EI / L²` (Euler's load). With the model's
//! Timoshenko beam and `K_GF` on the slope (Engesser), as derived in
//! `tests/integration/pinned_column_under_compression.rs`:
//! `f_1(P) / f_1(0) = sqrt(1 − (P/P_E)(1 + s))`, `s = EI k² / (β G S)`, `k = π/L`.
//!
//! **Goal.** Issue 15 item 5 (docs/speed-dependent-loads.md): `wob` as a table against
//! rpm. The statics, prestress and basis are solved at each knot; the Campbell diagram is
//! reduced on the common basis and the reduced stiffness interpolated between knots with
//! the load's hat weights. Here the WOB goes linearly from 0 at 0 rpm to 0.5 P_E at
//! 100 rpm (two knots), so at speed Ω the load is `P(Ω) = 0.5 P_E · rpm / 100`.
//!
//! **Sketch** (as `tests/integration/pinned_column_under_compression.rs`): a straight vertical steel
//! tube, OD 0.127 m, ID 0.1086 m, L = 20 m, 40 elements; top u, v, w, rz held, bottom u, v
//! held; gravity 0, no fluid, no contact, TOB 0, no damping.
//!
//! **Parameters.** E = 2.1e11 Pa, ρ = 7860 kg/m³, ν = 0.3, β = 0.9; EI = 1.24780e6 N m²,
//! P_E = 30 788.1 N, s = 1.2440e-4; f_1(0) = 0.847967 Hz (Euler–Bernoulli). Speeds 0 to
//! 100 rpm by 12.5.
//!
//! **Expected numbers.** At 0 rpm (knot 1, P = 0) f = f_1(0); at 100 rpm (knot 2,
//! P = 0.5 P_E) f / f_1(0) = sqrt(1 − 0.5 (1 + s)) = 0.707063; between, at P(Ω), e.g.
//! 50 rpm: P = 0.25 P_E, ratio sqrt(1 − 0.25 (1 + s)) = 0.866007.
//!
//! **Interpolation error (derived in docs/speed-dependent-loads.md).** The string stays
//! straight, so `K1(P) = K_a + P K_G1` is exactly linear in P, and P is linear in rpm
//! between the knots: the interpolated reduced stiffness is the projection of `K1(P(Ω))`
//! itself. What remains is the Ritz error of the common basis (the two knots' modes; the
//! exact discrete mode at P(Ω) differs from them only in the rotation/displacement mix of
//! the discrete shapes, a second-order effect in the Rayleigh quotient). Against the closed
//! form, what is left is the mesh error of the cubic shapes (h⁴, `πh/L` = 0.079; 1e-5 in
//! `tests/integration/pinned_column_under_compression.rs`), growing with P: measured 5.1e-8 at
//! 0.5 P_E, 3e-9 at 0.0625 P_E; bound 1e-6. Against a constant-load run at P(Ω) (its own
//! statics and basis, same mesh: the mesh error cancels), what is left is the Ritz error
//! and rounding: measured 4e-12 at every speed; bound 1e-9 (an interpolation of the
//! stiffness not linear in P, or hat weights off by one knot, would be 1e-3 and more).
//!
//! **Gyroscopic split.** The tube's own rotary inertia splits the pair into forward and
//! backward whirl by about `Ω (kr)² ~ 1e-4` of f; the mean of the two copies cancels it
//! to first order (second order: ~1e-8), so the mean is compared.
//!
//! **Forced response.** With `[[excitations]]` the full banded model at each speed takes
//! the stiffness interpolated between the knots' full `K1` (the load interpolation in the
//! full matrices): an unbalance at mid-span, with mass damping, is compared at every speed
//! with a constant-load run at P(Ω) (its own statics): 1e-9 (the same linear-in-P
//! argument; measured 1.3e-11 at worst), through the resonance that the rising load moves.
//! The reduced response on the common basis converges to it as the basis grows: 1.3e-2
//! to 5.8e-2 with 4 modes a knot, 1.6e-4 to 2.7e-3 with 12 (asserted: under a fifth).
//!
//! **Other checks.** A table whose values are all equal gives exactly (bitwise) the
//! constant-load Campbell diagram and critical speeds; the Campbell output is the same
//! bytes on 1 and 2 threads; every bad table is one line naming its key.

use crate::common;

use common::{StraightPipe, PINNED_ENDS};
use drillstring::case::Case;
use drillstring::Run;
use std::f64::consts::PI;
use std::path::Path;

const LENGTH: f64 = 20.0;
const OD: f64 = 0.127;
const ID: f64 = 0.1086;
const YOUNG: f64 = 2.1e11;
const POISSON: f64 = 0.3;
const SHEAR_FACTOR: f64 = 0.9;
const TOP_RPM: f64 = 100.0;

fn euler_load() -> f64 {
    PI * PI * YOUNG * common::tube_inertia(OD, ID) / (LENGTH * LENGTH)
}

/// s = EI k² / (β G S).
fn shear_term() -> f64 {
    let k = PI / LENGTH;
    let g = YOUNG / (2.0 * (1.0 + POISSON));
    YOUNG * common::tube_inertia(OD, ID) * k * k / (SHEAR_FACTOR * g * common::tube_area(OD, ID))
}

/// The closed-form ratio f_1(P) / f_1(0).
fn ratio(p: f64) -> f64 {
    (1.0 - p / euler_load() * (1.0 + shear_term())).sqrt()
}

fn case_text(loads: &str, extra: &str) -> String {
    StraightPipe {
        name: "speed_dependent_loads",
        length: LENGTH,
        hole: 10.0,
        od: OD,
        id: ID,
        elements: 40,
        density: 7860.0,
        young_modulus: YOUNG,
        poisson_ratio: POISSON,
        shear_factor: SHEAR_FACTOR,
        constraints: PINNED_ENDS,
        loads,
        extra: &format!(
            "[campbell]\nmodes = 4\nspeeds_rpm = {{ from = 0.0, to = {TOP_RPM}, step = 12.5 }}\n{extra}"
        ),
    }
    .toml()
}

fn parse(text: &str) -> Result<Case, String> {
    Case::from_str_in(text, Path::new("loads.toml"), Path::new(".")).map_err(|e| e.to_string())
}

fn run(text: &str, threads: usize) -> Run {
    let mut run = Run::new(parse(text).expect("valid case")).expect("model");
    run.campbell(Some(threads), &|_, _| {}).expect("campbell");
    run
}

/// Mean frequency of the two lowest modes (the first whirling pair) at each speed.
fn first_pair(run: &Run) -> Vec<(f64, f64)> {
    let c = run.campbell.as_ref().expect("campbell");
    c.speeds
        .iter()
        .map(|s| {
            let mut f: Vec<f64> = s.modes.iter().map(|m| m.frequency_hz).collect();
            f.sort_by(f64::total_cmp);
            (s.speed_rpm, 0.5 * (f[0] + f[1]))
        })
        .collect()
}

#[test]
fn the_frequency_follows_the_euler_load_at_and_between_the_knots() {
    let pe = euler_load();
    let table = format!(
        "wob = {{ rpm = [0.0, {TOP_RPM}], value = [0.0, {:e}] }}\ntob = 0.0",
        0.5 * pe
    );
    let r = run(&case_text(&table, ""), 2);
    let knots = &r.load_knots;
    assert_eq!(knots.len(), 2);
    // A straight string: no contact, nothing to warn about.
    assert!(
        r.warnings
            .iter()
            .all(|w| !w.si().starts_with("speed-dependent")),
        "{:?}",
        r.warnings
    );
    assert_eq!((knots[0].rpm, knots[0].wob), (0.0, 0.0));
    assert_eq!((knots[1].rpm, knots[1].wob), (TOP_RPM, 0.5 * pe));
    // The knots' statics: the hook load is the axial force at the top, -WOB.
    assert!(knots[0].hook_load.abs() < 1e-9 * pe);
    assert!(
        (knots[1].hook_load + 0.5 * pe).abs() < 1e-9 * pe,
        "{}",
        knots[1].hook_load
    );
    let pairs = first_pair(&r);
    let f0 = pairs[0].1;
    let eb = PI / (2.0 * LENGTH * LENGTH)
        * (YOUNG * common::tube_inertia(OD, ID) / (7860.0 * common::tube_area(OD, ID))).sqrt();
    assert!(
        (f0 / eb - 1.0).abs() < 1e-3,
        "f1(0) {f0} vs Euler-Bernoulli {eb}"
    );
    let mut worst = (0.0f64, 0.0f64);
    for &(rpm, f) in &pairs {
        let p = 0.5 * pe * rpm / TOP_RPM;
        // An independent run: the constant load P(Ω), its own statics and basis.
        let constant = run(&case_text(&format!("wob = {p:e}\ntob = 0.0"), ""), 2);
        let fc = first_pair(&constant)
            .into_iter()
            .find(|x| x.0 == rpm)
            .expect("same speed")
            .1;
        let e_closed = f / f0 / ratio(p) - 1.0;
        let e_constant = f / fc - 1.0;
        println!(
            "{rpm:6.1} rpm: P/P_E = {:.4}, f = {f:.7} Hz, f/f0 = {:.7}, closed form {:.7} \
             ({e_closed:+.2e}); constant-load run {fc:.7} Hz ({e_constant:+.2e})",
            p / pe,
            f / f0,
            ratio(p)
        );
        worst.0 = worst.0.max(e_closed.abs());
        worst.1 = worst.1.max(e_constant.abs());
        assert!(e_closed.abs() < 1e-6, "{rpm} rpm: {e_closed:e}");
        assert!(e_constant.abs() < 1e-9, "{rpm} rpm: {e_constant:e}");
    }
    println!(
        "worst error against the closed form {:.2e}, against the constant-load runs {:.2e}",
        worst.0, worst.1
    );
}

#[test]
fn a_table_of_equal_values_is_exactly_the_constant_load() {
    let wob = 0.3 * euler_load();
    let constant = run(&case_text(&format!("wob = {wob:e}\ntob = 500.0"), ""), 2);
    let table = run(
        &case_text(
            &format!(
                "wob = {{ rpm = [0.0, 40.0, {TOP_RPM}], value = [{wob:e}, {wob:e}, {wob:e}] }}\n\
                 tob = {{ rpm = [0.0, 200.0], value = [500.0, 500.0] }}"
            ),
            "",
        ),
        2,
    );
    assert_eq!(table.load_knots.len(), 3);
    let (a, b) = (
        constant.campbell.as_ref().expect("campbell"),
        table.campbell.as_ref().expect("campbell"),
    );
    assert_eq!(
        drillstring::report::csv::campbell(a),
        drillstring::report::csv::campbell(b)
    );
    assert_eq!(
        drillstring::report::csv::critical_speeds(a),
        drillstring::report::csv::critical_speeds(b)
    );
    assert!(!a.critical_speeds.is_empty());
}

#[test]
fn the_campbell_output_is_the_same_on_one_and_two_threads() {
    let pe = euler_load();
    let table = format!(
        "wob = {{ rpm = [0.0, 50.0, {TOP_RPM}], value = [0.0, {:e}, {:e}] }}\n\
         tob = {{ rpm = [0.0, {TOP_RPM}], value = [0.0, 800.0] }}",
        0.4 * pe,
        0.2 * pe
    );
    let one = run(&case_text(&table, ""), 1);
    let two = run(&case_text(&table, ""), 2);
    let text = |r: &Run| drillstring::report::csv::campbell(r.campbell.as_ref().expect("campbell"));
    assert_eq!(text(&one), text(&two));
    assert_eq!(one.load_knots, two.load_knots);
}

fn assert_refused(loads: &str, extra: &str, words: &[&str]) {
    let message = match parse(&case_text(loads, extra)) {
        Err(e) => e,
        Ok(_) => panic!("accepted: {loads} {extra}"),
    };
    assert!(message.starts_with("loads.toml: "), "{message}");
    assert!(!message.contains('\n'), "one line: {message}");
    for w in words {
        assert!(message.contains(w), "'{w}' not in: {message}");
    }
}

#[test]
fn every_bad_table_is_one_line_naming_its_key() {
    let ok = "rpm = [0.0, 100.0], value = [1.0, 2.0]";
    assert!(parse(&case_text(&format!("wob = {{ {ok} }}"), "")).is_ok());
    assert_refused(
        "wob = { rpm = [0.0, 100.0], value = [1.0] }",
        "",
        &["loads.wob.value", "1 values for 2 rpm"],
    );
    assert_refused(
        "tob = { rpm = [0.0, 100.0, 100.0], value = [1.0, 2.0, 3.0] }",
        "",
        &["loads.tob.rpm", "increase"],
    );
    assert_refused(
        "tob = { rpm = [100.0, 0.0], value = [1.0, 2.0] }",
        "",
        &["loads.tob.rpm", "increase"],
    );
    assert_refused(
        "wob = { rpm = [0.0, 100.0], value = [1.0, nan] }",
        "",
        &["loads.wob.value[2]"],
    );
    assert_refused(
        "wob = { rpm = [0.0, inf], value = [1.0, 2.0] }",
        "",
        &["loads.wob.rpm[2]"],
    );
    assert_refused(
        "wob = { rpm = [0.0, 100.0], value = [1.0, -2.0] }",
        "",
        &["loads.wob.value[2]"],
    );
    assert_refused(
        "wob = { rpm = [0.0], value = [1.0] }",
        "",
        &["loads.wob.rpm", "two points"],
    );
    assert_refused(
        "wob = { rpm = [0.0, 100.0] }",
        "",
        &["loads.wob.value", "missing"],
    );
    assert_refused(
        "wob = { rpm = [0.0, 100.0], value = [1.0, 2.0], step = 1 }",
        "",
        &["loads.wob.step"],
    );
    assert_refused(
        "wob = { rpm = [0.0, 100.0], value = [1.0, \"x\"] }",
        "",
        &["loads.wob.value[2]"],
    );
    assert_refused("wob = \"heavy\"", "", &["loads.wob"]);
    // The sweep (0 to 100 rpm) outside a table.
    assert_refused(
        "wob = { rpm = [0.0, 80.0], value = [1.0, 2.0] }",
        "",
        &["loads.wob.rpm", "87.5 rpm", "outside"],
    );
    assert_refused(
        "tob = { rpm = [10.0, 200.0], value = [1.0, 2.0] }",
        "",
        &["loads.tob.rpm", "0 rpm", "outside"],
    );
    // Units: a force where a torque is due, a length where a speed is due.
    assert_refused(
        "tob = { rpm = [0.0, 100.0], value = [\"1 kN\", \"2 kN\"] }",
        "",
        &["loads.tob.value[1]"],
    );
    assert_refused(
        "wob = { rpm = [\"0 m\", \"100 m\"], value = [1.0, 2.0] }",
        "",
        &["loads.wob.rpm[1]"],
    );
    // Too many coordinates for the common basis: 501 distinct loads × 4 modes.
    let rpm: Vec<String> = (0..=500).map(|k| format!("{:?}", 0.2 * k as f64)).collect();
    let value: Vec<String> = (0..=500).map(|k| format!("{:?}", k as f64)).collect();
    assert_refused(
        &format!(
            "wob = {{ rpm = [{}], value = [{}] }}",
            rpm.join(", "),
            value.join(", ")
        ),
        "",
        &["loads", "2004 coordinates"],
    );
    // The map sets the WOB itself (docs/speed-dependent-loads.md).
    assert_refused(
        &format!("wob = {{ {ok} }}"),
        "[map]\nwob = [1.0, 2.0]",
        &["map.wob"],
    );
}

#[test]
fn a_table_with_units_is_converted() {
    let case = parse(&case_text(
        "wob = { rpm = [0.0, 100.0], value = [\"1 kN\", \"2 kN\"] }\n\
         tob = { rpm = [0.0, 100.0], value = [\"1 kN.m\", \"3 kN.m\"] }",
        "",
    ))
    .expect("valid");
    let s = case.speed_loads.expect("tables");
    assert_eq!(s.knot_rpm(), vec![0.0, 100.0]);
    assert_eq!((s.knots[1].wob, s.knots[1].tob), (2000.0, 3000.0));
    assert_eq!((case.loads.wob, case.loads.tob), (1000.0, 1000.0));
    // Bare numbers in the case's system: metric forces in kN, torques in kN.m.
    let case = parse(&case_text(
        "wob = { rpm = [0.0, 100.0], value = [10.0, 20.0] }\n\
         tob = { rpm = [0.0, 100.0], value = [1.5, 3.0] }",
        "[units]\nsystem = \"metric\"",
    ))
    .expect("valid");
    let s = case.speed_loads.expect("tables");
    assert_eq!((s.knots[1].wob, s.knots[1].tob), (20000.0, 3000.0));
    // The union of two tables' rpm where both are defined, and the loads there.
    let case = parse(&case_text(
        "wob = { rpm = [0.0, 50.0, 150.0], value = [0.0, 100.0, 300.0] }\n\
         tob = { rpm = [0.0, 100.0, 120.0], value = [10.0, 20.0, 40.0] }",
        "",
    ))
    .expect("valid");
    let s = case.speed_loads.expect("tables");
    assert_eq!(s.knot_rpm(), vec![0.0, 50.0, 100.0, 120.0]);
    let wob: Vec<f64> = s.knots.iter().map(|k| k.wob).collect();
    let tob: Vec<f64> = s.knots.iter().map(|k| k.tob).collect();
    assert_eq!(wob, vec![0.0, 100.0, 200.0, 240.0]);
    assert_eq!(tob, vec![10.0, 15.0, 20.0, 40.0]);
}

/// The interpolation error where the static shape changes between knots (contacts,
/// curvature): `cases/paper_s_well_speed_loads.toml` (knots 0, 300, 600 rpm). At the
/// middle of each interval the interpolated reduced `K1` is compared with the projection,
/// on the same common basis, of `K1` of the statics solved at the interpolated loads
/// themselves: the matrices, and the ten lowest frequencies of `sym(k) q = w² m q` (the
/// basis pencil at rest; `m` = I, the basis being M-orthonormal). Asserted: at a knot
/// both are the same solve (difference below rounding, 1e-9 on a frequency of 0.02 Hz
/// through a square root); between knots the contact set changes (2 nodes between 0 and
/// 300 rpm, 1 between 300 and 600), and the run warns about both intervals. The error
/// between knots is measured, not bounded: it is the one limit of the method
/// (docs/speed-dependent-loads.md gives the numbers: 1.7 at 150 rpm, where one of the
/// lowest pairs stiffens by a wall contact that half a contact stiffness misrepresents).
#[test]
fn between_knots_on_the_s_well_the_interpolation_error_is_measured() {
    use drillstring::linalg::projection::RowBasis;
    use drillstring::modal::system::SystemMatrices;
    use faer::{Mat, Side};
    let case = Case::from_file(Path::new("cases/paper_s_well_speed_loads.toml")).expect("case");
    let speed_loads = case.speed_loads.clone().expect("tables");
    let mut r = Run::new(case).expect("model");
    r.modal().expect("modal");
    let warned: Vec<String> = r
        .warnings
        .iter()
        .map(|w| w.si())
        .filter(|w| w.starts_with("speed-dependent loads: between the knots"))
        .collect();
    println!("{warned:#?}");
    assert_eq!(warned.len(), 2);
    assert!(warned[0].contains("0 and 300 rpm") && warned[1].contains("300 and 600 rpm"));
    let (basis, reduced) = (
        r.basis.as_ref().expect("basis"),
        r.reduced.as_ref().expect("reduced"),
    );
    let rows = RowBasis::new(&basis.vectors);
    let lowest = |k: &Mat<f64>| -> Vec<f64> {
        let n = k.nrows();
        let sym = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (k[(i, j)] + k[(j, i)]));
        let eig = sym.self_adjoint_eigen(Side::Lower).expect("eigen");
        (0..10)
            .map(|j| eig.S()[j].abs().sqrt() / (2.0 * PI))
            .collect()
    };
    let knot_frequencies: Vec<Vec<f64>> = speed_loads
        .knots
        .iter()
        .map(|k| {
            let omega = k.rpm * PI / 30.0;
            let (_, stiffness) = reduced.at_speed(omega);
            lowest(&Mat::<f64>::from_fn(
                stiffness.nrows(),
                stiffness.ncols(),
                |i, j| stiffness[(i, j)] - omega * omega * reduced.fluid_stiffness[(i, j)],
            ))
        })
        .collect();
    for (rpm, interval) in [(300.0, 1), (150.0, 0), (450.0, 1)] {
        let (wob, tob) = (
            speed_loads
                .wob
                .as_ref()
                .and_then(|t| t.at(rpm))
                .expect("wob"),
            speed_loads
                .tob
                .as_ref()
                .and_then(|t| t.at(rpm))
                .expect("tob"),
        );
        let mut at_load = r.model.case.clone();
        at_load.loads.wob = wob;
        at_load.loads.tob = tob;
        let st =
            drillstring::statics::solve(&at_load, &r.model.mesh, &r.model.dofs).expect("statics");
        let exact_k = rows.project(&SystemMatrices::new(&r.model, &st).stiffness);
        // k(Ω) less the fluid's Ω² K_fe: the interpolated K1.
        let omega = rpm * PI / 30.0;
        let (_, k) = reduced.at_speed(omega);
        let k = Mat::<f64>::from_fn(k.nrows(), k.ncols(), |i, j| {
            k[(i, j)] - omega * omega * reduced.fluid_stiffness[(i, j)]
        });
        let diff = (&k - &exact_k).norm_l2() / exact_k.norm_l2();
        let (fi, fe) = (lowest(&k), lowest(&exact_k));
        let error = fi
            .iter()
            .zip(&fe)
            .map(|(a, b)| (a / b - 1.0).abs())
            .fold(0.0, f64::max);
        let change = knot_frequencies[interval]
            .iter()
            .zip(&knot_frequencies[interval + 1])
            .map(|(a, b)| (a / b - 1.0).abs())
            .fold(0.0, f64::max);
        println!(
            "{rpm} rpm (WOB {wob} N, TOB {tob} N.m): |k_interp - k_exact| / |k_exact| = \
             {diff:.2e}; ten lowest frequencies at rest {:.5?} Hz, worst error {error:.2e} \
             (change across the interval {change:.2e})",
            fe
        );
        println!(
            "    interpolated {fi:.5?} Hz; knots {:.5?} and {:.5?} Hz",
            knot_frequencies[interval],
            knot_frequencies[interval + 1]
        );
        if rpm == 300.0 {
            assert!(diff < 1e-12 && error < 1e-9, "a knot: {diff:e} {error:e}");
        }
    }
}

/// `loads.csv` and the summary keys, from the `static` command on: one row a knot, the
/// hook load of the pinned column being −WOB (the axial force at the top of a weightless
/// straight column) and the torque TOB.
#[test]
fn loads_csv_lists_every_knot_with_its_statics() {
    use drillstring::report::outputs::{Command, Options, Outputs};
    let pe = euler_load();
    let table = format!(
        "wob = {{ rpm = [0.0, 50.0, {TOP_RPM}], value = [0.0, {:e}, {:e}] }}\n\
         tob = {{ rpm = [0.0, {TOP_RPM}], value = [0.0, 800.0] }}",
        0.4 * pe,
        0.2 * pe
    );
    let run = Run::new(parse(&case_text(&table, "")).expect("valid")).expect("model");
    let out = Outputs::execute(run, Command::Static, Options::default(), None, &|_, _| {})
        .expect("static");
    let text = out.file("loads.csv").expect("loads.csv");
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("speed_rpm,wob,tob,hook_load,surface_torque,max_contact_force,buckled")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .take(6)
                .map(|x| x.parse::<f64>().expect("number"))
                .collect()
        })
        .collect();
    assert_eq!(rows.len(), 3);
    for (row, (rpm, wob, tob)) in rows.iter().zip([
        (0.0, 0.0, 0.0),
        (50.0, 0.4 * pe, 400.0),
        (TOP_RPM, 0.2 * pe, 800.0),
    ]) {
        assert_eq!((row[0], row[1], row[2]), (rpm, wob, tob));
        assert!(
            (row[3] + wob).abs() < 1e-9 * pe,
            "hook load {} for WOB {wob}",
            row[3]
        );
        assert!(
            (row[4] - tob).abs() < 1e-9 * 800.0,
            "surface torque {} for TOB {tob}",
            row[4]
        );
        assert_eq!(row[5], 0.0);
    }
    let summary: serde_json::Value =
        serde_json::from_str(out.file("summary.json").expect("summary")).expect("json");
    assert_eq!(summary["load_knots"], 3);
    assert_eq!(summary["load_knots_distinct"], 3);
    assert_eq!(
        summary["load_knots_speed_rpm"],
        serde_json::json!([0.0, 100.0])
    );
}

/// The forced response with a WOB table: at every speed the full model's response equals
/// that of a constant-load run at the speed's own load (see the header).
#[test]
fn the_forced_response_takes_each_speed_own_load() {
    let pe = euler_load();
    let excitation = "[damping]\nmass = 0.05\n[[excitations]]\nkind = \"unbalance\"\nat = 10.0\n\
                      mass_eccentricity = 0.01\n[response]\nprobes = [10.0]";
    let table = format!(
        "wob = {{ rpm = [0.0, {TOP_RPM}], value = [0.0, {:e}] }}\ntob = 0.0",
        0.5 * pe
    );
    let mut r = Run::new(parse(&case_text(&table, excitation)).expect("valid")).expect("model");
    let response = r
        .response(Some(2))
        .expect("response")
        .expect("excitations")
        .clone();
    let probe = response.probe_nodes[0];
    let mut worst = 0.0f64;
    for (s, &rpm) in response.speeds_rpm.iter().enumerate() {
        if rpm == 0.0 {
            continue;
        }
        let p = 0.5 * pe * rpm / TOP_RPM;
        let constant = case_text(&format!("wob = {p:e}\ntob = 0.0"), excitation).replace(
            &format!("speeds_rpm = {{ from = 0.0, to = {TOP_RPM}, step = 12.5 }}"),
            &format!("speeds_rpm = [{rpm:?}]"),
        );
        let mut c = Run::new(parse(&constant).expect("valid")).expect("model");
        let expected = c.response(Some(2)).expect("response").expect("excitations");
        let (a, b) = (
            response.harmonics[s][0].amplitudes.lateral[probe],
            expected.harmonics[0][0].amplitudes.lateral[probe],
        );
        let e = a / b - 1.0;
        println!(
            "{rpm:6.1} rpm: P/P_E = {:.4}, orbit {a:.6e} m, constant-load run {b:.6e} m ({e:+.1e})",
            p / pe
        );
        worst = worst.max(e.abs());
        assert!(e.abs() < 1e-9, "{rpm} rpm: {a} vs {b}");
    }
    println!("worst {worst:.1e}");
    // The reduced model on the common basis, with the interpolated reduced stiffness,
    // converges to the full one as the basis grows: its error at every speed with 12
    // modes a knot is under a fifth of that with 4 (the truncated modes are those the
    // mid-span unbalance drives next, n = 3, 5, ...; docs/forced-response.md's
    // convergence table shows the same order for a constant load).
    let reduced_error = |modes: usize| -> Vec<f64> {
        let text = case_text(&table, &format!("{excitation}\nmodel = \"reduced\""))
            .replace("modes = 4", &format!("modes = {modes}"));
        let mut rr = Run::new(parse(&text).expect("valid")).expect("model");
        let reduced = rr
            .response(Some(2))
            .expect("response")
            .expect("excitations");
        (1..reduced.speeds_rpm.len())
            .map(|s| {
                reduced.harmonics[s][0].amplitudes.lateral[probe]
                    / response.harmonics[s][0].amplitudes.lateral[probe]
                    - 1.0
            })
            .collect()
    };
    let (coarse, fine) = (reduced_error(4), reduced_error(12));
    for (s, (a, b)) in coarse.iter().zip(&fine).enumerate() {
        println!(
            "{:6.1} rpm: reduced against full, 4 modes a knot {a:+.1e}, 12 modes {b:+.1e}",
            response.speeds_rpm[s + 1]
        );
        assert!(
            b.abs() < 0.2 * a.abs(),
            "{} rpm: {a:e} then {b:e}",
            response.speeds_rpm[s + 1]
        );
    }
}

/// `[map] wob` with a TOB table against rpm: each map point is the single run with that
/// (constant) WOB and the TOB table, to the bit (the map's own reference,
/// `tests/integration/operating_map.rs`).
#[test]
fn a_map_with_a_tob_table_is_the_single_runs_at_each_wob() {
    let pe = euler_load();
    let tob = format!("tob = {{ rpm = [0.0, {TOP_RPM}], value = [0.0, 2000.0] }}");
    let wobs = [0.0, 0.3 * pe];
    let map_case = parse(&case_text(
        &tob,
        &format!("[map]\nwob = [{:e}, {:e}]", wobs[0], wobs[1]),
    ))
    .expect("valid");
    let map = drillstring::map::operating_map(&map_case, 2).expect("map");
    for &wob in &wobs {
        let single = run(&case_text(&format!("wob = {wob:e}\n{tob}"), ""), 2);
        let c = single.campbell.as_ref().expect("campbell");
        let rows: Vec<_> = map.rows.iter().filter(|r| r.wob == wob).collect();
        assert_eq!(rows.len(), c.speeds.len());
        for (row, speed) in rows.iter().zip(&c.speeds) {
            let growth = speed
                .modes
                .iter()
                .filter(|m| !m.rigid)
                .map(|m| m.growth_rate)
                .fold(f64::NEG_INFINITY, f64::max);
            assert_eq!(row.speed_rpm, speed.speed_rpm);
            assert_eq!(
                row.max_growth_rate, growth,
                "WOB {wob} at {} rpm",
                row.speed_rpm
            );
        }
        assert_eq!(single.load_knots.len(), 2);
    }
}

//! Running one generated case of the robustness suite and judging the outcome
//! (`tests/integration/robustness.rs` lists the checks and their tolerances).
//!
//! A case runs in a child process under `catch_unwind`, so that a panic (or an abort) is
//! an outcome and a hang is killed after [`HANG_LIMIT`] without stopping the suite.

use drillstring::campbell::{self, Campbell};
use drillstring::case::Case;
use drillstring::map::MapError;
use drillstring::pipeline::Run;
use drillstring::report::csv;
use drillstring::report::json::Summary;
use drillstring::statics::{self, StaticError};
use drillstring::Error;
use std::io::Read as _;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// A case slower than this is flagged slow (s).
pub const SLOW_LIMIT: f64 = 10.0;

/// A case still running after this is a hang: its process is killed (the full suite;
/// the CI sample kills at [`SAMPLE_HANG_LIMIT`] to keep its time).
pub const HANG_LIMIT: Duration = Duration::from_secs(30);
pub const SAMPLE_HANG_LIMIT: Duration = Duration::from_secs(11);

/// Onsets on the two grids agree within this (rpm): the refinement between grid speeds
/// brackets a sign change of the growth rate to a thousandth of the step or better.
pub const ONSET_TOLERANCE_RPM: f64 = 0.01;

/// Largest `|f - order rpm / 60| / f` of a listed critical speed, by the row's own
/// numbers (issue 26: each crossing is refined by Brent's method to 1e-11 of f).
pub const CRITICAL_RESIDUAL: f64 = 1e-9;

/// Critical speeds on the two grids agree within this (rpm): each is the zero of one
/// continuous root, refined to about 1e-11 rpm (issue 26's requirement is 1e-6).
pub const CRITICAL_GRID_TOLERANCE_RPM: f64 = 1e-6;

/// Largest penetration into the wall with the paper's contact law (m) that passes
/// silently: k_c = 1e7 N/m carries 10 kN (a heavy collar span in a dogleg) at 1 mm, so a
/// few mm is a wall that holds. Beyond it the run must say so: the program's own warning
/// (`statics::penetration_warning`, at the same 5 mm) naming the node and its force, and
/// the force must be the law's at that penetration (`Kc(G) G` and its tail), i.e. the depth is the
/// law's compliance under the node's load and not a node the solver let through the
/// wall. Seeds 279 and 348 (7 km strings in a build on 28.5 m elements: node forces
/// T κ L of 53 and 117 kN) are that: halving the elements of 348 gives 11.7, 6.1 and
/// 3.2 mm (docs/robustness.md).
pub const PENETRATION_LIMIT_M: f64 = 5e-3;

/// Relative force residual `|R| / |F_s|` below which the statics accept an equilibrium
/// (docs/case-format.md, `[static]`), unless the round-off floor of the residual
/// (`StaticSolution::residual_floor`) is above it.
pub const STATIC_RESIDUAL: f64 = 1e-7;

/// The knot-perturbation check runs on the seeds that are multiples of this (it solves
/// the statics and basis of three knots and two more Campbell sweeps).
pub const KNOT_PERTURBATION_EVERY: u64 = 5;

/// The knot-perturbation check runs where `modes³ × speeds` is at most this (the common
/// basis of three knots is up to three times as wide, and the dense eigenproblem costs
/// its cube: a 27th of the generator's bound) and on strings of at most
/// [`KNOT_PERTURBATION_ELEMENTS`] elements (it solves six statics), so that it adds a few
/// seconds to a case at most and the CI sample's cases stay within its kill limit.
pub const KNOT_PERTURBATION_COST: f64 = 7.4e4;
pub const KNOT_PERTURBATION_ELEMENTS: usize = 1000;

/// How far (relative) the basis frequencies and the Campbell roots may move when one knot of
/// the WOB table moves by one ulp: ten times the case's `[static] tolerance`, at least
/// 1e-7. The knots' statics stop within their tolerance or at their round-off floor (an
/// input an ulp away moves the S well example's results by 9e-9 with a tolerance of
/// 1e-8: tests/integration/continuity_in_the_loads.rs); a discontinuity (a basis choice or
/// contact set flipping) moves them by far more (1e-6 to 1e-4 in issue 26).
pub fn knot_perturbation_limit(static_tolerance: f64) -> f64 {
    (10.0 * static_tolerance).max(1e-7)
}

/// What can go wrong with a case.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Check {
    /// The run panicked.
    NoPanic,
    /// The run took longer than [`SLOW_LIMIT`] (or never ended).
    NoHang,
    /// An error's message is one line naming a cause.
    OneLineError,
    /// A valid case is solved: no solver failure (Newton, eigensolver, Sturm count).
    Solved,
    /// Static force residual (relative to the loads) at or below the acceptance of the
    /// statics, the larger of [`STATIC_RESIDUAL`] and the solution's round-off floor
    /// (`residual_floor`: a string sagging metres with no wall). The case's `[static] tolerance` bounds the relative
    /// displacement correction, not the residual (docs/case-format.md, MODEL.md §6).
    StaticResidual,
    /// The Sturm count equals the number of basis modes (rigid ones included).
    SturmCount,
    /// No NaN or infinity in any result or output text.
    Finite,
    /// Max penetration within [`PENETRATION_LIMIT_M`] with the paper's contact law.
    Penetration,
    /// The instability onset is the same on the case's grid and on the halved grid.
    GridIndependentOnset,
    /// The hook load is the tension along the string's axis at the top (MODEL.md §12).
    HookLoad,
    /// Every critical speed on its line: `|f - order rpm / 60| < 1e-9 f` by the row's own
    /// numbers, on the case's grid and on the halved grid.
    CriticalSpeedOnLine,
    /// The critical speeds (order, rpm) are the same on the case's grid and on the halved
    /// grid, to [`CRITICAL_GRID_TOLERANCE_RPM`].
    GridIndependentCriticalSpeeds,
    /// The same with the track of each critical speed: the label is the grid tracker's
    /// (NC2O between consecutive grid speeds), which at a veering can depend on the grid.
    GridIndependentCriticalTracks,
    /// Compression family: every operation converged (residual within the acceptance),
    /// or ended in a lock-up the continuation located, or loads nothing holds.
    Converged,
    /// Compression family: no element whose axial force is a tension is buckled.
    TensionNotBuckled,
    /// Compression family: the surface torque of a rotating operation is at least its
    /// torque at the bit.
    TorqueAtLeastTob,
    /// Compression family: the `friction_force` column of `static_nodes.csv` sums to
    /// `Σ μ N` (every contact carries its whole friction).
    FrictionColumn,
    /// Compression family: pick-up minus slack-off hook load is the axial friction of
    /// both (`compression::DRAG_RELATIVE`).
    DragIsFriction,
    /// Compression family: where nothing is buckled the stiff string's hook load is the
    /// soft string's within `compression::STIFF_SOFT_RELATIVE`.
    StiffNearSoft,
    /// Compression family: each static solve under `compression::SOLVE_SECONDS`.
    SolveTime,
    /// With the WOB made a table against rpm, moving one knot by one ulp moves the basis
    /// frequencies and the Campbell roots at the grid speeds by at most [`knot_perturbation_limit`] (issue 26
    /// item 3; on every [`KNOT_PERTURBATION_EVERY`]-th seed).
    KnotPerturbation,
}

impl Check {
    pub const ALL: [Check; 14] = [
        Check::NoPanic,
        Check::NoHang,
        Check::OneLineError,
        Check::Solved,
        Check::StaticResidual,
        Check::SturmCount,
        Check::Finite,
        Check::Penetration,
        Check::GridIndependentOnset,
        Check::HookLoad,
        Check::CriticalSpeedOnLine,
        Check::GridIndependentCriticalSpeeds,
        Check::GridIndependentCriticalTracks,
        Check::KnotPerturbation,
    ];

    /// The checks of the compression family (`compression::judge`).
    pub const COMPRESSION: [Check; 11] = [
        Check::NoPanic,
        Check::NoHang,
        Check::OneLineError,
        Check::Converged,
        Check::Finite,
        Check::TensionNotBuckled,
        Check::TorqueAtLeastTob,
        Check::FrictionColumn,
        Check::DragIsFriction,
        Check::StiffNearSoft,
        Check::SolveTime,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Check::Converged => "converged, or lock-up / a clear error",
            Check::TensionNotBuckled => "no element in tension buckled",
            Check::TorqueAtLeastTob => "surface torque >= TOB when rotating",
            Check::FrictionColumn => "friction_force column sums to Σ μ N",
            Check::DragIsFriction => "pick-up - slack-off = axial friction of both",
            Check::StiffNearSoft => "stiff hook load near the soft one where nothing buckles",
            Check::SolveTime => "each static solve <= 5 s",
            Check::NoPanic => "no panic",
            Check::NoHang => "no hang (<= 10 s)",
            Check::OneLineError => "one-line error",
            Check::Solved => "valid case solved (no solver failure)",
            Check::StaticResidual => "static residual <= tolerance",
            Check::SturmCount => "Sturm count = basis size",
            Check::Finite => "no NaN/inf",
            Check::Penetration => {
                "penetration <= 5 mm, or warned as the law's compliance (paper's contact law)"
            }
            Check::GridIndependentOnset => "onset independent of the speed grid",
            Check::HookLoad => "hook load = axial tension at the top",
            Check::CriticalSpeedOnLine => "critical speeds on their line (|f - k rpm/60| < 1e-9 f)",
            Check::GridIndependentCriticalSpeeds => {
                "critical speeds (order, rpm) independent of the speed grid"
            }
            Check::GridIndependentCriticalTracks => {
                "critical speeds' tracks independent of the speed grid"
            }
            Check::KnotPerturbation => "results continuous in a load knot (one ulp)",
        }
    }
}

/// One failed check.
#[derive(Clone, Debug)]
pub struct Failure {
    pub check: Check,
    pub message: String,
}

/// The outcome of one case.
#[derive(Clone, Debug)]
pub struct CaseResult {
    pub seed: u64,
    pub description: String,
    pub seconds: f64,
    /// The error's message when the pipeline returned one.
    pub error: Option<String>,
    pub failures: Vec<Failure>,
    /// Seconds a stage, as `static 0.12, ...`.
    pub stages: String,
}

impl CaseResult {
    pub fn failed(&self, checks: &[Check]) -> Vec<&Failure> {
        self.failures
            .iter()
            .filter(|f| checks.contains(&f.check))
            .collect()
    }
}

/// Env var that makes `robustness_child` judge one seed and print its result.
pub const CHILD_SEED: &str = "ROBUSTNESS_CHILD_SEED";

/// Env var naming the family of the child's seed (`compression`; else the mixed one).
pub const CHILD_FAMILY: &str = "ROBUSTNESS_CHILD_FAMILY";

/// The two generators: the mixed one (`generator::generate`: drilling strings and
/// rotors, the whole pipeline) and the compression family (`generator::compression`:
/// the statics of every operation, `compression::judge`), each with its own seeds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    Mixed,
    Compression,
}

impl Family {
    fn name(self) -> &'static str {
        match self {
            Family::Mixed => "mixed",
            Family::Compression => "compression",
        }
    }
}

/// Marker of the child's result line on its stdout.
const RESULT_MARK: &str = "ROBUSTNESS-RESULT ";

/// Runs case `seed` in a child process (this test binary, running `robustness_child`):
/// a panic, an abort or a stack overflow is an outcome, and a hang is killed after
/// `kill_after` instead of holding a core for the rest of the suite.
pub fn run_case(seed: u64, description: &str, kill_after: Duration) -> CaseResult {
    run_case_in(Family::Mixed, seed, description, kill_after)
}

/// [`run_case`] for a seed of `family`.
pub fn run_case_in(
    family: Family,
    seed: u64,
    description: &str,
    kill_after: Duration,
) -> CaseResult {
    let clock = Instant::now();
    let mut result = CaseResult {
        seed,
        description: description.to_string(),
        seconds: 0.0,
        error: None,
        failures: Vec::new(),
        stages: String::new(),
    };
    let mut child = Command::new(std::env::current_exe().expect("the test binary"))
        .args([
            "--ignored",
            "--exact",
            "robustness::robustness_child",
            "--nocapture",
            "--test-threads=1",
        ])
        .env(CHILD_SEED, seed.to_string())
        .env(CHILD_FAMILY, family.name())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the child runs");
    let (mut stdout, mut stderr) = (child.stdout.take(), child.stderr.take());
    let out = std::thread::spawn(move || {
        let mut s = String::new();
        if let Some(p) = stdout.as_mut() {
            let _ = p.read_to_string(&mut s);
        }
        s
    });
    let err = std::thread::spawn(move || {
        let mut s = String::new();
        if let Some(p) = stderr.as_mut() {
            let _ = p.read_to_string(&mut s);
        }
        s
    });
    let mut killed = false;
    let status = loop {
        if let Ok(Some(status)) = child.try_wait() {
            break Some(status);
        }
        if clock.elapsed() > kill_after {
            let _ = child.kill();
            let _ = child.wait();
            killed = true;
            break None;
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    result.seconds = clock.elapsed().as_secs_f64();
    let (out, err) = (
        out.join().unwrap_or_default(),
        err.join().unwrap_or_default(),
    );
    let parsed = out
        .lines()
        .find_map(|l| l.find(RESULT_MARK).map(|i| &l[i + RESULT_MARK.len()..]))
        .and_then(|json| serde_json::from_str::<serde_json::Value>(json).ok());
    match (killed, parsed) {
        (true, _) => {
            // The compression family's child says which operation it was solving.
            let last = |mark: &str| {
                out.lines()
                    .filter_map(|l| l.find(mark).map(|i| l[i + mark.len()..].to_string()))
                    .collect::<Vec<_>>()
            };
            let solving = last(super::compression::SOLVING);
            let solved = last(super::compression::SOLVED);
            result.stages = solved.join(", ");
            result.failures.push(Failure {
                check: Check::NoHang,
                message: format!(
                    "still running after {} s (killed){}",
                    kill_after.as_secs(),
                    match solving.last() {
                        Some(op) if solving.len() > solved.len() => format!(" solving {op}"),
                        _ => String::new(),
                    }
                ),
            })
        }
        (false, Some(v)) => {
            result.error = v["error"].as_str().map(str::to_string);
            result.stages = v["stages"].as_str().unwrap_or("").to_string();
            if let Some(seconds) = v["seconds"].as_f64() {
                // The case's own time, without the child's start and the halved-grid
                // run of the grid check.
                result.seconds = seconds;
            }
            for f in v["failures"].as_array().into_iter().flatten() {
                let check = Check::ALL
                    .into_iter()
                    .chain(Check::COMPRESSION)
                    .find(|c| Some(c.name()) == f["check"].as_str())
                    .unwrap_or(Check::NoPanic);
                result.failures.push(Failure {
                    check,
                    message: f["message"].as_str().unwrap_or("").to_string(),
                });
            }
        }
        (false, None) => {
            let panic_line = err
                .lines()
                .skip_while(|l| !l.contains("panicked at"))
                .nth(1)
                .unwrap_or("");
            result.failures.push(Failure {
                check: Check::NoPanic,
                message: format!(
                    "the run died ({}): {}",
                    status.map_or("no status".into(), |s| s.to_string()),
                    if panic_line.is_empty() {
                        err.lines().last().unwrap_or("").to_string()
                    } else {
                        panic_line.to_string()
                    }
                ),
            });
        }
    }
    if result.seconds > SLOW_LIMIT && !result.failures.iter().any(|f| f.check == Check::NoHang) {
        result.failures.push(Failure {
            check: Check::NoHang,
            message: format!("took {:.1} s", result.seconds),
        });
    }
    result
}

/// The child's side: judges case `seed` under `catch_unwind` and prints the result
/// line (the parent reads it).
pub fn child(seed: u64) {
    let compression = std::env::var(CHILD_FAMILY).as_deref() == Ok(Family::Compression.name());
    let case = if compression {
        super::generator::compression(seed)
    } else {
        super::generator::generate(seed)
    };
    let clock = Instant::now();
    let outcome = std::panic::catch_unwind(|| {
        if compression {
            let (error, failures, stages) = super::compression::judge(seed, &case.toml);
            (error, failures, stages, 0.0)
        } else {
            judge(seed, &case.toml)
        }
    });
    let seconds = clock.elapsed().as_secs_f64();
    let value = match outcome {
        Ok((error, failures, stages, check_seconds)) => serde_json::json!({
            "error": error,
            "seconds": seconds - check_seconds,
            "stages": stages,
            "failures": failures
                .iter()
                .map(|f| serde_json::json!({ "check": f.check.name(), "message": f.message }))
                .collect::<Vec<_>>(),
        }),
        Err(payload) => {
            let message = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic with no message".into());
            serde_json::json!({
                "error": null,
                "seconds": seconds,
                "stages": "",
                "failures": [{
                    "check": Check::NoPanic.name(),
                    "message": format!("panicked: {}", first_line(&message)),
                }],
            })
        }
    };
    println!("{RESULT_MARK}{value}");
}

/// `x <= limit`, false for a NaN (so that a NaN fails the check).
pub fn within(x: f64, limit: f64) -> bool {
    x <= limit
}

pub fn first_line(s: &str) -> String {
    s.lines().next().unwrap_or("").to_string()
}

/// The pipeline and every check; returns the error message (if any) and the failures.
/// The case's error, the failed checks, the stages' times, and the seconds spent on the
/// halved-grid run (a check the suite adds: not counted in the case's time).
fn judge(seed: u64, toml: &str) -> (Option<String>, Vec<Failure>, String, f64) {
    let mut failures = Vec::new();
    let file = format!("robust_seed_{seed}.toml");
    let mut run = match pipeline(&file, toml) {
        Ok(run) => run,
        Err(e) => {
            let message = e.to_string();
            if message.contains('\n') || message.trim().len() < 12 || matches!(e, Error::Stage(_)) {
                failures.push(Failure {
                    check: Check::OneLineError,
                    message: format!("error is not one line naming a cause: {message:?}"),
                });
            }
            if is_solver_failure(&e) {
                failures.push(Failure {
                    check: Check::Solved,
                    message: message.clone(),
                });
            }
            return (Some(message), failures, String::new(), 0.0);
        }
    };
    let mut fail = |check: Check, message: String| failures.push(Failure { check, message });
    let (Some(st), Some(basis), Some(c)) = (&run.statics, &run.basis, &run.campbell) else {
        fail(Check::Solved, "a stage returned no result".into());
        return (None, failures, String::new(), 0.0);
    };
    let case = &run.model.case;

    // Static residual against the documented acceptance.
    let acceptance = STATIC_RESIDUAL.max(st.residual_floor);
    if !within(st.residual, acceptance) {
        fail(
            Check::StaticResidual,
            format!(
                "static residual {:.3e} > {acceptance:.1e} (the larger of {STATIC_RESIDUAL:.0e} and the round-off floor {:.1e})",
                st.residual, st.residual_floor
            ),
        );
    }

    // Sturm count: every eigenvalue below the shift is a mode of the basis.
    let size = basis.len() + basis.rigid_modes.len();
    if basis.sturm.1 != size || !basis.sturm.0.is_finite() {
        fail(
            Check::SturmCount,
            format!(
                "Sturm count {} below shift {:e}, basis has {size} modes ({} requested)",
                basis.sturm.1, basis.sturm.0, basis.requested
            ),
        );
    }

    // Finite results.
    let mut bad = Vec::new();
    let mut finite = |what: &str, values: &mut dyn Iterator<Item = f64>| {
        if let Some((i, v)) = values.enumerate().find(|(_, v)| !v.is_finite()) {
            bad.push(format!("{what}[{i}] = {v}"));
        }
    };
    finite("static displacement", &mut st.displacements.iter().copied());
    finite(
        "contact",
        &mut st.contacts.iter().flat_map(|n| {
            [
                n.gap,
                n.normal_force,
                n.friction_force,
                n.friction_torque,
                n.force[0],
                n.force[1],
            ]
        }),
    );
    finite("axial force", &mut st.axial_force.iter().copied());
    finite("torque", &mut st.torque.iter().copied());
    finite(
        "hook load, surface torque, residual, penetration",
        &mut [
            st.hook_load,
            st.surface_torque,
            st.residual,
            st.max_penetration,
        ]
        .into_iter(),
    );
    finite("basis frequency", &mut basis.frequencies_hz().into_iter());
    finite(
        "Campbell mode (f, alpha, zeta)",
        &mut c.speeds.iter().flat_map(|s| {
            s.modes
                .iter()
                .flat_map(|m| [m.frequency_hz, m.growth_rate, m.damping_ratio])
        }),
    );
    finite(
        "critical speed (rpm, Hz)",
        &mut c
            .critical_speeds
            .iter()
            .flat_map(|k| [k.speed_rpm, k.frequency_hz]),
    );
    finite(
        "instability range (from, to)",
        &mut c.instabilities.iter().flat_map(|r| [r.from_rpm, r.to_rpm]),
    );
    let texts = [
        ("mesh_nodes.csv", csv::mesh_nodes(&run.model)),
        ("static_nodes.csv", csv::static_nodes(&run.model, st)),
        ("static_elements.csv", csv::static_elements(&run.model, st)),
        ("modes.csv", csv::modes(basis)),
        ("campbell.csv", csv::campbell(c)),
        ("critical_speeds.csv", csv::critical_speeds(c)),
        ("instability.csv", csv::instability(c)),
    ];
    for (name, text) in &texts {
        if let Some(token) = text
            .split(|ch: char| ch == ',' || ch.is_whitespace())
            .find(|t| is_non_finite_token(t))
        {
            bad.push(format!("{name} holds {token:?}"));
        }
    }
    let json = Summary::new(&run.model, Some(st), Some(basis), Some(c)).to_json();
    match serde_json::from_str::<serde_json::Value>(&json) {
        Ok(value) => {
            if let Some(path) = null_in(&value, "") {
                bad.push(format!("summary.json has null (a NaN or inf) at {path}"));
            }
        }
        Err(e) => bad.push(format!("summary.json does not parse: {e}")),
    }
    if !bad.is_empty() {
        fail(Check::Finite, bad.join("; "));
    }

    // Penetration with the paper's contact law: within the limit, or warned and the
    // law's own compliance under the deepest node's force.
    if case.contact.enabled
        && case.contact.stiffness == 1.0e7
        && case.contact.regularization == 7.0e7
        && !within(st.max_penetration, PENETRATION_LIMIT_M)
    {
        let law = drillstring::fe::contact::ContactLaw {
            stiffness: case.contact.stiffness,
            regularization: case.contact.regularization,
        };
        let deepest = st.contacts.iter().max_by(|a, b| a.gap.total_cmp(&b.gap));
        let explained = deepest.is_some_and(|c| {
            let f = law.force_magnitude(c.gap).0;
            (c.normal_force - f).abs() <= 1e-6 * f
        });
        let warned = run
            .warnings
            .iter()
            .any(|w| w.show(&case.units).starts_with("contact: the string sinks"));
        if !(explained && warned) {
            fail(
                Check::Penetration,
                format!(
                    "max penetration {:.3e} m > {PENETRATION_LIMIT_M} m ({}{})",
                    st.max_penetration,
                    if warned { "warned" } else { "not warned" },
                    if explained {
                        ""
                    } else {
                        ", and not the contact law's force at that depth"
                    }
                ),
            );
        }
    }

    // Hook load: the axial tension at the top, when the top carries the string (its w
    // constrained). The top element's axial force differs from the top reaction by at
    // most that element's own weight along the axis.
    let top_holds = run.model.dofs.free_index[2].is_none();
    if top_holds {
        let top = &run.model.mesh.elements[0];
        let weight = statics::buoyed_weight(case, &top.section).abs() * top.length;
        let tension = st.axial_force[0];
        let allowed = weight + 1e-6 * tension.abs() + 1.0;
        if !within((st.hook_load - tension).abs(), allowed) {
            fail(
                Check::HookLoad,
                format!(
                    "hook load {:.1} N, axial tension at the top {:.1} N (allowed difference {:.1} N, \
                     top inclination {:.1} deg)",
                    st.hook_load,
                    tension,
                    allowed,
                    top.frame[2][2].clamp(-1.0, 1.0).acos().to_degrees()
                ),
            );
        }
    }

    // The instability onset on the halved grid over the same range.
    let onset = c.instability_onset_rpm();
    let grid = case.campbell.speeds_rpm.clone();
    let mut halved = Vec::with_capacity(2 * grid.len());
    for w in grid.windows(2) {
        halved.push(w[0]);
        halved.push(0.5 * (w[0] + w[1]));
    }
    halved.extend(grid.last());
    run.model.case.campbell.speeds_rpm = halved;
    let mut stages: Vec<String> = run
        .timings
        .iter()
        .map(|(name, s)| format!("{name} {s:.2}"))
        .collect();
    let (Some(basis), Some(reduced)) = (&run.basis, &run.reduced) else {
        return (None, failures, stages.join(", "), 0.0);
    };
    let clock = Instant::now();
    match campbell::campbell(&run.model, reduced, basis, 1, &|_, _| {}) {
        Ok(fine) => {
            for (grid, list) in [
                ("case's", &c.critical_speeds),
                ("halved", &fine.critical_speeds),
            ] {
                let off: Vec<String> = list
                    .iter()
                    .filter(|x| {
                        let line = x.order * x.speed_rpm / 60.0;
                        // A NaN is off its line too.
                        let on_line =
                            (x.frequency_hz - line).abs() < CRITICAL_RESIDUAL * x.frequency_hz;
                        !on_line
                    })
                    .map(|x| {
                        format!(
                            "track {} at {:.6} rpm has f = {:.6e} Hz = {:.6} rpm / {}",
                            x.track,
                            x.speed_rpm,
                            x.frequency_hz,
                            60.0 * x.frequency_hz / x.order,
                            60.0
                        )
                    })
                    .collect();
                if !off.is_empty() {
                    failures.push(Failure {
                        check: Check::CriticalSpeedOnLine,
                        message: format!(
                            "{} off their line on the {grid} grid: {}",
                            off.len(),
                            off.join("; ")
                        ),
                    });
                }
            }
            let (unmatched, relabelled) =
                compare_critical(&c.critical_speeds, &fine.critical_speeds);
            if !unmatched.is_empty() {
                failures.push(Failure {
                    check: Check::GridIndependentCriticalSpeeds,
                    message: format!(
                        "{} of {} / {} critical speeds not on both grids: {}",
                        unmatched.len(),
                        c.critical_speeds.len(),
                        fine.critical_speeds.len(),
                        unmatched.join("; ")
                    ),
                });
            }
            if !relabelled.is_empty() {
                failures.push(Failure {
                    check: Check::GridIndependentCriticalTracks,
                    message: format!(
                        "{} critical speeds under another track on the halved grid: {}",
                        relabelled.len(),
                        relabelled.join("; ")
                    ),
                });
            }
            let onset_fine = fine.instability_onset_rpm();
            let same = match (onset, onset_fine) {
                (None, None) => true,
                (Some(a), Some(b)) => (a - b).abs() <= ONSET_TOLERANCE_RPM,
                _ => false,
            };
            if !same {
                failures.push(Failure {
                    check: Check::GridIndependentOnset,
                    message: format!(
                        "onset {} on the case's grid, {} on the halved grid",
                        describe_onset(onset, c),
                        describe_onset(onset_fine, &fine)
                    ),
                });
            }
        }
        Err(e) => failures.push(Failure {
            check: Check::Solved,
            message: format!("the Campbell sweep on the halved grid failed: {e}"),
        }),
    }
    let halved_seconds = clock.elapsed().as_secs_f64();
    stages.push(format!("halved grid {halved_seconds:.2}"));
    let mut extra_seconds = halved_seconds;
    if seed.is_multiple_of(KNOT_PERTURBATION_EVERY)
        && run.model.mesh.elements.len() <= KNOT_PERTURBATION_ELEMENTS
    {
        let mut case = run.model.case.clone();
        case.campbell.speeds_rpm = grid;
        let clock = Instant::now();
        if let Some(message) = knot_perturbation(case) {
            failures.push(Failure {
                check: Check::KnotPerturbation,
                message,
            });
        }
        let seconds = clock.elapsed().as_secs_f64();
        extra_seconds += seconds;
        stages.push(format!("knot perturbation {seconds:.2}"));
    }
    (None, failures, stages.join(", "), extra_seconds)
}

/// The case with its WOB `W` made the table `[W, 0.9 W, 0.8 W]` over the sweep's range,
/// swept (basis and roots at the grid speeds) as it is and with the middle knot one ulp
/// higher: `None` when the two agree within
/// [`knot_perturbation_limit`] (or the check does not apply: no WOB, a one-speed sweep, a
/// wide basis, a string left free to move rigidly), else what moved.
fn knot_perturbation(case: Case) -> Option<String> {
    use drillstring::case::{LoadKnot, LoadTable, SpeedLoads};
    let speeds = &case.campbell.speeds_rpm;
    let (Some(&lo), Some(&hi)) = (speeds.first(), speeds.last()) else {
        return None;
    };
    let wob = case.loads.wob;
    let cost = (case.campbell.modes as f64).powi(3) * speeds.len() as f64;
    if hi <= lo || wob <= 0.0 || cost > KNOT_PERTURBATION_COST {
        return None;
    }
    let mid = 0.5 * (lo + hi);
    let tabled = |middle: f64| {
        let mut c = case.clone();
        let rpm = vec![lo, mid, hi];
        let value = vec![wob, middle, 0.8 * wob];
        c.speed_loads = Some(SpeedLoads {
            knots: rpm
                .iter()
                .zip(&value)
                .map(|(&rpm, &wob)| LoadKnot {
                    rpm,
                    wob,
                    tob: case.loads.tob,
                })
                .collect(),
            wob: Some(LoadTable { rpm, value }),
            tob: None,
        });
        c
    };
    let middle = 0.9 * wob;
    // The basis frequencies and, at every grid speed, the Campbell roots' frequencies in
    // increasing order (the sweep alone: the critical speeds are refined from these roots
    // continuously, and their walks would cost seconds a case).
    let results = |c: Case| -> Result<(Vec<f64>, Vec<Vec<f64>>), Error> {
        let mut run = Run::new(c)?;
        run.modal()?;
        let (Some(basis), Some(reduced)) = (&run.basis, &run.reduced) else {
            return Err(Error::Stage("modal basis"));
        };
        let speeds = &run.model.case.campbell.speeds_rpm;
        let sweep = campbell::sweep(reduced, &basis.energy, speeds, 1, &|_, _| {})?;
        let roots = sweep
            .iter()
            .map(|s| {
                let mut f: Vec<f64> = s.modes.iter().map(|m| m.frequency_hz).collect();
                f.sort_by(f64::total_cmp);
                f
            })
            .collect();
        Ok((basis.frequencies_hz(), roots))
    };
    let a = match results(tabled(middle)) {
        Ok(a) => a,
        Err(e) if !is_solver_failure(&e) => return None,
        Err(e) => return Some(format!("the WOB table's run failed: {e}")),
    };
    let b = match results(tabled(f64::from_bits(middle.to_bits() + 1))) {
        Ok(b) => b,
        Err(e) => return Some(format!("the run with a knot one ulp away failed: {e}")),
    };
    if a.0.len() != b.0.len() {
        return Some(format!(
            "one ulp on the knot at {mid} rpm: basis {} / {} modes",
            a.0.len(),
            b.0.len()
        ));
    }
    // Relative, except for a root below 1e-6 of the largest at its speed (a rigid or
    // diverging root at zero frequency, measured against that scale).
    let rel = |x: f64, y: f64, scale: f64| (x - y).abs() / x.abs().max(y.abs()).max(1e-6 * scale);
    let worst = |x: &[f64], y: &[f64]| {
        let scale = x.iter().chain(y).fold(0.0f64, |m, v| m.max(v.abs()));
        x.iter()
            .zip(y)
            .map(|(&p, &q)| rel(p, q, scale))
            .fold(0.0, f64::max)
    };
    let basis = worst(&a.0, &b.0);
    let (roots, at) =
        a.1.iter()
            .zip(&b.1)
            .zip(&case.campbell.speeds_rpm)
            .map(|((x, y), &rpm)| (worst(x, y), rpm))
            .fold((0.0, 0.0), |m, v| if v.0 > m.0 { v } else { m });
    let limit = knot_perturbation_limit(case.statics.tolerance);
    (basis > limit || roots > limit).then(|| {
        format!(
            "one ulp on the knot at {mid} rpm moved the basis frequencies by {basis:.2e} and \
             the Campbell roots by {roots:.2e} (at {at} rpm; limit {limit:.0e})"
        )
    })
}

/// The critical speeds of `a` (the case's grid) and `b` (the halved grid) matched one to
/// one by order and speed (within [`CRITICAL_GRID_TOLERANCE_RPM`]): those on one grid
/// only (`grid: track@rpm xorder`), and those matched under another track.
fn compare_critical(
    a: &[campbell::CriticalSpeed],
    b: &[campbell::CriticalSpeed],
) -> (Vec<String>, Vec<String>) {
    let mut used = vec![false; b.len()];
    let mut unmatched = Vec::new();
    let mut relabelled = Vec::new();
    let close = |x: &campbell::CriticalSpeed, y: &campbell::CriticalSpeed| {
        x.order == y.order && (x.speed_rpm - y.speed_rpm).abs() <= CRITICAL_GRID_TOLERANCE_RPM
    };
    for x in a {
        // The same track first, then any.
        let found = (0..b.len())
            .find(|&j| !used[j] && close(x, &b[j]) && b[j].track == x.track)
            .or_else(|| (0..b.len()).find(|&j| !used[j] && close(x, &b[j])));
        match found {
            Some(j) => {
                used[j] = true;
                if b[j].track != x.track {
                    relabelled.push(format!(
                        "{:.6} rpm x{}: track {} / {}",
                        x.speed_rpm, x.order, x.track, b[j].track
                    ));
                }
            }
            None => unmatched.push(format!(
                "case's grid: track {} at {:.6} rpm x{}",
                x.track, x.speed_rpm, x.order
            )),
        }
    }
    for (j, y) in b.iter().enumerate() {
        if !used[j] {
            unmatched.push(format!(
                "halved grid: track {} at {:.6} rpm x{}",
                y.track, y.speed_rpm, y.order
            ));
        }
    }
    (unmatched, relabelled)
}

fn describe_onset(onset: Option<f64>, c: &Campbell) -> String {
    match onset {
        None => "none".into(),
        Some(rpm) => {
            let range = c
                .instabilities
                .iter()
                .min_by(|a, b| a.from_rpm.total_cmp(&b.from_rpm))
                .map(|r| {
                    format!(
                        " (track {} {:?} {:.3}-{:.3} rpm{})",
                        r.track,
                        r.kind,
                        r.from_rpm,
                        r.to_rpm,
                        if r.onset_refined { "" } else { ", not refined" }
                    )
                })
                .unwrap_or_default();
            format!("{rpm:.4} rpm{range}")
        }
    }
}

/// The whole pipeline on one thread, as the CLI's `campbell` command runs it.
fn pipeline(file: &str, toml: &str) -> Result<Run, Error> {
    let case = Case::from_str_in(toml, Path::new(file), Path::new("."))?;
    let mut run = Run::new(case)?;
    run.statics()?;
    run.modal()?;
    run.campbell(Some(1), &|_, _| {})?;
    Ok(run)
}

/// A solver that gave up on a case the validation accepted: Newton, the eigensolver,
/// the Sturm check. An input the case checks reject, or loads that nothing holds, are
/// the user's to mend, not failures of the program.
pub fn is_solver_failure(e: &Error) -> bool {
    match e {
        Error::Static(StaticError::Unheld { .. }) => false,
        Error::Static(_)
        | Error::Modal(_)
        | Error::Campbell(_)
        | Error::Response(_)
        | Error::Dynamics(_)
        | Error::Stage(_)
        | Error::LoadKnot { .. }
        | Error::Fatigue(_) => true,
        Error::Map(MapError::NoPoint { source, .. }) => is_solver_failure(source),
        Error::Map(MapError::Pool(_)) => true,
        Error::Map(MapError::NoWob { .. }) => false,
        Error::Case(_) | Error::Mesh(_) | Error::Output(_) | Error::Input(_) => false,
    }
}

pub fn is_non_finite_token(t: &str) -> bool {
    let lower = t.trim_matches('"').to_ascii_lowercase();
    matches!(
        lower.as_str(),
        "nan" | "-nan" | "+nan" | "inf" | "-inf" | "+inf" | "infinity" | "-infinity"
    )
}

/// The path of the first `null` in a JSON value (serde_json writes NaN and inf as
/// null), except `instability_onset_rpm`, which is null for a stable string, and
/// `lock_up`, null when the statics converged.
fn null_in(value: &serde_json::Value, path: &str) -> Option<String> {
    match value {
        serde_json::Value::Null => Some(path.to_string()),
        serde_json::Value::Array(items) => items
            .iter()
            .enumerate()
            .find_map(|(i, v)| null_in(v, &format!("{path}[{i}]"))),
        serde_json::Value::Object(map) => map
            .iter()
            .filter(|(k, _)| !matches!(k.as_str(), "instability_onset_rpm" | "lock_up"))
            .find_map(|(k, v)| null_in(v, &format!("{path}.{k}"))),
        _ => None,
    }
}

//! Judging one case of the compression family (`generator::compression`): every
//! operation of `[static] operations` solved as `drillstring static` solves them, and the
//! checks of `tests/integration/robustness.rs` ("The compression family").
//!
//! The run's own operation goes through `pipeline::Run::statics` (statics and the
//! buckling stage); the others through `torque_drag::solve_operation_from`, each started
//! from the last solution with the same friction angle (`torque_drag::WarmStarts`), as
//! `torque_drag::analyse` does, but keeping each operation's whole static solution (its
//! contacts, for the friction checks) and its own time. Unlike the command, a failure of
//! the first operation does not stop the others: each operation is judged.

use super::checks::{first_line, is_non_finite_token, within, Check, Failure, STATIC_RESIDUAL};
use drillstring::buckling::criteria::State;
use drillstring::buckling::states::{self, ElementState};
use drillstring::case::{Case, Operation};
use drillstring::pipeline::Run;
use drillstring::report::csv;
use drillstring::statics::{StaticError, StaticSolution};
use drillstring::torque_drag::{self, soft_string, WarmStarts};
use drillstring::{Error, Model};
use std::path::Path;
use std::time::Instant;

/// A static solve slower than this is reported (s): issue 25 wants each under 5 s on
/// the developers' machine; not asserted (tests do not assert times).
pub const SOLVE_SECONDS: f64 = 5.0;

/// An element whose axial force is above this tension (N) must not be buckled: a
/// newton of round-off on a force of hundreds of kN is not a compression.
pub const TENSION_MARGIN_N: f64 = 1.0;

/// Relative tolerance of the `friction_force` column's sum against `Σ μ N` (the column
/// is `μ N` node by node, written to 6 significant digits or better).
pub const FRICTION_SUM_TOLERANCE: f64 = 1e-5;

/// Pick-up minus slack-off hook load against the axial friction of both solves:
/// `|ΔH - (Σ|f_a|_out + Σ|f_a|_in)| <= DRAG_RELATIVE (Σ ...) + DRAG_ABSOLUTE_N`.
/// Along a soft string `dT/ds = w cos I ± μ N` holds exactly, so with the bit off bottom
/// in both the difference of the hook loads is the sum of the two friction integrals;
/// in the stiff string the axial equilibrium also carries the curvature times the shear
/// force of the bent string, which differs between the two solves only as their contact
/// forces differ (a few per cent of the drag in a build), and the friction acts along the
/// nodal axis, not the chord of the elements (1 - cos of the element's turn).
pub const DRAG_RELATIVE: f64 = 0.05;
pub const DRAG_ABSOLUTE_N: f64 = 500.0;

/// Stiff against soft hook load where nothing is buckled:
/// `|H_stiff - H_soft| <= STIFF_SOFT_RELATIVE |H_soft| + STIFF_SOFT_ABSOLUTE_N`. The stiff
/// string's bending adds contact force in the doglegs (`EI κ` of the collars and the pipe
/// pressed against the wall), and with it friction the soft string does not have; a build
/// of up to 10 deg/30 m over a km of drill pipe at μ 0.4 gives a few per cent of the hook
/// load (issue 25: "within a few per cent").
pub const STIFF_SOFT_RELATIVE: f64 = 0.05;
pub const STIFF_SOFT_ABSOLUTE_N: f64 = 2000.0;

/// Marks of the child's progress lines on its stdout: the parent names the operation a
/// killed case was solving (`checks::run_case_in`).
pub const SOLVING: &str = "ROBUSTNESS-SOLVING ";
pub const SOLVED: &str = "ROBUSTNESS-SOLVED ";

fn progress(mark: &str, what: &str) {
    use std::io::Write as _;
    println!("{mark}{what}");
    let _ = std::io::stdout().flush();
}

/// One operation's outcome.
struct Solved {
    op: Operation,
    case: Case,
    result: Result<StaticSolution, StaticError>,
    seconds: f64,
    /// The element states of the buckling stage's logic (`buckling::analyse` without the
    /// critical WOB): from the solved geometry where the string is buckled, else from the
    /// closed-form criteria.
    states: Vec<ElementState>,
    soft_hook_load: f64,
}

/// The states `buckling::analyse` gives the elements of `st` (its critical-WOB search
/// left out: the first operation's come from the stage itself).
fn element_states(model: &Model, st: &StaticSolution) -> Vec<ElementState> {
    let mut elements = states::element_states(model, st);
    if let Some(departure) = &st.stability.departure {
        let ranges = states::ranges_of_buckled_shape(model, st, departure);
        states::states_from_geometry(model, st, &ranges, &mut elements);
    }
    elements
}

/// A static error that is an answer, not a failure: lock-up where the continuation found
/// where the string locks (`LockUp` with its numbers), or loads nothing holds.
fn is_clear(e: &StaticError) -> bool {
    matches!(
        e,
        StaticError::LockUp {
            lock_up: Some(_),
            ..
        } | StaticError::Unheld { .. }
    )
}

fn rotating(op: Operation) -> bool {
    matches!(
        op,
        Operation::RotatingOnBottom
            | Operation::RotatingOffBottom
            | Operation::RotatingWhileTripping
    )
}

/// The sum of column `name` of a CSV text (None: no such column or a cell not a number).
fn column_sum(text: &str, name: &str) -> Option<f64> {
    let mut lines = text.lines();
    let header = lines.next()?;
    let i = header.split(',').position(|h| h.trim() == name)?;
    let mut sum = 0.0;
    for line in lines.filter(|l| !l.trim().is_empty()) {
        sum += line.split(',').nth(i)?.trim().parse::<f64>().ok()?;
    }
    Some(sum)
}

/// The case's error, the failed checks and the times of the solves (`op s, ...`).
pub fn judge(seed: u64, toml: &str) -> (Option<String>, Vec<Failure>, String) {
    let mut failures = Vec::new();
    let mut fail = |check: Check, message: String| failures.push(Failure { check, message });
    let file = format!("robust_compression_{seed}.toml");
    let model_error = |e: Error| {
        let message = e.to_string();
        let mut f = Vec::new();
        if message.contains('\n') || message.trim().len() < 12 {
            f.push(Failure {
                check: Check::OneLineError,
                message: format!("error is not one line naming a cause: {message:?}"),
            });
        }
        // The generator writes valid cases only: a rejected one is the generator's bug
        // or the validation's, and is reported.
        f.push(Failure {
            check: Check::Converged,
            message: format!("the case was rejected: {}", first_line(&message)),
        });
        (Some(message), f, String::new())
    };
    let case = match Case::from_str_in(toml, Path::new(&file), Path::new(".")) {
        Ok(case) => case,
        Err(e) => return model_error(e.into()),
    };
    let mut run = match Run::new(case) {
        Ok(run) => run,
        Err(e) => return model_error(e),
    };

    // The run's own operation, as `drillstring static` solves it; its time is the
    // statics' lap (the buckling stage after it is timed apart).
    progress(SOLVING, run.model.case.statics.operation.name());
    let clock = Instant::now();
    let mut first = Some(run.statics().cloned());
    let buckling_seconds: f64 = run
        .timings
        .iter()
        .filter(|(n, _)| *n == "buckling")
        .map(|(_, s)| s)
        .sum();
    let first_seconds = clock.elapsed().as_secs_f64() - buckling_seconds;
    progress(
        SOLVED,
        &format!(
            "{} {first_seconds:.2}",
            run.model.case.statics.operation.name()
        ),
    );
    let model = &run.model;
    let mut warm = WarmStarts::default();
    let mut solved: Vec<Solved> = Vec::new();
    for &op in &model.case.statics.operations {
        let case = torque_drag::case_for(&model.case, op);
        let (result, seconds) = if op == model.case.statics.operation {
            let result = match first.take() {
                Some(Ok(st)) => Ok(st),
                Some(Err(Error::Static(e))) => Err(e),
                Some(Err(e)) => {
                    fail(Check::Converged, format!("{}: {e}", op.name()));
                    continue;
                }
                None => torque_drag::solve_operation(&case, &model.mesh),
            };
            (result, first_seconds)
        } else {
            progress(SOLVING, op.name());
            let clock = Instant::now();
            let result = torque_drag::solve_operation_from(
                &case,
                &model.mesh,
                warm.start(&case, &model.mesh),
            );
            let seconds = clock.elapsed().as_secs_f64();
            progress(SOLVED, &format!("{} {seconds:.2}", op.name()));
            (result, seconds)
        };
        let mut op_model = model.clone();
        op_model.case = case.clone();
        let states = match (&result, op == model.case.statics.operation, &run.buckling) {
            (Ok(_), true, Some(b)) => b.elements.clone(),
            (Ok(st), _, _) => element_states(&op_model, st),
            (Err(_), _, _) => Vec::new(),
        };
        if let Ok(st) = &result {
            warm.keep(&case, &model.mesh, st);
        }
        let soft_hook_load = soft_string::solve(&case, &model.well, &model.mesh).hook_load;
        solved.push(Solved {
            op,
            case,
            result,
            seconds,
            states,
            soft_hook_load,
        });
    }

    let mut error = None;
    for s in &solved {
        let name = s.op.name();
        let st = match &s.result {
            Ok(st) => st,
            Err(e) => {
                let message = e.to_string();
                if message.contains('\n') || message.trim().len() < 12 {
                    fail(
                        Check::OneLineError,
                        format!("{name}: error is not one line naming a cause: {message:?}"),
                    );
                }
                if !is_clear(e) {
                    fail(
                        Check::Converged,
                        format!("{name}: {}", first_line(&message)),
                    );
                }
                if let Some(l) = e.lock_up() {
                    let (wob, _) = s.case.statics.bit_loads(&s.case.loads);
                    if !(l.max_wob.is_finite() && l.surface_load.is_finite() && l.md.is_finite())
                        || l.max_wob > wob
                    {
                        fail(
                            Check::Finite,
                            format!(
                                "{name}: lock-up at WOB {} N (asked {wob} N), surface load {} N, MD {} m",
                                l.max_wob, l.surface_load, l.md
                            ),
                        );
                    }
                }
                error.get_or_insert(format!("{name}: {}", first_line(&message)));
                continue;
            }
        };
        let mut op_model = model.clone();
        op_model.case = s.case.clone();

        // Converged: the residual within the statics' acceptance.
        let acceptance = STATIC_RESIDUAL.max(st.residual_floor);
        if !within(st.residual, acceptance) {
            fail(
                Check::Converged,
                format!(
                    "{name}: static residual {:.3e} > {acceptance:.1e}",
                    st.residual
                ),
            );
        }

        // Finite numbers and output text.
        let nodes_csv = csv::static_nodes(&op_model, st);
        let mut bad = Vec::new();
        let numbers = st
            .displacements
            .iter()
            .chain(&st.axial_force)
            .chain(&st.torque)
            .copied()
            .chain(st.contacts.iter().flat_map(|c| {
                [
                    c.gap,
                    c.normal_force,
                    c.friction_force,
                    c.friction_torque,
                    c.axial_friction,
                ]
            }))
            .chain([
                st.hook_load,
                st.surface_torque,
                st.residual,
                s.soft_hook_load,
            ]);
        if let Some(v) = numbers.into_iter().find(|v| !v.is_finite()) {
            bad.push(format!("a result is {v}"));
        }
        for (file, text) in [
            ("static_nodes.csv", &nodes_csv),
            ("static_elements.csv", &csv::static_elements(&op_model, st)),
        ] {
            if let Some(token) = text
                .split(|ch: char| ch == ',' || ch.is_whitespace())
                .find(|t| is_non_finite_token(t))
            {
                bad.push(format!("{file} holds {token:?}"));
            }
        }
        if !bad.is_empty() {
            fail(Check::Finite, format!("{name}: {}", bad.join("; ")));
        }

        // No element in tension marked buckled.
        let tension: Vec<&ElementState> = s
            .states
            .iter()
            .filter(|e| e.axial_force > TENSION_MARGIN_N && e.state != State::None)
            .collect();
        if let Some(worst) = tension
            .iter()
            .max_by(|a, b| a.axial_force.total_cmp(&b.axial_force))
        {
            fail(
                Check::TensionNotBuckled,
                format!(
                    "{name}: {} element(s) in tension marked buckled, up to {:.1} kN ({:?} at MD {:.1}-{:.1} m)",
                    tension.len(),
                    worst.axial_force / 1e3,
                    worst.state,
                    worst.md_top,
                    worst.md_bottom
                ),
            );
        }

        // Surface torque at least the bit's torque when rotating.
        let (_, tob) = s.case.statics.bit_loads(&s.case.loads);
        if rotating(s.op) && !within(tob - 1e-9 * tob.abs() - 1e-6, st.surface_torque) {
            fail(
                Check::TorqueAtLeastTob,
                format!(
                    "{name}: surface torque {:.2} N.m < TOB {tob:.2} N.m",
                    st.surface_torque
                ),
            );
        }

        // The friction_force column carries the whole friction μ N of every contact.
        let mu_n: f64 = st
            .contacts
            .iter()
            .zip(&op_model.mesh.nodes)
            .map(|(c, n)| n.friction * c.normal_force)
            .sum();
        match column_sum(&nodes_csv, "friction_force") {
            Some(sum) if (sum - mu_n).abs() <= FRICTION_SUM_TOLERANCE * mu_n + 1.0 => {}
            sum => fail(
                Check::FrictionColumn,
                format!(
                    "{name}: friction_force column sums to {} N, Σ μ N = {mu_n:.1} N",
                    sum.map_or("no number".into(), |v| format!("{v:.1}"))
                ),
            ),
        }

        // Stiff near soft where nothing is buckled.
        let straight = !st.stability.buckled
            && !st.stability.is_unstable()
            && s.states.iter().all(|e| e.state == State::None);
        let allowed = STIFF_SOFT_RELATIVE * s.soft_hook_load.abs() + STIFF_SOFT_ABSOLUTE_N;
        if straight && !within((st.hook_load - s.soft_hook_load).abs(), allowed) {
            fail(
                Check::StiffNearSoft,
                format!(
                    "{name}: stiff hook load {:.1} kN, soft {:.1} kN (allowed {:.1} kN), nothing buckled",
                    st.hook_load / 1e3,
                    s.soft_hook_load / 1e3,
                    allowed / 1e3
                ),
            );
        }

        if s.seconds > SOLVE_SECONDS {
            fail(
                Check::SolveTime,
                format!("{name}: static solve {:.1} s", s.seconds),
            );
        }
    }

    // Pick-up minus slack-off against the axial friction of both.
    let find = |op: Operation| {
        solved
            .iter()
            .find(|s| s.op == op)
            .and_then(|s| s.result.as_ref().ok())
    };
    if let (Some(out), Some(inn)) = (find(Operation::TrippingOut), find(Operation::TrippingIn)) {
        let friction = |st: &StaticSolution| -> f64 {
            st.contacts.iter().map(|c| c.axial_friction.abs()).sum()
        };
        let (f_out, f_in) = (friction(out), friction(inn));
        let drag = out.hook_load - inn.hook_load;
        let allowed = DRAG_RELATIVE * (f_out + f_in) + DRAG_ABSOLUTE_N;
        if !within((drag - (f_out + f_in)).abs(), allowed) {
            fail(
                Check::DragIsFriction,
                format!(
                    "pick-up {:.1} kN - slack-off {:.1} kN = {:.1} kN, axial friction {:.1} + {:.1} kN (allowed {:.1} kN)",
                    out.hook_load / 1e3,
                    inn.hook_load / 1e3,
                    drag / 1e3,
                    f_out / 1e3,
                    f_in / 1e3,
                    allowed / 1e3
                ),
            );
        }
    }

    let mut stages: Vec<String> = solved
        .iter()
        .map(|s| {
            format!(
                "{} {:.2}{}",
                s.op.name(),
                s.seconds,
                match &s.result {
                    Ok(st) if st.stability.buckled => " buckled",
                    Ok(_) => "",
                    Err(e) if e.lock_up().is_some() => " lock-up",
                    Err(_) => " failed",
                }
            )
        })
        .collect();
    stages.push(format!("buckling stage {buckling_seconds:.2}"));
    (error, failures, stages.join(", "))
}

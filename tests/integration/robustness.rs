//! A seeded randomized robustness suite: trust on any case a user writes (issue 13).
//!
//! **What it is for.** The reference problems of the other test files each check one
//! physical term on one case. This suite throws hundreds of different, valid cases at the
//! whole pipeline (parser, mesh, statics, modal basis, Campbell diagram, outputs) and
//! checks what must hold on *every* case: no panic, no hang, no NaN, an answer that is
//! converged and consistent, or else a clear one-line error.
//!
//! **The space** (`robustness/generator.rs`; a seed gives one case as TOML text, parsed
//! like a user's file; splitmix64, no dependency):
//! - drilling strings (82 %): vertical, J, S, 3D (build and turn), horizontal and slant
//!   wells, 200 m to 8 km MD, 1–3 hole sections in 6 1/8, 8 1/2 or 12 1/4 in; with a BHA
//!   (bit, stabilizers rigid or with a blade stiffness, collars, heavy-weight, an MWD
//!   mass) or without (drill pipe only, or plain pipe hanging off bottom); drill pipe of
//!   9.5, 13.7 or 28.5 m joints with or without tool joints, steel, aluminium or titanium;
//! - rotors (18 %): a shaft with 1–3 `[[disks]]` on two `[[supports]]` (direct, cross-
//!   coupled, damped, thrust), vertical or horizontal, no well contact, as
//!   `cases/friswell_5_9_1.toml`;
//! - gravity on or off; WOB 0 to 90 % of a closed-form critical load for a vertical
//!   string (Lubinski's `1.94 (EI q²)^(1/3)` with gravity, Euler's clamped-free column
//!   without; `generator::critical_wob`); TOB; mud or none (density, friction factor,
//!   viscosity); static friction on or off and hole friction 0 to 0.45; contact law the
//!   paper's, another, or disabled; Rayleigh damping; element length 0.4 to 25 m (coarsened
//!   to at most 2000 elements); constraints default, explicit (clamped, pinned, top only)
//!   or none with the string on supports; static tolerance 1e-10 to 1e-6, iterations,
//!   tension stiffening off; `campbell.modes` 2 to 100 (at most a third of the free dofs,
//!   `modes × elements <= 60 000`); 2 to 61 speeds of a round step, as a range or a
//!   list, `modes³ × speeds <= 2e6` (the cost of the dense eigenproblem at each speed).
//!
//! **The checks** (`robustness/checks.rs`), each case run in a child process (this test
//! binary, `robustness_child`) under `catch_unwind`, through `pipeline::Run` (statics,
//! modal, Campbell on 1 thread):
//! - *no panic*;
//! - *no hang*: at most 10 s a case: the user's run of it (statics, basis, Campbell on
//!   the case's grid), without the suite's second Campbell run on the halved grid (listed
//!   among the stages); most take well under 1 s, 10 s is a solver looping, not a slow
//!   machine; a case still running after 60 s (both runs) is killed (20 s in the CI sample);
//! - *one-line error*: a failure is an `Error` whose message is one line (no newline)
//!   naming its cause (not the internal "stage has not run");
//! - *solved*: a valid case does not end in a solver failure (Newton, eigensolver, Sturm
//!   mismatch); a case the validation rejects or whose loads nothing holds is a clear
//!   error, not a failure;
//! - *static residual <= 1e-7*: the relative residual `|R| / |F_s|` reported is within
//!   the statics' documented acceptance (the case's `[static] tolerance` bounds the
//!   displacement correction, not the residual: docs/case-format.md);
//! - *Sturm count = basis size*: the inertia of `K - s M` at the check's shift counts
//!   exactly the basis modes (rigid ones included): no mode was missed, and the shift is
//!   a number;
//! - *no NaN or inf*: static displacements, contact and element forces, hook load,
//!   basis frequencies, every Campbell mode's frequency, growth rate and damping ratio,
//!   critical speeds, instability ranges, the CSV texts of `report::csv` and the
//!   `summary.json` of `Summary::new(..).to_json()` (where serde writes NaN as `null`);
//! - *penetration <= 5 mm* with the paper's contact law (k_c = 1e7 N/m holds 10 kN at
//!   1 mm: more than a few mm is a wall the string went through);
//! - *grid-independent onset*: the Campbell sweep rerun on the same range with the step
//!   halved gives the same instability onset within 0.01 rpm, or both are stable (the
//!   refinement between grid speeds brackets a sign change to a thousandth of a step);
//! - *critical speeds on their line*: every row of the critical speeds, on the case's grid
//!   and on the halved grid, has `|f - order rpm / 60| < 1e-9 f` by its own numbers (each
//!   crossing is refined by Brent's method to 1e-11 f on one root followed continuously);
//! - *grid-independent critical speeds*: the halved grid's critical speeds (order, rpm)
//!   are the case's grid's, one to one, within 1e-6 rpm (asserted); their tracks too
//!   (reported, not asserted: the label is the grid tracker's; see [`KNOWN_FAILING`]);
//! - *continuous in a load knot* (issue 26 item 3; every fifth seed, on strings of at most
//!   1000 elements with `modes³ × speeds <= 7.4e4`): the case's WOB `W` made the table
//!   `[W, 0.9 W, 0.8 W]` over the sweep's range (statics and basis at three knots, the
//!   common basis), swept again with the middle knot one ulp higher: the basis
//!   frequencies and the Campbell roots at every grid speed move by at most ten times the
//!   case's `[static] tolerance` (at least 1e-7; a root below 1e-6 of the largest against
//!   that), with the same basis size; its seconds are left out of the time limit, as the
//!   halved grid's are;
//! - *hook load*: where the top node carries the string (its `w` constrained), the hook
//!   load is the tension along the string's axis at the top (MODEL.md §12), i.e. the top
//!   element's axial force within that element's own weight.
//!
//! **The compression family** (issue 25 item 8; `generator::compression`, judged by
//! `robustness/compression.rs`): strings in compression against the wall, with seeds of
//! their own (seed `n` of this family is unrelated to seed `n` above, whose cases are
//! unchanged). Horizontal wells (KOP 300–2000 m, 3–10 deg/30 m to 90 deg, laterals
//! 300–2000 m), extended-reach wells (6–12 km MD, tangents of 60–85 deg) and S wells
//! (back to 0–5 deg); the paper's BHA-like string or drill pipe only, one element a pipe
//! body (at most 900 elements); WOB from 0 to 3 times the closed-form critical load at the
//! bit (Dawson–Paslay `2 sqrt(EI w sin I / r)` in a tangent or lateral, the smaller of the
//! collars' and the pipe's; Lubinski's `1.94 (EI q²)^(1/3)` where TD is near vertical);
//! friction 0.1–0.4; `[static] operations` all six or a random subset. Each operation is
//! solved as `drillstring static` solves it (the first by `pipeline::Run::statics`, with
//! the buckling stage; the others by `torque_drag::solve_operation_from` from the warm
//! starts of `torque_drag::analyse`), and judged:
//! - *converged*: the residual within the statics' acceptance, or a lock-up the
//!   continuation located (`StaticError::LockUp` with its numbers, the lock-up's WOB at
//!   most the asked one), or loads nothing holds; a Newton failure, a stall without a
//!   lock-up or a rejected case fails; the message is one line (*one-line error*), and no
//!   panic, no NaN in the results, `static_nodes.csv` and `static_elements.csv`;
//! - *no element in tension buckled*: the buckling stage's states (for the first
//!   operation; for the others the stage's logic without its critical-WOB search: from
//!   the solved geometry where buckled, else the closed-form criteria), none buckled with
//!   an axial force above 1 N of tension;
//! - *surface torque >= TOB* in the rotating operations (`bit_loads`' TOB, to 1e-9);
//! - *friction_force column*: its sum in `static_nodes.csv` is `Σ μ N` to 1e-5 (every
//!   contact carries its whole friction, none dropped);
//! - *pick-up - slack-off = axial friction of both*: `H_out - H_in` against
//!   `Σ|f_a|_out + Σ|f_a|_in` within 5 % + 500 N (`compression::DRAG_RELATIVE`: exact
//!   for the soft string, `dT/ds = w cos I ± μ N`; the stiff string's axial equilibrium
//!   also carries curvature times shear);
//! - *stiff near soft*: where nothing is buckled, the stiff hook load within 5 % + 2 kN
//!   of the soft string's (`compression::STIFF_SOFT_RELATIVE`: bending adds contact
//!   force, and friction, in the doglegs);
//! - *each static solve <= 5 s* (reported, not asserted: a wall-clock figure); a case
//!   still running is killed after 60 s (30 s in the CI sample) and the operation it was
//!   solving named.
//!
//! **The entry points.**
//! - `robustness_sample` (CI): seeds 0..50, the checks that hold on every seed with
//!   today's code ([`HOLDS_TODAY`]: every check but the time limit, since session 8);
//!   a hang is killed at 11 s, so a slow seed costs at most that (about 2.5 min wall
//!   time on this loaded 2-core machine, 65 s of CPU).
//! - `robustness_sample_strict` (`#[ignore]`d): the same seeds with *all* checks, the
//!   time limit ([`KNOWN_FAILING`]) included: a wall-clock figure, asserted only when run
//!   by hand on an idle machine (tests do not assert times). The checks that failed
//!   before the fixes of issue 13 (the instability onset depended on the speed grid; the
//!   eigensolver failed to converge, or ran for minutes, on slack strings; Newton failed
//!   with contact disabled; the Sturm shift fell inside a near-double pair) hold on all
//!   500 seeds of `robustness_full` since session 8 and are asserted in CI.
//!   `docs/robustness.md` lists the seeds.
//! - `robustness_full` (`#[ignore]`d): seeds 0..500 with all checks; prints the outcome
//!   counts, the slowest cases and every failure with its seed, and writes them to
//!   `docs/robustness.md` when `ROBUSTNESS_WRITE_DOCS=1`:
//!   `ROBUSTNESS_WRITE_DOCS=1 cargo test --release --test integration -- --ignored robustness::robustness_full --nocapture`
//! - `robustness_compression_sample` (CI): compression seeds 0..12, asserting the checks
//!   of [`COMPRESSION_HOLDS_TODAY`] (the others, [`COMPRESSION_KNOWN_FAILING`], fail on
//!   some seeds today: docs/robustness.md lists them); about 2.5 min on this machine, most
//!   of it the 5 of 12 seeds killed at 30 s.
//! - `robustness_compression_full` (`#[ignore]`d): compression seeds 0..500
//!   (`ROBUSTNESS_CASES`, `ROBUSTNESS_KILL_S` to kill sooner); writes its section of
//!   `docs/robustness.md` with `ROBUSTNESS_WRITE_DOCS=1` (and `robustness_full` keeps it);
//!   `robustness_compression_one` reproduces one seed (`ROBUSTNESS_SEED`, `ROBUSTNESS_DRY`).
//! - `robustness_one` (`#[ignore]`d): reproduces one seed, writes its case file to a temp
//!   path it prints (then `target/release/drillstring campbell FILE -o DIR --no-plots`
//!   runs it from the CLI):
//!   `ROBUSTNESS_SEED=17 cargo test --release --test integration -- --ignored robustness::robustness_one --nocapture`
//!   (`ROBUSTNESS_DRY=1` writes the file and stops there).

#[path = "robustness/checks.rs"]
mod checks;
#[path = "robustness/compression.rs"]
mod compression;
#[path = "robustness/generator.rs"]
mod generator;
#[path = "robustness/summary.rs"]
mod summary;

use checks::{CaseResult, Check, Family};

/// Seeds of the CI sample.
const SAMPLE: std::ops::Range<u64> = 0..50;

/// Seeds of the full suite (`ROBUSTNESS_CASES` sets another count).
const FULL: u64 = 500;

/// Checks that hold on every sample seed with today's code.
const HOLDS_TODAY: [Check; 12] = [
    Check::NoPanic,
    Check::OneLineError,
    Check::Finite,
    Check::Penetration,
    Check::StaticResidual,
    Check::HookLoad,
    Check::Solved,
    Check::SturmCount,
    Check::GridIndependentOnset,
    Check::CriticalSpeedOnLine,
    Check::GridIndependentCriticalSpeeds,
    Check::KnotPerturbation,
];

/// Checks not asserted in CI: the time limit is a wall-clock figure of the machine (the
/// suite reports it; a hang is still killed), asserted only by `robustness_sample_strict`
/// run by hand on an idle machine; the track label of a critical speed is the grid
/// tracker's, which at a veering of a dense spectrum depends on the grid (issue 26:
/// the speeds are grid-independent, their labels not yet).
const KNOWN_FAILING: [Check; 2] = [Check::NoHang, Check::GridIndependentCriticalTracks];

/// Seeds of the compression family's CI sample (its own seeds: `generator::compression`).
const COMPRESSION_SAMPLE: std::ops::Range<u64> = 0..12;

/// A compression case still running after this is killed: six static solves of up to
/// 900 elements take a few seconds each when they converge.
const COMPRESSION_HANG_LIMIT: std::time::Duration = std::time::Duration::from_secs(60);
const COMPRESSION_SAMPLE_HANG_LIMIT: std::time::Duration = std::time::Duration::from_secs(30);

/// Checks of the compression family that hold on every seed of its sample today, and on
/// every case of its first 50 seeds that finished (docs/robustness.md).
const COMPRESSION_HOLDS_TODAY: [Check; 7] = [
    Check::NoPanic,
    Check::OneLineError,
    Check::Finite,
    Check::TensionNotBuckled,
    Check::TorqueAtLeastTob,
    Check::FrictionColumn,
    Check::DragIsFriction,
];

/// Checks of the compression family reported, not asserted: the times (wall clock: 25 of
/// the first 50 seeds were killed after 30 s, most in `rotating_on_bottom` or `sliding`
/// past the critical WOB, some in `tripping_in`), convergence (seed 34:
/// `rotating_on_bottom` fails after 800 Newton iterations) and the stiff string against the
/// soft where nothing buckles (seed 27: pick-up 818.0 kN stiff against 867.2 kN soft).
const COMPRESSION_KNOWN_FAILING: [Check; 4] = [
    Check::NoHang,
    Check::SolveTime,
    Check::Converged,
    Check::StiffNearSoft,
];

fn run_compression_seeds(
    seeds: impl Iterator<Item = u64>,
    kill_after: std::time::Duration,
) -> Vec<CaseResult> {
    seeds
        .map(|seed| {
            let case = generator::compression(seed);
            let result =
                checks::run_case_in(Family::Compression, seed, &case.description, kill_after);
            println!("{}", summary::line(&result));
            result
        })
        .collect()
}

fn run_seeds(
    seeds: impl Iterator<Item = u64>,
    kill_after: std::time::Duration,
    verbose: bool,
) -> Vec<CaseResult> {
    seeds
        .map(|seed| {
            let case = generator::generate(seed);
            let result = checks::run_case(seed, &case.description, kill_after);
            if verbose {
                println!("{}", summary::line(&result));
            }
            result
        })
        .collect()
}

/// Fails with every failure of `checks` among `results`, one line each.
fn assert_checks(results: &[CaseResult], checks: &[Check]) {
    let lines: Vec<String> = results
        .iter()
        .flat_map(|r| {
            r.failed(checks).into_iter().map(move |f| {
                format!(
                    "seed {}: {}: {} [{}]",
                    r.seed,
                    f.check.name(),
                    f.message,
                    r.description
                )
            })
        })
        .collect();
    assert!(
        lines.is_empty(),
        "{} failure(s):\n{}",
        lines.len(),
        lines.join("\n")
    );
}

#[test]
fn robustness_sample() {
    let results = run_seeds(SAMPLE, checks::SAMPLE_HANG_LIMIT, false);
    println!("{}", summary::counts(&results));
    assert_checks(&results, &HOLDS_TODAY);
}

#[test]
#[ignore = "asserts the wall-clock limit too: run by hand on an idle machine"]
fn robustness_sample_strict() {
    let results = run_seeds(SAMPLE, checks::SAMPLE_HANG_LIMIT, true);
    println!("{}", summary::counts(&results));
    assert_checks(&results, &Check::ALL);
}

#[test]
#[ignore = "500 cases, several minutes: run by hand"]
fn robustness_full() {
    let clock = std::time::Instant::now();
    let count = std::env::var("ROBUSTNESS_CASES")
        .ok()
        .and_then(|n| n.trim().parse().ok())
        .unwrap_or(FULL);
    let results = run_seeds(0..count, checks::HANG_LIMIT, true);
    let text = summary::report(
        &results,
        0..count,
        clock.elapsed().as_secs_f64(),
        &KNOWN_FAILING,
    );
    println!("\n{text}");
    if std::env::var("ROBUSTNESS_WRITE_DOCS").as_deref() == Ok("1") {
        // The compression family's section (written by `robustness_compression_full`) is kept.
        write_docs(|old| format!("{text}{}", summary::compression_section(old)));
    }
    // The checks that hold today must hold on every seed, not only the sample's.
    assert_checks(&results, &HOLDS_TODAY);
}

/// Rewrites `docs/robustness.md` by `edit` of its text.
fn write_docs(edit: impl FnOnce(&str) -> String) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/robustness.md");
    let old = std::fs::read_to_string(&path).unwrap_or_default();
    std::fs::write(&path, edit(&old)).expect("write docs/robustness.md");
    println!("written to {}", path.display());
}

#[test]
fn robustness_compression_sample() {
    let results = run_compression_seeds(COMPRESSION_SAMPLE, COMPRESSION_SAMPLE_HANG_LIMIT);
    println!("{}", summary::counts(&results));
    assert_checks(&results, &COMPRESSION_HOLDS_TODAY);
}

#[test]
#[ignore = "500 compression cases, an hour or more: run by hand"]
fn robustness_compression_full() {
    let clock = std::time::Instant::now();
    let count = std::env::var("ROBUSTNESS_CASES")
        .ok()
        .and_then(|n| n.trim().parse().ok())
        .unwrap_or(FULL);
    // `ROBUSTNESS_KILL_S` kills a case sooner (a shorter run of a loaded machine).
    let kill = std::env::var("ROBUSTNESS_KILL_S")
        .ok()
        .and_then(|s| s.trim().parse().ok())
        .map_or(COMPRESSION_HANG_LIMIT, std::time::Duration::from_secs);
    let results = run_compression_seeds(0..count, kill);
    let text = summary::compression_report(
        &results,
        0..count,
        clock.elapsed().as_secs_f64(),
        &COMPRESSION_KNOWN_FAILING,
    );
    println!("\n{text}");
    if std::env::var("ROBUSTNESS_WRITE_DOCS").as_deref() == Ok("1") {
        write_docs(|old| {
            let head = old.len() - summary::compression_section(old).len();
            format!("{}{text}", &old[..head])
        });
    }
    assert_checks(&results, &COMPRESSION_HOLDS_TODAY);
}

#[test]
#[ignore = "reproduces the compression seed in ROBUSTNESS_SEED"]
fn robustness_compression_one() {
    let seed: u64 = std::env::var("ROBUSTNESS_SEED")
        .expect("set ROBUSTNESS_SEED to the seed to reproduce")
        .trim()
        .parse()
        .expect("ROBUSTNESS_SEED is a whole number");
    let case = generator::compression(seed);
    let path = std::env::temp_dir().join(format!("robust_compression_{seed}.toml"));
    std::fs::write(&path, &case.toml).expect("write the case");
    println!("seed {}: {}", case.seed, case.description);
    println!("case file: {}", path.display());
    if std::env::var("ROBUSTNESS_DRY").as_deref() == Ok("1") {
        return;
    }
    let result = checks::run_case_in(
        Family::Compression,
        seed,
        &case.description,
        COMPRESSION_HANG_LIMIT,
    );
    println!("{}", summary::line(&result));
    assert_checks(&[result], &Check::COMPRESSION);
}

/// The child process of [`checks::run_case`]: judges the seed in the env var
/// `ROBUSTNESS_CHILD_SEED` (does nothing without it).
#[test]
#[ignore = "run by the suite in a child process"]
fn robustness_child() {
    if let Ok(seed) = std::env::var(checks::CHILD_SEED) {
        checks::child(seed.trim().parse().expect("a seed"));
    }
}

#[test]
#[ignore = "reproduces the seed in ROBUSTNESS_SEED"]
fn robustness_one() {
    let seed: u64 = std::env::var("ROBUSTNESS_SEED")
        .expect("set ROBUSTNESS_SEED to the seed to reproduce")
        .trim()
        .parse()
        .expect("ROBUSTNESS_SEED is a whole number");
    let case = generator::generate(seed);
    let path = std::env::temp_dir().join(format!("robust_seed_{seed}.toml"));
    std::fs::write(&path, &case.toml).expect("write the case");
    println!("seed {}: {}", case.seed, case.description);
    println!("case file: {}", path.display());
    if std::env::var("ROBUSTNESS_DRY").as_deref() == Ok("1") {
        return;
    }
    let result = checks::run_case(seed, &case.description, checks::HANG_LIMIT);
    println!("{}", summary::line(&result));
    assert_checks(&[result], &Check::ALL);
}

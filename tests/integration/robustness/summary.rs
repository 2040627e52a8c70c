//! The text of the robustness suite's results: one line a case, the outcome counts, and
//! the whole report that `robustness_full` prints and writes to `docs/robustness.md`.

use super::checks::{CaseResult, Check};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// The outcome class of a case, worst first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Outcome {
    Panic,
    Slow,
    CheckFailed,
    ClearError,
    Ok,
}

impl Outcome {
    pub fn of(r: &CaseResult) -> Outcome {
        let has = |c: Check| r.failures.iter().any(|f| f.check == c);
        if has(Check::NoPanic) {
            Outcome::Panic
        } else if has(Check::NoHang)
            || (has(Check::SolveTime) && r.failures.iter().all(|f| f.check == Check::SolveTime))
        {
            Outcome::Slow
        } else if !r.failures.is_empty() {
            Outcome::CheckFailed
        } else if r.error.is_some() {
            Outcome::ClearError
        } else {
            Outcome::Ok
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Outcome::Panic => "panic",
            Outcome::Slow => "slow (> 10 s)",
            Outcome::CheckFailed => "check failed",
            Outcome::ClearError => "clear error",
            Outcome::Ok => "ok",
        }
    }
}

/// One line for a case: seed, outcome, time, failures or error.
pub fn line(r: &CaseResult) -> String {
    let outcome = Outcome::of(r);
    let mut s = format!(
        "seed {:4}: {:13} {:6.2} s",
        r.seed,
        outcome.name(),
        r.seconds
    );
    for f in &r.failures {
        let _ = write!(s, " | {}: {}", f.check.name(), f.message);
    }
    if let (Some(e), true) = (&r.error, r.failures.is_empty()) {
        let _ = write!(s, " | error: {e}");
    }
    if !r.stages.is_empty() {
        let _ = write!(s, " [{}]", r.stages);
    }
    s
}

/// The outcome counts, one line.
pub fn counts(results: &[CaseResult]) -> String {
    let mut by: BTreeMap<Outcome, usize> = BTreeMap::new();
    for r in results {
        *by.entry(Outcome::of(r)).or_default() += 1;
    }
    let total: f64 = results.iter().map(|r| r.seconds).sum();
    format!(
        "{} cases in {total:.1} s: {}",
        results.len(),
        [
            Outcome::Ok,
            Outcome::ClearError,
            Outcome::CheckFailed,
            Outcome::Panic,
            Outcome::Slow
        ]
        .iter()
        .map(|o| format!("{} {}", by.get(o).copied().unwrap_or(0), o.name()))
        .collect::<Vec<_>>()
        .join(", ")
    )
}

/// The whole report (Markdown).
pub fn report(
    results: &[CaseResult],
    seeds: std::ops::Range<u64>,
    wall_seconds: f64,
    known_failing: &[Check],
) -> String {
    let mut t = String::new();
    let _ = writeln!(t, "# Robustness suite: results\n");
    let _ = writeln!(
        t,
        "Written by `ROBUSTNESS_WRITE_DOCS=1 cargo test --release --test integration -- \
         --ignored robustness::robustness_full --nocapture` (`tests/integration/robustness.rs`: the generator's \
         space and the checks are in its header). Seeds {}..{}, {} cases, {:.0} s wall \
         time in release on this machine (2 cores shared with other builds). Reproduce a \
         seed with `ROBUSTNESS_SEED=N cargo test --release --test integration -- --ignored \
         robustness::robustness_one --nocapture`.\n",
        seeds.start,
        seeds.end,
        results.len(),
        wall_seconds
    );
    let _ = writeln!(t, "## Outcomes\n");
    let _ = writeln!(t, "| outcome | cases |\n|---|---|");
    let mut by: BTreeMap<Outcome, usize> = BTreeMap::new();
    for r in results {
        *by.entry(Outcome::of(r)).or_default() += 1;
    }
    for o in [
        Outcome::Ok,
        Outcome::ClearError,
        Outcome::CheckFailed,
        Outcome::Panic,
        Outcome::Slow,
    ] {
        let _ = writeln!(t, "| {} | {} |", o.name(), by.get(&o).copied().unwrap_or(0));
    }
    let _ = writeln!(
        t,
        "\n\"clear error\": the case was rejected with a one-line message that is not a \
         solver failure (a validation the generator did not foresee, or loads that \
         nothing holds). A case can fail several checks; \"check failed\" counts cases.\n"
    );

    let _ = writeln!(t, "## Failures by check\n");
    let _ = writeln!(t, "| check | cases | seeds | status |\n|---|---|---|---|");
    for check in Check::ALL {
        let seeds: Vec<u64> = results
            .iter()
            .filter(|r| r.failures.iter().any(|f| f.check == check))
            .map(|r| r.seed)
            .collect();
        let listed: Vec<String> = seeds.iter().take(40).map(|s| s.to_string()).collect();
        let _ = writeln!(
            t,
            "| {} | {} | {}{} | {} |",
            check.name(),
            seeds.len(),
            listed.join(", "),
            if seeds.len() > 40 { ", …" } else { "" },
            if known_failing.contains(&check) {
                "wall clock: asserted by `robustness_sample_strict` only"
            } else {
                "asserted by `robustness_sample`"
            }
        );
    }

    let clear: Vec<&CaseResult> = results
        .iter()
        .filter(|r| Outcome::of(r) == Outcome::ClearError)
        .collect();
    if !clear.is_empty() {
        let _ = writeln!(t, "\n## Clear errors\n");
        for r in clear {
            let _ = writeln!(
                t,
                "- seed {}: `{}` — {}",
                r.seed,
                r.error.as_deref().unwrap_or(""),
                r.description
            );
        }
    }

    let _ = writeln!(t, "\n## Slowest 10 cases\n");
    let mut by_time: Vec<&CaseResult> = results.iter().collect();
    by_time.sort_by(|a, b| b.seconds.total_cmp(&a.seconds));
    for r in by_time.iter().take(10) {
        let _ = writeln!(
            t,
            "- seed {}: {:.2} s ({}) — {}",
            r.seed, r.seconds, r.stages, r.description
        );
    }

    let _ = writeln!(t, "\n## Every failure\n");
    let _ = writeln!(t, "Seed, check, message; then the case in one line.\n");
    for r in results.iter().filter(|r| !r.failures.is_empty()) {
        failure_entry(&mut t, r);
    }
    t
}

/// The heading that starts the compression family's section of `docs/robustness.md`.
pub const COMPRESSION_HEADING: &str = "\n# The compression family\n";

/// The compression family's section at the end of `text` (empty when there is none).
pub fn compression_section(text: &str) -> &str {
    text.find(COMPRESSION_HEADING).map_or("", |i| &text[i..])
}

/// The compression family's report (Markdown), a section of `docs/robustness.md`.
pub fn compression_report(
    results: &[CaseResult],
    seeds: std::ops::Range<u64>,
    wall_seconds: f64,
    known_failing: &[Check],
) -> String {
    let mut t = String::from(COMPRESSION_HEADING);
    let _ = writeln!(
        t,
        "\nWritten by `ROBUSTNESS_WRITE_DOCS=1 ROBUSTNESS_CASES={} cargo test --release --test \
         integration -- --ignored robustness::robustness_compression_full --nocapture` \
         (`generator::compression` and `robustness/compression.rs`: the space and the checks \
         are in `tests/integration/robustness.rs`). Seeds {}..{} of the compression family, \
         {} cases, {:.0} s wall time in release on this machine (2 cores shared with other \
         builds). Reproduce a seed with `ROBUSTNESS_SEED=N cargo test --release --test \
         integration -- --ignored robustness::robustness_compression_one --nocapture`.\n",
        seeds.end - seeds.start,
        seeds.start,
        seeds.end,
        results.len(),
        wall_seconds
    );
    let _ = writeln!(t, "{}\n", counts(results));
    let _ = writeln!(
        t,
        "\"slow\" here: the case took more than 10 s, or one of its static solves more than \
         5 s, or it was killed (the operation it was solving is named below). \"clear \
         error\": a lock-up the continuation located, or loads nothing holds.\n"
    );
    let _ = writeln!(t, "| check | cases | seeds | status |\n|---|---|---|---|");
    for check in Check::COMPRESSION {
        let seeds: Vec<String> = results
            .iter()
            .filter(|r| r.failures.iter().any(|f| f.check == check))
            .map(|r| r.seed.to_string())
            .collect();
        let _ = writeln!(
            t,
            "| {} | {} | {} | {} |",
            check.name(),
            seeds.len(),
            seeds.join(", "),
            if known_failing.contains(&check) {
                "reported"
            } else {
                "asserted by `robustness_compression_sample`"
            }
        );
    }
    let mut times: Vec<f64> = results
        .iter()
        .flat_map(|r| {
            r.stages
                .split(", ")
                .filter_map(|s| s.split_whitespace().nth(1)?.parse::<f64>().ok())
                .collect::<Vec<_>>()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    if let (Some(last), false) = (times.last(), times.is_empty()) {
        let _ = writeln!(
            t,
            "\nStatic solves: {} timed, median {:.2} s, 90 % {:.2} s, largest {:.2} s; {} over 5 s.",
            times.len(),
            times[times.len() / 2],
            times[(times.len() * 9) / 10],
            last,
            times.iter().filter(|&&s| s > 5.0).count()
        );
    }
    let _ = writeln!(t, "\n## Every failure (compression)\n");
    for r in results.iter().filter(|r| !r.failures.is_empty()) {
        failure_entry(&mut t, r);
        let _ = writeln!(t, "  - solves: {}", r.stages);
    }
    let errors: Vec<&CaseResult> = results.iter().filter(|r| r.error.is_some()).collect();
    if !errors.is_empty() {
        let _ = writeln!(t, "\n## Lock-ups and errors (compression)\n");
        for r in errors {
            let _ = writeln!(
                t,
                "- seed {}: `{}`",
                r.seed,
                r.error.as_deref().unwrap_or("")
            );
        }
    }
    t
}

/// A case's failures, a line each, then the case in one line.
fn failure_entry(t: &mut String, r: &CaseResult) {
    for f in &r.failures {
        let _ = writeln!(
            t,
            "- seed {}: **{}**: {}",
            r.seed,
            f.check.name(),
            f.message
        );
    }
    let _ = writeln!(t, "  - case: {}", r.description);
}

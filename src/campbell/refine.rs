//! Critical speeds and instability ranges read from a tracked sweep: the crossings of the
//! excitation lines on roots followed continuously (`critical.rs`); the unstable
//! stretches of each track, followed continuously down to their onset and up to their
//! end; and the search for unstable windows narrower than the grid.

use super::CampbellError;
use crate::modal::kind::EnergySplit;
use rayon::prelude::*;

use super::critical::critical_speeds;
use super::divergence::divergence_speeds;
use super::follow::{follow, follow_path, PathEnd};
use super::slope::root_slopes;
use super::{
    nc2o, solve_speed, CriticalSpeed, InstabilityRange, Mode, ReducedSystem, SpeedSolution,
};
use crate::parallel::on_pool;
use faer::c64;

/// Root of `h(speed)` between `a` (value `ha`) and `b` (value `hb`) of opposite signs, by
/// the Illinois variant of regula falsi, following one mode.
#[allow(clippy::too_many_arguments)]
fn refine(
    reduced: &ReducedSystem,
    energy: &EnergySplit,
    reference: &Mode,
    (mut a, mut ha): (f64, f64),
    (mut b, mut hb): (f64, f64),
    h: &dyn Fn(&Mode, f64) -> f64,
    tolerance_rpm: f64,
) -> Result<(f64, Mode), CampbellError> {
    let mut best = reference.clone();
    let mut x = a;
    let mut side = 0;
    for _ in 0..20 {
        x = if hb != ha {
            (a * hb - b * ha) / (hb - ha)
        } else {
            0.5 * (a + b)
        };
        if !(x > a.min(b) && x < a.max(b)) {
            x = 0.5 * (a + b);
        }
        let mode = follow(reduced, energy, &best, x)?;
        let hx = h(&mode, x);
        best = mode;
        if hx == 0.0 || (b - a).abs() < tolerance_rpm {
            break;
        }
        if (hx > 0.0) == (hb > 0.0) {
            b = x;
            hb = hx;
            if side == -1 {
                ha *= 0.5;
            }
            side = -1;
        } else {
            a = x;
            ha = hx;
            if side == 1 {
                hb *= 0.5;
            }
            side = 1;
        }
        if (b - a).abs() < tolerance_rpm {
            break;
        }
    }
    Ok((x, best))
}

/// An unstable stretch of one track seen on the grid (or a root found unstable between
/// grid speeds): the mode at its lowest and at its highest unstable speed, from which the
/// root is followed down to its onset and up to the end of its range.
#[derive(Debug, Clone)]
struct Run {
    track: usize,
    first: (f64, Mode),
    last: (f64, Mode),
    /// `first` is the first speed of the sweep (the range starts there, unrefined).
    from_start: bool,
    /// `last` is the last speed of the sweep (the range ends there).
    to_end: bool,
    /// Seen on the grid (not a window found between grid speeds).
    on_grid: bool,
    /// The stable grid speed just below `first` (on the grid, not at the first speed).
    previous_rpm: Option<f64>,
}

impl Run {
    /// A root found unstable at one speed between grid speeds.
    fn window(track: usize, seed: (f64, Mode)) -> Run {
        Run {
            track,
            first: seed.clone(),
            last: seed,
            from_start: false,
            to_end: false,
            on_grid: false,
            previous_rpm: None,
        }
    }
}

/// Whether a root whose frequency is `ma` at `sa` and `mb` at `sb` (rpm) may pass through
/// f = 0 between them: its frequency is smaller than its change over the interval, or,
/// when it is `falling` there, than the interval itself in Hz (a whirl pair splits by
/// about the speed, so a backward whirl can fall by that much and rise again between two
/// speeds where it looks level).
fn may_pass_zero((sa, ma): (f64, &Mode), (sb, mb): (f64, &Mode), falling: bool) -> bool {
    let (fa, fb) = (ma.frequency_hz, mb.frequency_hz);
    fa.min(fb) < (fb - fa).abs() || (falling && fa.min(fb) < (sb - sa).abs() / 60.0)
}

/// Whether the growth margin of a root, `ga` with slope `ma` (per rpm) at `sa` and `gb`,
/// `mb` at `sb`, both stable, may peak above zero in between: the cubic Hermite
/// interpolant of those values and slopes rises above zero, or more than halfway from the
/// higher end to zero (the cubic underestimates a narrow peak; seed 28's window at
/// 35.9-38.5 rpm between -0.0070 and -0.0090 1/s at 30 and 40 rpm).
fn hermite_peak((sa, ga, ma): (f64, f64, f64), (sb, gb, mb): (f64, f64, f64)) -> bool {
    let h = sb - sa;
    if !(h > 0.0 && ma.is_finite() && mb.is_finite()) {
        return false;
    }
    let threshold = 0.5 * ga.max(gb);
    (1..HERMITE_SAMPLES).any(|k| {
        let t = k as f64 / HERMITE_SAMPLES as f64;
        let (t2, t3) = (t * t, t * t * t);
        let p = (2.0 * t3 - 3.0 * t2 + 1.0) * ga
            + (t3 - 2.0 * t2 + t) * h * ma
            + (-2.0 * t3 + 3.0 * t2) * gb
            + (t3 - t2) * h * mb;
        p > threshold
    })
}

/// Points at which [`hermite_peak`] evaluates the cubic.
const HERMITE_SAMPLES: usize = 64;

/// Sub-steps looked at inside a grid interval where a track's growth rate may turn above
/// zero, and into which [`stability_end`] cuts a step it follows again.
const SUBSTEPS: usize = 8;

/// Largest step, rpm, of the path followed from an unstable speed to where its growth
/// rate crosses zero (MODEL.md §10, docs/model-notes.md): small against the speed over
/// which two roots veer, so that the onset does not depend on the grid.
const STABILITY_PATH_STEP_RPM: f64 = 1.0;

/// Smallest step (rpm) that [`stability_end`] follows again, finer, when the frequency may
/// have passed through zero inside it: ten times the regula falsi's final bracket.
const ZERO_FREQUENCY_MIN_STEP_RPM: f64 = 1e-4;

/// Width (rpm) of the bracket at which the regula falsi of an onset or a range end stops:
/// the growth rate is checked on both sides of the speed reported, this close to it.
const STABILITY_END_TOLERANCE_RPM: f64 = 1e-5;

/// Two ranges whose ends agree to this (rpm) are one root's (each end is refined to
/// [`STABILITY_END_TOLERANCE_RPM`]); a divergence speed this close to a refined range end
/// is that end.
const SAME_RANGE_RPM: f64 = 1e-4;

/// Largest distance (rpm) from a divergence speed at which the root that passes through
/// zero there is looked for on either side (a quarter of the distance to the next
/// divergence speed when that is closer).
const DIVERGENCE_PROBE_RPM: f64 = 1e-3;

/// Critical speeds (`critical::critical_speeds`) and instability ranges of a tracked
/// sweep, refined between grid speeds
/// (the searches and refinements run in parallel on `threads` workers; a worker's panic
/// is [`CampbellError::Pool`]).
///
/// Each unstable stretch of a track on the grid is followed continuously
/// ([`follow_path`], NC2O-checked steps of at most [`STABILITY_PATH_STEP_RPM`]) down from
/// its lowest unstable grid speed to where its growth rate crosses zero, possibly below the
/// previous grid speed (where the grid's track may be another root), and up from its
/// highest to where it is stable again; each crossing is then refined by regula falsi
/// inside the last step, so both sides of it are checked. Ranges of one track that
/// overlap are merged; two ranges with the same ends (one root reached from two tracks)
/// are one.
///
/// A root can also be unstable over a window narrower than the grid while every track is
/// stable at both grid speeds around it:
/// - a real root passing through zero and back (divergence; a backward whirl whose
///   frequency falls to zero): every speed where a root is zero is computed at once
///   ([`divergence_speeds`], independent of the grid), and each one that is not already a
///   refined range end is looked at on both sides; the root found unstable there is
///   followed as above;
/// - a complex root's growth rate peaking between two speeds: where the growth rate rises
///   into an interval from both sides and its two tangents meet above zero, or where the
///   cubic Hermite interpolant of its values and slopes (`slope::root_slopes`, the
///   eigenvalue derivatives) comes more than halfway up to zero, the interval is searched
///   at [`SUBSTEPS`] sub-speeds and by golden section ([`unstable_inside`]); an interval
///   where the frequency falls low (a backward whirl, where the growth rate has been seen
///   to turn too sharply for its slopes to show) is looked at its sub-speeds.
///
/// Two ranges with the same onset whose tracks are both unstable at one grid speed are two
/// roots there: the later one's onset is followed again (see the body).
pub fn analyse(
    reduced: &ReducedSystem,
    energy: &EnergySplit,
    speeds: &[SpeedSolution],
    orders: &[f64],
    threads: usize,
) -> Result<(Vec<CriticalSpeed>, Vec<InstabilityRange>), CampbellError> {
    let (Some(first), Some(last)) = (speeds.first(), speeds.last()) else {
        return Ok((Vec::new(), Vec::new()));
    };
    let sweep = Sweep {
        reduced,
        energy,
        speeds,
        lowest: first.speed_rpm,
        highest: last.speed_rpm,
    };
    // d alpha / d rpm + j d f / d rpm of every mode at every grid speed.
    let mass_lu = reduced.mass.partial_piv_lu();
    let root_slopes: Vec<Vec<c64>> = on_pool(threads, || {
        speeds
            .par_iter()
            .map(|s| root_slopes(reduced, &mass_lu, s.speed_rpm, &s.modes))
            .collect()
    })?;
    let slopes: Vec<Vec<f64>> = root_slopes
        .iter()
        .map(|s| s.iter().map(|d| d.re).collect())
        .collect();
    let (mut runs, intervals) = grid_runs(speeds, &slopes);
    let divergence = divergence_speeds(reduced, sweep.lowest, sweep.highest)?;
    let (critical, ranges) = on_pool(threads, || {
        // Search the stable intervals where a growth rate may peak above zero, or the
        // frequency falls low.
        let searched: Vec<Result<Option<(f64, Mode)>, CampbellError>> = intervals
            .par_iter()
            .map(|&(_, sa, ref ma, sb, peak)| unstable_inside(reduced, energy, (sa, ma), sb, peak))
            .collect();
        for (r, p) in searched.into_iter().zip(&intervals) {
            if let Some(seed) = r? {
                runs.push(Run::window(p.0, seed));
            }
        }
        // Every excitation crossing, on the roots followed continuously.
        let critical = critical_speeds(reduced, energy, &mass_lu, speeds, &root_slopes, orders)?;
        // Follow every unstable run to both ends of its range.
        let mut ranges = runs
            .par_iter()
            .map(|run| sweep.follow_run(run))
            .collect::<Result<Vec<_>, _>>()?;
        sweep.refollow_shared_onsets(&runs, &mut ranges)?;
        let windows = sweep.divergence_windows(&divergence, &ranges)?;
        ranges.extend(
            windows
                .par_iter()
                .map(|run| sweep.follow_run(run))
                .collect::<Result<Vec<_>, _>>()?,
        );
        Ok::<_, CampbellError>((critical, ranges))
    })??;
    Ok((critical, distinct_ranges(ranges)))
}

/// The grid speeds of a track at which it is unstable (`(first, last)`), on a range
/// found by following a run; `None` for a window found between grid speeds.
type Span = Option<(f64, f64)>;

/// A stable interval of a track to search between grid speeds: `(track, from rpm, its
/// mode there, to rpm, whether the growth rate may peak inside)`.
type Interval = (usize, f64, Mode, f64, bool);

/// The unstable stretches of every track on the grid ([`Run`]s), and the stable
/// intervals where a growth rate may peak above zero or the frequency falls low
/// (`slopes[i][t]`: `d alpha / d rpm` of track `t` at grid speed `i`).
fn grid_runs(speeds: &[SpeedSolution], slopes: &[Vec<f64>]) -> (Vec<Run>, Vec<Interval>) {
    let tracks = speeds.first().map(|s| s.modes.len()).unwrap_or(0);
    let mut intervals = Vec::new();
    let mut runs = Vec::new();
    for t in 0..tracks {
        // Unstable stretches of the grid, and stable intervals to search.
        let unstable = |i: usize| !speeds[i].modes[t].stable();
        let margin = |i: usize| speeds[i].modes[t].instability_margin();
        let mut i = 0;
        while i < speeds.len() {
            if unstable(i) {
                let mut j = i;
                while j + 1 < speeds.len() && unstable(j + 1) {
                    j += 1;
                }
                runs.push(Run {
                    track: t,
                    first: (speeds[i].speed_rpm, speeds[i].modes[t].clone()),
                    last: (speeds[j].speed_rpm, speeds[j].modes[t].clone()),
                    from_start: i == 0,
                    to_end: j + 1 == speeds.len(),
                    on_grid: true,
                    previous_rpm: (i > 0).then(|| speeds[i - 1].speed_rpm),
                });
                i = j + 1;
                continue;
            }
            if i + 1 < speeds.len() && !unstable(i + 1) {
                let (ma, mb) = (&speeds[i].modes[t], &speeds[i + 1].modes[t]);
                let (sa, sb) = (speeds[i].speed_rpm, speeds[i + 1].speed_rpm);
                let slope = |k: usize| {
                    (margin(k + 1) - margin(k)) / (speeds[k + 1].speed_rpm - speeds[k].speed_rpm)
                };
                let secants = (i > 0 && i + 2 < speeds.len()) && {
                    let (la, lb) = (slope(i - 1), slope(i + 1));
                    let (ga, gb) = (margin(i), margin(i + 1));
                    la > 0.0 && lb < 0.0 && {
                        let x = (gb - ga + la * sa - lb * sb) / (la - lb);
                        x > sa && x < sb && ga + la * (x - sa) > 0.0
                    }
                };
                let peak = secants
                    || hermite_peak(
                        (sa, margin(i), slopes[i][t]),
                        (sb, margin(i + 1), slopes[i + 1][t]),
                    );
                // A frequency falling low in an interval (a backward whirl: at the first
                // speed, over the interval before, or across it) is where a root's growth
                // rate has been seen to turn sharply, too narrow for its slopes to show
                // (seed 28: 35.9-38.5 rpm inside 30-40): its sub-speeds are looked at.
                let falling = i == 0
                    || speeds[i - 1].modes[t].frequency_hz > ma.frequency_hz
                    || mb.frequency_hz < ma.frequency_hz;
                let low = may_pass_zero((sa, ma), (sb, mb), falling);
                if (peak || low) && !ma.rigid && !mb.rigid {
                    intervals.push((t, sa, ma.clone(), sb, peak));
                }
            }
            i += 1;
        }
    }
    (runs, intervals)
}

/// The sweep an analysis refines: the reduced system, the grid's solutions and its ends
/// (rpm).
struct Sweep<'a> {
    reduced: &'a ReducedSystem,
    energy: &'a EnergySplit,
    speeds: &'a [SpeedSolution],
    lowest: f64,
    highest: f64,
}

impl Sweep<'_> {
    /// An unstable run followed to both ends of its range ([`stability_end`]), with the
    /// grid speeds at which its track is unstable (none for a window).
    fn follow_run(&self, run: &Run) -> Result<(InstabilityRange, Span), CampbellError> {
        let (reduced, energy) = (self.reduced, self.energy);
        let (lowest, highest) = (self.lowest, self.highest);
        let last = &self.speeds[self.speeds.len() - 1];
        let onset = if run.from_start {
            None
        } else {
            stability_end(reduced, energy, &run.first, lowest, STABILITY_PATH_STEP_RPM)?
        };
        let end = if run.to_end {
            None
        } else {
            stability_end(reduced, energy, &run.last, highest, STABILITY_PATH_STEP_RPM)?
        };
        let kind = match &onset {
            Some((_, mode)) => mode.kind.kind,
            None => last.modes[run.track].kind.kind,
        };
        let range = InstabilityRange {
            track: run.track,
            kind,
            from_rpm: onset.as_ref().map_or(lowest, |o| o.0),
            to_rpm: end.map_or(highest, |e| e.0),
            onset_refined: onset.is_some(),
        };
        // The grid speeds at which the run's track is unstable (none for a window).
        let span = run.on_grid.then_some((run.first.0, run.last.0));
        Ok((range, span))
    }

    /// Two tracks unstable at one grid speed are two roots there; when their onsets are
    /// the same, one path reached the other root: the later range's onset is followed
    /// again (in `ranges`, the ranges of `runs`, in order).
    fn refollow_shared_onsets(
        &self,
        runs: &[Run],
        ranges: &mut [(InstabilityRange, Span)],
    ) -> Result<(), CampbellError> {
        let (reduced, energy, speeds, lowest) =
            (self.reduced, self.energy, self.speeds, self.lowest);
        // Two tracks unstable at one grid speed are two roots there; when their onsets
        // are the same, one path reached the other root. Seed 8: tracks 6 and 3 both from
        // 33.09 rpm; track 6 unstable on the grid from 40, track 3 from 80; the sweep's
        // labels swapped between 60 and 80, so the root unstable at 60 is track 3's at 80,
        // and the other root unstable at 80 has its onset between 60 and 80. At the later
        // range's first unstable grid speed both tracks' modes are followed down again, in
        // steps of a tenth, to the stable grid speed below: the one that turns stable
        // there gives the later range its onset (kept as it was when neither does).
        // A pair of bending planes can turn unstable at one speed (seed 1, a vertical
        // string: two roots at 0.026238 rpm), so ranges that share an onset are suspect
        // only when fewer roots turn unstable there than ranges start there (full solves
        // 1e-3 rpm either side).
        let turning = |x: f64| -> Result<usize, CampbellError> {
            let count = |rpm: f64| -> Result<usize, CampbellError> {
                Ok(solve_speed(reduced, energy, rpm)?.unstable_count())
            };
            Ok(count(x + 1e-3)?.saturating_sub(count(x - 1e-3)?))
        };
        let candidates: Vec<(usize, usize, usize)> = (0..ranges.len())
            .filter_map(|i| {
                let (r, Some(a)) = &ranges[i] else {
                    return None;
                };
                if !r.onset_refined || runs[i].previous_rpm.is_none() {
                    return None;
                }
                let group: Vec<usize> = (0..ranges.len())
                    .filter(|&j| (ranges[j].0.from_rpm - r.from_rpm).abs() < SAME_RANGE_RPM)
                    .collect();
                ranges
                    .iter()
                    .enumerate()
                    .find(|(j, (_, b))| {
                        *j != i
                            && group.contains(j)
                            && b.is_some_and(|b| {
                                (b.0 < a.0 || (b.0 == a.0 && *j < i)) && b.1 >= a.0
                            })
                    })
                    .map(|(j, _)| (i, j, group.len()))
            })
            .collect();
        let mut suspects = Vec::new();
        for (i, j, claimed) in candidates {
            if turning(ranges[i].0.from_rpm)? < claimed {
                suspects.push((i, j));
            }
        }
        let redone = suspects
            .par_iter()
            .map(|&(i, j)| -> Result<Option<(f64, Mode)>, CampbellError> {
                let (at, _) = runs[i].first;
                let limit = runs[i].previous_rpm.unwrap_or(lowest);
                let other = speeds
                    .iter()
                    .find(|s| s.speed_rpm == at)
                    .and_then(|s| s.modes.get(runs[j].track))
                    .map(|m| (at, m.clone()));
                // Only an onset of another root counts (the path may reach the shared one
                // again).
                let shared = ranges[i].0.from_rpm;
                for seed in std::iter::once(runs[i].first.clone()).chain(other) {
                    let onset = stability_end(
                        reduced,
                        energy,
                        &seed,
                        limit,
                        0.1 * STABILITY_PATH_STEP_RPM,
                    )?;
                    if let Some(o) = onset.filter(|o| (o.0 - shared).abs() >= SAME_RANGE_RPM) {
                        return Ok(Some(o));
                    }
                }
                Ok(None)
            })
            .collect::<Result<Vec<_>, _>>()?;
        for (&(i, _), onset) in suspects.iter().zip(redone) {
            if let Some((x, mode)) = onset {
                ranges[i].0.from_rpm = x;
                ranges[i].0.kind = mode.kind.kind;
            }
        }
        Ok(())
    }

    /// The windows between grid speeds that start or end at a divergence speed not yet
    /// an end of one of `ranges`, as runs to follow ([`diverging_root`]).
    fn divergence_windows(
        &self,
        divergence: &[f64],
        ranges: &[(InstabilityRange, Span)],
    ) -> Result<Vec<Run>, CampbellError> {
        let (reduced, energy, speeds) = (self.reduced, self.energy, self.speeds);
        // The divergence speeds that are not an end of a range already found: a window
        // between grid speeds starts or ends there.
        let ends: Vec<f64> = ranges
            .iter()
            .flat_map(|(r, _)| [r.from_rpm, r.to_rpm])
            .collect();
        let open: Vec<usize> = (0..divergence.len())
            .filter(|&k| {
                ends.iter()
                    .all(|e| (e - divergence[k]).abs() >= SAME_RANGE_RPM)
            })
            .collect();
        let known: Vec<InstabilityRange> = ranges.iter().map(|(r, _)| r.clone()).collect();
        let seeds = open
            .par_iter()
            .map(|&k| diverging_root(reduced, energy, speeds, divergence, k, &known))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(seeds.into_iter().flatten().collect())
    }
}

/// The ranges found, each root's once, by onset: a window that is a range seen on the
/// grid dropped, the overlapping ranges of a track merged, one root's range reached from
/// two tracks kept once.
fn distinct_ranges(ranges: Vec<(InstabilityRange, Span)>) -> Vec<InstabilityRange> {
    // A window found between grid speeds whose root, followed, is that of a range seen
    // on the grid (or of an earlier window) is that range: dropped before the merge of a
    // track's ranges, which would otherwise stretch its track's own range to it.
    let same = |a: &InstabilityRange, b: &InstabilityRange| {
        (a.from_rpm - b.from_rpm).abs() < SAME_RANGE_RPM
            && (a.to_rpm - b.to_rpm).abs() < SAME_RANGE_RPM
    };
    let mut found: Vec<(InstabilityRange, Span)> = Vec::new();
    for (i, (r, span)) in ranges.iter().enumerate() {
        let seen = span.is_none()
            && ranges
                .iter()
                .enumerate()
                .any(|(j, (o, o_span))| j != i && same(r, o) && (o_span.is_some() || j < i));
        if !seen {
            found.push((r.clone(), *span));
        }
    }
    found.sort_by(|(a, _), (b, _)| {
        a.track
            .cmp(&b.track)
            .then(a.from_rpm.total_cmp(&b.from_rpm))
    });
    // Ranges of one track that overlap (two runs followed to the same root) are one.
    let mut merged: Vec<(InstabilityRange, Span)> = Vec::new();
    for (r, span) in found {
        match merged.last_mut() {
            Some((u, u_span)) if u.track == r.track && r.from_rpm <= u.to_rpm => {
                u.to_rpm = u.to_rpm.max(r.to_rpm);
                *u_span = match (*u_span, span) {
                    (Some(a), Some(b)) => Some((a.0.min(b.0), a.1.max(b.1))),
                    (a, b) => a.or(b),
                };
            }
            _ => merged.push((r, span)),
        }
    }
    // Two ranges with the same ends are one root's reached from two tracks: a window found
    // between grid speeds whose root is another track's range (the grid's range is kept),
    // or two tracks that swapped labels between grid speeds, both followed to the same
    // root (the first is kept). Two tracks unstable at one grid speed are two roots there,
    // whatever their ends (two ranges over the whole sweep share both ends).
    let disjoint = |a: (f64, f64), b: (f64, f64)| a.1 < b.0 || b.1 < a.0;
    let mut unstable: Vec<InstabilityRange> = Vec::new();
    for (i, (r, span)) in merged.iter().enumerate() {
        let duplicate = merged.iter().enumerate().any(|(j, (o, o_span))| {
            j != i
                && same(r, o)
                && match (span, o_span) {
                    (None, Some(_)) => true,
                    (None, None) => j < i,
                    (Some(a), Some(b)) => j < i && disjoint(*a, *b),
                    (Some(_), None) => false,
                }
        });
        if !duplicate {
            unstable.push(r.clone());
        }
    }
    unstable.sort_by(|a, b| {
        a.from_rpm
            .total_cmp(&b.from_rpm)
            .then(a.track.cmp(&b.track))
    });
    unstable
}

/// The root that passes through zero at the divergence speed `divergence[k]`, on the side
/// where it is positive (unstable), as a window to follow: the smallest positive real
/// root of a full solve just below and just above that speed (unless the ranges `known`
/// already hold as many roots there as are unstable), with the track whose mode
/// at the nearest grid speed it resembles most (NC2O), followed there continuously. `None` when neither side has one
/// (a root that touches zero without crossing, or a crossing too close to another to be
/// resolved).
fn diverging_root(
    reduced: &ReducedSystem,
    energy: &EnergySplit,
    speeds: &[SpeedSolution],
    divergence: &[f64],
    k: usize,
    known: &[InstabilityRange],
) -> Result<Option<Run>, CampbellError> {
    let c = divergence[k];
    let (lowest, highest) = match (speeds.first(), speeds.last()) {
        (Some(a), Some(b)) => (a.speed_rpm, b.speed_rpm),
        _ => return Ok(None),
    };
    let gap = |j: Option<&f64>| j.map_or(f64::INFINITY, |d| (d - c).abs());
    let probe = DIVERGENCE_PROBE_RPM
        .min(0.25 * gap(k.checked_sub(1).and_then(|j| divergence.get(j))))
        .min(0.25 * gap(divergence.get(k + 1)));
    for side in [c + probe, c - probe] {
        if !(side > lowest && side < highest) {
            continue;
        }
        let solution = solve_speed(reduced, energy, side)?;
        // As many ranges found over this speed as unstable roots: the root that passes
        // through zero here belongs to one of them (a real pair inside a flutter range,
        // one of whose roots goes back through zero: seed 164, 25 such speeds).
        let unstable = solution.unstable_count();
        let over = known
            .iter()
            .filter(|r| r.from_rpm <= side && side <= r.to_rpm)
            .count();
        if unstable <= over {
            return Ok(None);
        }
        let real = |m: &Mode| m.root.im.abs() <= 1e-9 * m.root.norm();
        let Some(root) = solution
            .modes
            .into_iter()
            .filter(|m| !m.rigid && !m.stable() && real(m))
            .min_by(|a, b| a.root.re.total_cmp(&b.root.re))
        else {
            continue;
        };
        // The root followed continuously to the nearest grid speed, where its track is
        // the one it resembles most.
        let nearest = speeds
            .iter()
            .min_by(|a, b| (a.speed_rpm - c).abs().total_cmp(&(b.speed_rpm - c).abs()))
            .ok_or(CampbellError::NoSpeed)?;
        let never = |_: &Mode| false;
        let there = match follow_path(
            reduced,
            energy,
            (side, &root),
            nearest.speed_rpm,
            STABILITY_PATH_STEP_RPM,
            &never,
        )? {
            PathEnd::Reached((_, mode)) => mode,
            PathEnd::Stopped((_, (_, mode))) => mode,
        };
        let track = nearest
            .modes
            .iter()
            .enumerate()
            .filter(|(_, m)| !m.rigid)
            .map(|(t, m)| (nc2o(&there, m), t))
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, t)| t);
        return Ok(track.map(|t| Run::window(t, (side, root))));
    }
    Ok(None)
}

/// Where the unstable root `seed` (speed, mode) stops being unstable, following it
/// continuously towards `limit` (down to its onset when `limit` is below, up to the end
/// of its range when above): the zero of its growth rate inside the first step where it
/// is stable, by regula falsi, with the mode there; `None` when it is unstable up to
/// `limit`.
fn stability_end(
    reduced: &ReducedSystem,
    energy: &EnergySplit,
    seed: &(f64, Mode),
    limit: f64,
    max_step: f64,
) -> Result<Option<(f64, Mode)>, CampbellError> {
    let is_stable = |m: &Mode| m.stable();
    let mut start = seed.clone();
    let mut step = max_step;
    let mut previous = f64::INFINITY;
    // While a step is followed again finer, the far end of that step.
    let mut refollowing: Option<f64> = None;
    let (unstable, stable) = loop {
        let to = refollowing.unwrap_or(limit);
        let (unstable, stable) =
            match follow_path(reduced, energy, (start.0, &start.1), to, step, &is_stable)? {
                PathEnd::Stopped(found) => found,
                // The root was unstable over the whole step followed again (the stable
                // mode at its end was the other root of a real pair): on from there at
                // the usual step (seed 302 followed the 450 rpm left in 1e-4 rpm steps).
                PathEnd::Reached(end) if refollowing.is_some() => {
                    start = end;
                    step = max_step;
                    previous = f64::INFINITY;
                    refollowing = None;
                    continue;
                }
                PathEnd::Reached(_) => return Ok(None),
            };
        // A root whose frequency is smaller than its change over the last step, or than
        // the step itself (in Hz: the whirl pair splits by about the speed), may have
        // passed through f = 0 inside it (a backward whirl turning into a divergence, the
        // onset just beyond), and the stable mode at the far end may be the other root of
        // the pair. Follow that step again, finer.
        let taken = (stable.0 - unstable.0).abs();
        // Only while the steps shrink: `follow_path` has a smallest step of its own, and
        // a step it cannot cut any more ends the refinement (it looped forever on a case
        // whose smallest step sat a rounding above ZERO_FREQUENCY_MIN_STEP_RPM).
        let shrinking = taken < 0.5 * previous;
        previous = taken;
        if may_pass_zero((unstable.0, &unstable.1), (stable.0, &stable.1), true)
            && taken > ZERO_FREQUENCY_MIN_STEP_RPM
            && shrinking
        {
            step = taken / SUBSTEPS as f64;
            refollowing = Some(stable.0);
            start = unstable;
            continue;
        }
        break (unstable, stable);
    };
    let h = |m: &Mode, _: f64| m.instability_margin();
    let (a, b) = if stable.0 < unstable.0 {
        (stable, unstable)
    } else {
        (unstable, stable)
    };
    refine(
        reduced,
        energy,
        &a.1,
        (a.0, h(&a.1, a.0)),
        (b.0, h(&b.1, b.0)),
        &h,
        STABILITY_END_TOLERANCE_RPM,
    )
    .map(Some)
}

/// An unstable root inside the grid interval `sa..sb` (the track's mode `ma` at `sa`,
/// stable at both ends) where the growth rate may turn above zero: the interval at
/// [`SUBSTEPS`] sub-speeds, following the mode, then, when every sub-speed is stable and
/// the slopes show a `peak`, a golden-section search for the highest growth rate around
/// the best sample. `None` when none is found.
fn unstable_inside(
    reduced: &ReducedSystem,
    energy: &EnergySplit,
    (sa, ma): (f64, &Mode),
    sb: f64,
    peak: bool,
) -> Result<Option<(f64, Mode)>, CampbellError> {
    let mut samples = vec![(sa, ma.clone())];
    for k in 1..=SUBSTEPS {
        let s = sa + (sb - sa) * k as f64 / SUBSTEPS as f64;
        let mode = follow(reduced, energy, &samples[samples.len() - 1].1, s)?;
        if !mode.stable() {
            return Ok(Some((s, mode)));
        }
        samples.push((s, mode));
    }
    if !peak {
        return Ok(None);
    }
    // The window sits where the growth rate is highest: golden section around the
    // highest sample.
    let key = |m: &Mode| -m.instability_margin();
    let k = (0..samples.len())
        .min_by(|&i, &j| key(&samples[i].1).total_cmp(&key(&samples[j].1)))
        .unwrap_or(0);
    let (lo, hi) = (k.saturating_sub(1), (k + 1).min(samples.len() - 1));
    if !(lo < k && k < hi) {
        return Ok(None);
    }
    let golden = 0.5 * (5f64.sqrt() - 1.0);
    let (mut x0, mut x1) = (samples[lo].0, samples[hi].0);
    let mut best = samples[k].clone();
    // Golden section, one new speed an iteration (the inner point kept is the other one
    // of the next interval).
    let (mut c, mut d) = (x1 - golden * (x1 - x0), x0 + golden * (x1 - x0));
    let mut mc = follow(reduced, energy, &best.1, c)?;
    let mut md = follow(reduced, energy, &best.1, d)?;
    for (x, mode) in [(c, &mc), (d, &md)] {
        if !mode.stable() {
            return Ok(Some((x, mode.clone())));
        }
        if key(mode) < key(&best.1) {
            best = (x, mode.clone());
        }
    }
    for _ in 0..16 {
        let (x, mode) = if key(&mc) < key(&md) {
            x1 = d;
            (d, md) = (c, mc);
            c = x1 - golden * (x1 - x0);
            mc = follow(reduced, energy, &best.1, c)?;
            (c, &mc)
        } else {
            x0 = c;
            (c, mc) = (d, md);
            d = x0 + golden * (x1 - x0);
            md = follow(reduced, energy, &best.1, d)?;
            (d, &md)
        };
        if !mode.stable() {
            return Ok(Some((x, mode.clone())));
        }
        if key(mode) < key(&best.1) {
            best = (x, mode.clone());
        }
    }
    Ok(None)
}

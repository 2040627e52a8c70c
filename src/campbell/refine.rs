//! Critical speeds and instability ranges read from a tracked sweep: the sign changes of
//! `f - order rpm / 60` and of the growth rate between grid speeds, each refined by
//! regula falsi while following the mode, and the search for divergence windows
//! narrower than the grid.

use crate::linalg::sym_eigen::ModalError;
use crate::modal::kind::EnergySplit;
use crate::model::dofs::Kind;
use rayon::prelude::*;

use super::follow::follow;
use super::workers::on_workers;
use super::{CriticalSpeed, InstabilityRange, Mode, ReducedSystem, SpeedSolution};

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
) -> Result<(f64, Mode), ModalError> {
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

/// What a refinement between two grid speeds looks for.
#[derive(Debug, Clone, Copy)]
enum Crossing {
    /// `f = order * rpm / 60`.
    Excitation(f64),
    /// `alpha = 0`, the track becoming unstable (`true`) or stable again (`false`).
    Stability(bool),
}

/// One bracket to refine: track `track` between two speeds where the crossing value
/// changes sign, with the track's mode at both.
#[derive(Debug, Clone)]
struct Bracket {
    track: usize,
    a: (f64, Mode),
    b: (f64, Mode),
    crossing: Crossing,
}

fn crossing_value(crossing: Crossing, mode: &Mode, rpm: f64) -> f64 {
    match crossing {
        Crossing::Excitation(order) => mode.frequency_hz - order * rpm / 60.0,
        Crossing::Stability(_) => mode.instability_margin(),
    }
}

/// Sub-steps looked at inside a grid interval where a track's frequency may pass through
/// zero (see [`analyse`]).
const ZERO_FREQUENCY_SUBSTEPS: usize = 8;

/// Critical speeds and instability ranges of a tracked sweep, refined between grid speeds
/// (the searches and refinements run in parallel on `threads` workers; a worker's panic
/// is [`ModalError::WorkerPanicked`]).
///
/// A track whose frequency passes through zero between two grid speeds (a backward whirl
/// pushed down by the fluid) can be unstable over a window narrower than the grid (a
/// real positive root, divergence) while both grid speeds are stable. Wherever a track's
/// frequency at an end of an interval is smaller than its change over the interval, the
/// interval is searched at [`ZERO_FREQUENCY_SUBSTEPS`] sub-speeds, following the mode.
pub fn analyse(
    reduced: &ReducedSystem,
    energy: &EnergySplit,
    speeds: &[SpeedSolution],
    orders: &[f64],
    threads: usize,
) -> Result<(Vec<CriticalSpeed>, Vec<InstabilityRange>), ModalError> {
    let tracks = speeds.first().map(|s| s.modes.len()).unwrap_or(0);
    let mut brackets = Vec::new();
    let mut critical = Vec::new();
    let mut suspicious = Vec::new();
    for t in 0..tracks {
        for w in speeds.windows(2) {
            let (ma, mb) = (&w[0].modes[t], &w[1].modes[t]);
            let (sa, sb) = (w[0].speed_rpm, w[1].speed_rpm);
            // Rigid-body roots have no critical speed and no stability to lose.
            if ma.rigid || mb.rigid {
                continue;
            }
            for &order in orders {
                let crossing = Crossing::Excitation(order);
                let (ha, hb) = (
                    crossing_value(crossing, ma, sa),
                    crossing_value(crossing, mb, sb),
                );
                if ha == 0.0 && sa > 0.0 {
                    critical.push(CriticalSpeed {
                        track: t,
                        order,
                        speed_rpm: sa,
                        frequency_hz: ma.frequency_hz,
                        kind: ma.kind.kind,
                    });
                }
                if ha * hb < 0.0 {
                    brackets.push(Bracket {
                        track: t,
                        a: (sa, ma.clone()),
                        b: (sb, mb.clone()),
                        crossing,
                    });
                }
            }
            let (ga, gb) = (ma.instability_margin(), mb.instability_margin());
            if (ga > 0.0) != (gb > 0.0) {
                brackets.push(Bracket {
                    track: t,
                    a: (sa, ma.clone()),
                    b: (sb, mb.clone()),
                    crossing: Crossing::Stability(gb > 0.0),
                });
            } else if ga <= 0.0
                && gb <= 0.0
                && ma.frequency_hz.min(mb.frequency_hz) < (mb.frequency_hz - ma.frequency_hz).abs()
            {
                suspicious.push((t, sa, ma.clone(), sb));
            }
        }
    }
    let refined: Vec<Result<(f64, Mode), ModalError>> = on_workers(threads, || {
        // Search the intervals where a frequency may pass through zero.
        let searched: Vec<Result<Vec<Bracket>, ModalError>> = suspicious
            .par_iter()
            .map(|&(track, sa, ref ma, sb)| {
                divergence_brackets(reduced, energy, track, (sa, ma), sb)
            })
            .collect();
        for r in searched {
            brackets.extend(r?);
        }
        // Refine every bracket; each is independent.
        Ok(brackets
            .par_iter()
            .map(|b| {
                let crossing = b.crossing;
                let h = move |m: &Mode, rpm: f64| crossing_value(crossing, m, rpm);
                let ((sa, ma), (sb, mb)) = (&b.a, &b.b);
                // A thousandth of the bracket, at most 1e-4 rpm finer.
                let tolerance = (1e-3 * (sb - sa)).max(1e-4);
                refine(
                    reduced,
                    energy,
                    ma,
                    (*sa, h(ma, *sa)),
                    (*sb, h(mb, *sb)),
                    &h,
                    tolerance,
                )
            })
            .collect())
    })?;
    // Stability events per track, in speed order, pair into ranges.
    let mut events: Vec<(usize, f64, bool, Kind)> = Vec::new();
    for (b, r) in brackets.iter().zip(refined) {
        let (x, mode) = r?;
        match b.crossing {
            Crossing::Excitation(order) => critical.push(CriticalSpeed {
                track: b.track,
                order,
                speed_rpm: x,
                frequency_hz: mode.frequency_hz,
                kind: mode.kind.kind,
            }),
            Crossing::Stability(becomes_unstable) => {
                events.push((b.track, x, becomes_unstable, b.a.1.kind.kind))
            }
        }
    }
    events.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut unstable = Vec::new();
    let mut start: Vec<Option<(f64, bool)>> = (0..tracks)
        .map(|t| {
            speeds
                .first()
                .filter(|s| !s.modes[t].stable() && !s.modes[t].rigid)
                .map(|s| (s.speed_rpm, false))
        })
        .collect();
    for (track, x, becomes_unstable, kind) in events {
        if becomes_unstable {
            start[track] = Some((x, true));
        } else if let Some((from, refined)) = start[track].take() {
            unstable.push(InstabilityRange {
                track,
                kind,
                from_rpm: from,
                to_rpm: x,
                onset_refined: refined,
            });
        }
    }
    if let Some(last) = speeds.last() {
        for (t, s) in start.into_iter().enumerate() {
            if let Some((from, refined)) = s {
                unstable.push(InstabilityRange {
                    track: t,
                    kind: last.modes[t].kind.kind,
                    from_rpm: from,
                    to_rpm: last.speed_rpm,
                    onset_refined: refined,
                });
            }
        }
    }
    critical.sort_by(|a, b| {
        a.speed_rpm
            .total_cmp(&b.speed_rpm)
            .then(a.track.cmp(&b.track))
    });
    unstable.sort_by(|a, b| {
        a.from_rpm
            .total_cmp(&b.from_rpm)
            .then(a.track.cmp(&b.track))
    });
    Ok((critical, unstable))
}

/// The stability brackets inside the grid interval `sa..sb` of `track` (its mode `ma` at
/// `sa`, stable at both ends) where its frequency may pass through zero: the interval at
/// [`ZERO_FREQUENCY_SUBSTEPS`] sub-speeds, following the mode, then, when no sub-speed
/// changes sign, a golden-section search for the lowest frequency.
fn divergence_brackets(
    reduced: &ReducedSystem,
    energy: &EnergySplit,
    track: usize,
    (sa, ma): (f64, &Mode),
    sb: f64,
) -> Result<Vec<Bracket>, ModalError> {
    let mut found = Vec::new();
    let mut samples = vec![(sa, ma.clone())];
    for k in 1..=ZERO_FREQUENCY_SUBSTEPS {
        let s = sa + (sb - sa) * k as f64 / ZERO_FREQUENCY_SUBSTEPS as f64;
        let previous = samples.last().cloned().ok_or(ModalError::Dense)?;
        let mode = follow(reduced, energy, &previous.1, s)?;
        let (ga, gb) = (previous.1.instability_margin(), mode.instability_margin());
        if (ga > 0.0) != (gb > 0.0) {
            found.push(Bracket {
                track,
                a: previous.clone(),
                b: (s, mode.clone()),
                crossing: Crossing::Stability(gb > 0.0),
            });
        }
        samples.push((s, mode));
    }
    if found.is_empty() {
        // The divergence window sits where the frequency touches zero: find the
        // lowest frequency around the lowest sample (golden section) and look there.
        let k = (0..samples.len())
            .min_by(|&i, &j| {
                samples[i]
                    .1
                    .frequency_hz
                    .total_cmp(&samples[j].1.frequency_hz)
            })
            .unwrap_or(0);
        let (lo, hi) = (k.saturating_sub(1), (k + 1).min(samples.len() - 1));
        if lo < k && k < hi {
            let golden = 0.5 * (5f64.sqrt() - 1.0);
            let (mut x0, mut x1) = (samples[lo].0, samples[hi].0);
            let mut best = samples[k].clone();
            // Golden section, one new speed an iteration (the inner point kept is
            // the other one of the next interval).
            let (mut c, mut d) = (x1 - golden * (x1 - x0), x0 + golden * (x1 - x0));
            let mut mc = follow(reduced, energy, &best.1, c)?;
            let mut md = follow(reduced, energy, &best.1, d)?;
            for (x, mode) in [(c, &mc), (d, &md)] {
                if mode.frequency_hz < best.1.frequency_hz {
                    best = (x, mode.clone());
                }
            }
            for _ in 0..16 {
                if !best.1.stable() {
                    break;
                }
                if mc.frequency_hz < md.frequency_hz {
                    x1 = d;
                    (d, md) = (c, mc);
                    c = x1 - golden * (x1 - x0);
                    mc = follow(reduced, energy, &best.1, c)?;
                    if mc.frequency_hz < best.1.frequency_hz {
                        best = (c, mc.clone());
                    }
                } else {
                    x0 = c;
                    (c, mc) = (d, md);
                    d = x0 + golden * (x1 - x0);
                    md = follow(reduced, energy, &best.1, d)?;
                    if md.frequency_hz < best.1.frequency_hz {
                        best = (d, md.clone());
                    }
                }
            }
            if !best.1.stable() {
                found.push(Bracket {
                    track,
                    a: samples[lo].clone(),
                    b: best.clone(),
                    crossing: Crossing::Stability(true),
                });
                found.push(Bracket {
                    track,
                    a: best,
                    b: samples[hi].clone(),
                    crossing: Crossing::Stability(false),
                });
            }
        }
    }
    Ok(found)
}

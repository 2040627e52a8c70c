//! Critical speeds (MODEL.md §10): the speeds where a root's frequency meets an excitation
//! line, `f(Omega) = order rpm / 60`, each one a zero of `h = f - order rpm / 60` on one
//! root followed continuously, not on the grid's track labels (docs/model-notes.md,
//! "How critical speeds are found").
//!
//! Every grid interval where a track's `h` may vanish (its sign changes between the grid
//! speeds, it changes by more than its distance to zero, or the cubic Hermite interpolant
//! of its values and slopes comes near zero) is walked from the track's mode at the
//! interval's lower speed, in steps of at most [`CRITICAL_PATH_STEP_RPM`], each one
//! NC2O-checked by [`follow_path`] so that it stays on one root. A step where `h` changes
//! sign holds a crossing, refined by Brent's method inside that step; a step whose Hermite
//! interpolant of `h` (slopes from the eigenvalue derivatives, `slope.rs`) dips towards
//! zero without a sign change at its ends is halved, so that a root that crosses the line
//! and back inside one step is found too. The walks of one interval are checked against
//! each other, so that each holds its own root: two that hold one root at a common
//! checkpoint, or find one crossing, are made again with a smaller gap, and a walk that
//! ends on the root of a track not walked has that track walked too ([`critical_speeds`]).
//! The result is the zero of one continuous root,
//! whatever the grid: `|f - order rpm / 60|` at the reported speed is at most
//! [`CRITICAL_RESIDUAL`] of `f`, and grids that follow the same root agree to the solve's
//! tolerance.

use super::CampbellError;
use crate::modal::kind::EnergySplit;
use faer::c64;
use faer::linalg::solvers::PartialPivLu;
use rayon::prelude::*;

use super::follow::{follow_by_inverse_iteration, follow_path, PathEnd, PATH_NC2O};
use super::slope::root_slopes;
use super::{nc2o, CriticalSpeed, Mode, ReducedSystem, SpeedSolution};

/// Largest step (rpm) of the path a crossing is looked for on: the same as the
/// instability onset's (`refine.rs`), small against the speed over which two roots veer,
/// so that what is found does not depend on the grid.
const CRITICAL_PATH_STEP_RPM: f64 = 1.0;

/// Smallest step (rpm) of a walk: below it a step is taken on the NC2O alone.
const CRITICAL_MIN_STEP_RPM: f64 = 1e-5;

/// Step (rpm) below which a walk's step is no longer held to the trapezoid rule (only to
/// the NC2O and the gap): near an exceptional point, or on a double root, the first-order
/// slopes are not those of the branch followed, and the rule would cut every step down to
/// [`CRITICAL_MIN_STEP_RPM`] (a crawl of millions of steps over a 100 rpm interval).
const TRAPEZOID_MIN_STEP_RPM: f64 = 1e-3;

/// Halvings at most of one step of a walk whose Hermite interpolant of `h` dips towards
/// zero (down to 1/256 of it, 0.004 rpm): a root that only grazes the line within that
/// is taken as not crossing.
const MAX_HALVINGS: u32 = 8;

/// Largest `|f - order rpm / 60| / f` at a reported critical speed (issue 26's
/// requirement); Brent's method is run to a hundredth of it.
pub const CRITICAL_RESIDUAL: f64 = 1e-9;

/// Imaginary part of a root, relative to its modulus, at or below which it is real (the
/// dense eigensolver leaves about 1e-12 on a real one).
const REAL_ROOT: f64 = 1e-9;

/// A root whose modulus is at most this fraction of the largest at its speed is neutral
/// (zero to rounding): it has no critical speed.
const NEUTRAL_ROOT: f64 = 1e-8;

/// A crossing at or below this speed (rpm; one turn in 100 minutes) is a root of all but
/// zero frequency near rest (the line `k rpm / 60` starts at zero): no resonance, and no
/// critical speed (robustness seeds 1, 26, 98: roots of 1e-11 to 2.5e-6 Hz crossing at
/// 1e-9 to 1.7e-3 rpm, where Brent's bracket cannot reach 1e-9 of f).
const AT_REST_RPM: f64 = 1e-2;

/// Points at which the Hermite interpolant of `h` over a step is looked at.
const HERMITE_SAMPLES: usize = 32;

/// `h = f - order rpm / 60` of a mode at a speed (Hz).
fn excitation_value(order: f64, mode: &Mode, rpm: f64) -> f64 {
    mode.frequency_hz - order * rpm / 60.0
}

/// A point of a followed path: speed (rpm), mode, `h` there, and the root's slope
/// `d alpha / d rpm + j d f / d rpm` (`slope.rs`).
#[derive(Clone)]
struct Point {
    rpm: f64,
    mode: Mode,
    h: f64,
    slope: c64,
}

impl Point {
    /// `d h / d rpm`.
    fn h_slope(&self, order: f64) -> f64 {
        self.slope.im - order / 60.0
    }
}

/// What the walks share: the system and the excitation order.
struct Walk<'a> {
    reduced: &'a ReducedSystem,
    energy: &'a EnergySplit,
    mass_lu: &'a PartialPivLu<f64>,
    order: f64,
    /// Distance (rad/s) from the root walked to the nearest other root at the two grid
    /// speeds around the walk (at least [`GAP_FLOOR`] of the root): a step may move the
    /// root by at most half of it, and its predictor error must be a tenth of it, so that
    /// the inverse iteration started at the prediction lands on the same root and not on
    /// a neighbour (the dense spectra of long strings, roots a few per cent apart).
    gap: f64,
}

/// What one walk found: the crossings (speed, mode) and the root at each checkpoint.
struct Crossings {
    found: Vec<(f64, Mode)>,
    checkpoints: Vec<Mode>,
}

/// One walk to make: the root of `track` at the lower speed of grid interval `interval`,
/// for the excitation order `orders[order]`, in steps limited by `gap`; `tries` walks of
/// it ended on another walk's root before.
#[derive(Clone, Copy)]
struct WalkJob {
    interval: usize,
    order: usize,
    track: usize,
    gap: f64,
    tries: u32,
}

/// Times at most a walk is made again, with a quarter of its gap,
/// when it ends a part on the root of another walk of its interval.
const MAX_REWALKS: u32 = 1;

/// Two walks hold one root at a checkpoint when their roots agree to this, relative to
/// the roots' modulus (inverse iteration converges to a residual of 1e-10 of it; two
/// distinct roots this close are a double root, whatever the walk).
const SAME_ROOT: f64 = 1e-7;

/// Whether two modes at one speed are the same root (see [`SAME_ROOT`]).
fn same_root(a: &Mode, b: &Mode) -> bool {
    (a.root - b.root).norm() <= SAME_ROOT * a.root.norm().max(b.root.norm()) && nc2o(a, b) > 0.5
}

/// Smallest gap between roots, relative to the root walked or to the line's frequency
/// (the larger), that limits its steps: an exact double root (the two bending planes of
/// an axisymmetric string) would otherwise stop the walk.
const GAP_FLOOR: f64 = 1e-3;

impl Walk<'_> {
    fn point(&self, rpm: f64, mode: Mode) -> Point {
        let slope = root_slopes(self.reduced, self.mass_lu, rpm, std::slice::from_ref(&mode))
            .first()
            .copied()
            .unwrap_or(c64::new(f64::NAN, f64::NAN));
        Point {
            h: excitation_value(self.order, &mode, rpm),
            rpm,
            mode,
            slope,
        }
    }

    /// The root of `from` continued to `to`: the points of the steps taken (the last one
    /// at `to`). Each step is predicted along the root's tangent and corrected by inverse
    /// iteration from there; it is taken when the root found has an NC2O of at least
    /// [`PATH_NC2O`] with the one at its start and its change over the step is that of
    /// the trapezoid rule on the two ends' slopes to a tenth (third order in the step on
    /// one smooth root, of the order of the distance between them on another); otherwise
    /// it is halved (the trapezoid rule down to [`TRAPEZOID_MIN_STEP_RPM`] only). Below
    /// [`CRITICAL_MIN_STEP_RPM`] a step is taken on the NC2O alone
    /// (a full solve when inverse iteration fails), as [`follow_path`] does.
    fn path(&self, from: &Point, to: f64) -> Result<Vec<Point>, CampbellError> {
        let two_pi = 2.0 * std::f64::consts::PI;
        let mut points = Vec::new();
        let mut here = from.clone();
        let mut step = (to - from.rpm).abs();
        let direction = if to >= from.rpm { 1.0 } else { -1.0 };
        while (to - here.rpm) * direction > 0.0 {
            let next = if (to - here.rpm).abs() <= step {
                to
            } else {
                here.rpm + direction * step
            };
            let taken = (next - here.rpm).abs();
            let delta = next - here.rpm;
            let predicted = here.mode.root + here.slope * (two_pi * delta);
            let mut start = here.mode.clone();
            if predicted.re.is_finite() && predicted.im.is_finite() {
                start.root = predicted;
            }
            let accepted = follow_by_inverse_iteration(self.reduced, None, &start, next)
                .filter(|m| nc2o(&here.mode, m) >= PATH_NC2O)
                .map(|m| self.point(next, m))
                .filter(|p| {
                    let change = p.mode.root - here.mode.root;
                    let trapezoid = (here.slope + p.slope) * (0.5 * two_pi * delta);
                    let error = (change - trapezoid).norm();
                    let smooth = !error.is_finite()
                        || taken <= TRAPEZOID_MIN_STEP_RPM
                        || error
                            <= 0.1 * change.norm().max(trapezoid.norm()).min(self.gap)
                                + 1e-9 * p.mode.root.norm();
                    smooth && (taken <= TRAPEZOID_MIN_STEP_RPM || change.norm() <= 0.5 * self.gap)
                });
            let point = match accepted {
                Some(p) => p,
                None if taken > 2.0 * CRITICAL_MIN_STEP_RPM => {
                    step = 0.5 * taken;
                    continue;
                }
                None => {
                    let never = |_: &Mode| false;
                    let mode = match follow_path(
                        self.reduced,
                        self.energy,
                        (here.rpm, &here.mode),
                        next,
                        taken,
                        &never,
                    )? {
                        PathEnd::Reached((_, mode)) => mode,
                        PathEnd::Stopped((_, (_, mode))) => mode,
                    };
                    self.point(next, mode)
                }
            };
            here = point.clone();
            points.push(point);
            step = 2.0 * taken;
        }
        Ok(points)
    }

    /// The root of `from` at `rpm` (see [`Walk::path`]).
    fn reach(&self, from: &Point, rpm: f64) -> Result<Point, CampbellError> {
        Ok(self.path(from, rpm)?.pop().unwrap_or_else(|| from.clone()))
    }

    /// Every crossing of the root of `start` with the line between `start.rpm` and `to`,
    /// and the root at each checkpoint of the walk (the ends of its parts of at most
    /// [`CRITICAL_PATH_STEP_RPM`], the same speeds for every walk of the interval; the
    /// last at `to`).
    fn crossings(&self, start: Point, to: f64) -> Result<Crossings, CampbellError> {
        let width = to - start.rpm;
        let steps = (width / CRITICAL_PATH_STEP_RPM).ceil().max(1.0) as usize;
        let mut found = Vec::new();
        let mut checkpoints = Vec::with_capacity(steps);
        let mut here = start;
        for k in 1..=steps {
            let rpm = if k == steps {
                to
            } else {
                here.rpm.max(to - width * (steps - k) as f64 / steps as f64)
            };
            for next in self.path(&here, rpm)? {
                self.scan(&here, &next, &mut found, 0)?;
                here = next;
            }
            checkpoints.push(here.mode.clone());
        }
        Ok(Crossings { found, checkpoints })
    }

    /// The crossings inside one step `a..b` of the path: a sign change of `h` refined by
    /// Brent's method; a dip of its Hermite interpolant towards zero halved first.
    fn scan(
        &self,
        a: &Point,
        b: &Point,
        found: &mut Vec<(f64, Mode)>,
        halvings: u32,
    ) -> Result<(), CampbellError> {
        let change = a.h * b.h < 0.0 || b.h == 0.0;
        if halvings < MAX_HALVINGS
            && b.rpm - a.rpm > CRITICAL_MIN_STEP_RPM
            && hermite_suspect(a, b, self.order)
        {
            let mid = 0.5 * (a.rpm + b.rpm);
            let mut here = a.clone();
            for next in self.path(a, mid)? {
                self.scan(&here, &next, found, halvings + 1)?;
                here = next;
            }
            return self.scan(&here, b, found, halvings + 1);
        }
        if change {
            found.push(self.brent(a, b)?);
        }
        Ok(())
    }

    /// The zero of `h` between `a` and `b` (of opposite signs, or `b.h == 0`), by Brent's
    /// method (inverse quadratic interpolation and secant steps, bisection whenever they
    /// leave the bracket or shrink it too slowly), each trial speed reached from the
    /// bracket's end nearest to it on the same root.
    fn brent(&self, a: &Point, b: &Point) -> Result<(f64, Mode), CampbellError> {
        if b.h == 0.0 {
            return Ok((b.rpm, b.mode.clone()));
        }
        // Notation of Brent (1973), `zero`: b the best point, c the other end of the
        // bracket, a the previous b.
        let (mut pa, mut pb) = (a.clone(), b.clone());
        if pa.h.abs() < pb.h.abs() {
            std::mem::swap(&mut pa, &mut pb);
        }
        let mut pc = pa.clone();
        let mut d = pb.rpm - pa.rpm;
        let mut e = d;
        for _ in 0..100 {
            if pb.h * pc.h > 0.0 {
                pc = pa.clone();
                d = pb.rpm - pa.rpm;
                e = d;
            }
            if pc.h.abs() < pb.h.abs() {
                pa = pb.clone();
                pb = pc.clone();
                pc = pa.clone();
            }
            let tolerance = 2.0 * f64::EPSILON * pb.rpm.abs() + 1e-12;
            let m = 0.5 * (pc.rpm - pb.rpm);
            let small = pb.h.abs() <= 1e-2 * CRITICAL_RESIDUAL * pb.mode.frequency_hz;
            if m.abs() <= tolerance || pb.h == 0.0 || small {
                break;
            }
            if e.abs() >= tolerance && pa.h.abs() > pb.h.abs() {
                let s = pb.h / pa.h;
                let (mut p, mut q);
                if pa.rpm == pc.rpm {
                    p = 2.0 * m * s;
                    q = 1.0 - s;
                } else {
                    let q0 = pa.h / pc.h;
                    let r = pb.h / pc.h;
                    p = s * (2.0 * m * q0 * (q0 - r) - (pb.rpm - pa.rpm) * (r - 1.0));
                    q = (q0 - 1.0) * (r - 1.0) * (s - 1.0);
                }
                if p > 0.0 {
                    q = -q;
                } else {
                    p = -p;
                }
                if 2.0 * p < (3.0 * m * q - (tolerance * q).abs()).min((e * q).abs()) {
                    e = d;
                    d = p / q;
                } else {
                    d = m;
                    e = m;
                }
            } else {
                d = m;
                e = m;
            }
            pa = pb.clone();
            let x = if d.abs() > tolerance {
                pb.rpm + d
            } else {
                pb.rpm + tolerance.copysign(m)
            };
            // From the bracket's end nearest to the trial speed.
            let from = if (x - pb.rpm).abs() <= (x - pc.rpm).abs() {
                &pb
            } else {
                &pc
            };
            pb = self.reach(from, x)?;
        }
        Ok((pb.rpm, pb.mode))
    }
}

/// Whether the cubic Hermite interpolant of `h` over `a..b` (values and slopes at both
/// ends) has more sign changes than its ends show, or comes, inside, more than halfway
/// from the nearer end to zero: a root that crosses the line and back inside the step,
/// or grazes it, and the step is halved.
fn hermite_suspect(a: &Point, b: &Point, order: f64) -> bool {
    let width = b.rpm - a.rpm;
    let (ma, mb) = (a.h_slope(order) * width, b.h_slope(order) * width);
    if !(width > 0.0 && ma.is_finite() && mb.is_finite()) {
        return false;
    }
    let (ha, hb) = (a.h, b.h);
    let value = |t: f64| {
        let (t2, t3) = (t * t, t * t * t);
        (2.0 * t3 - 3.0 * t2 + 1.0) * ha
            + (t3 - 2.0 * t2 + t) * ma
            + (-2.0 * t3 + 3.0 * t2) * hb
            + (t3 - t2) * mb
    };
    let mut changes = 0;
    let mut previous = ha;
    let mut nearest = f64::INFINITY;
    for k in 1..=HERMITE_SAMPLES {
        let p = value(k as f64 / HERMITE_SAMPLES as f64);
        if k < HERMITE_SAMPLES {
            nearest = nearest.min(p.abs());
        }
        if p * previous < 0.0 {
            changes += 1;
        }
        if p != 0.0 {
            previous = p;
        }
    }
    let ends = usize::from(ha * hb < 0.0);
    changes > ends || (ends == 0 && nearest < 0.5 * ha.abs().min(hb.abs()))
}

/// Whether the track's `h` over one grid interval may vanish inside it: a sign change, a
/// change larger than its distance to zero (the root may be another than the grid's label
/// at the far end, as at a veering, or turn), or a Hermite interpolant that comes near
/// zero.
fn may_cross(a: &Point, b: &Point, order: f64) -> bool {
    let (ha, hb) = (a.h, b.h);
    ha * hb <= 0.0 || ha.abs().min(hb.abs()) <= (ha - hb).abs() || hermite_suspect(a, b, order)
}

/// The track of a mode found at `rpm` inside the grid interval `interval`: the one whose
/// mode at the nearer of its two grid speeds is most like it (NC2O). The tracks follow
/// mode shapes (MODEL.md §10), and a root followed continuously through a veering takes
/// the other shape: labelled from the nearer grid speed, a crossing gets the label of its
/// shape there, not that of the root's start, whose side of the veering depends on the
/// grid.
fn track_of(speeds: &[SpeedSolution], interval: usize, rpm: f64, mode: &Mode) -> usize {
    let (a, b) = (&speeds[interval], &speeds[interval + 1]);
    let nearer = if rpm - a.speed_rpm <= b.speed_rpm - rpm {
        a
    } else {
        b
    };
    nearer
        .modes
        .iter()
        .enumerate()
        .filter(|(_, m)| !m.rigid)
        .map(|(t, m)| (nc2o(mode, m), t))
        .max_by(|x, y| x.0.total_cmp(&y.0).then(y.1.cmp(&x.1)))
        .map_or(0, |(_, t)| t)
}

/// Every critical speed of a tracked sweep, for each excitation order: the crossings of
/// each root followed from each grid speed to the next (see the module's header), listed
/// under the track whose mode it resembles most at the nearer grid speed ([`track_of`]); two that are one root's crossing
/// (the same order and speed, NC2O above 0.99) are one, under the lower track. Sorted by
/// speed, then track.
pub(super) fn critical_speeds(
    reduced: &ReducedSystem,
    energy: &EnergySplit,
    mass_lu: &PartialPivLu<f64>,
    speeds: &[SpeedSolution],
    slopes: &[Vec<c64>],
    orders: &[f64],
) -> Result<Vec<CriticalSpeed>, CampbellError> {
    let tracks = speeds.first().map_or(0, |s| s.modes.len());
    let mut critical = Vec::new();
    let point = |i: usize, t: usize, order: f64| Point {
        rpm: speeds[i].speed_rpm,
        mode: speeds[i].modes[t].clone(),
        h: excitation_value(order, &speeds[i].modes[t], speeds[i].speed_rpm),
        slope: slopes[i][t],
    };
    // A root real at both grid speeds stays at f = 0 below the line; so does a neutral one
    // (zero to rounding against the spectrum: the free turn of a helix about a vertical
    // hole). Rigid-body roots have no critical speed.
    let walkable = |i: usize, t: usize| {
        let (ma, mb) = (&speeds[i].modes[t], &speeds[i + 1].modes[t]);
        let real = |m: &Mode| m.root.im.abs() <= REAL_ROOT * m.root.norm();
        let neutral = |s: &SpeedSolution, m: &Mode| {
            let scale = s.modes.iter().map(|x| x.root.norm()).fold(0.0, f64::max);
            m.root.norm() <= NEUTRAL_ROOT * scale
        };
        let still = |s: &SpeedSolution, m: &Mode| real(m) || neutral(s, m);
        let still_over = still(&speeds[i], ma) && still(&speeds[i + 1], mb);
        !(ma.rigid || mb.rigid || still_over)
    };
    // The distance from the root of track `t` to its nearest neighbour at the interval's
    // two grid speeds. The line's frequency at the interval's end (rad/s) bounds the floor
    // from below: roots close together near f = 0 (a real pair, a backward whirl through
    // zero), far below the line, would otherwise cut the steps to nothing.
    let gap_of = |i: usize, t: usize, order: f64| {
        let line = 2.0 * std::f64::consts::PI * order * speeds[i + 1].speed_rpm / 60.0;
        let gap = |s: &SpeedSolution| {
            let r = s.modes[t].root;
            s.modes
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != t)
                .map(|(_, m)| (m.root - r).norm())
                .fold(f64::INFINITY, f64::min)
                .max(GAP_FLOOR * r.norm().max(line))
        };
        gap(&speeds[i]).min(gap(&speeds[i + 1]))
    };
    let mut jobs = Vec::new();
    for (o, &order) in orders.iter().enumerate() {
        for t in 0..tracks {
            if let Some(first) = speeds.first() {
                let m = &first.modes[t];
                if !m.rigid
                    && first.speed_rpm > 0.0
                    && excitation_value(order, m, first.speed_rpm) == 0.0
                {
                    critical.push(CriticalSpeed {
                        track: t,
                        order,
                        speed_rpm: first.speed_rpm,
                        frequency_hz: m.frequency_hz,
                        kind: m.kind.kind,
                    });
                }
            }
            for i in 0..speeds.len().saturating_sub(1) {
                if walkable(i, t) && may_cross(&point(i, t, order), &point(i + 1, t, order), order)
                {
                    jobs.push(WalkJob {
                        interval: i,
                        order: o,
                        track: t,
                        gap: gap_of(i, t, order),
                        tries: 0,
                    });
                }
            }
        }
    }
    // The walks of one interval and order must each hold their own root: a step that
    // jumps to a neighbouring root (at a veering narrower than the step, which the gap
    // measured at the grid speeds does not see) loses that root's crossing, and where it
    // jumps depends on the grid. Two walks that hold one root at a checkpoint are made
    // again with a smaller gap; a walk that ends on the root of a track not walked has
    // that track walked too (its own walk then ends on the same root, or the first walk
    // is the track's continuation), until the walked roots at the interval's end are
    // those the walks started from, one to one.
    let mut done: std::collections::BTreeMap<(usize, usize, usize), (WalkJob, Crossings)> =
        std::collections::BTreeMap::new();
    while !jobs.is_empty() {
        let walked = jobs
            .par_iter()
            .map(|job| -> Result<(WalkJob, Crossings), CampbellError> {
                let order = orders[job.order];
                let walk = Walk {
                    reduced,
                    energy,
                    mass_lu,
                    order,
                    gap: job.gap,
                };
                let end = speeds[job.interval + 1].speed_rpm;
                Ok((
                    *job,
                    walk.crossings(point(job.interval, job.track, order), end)?,
                ))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let mut groups: Vec<(usize, usize)> =
            walked.iter().map(|(j, _)| (j.interval, j.order)).collect();
        groups.sort_unstable();
        groups.dedup();
        for (job, result) in walked {
            done.insert((job.interval, job.order, job.track), (job, result));
        }
        jobs = Vec::new();
        for (i, o) in groups {
            let group: Vec<&(WalkJob, Crossings)> = done
                .range((i, o, 0)..(i, o, tracks))
                .map(|(_, w)| w)
                .collect();
            for (x, (job, walk)) in group.iter().enumerate() {
                // One root at a checkpoint, or one crossing found by both (a walk that
                // went over to its neighbour and back inside one part, or whose Brent
                // iterate was reached on the neighbour: a veering at the line).
                let shared = group.iter().enumerate().any(|(y, (_, other))| {
                    y != x
                        && (walk
                            .checkpoints
                            .iter()
                            .zip(&other.checkpoints)
                            .any(|(a, b)| same_root(a, b))
                            || walk.found.iter().any(|(p, a)| {
                                other.found.iter().any(|(q, b)| {
                                    (p - q).abs() <= SAME_ROOT * p.abs().max(1.0) && same_root(a, b)
                                })
                            }))
                });
                if shared && job.tries < MAX_REWALKS {
                    jobs.push(WalkJob {
                        gap: 0.25 * job.gap,
                        tries: job.tries + 1,
                        ..*job
                    });
                }
                let Some(end) = walk.checkpoints.last() else {
                    continue;
                };
                let label = speeds[i + 1]
                    .modes
                    .iter()
                    .enumerate()
                    .filter(|(_, m)| !m.rigid)
                    .map(|(t, m)| (nc2o(end, m), t))
                    .max_by(|a, b| a.0.total_cmp(&b.0).then(b.1.cmp(&a.1)))
                    .map(|(_, t)| t);
                if let Some(t) = label {
                    let walked = group.iter().any(|(j, _)| j.track == t)
                        || jobs
                            .iter()
                            .any(|j| (j.interval, j.order, j.track) == (i, o, t));
                    if !walked && walkable(i, t) {
                        jobs.push(WalkJob {
                            interval: i,
                            order: o,
                            track: t,
                            gap: gap_of(i, t, orders[o]),
                            tries: 0,
                        });
                    }
                }
            }
        }
    }
    let found: Vec<Vec<(usize, f64, f64, Mode)>> = done
        .into_values()
        .map(|(job, walk)| {
            walk.found
                .into_iter()
                // A real root (its frequency the rounding of a zero imaginary part) meets
                // the line only at rest, and a crossing at rest is no resonance: no
                // critical speed.
                .filter(|(x, m)| {
                    !m.rigid && m.root.im.abs() > REAL_ROOT * m.root.norm() && *x > AT_REST_RPM
                })
                .map(|(x, m)| {
                    (
                        track_of(speeds, job.interval, x, &m),
                        orders[job.order],
                        x,
                        m,
                    )
                })
                .collect()
        })
        .collect();
    let mut rows: Vec<(usize, f64, f64, Mode)> = found.into_iter().flatten().collect();
    rows.sort_by(|a, b| a.2.total_cmp(&b.2).then(a.0.cmp(&b.0)));
    let mut kept: Vec<(usize, f64, f64, Mode)> = Vec::new();
    for row in rows {
        let same = kept.iter().any(|k| {
            k.1 == row.1
                && (k.2 - row.2).abs() <= 1e-7 * row.2.abs().max(1.0)
                && nc2o(&k.3, &row.3) > 0.99
        });
        if !same {
            kept.push(row);
        }
    }
    critical.extend(
        kept.into_iter()
            .map(|(track, order, speed_rpm, mode)| CriticalSpeed {
                track,
                order,
                speed_rpm,
                frequency_hz: mode.frequency_hz,
                kind: energy.classify(mode.coordinates()).kind,
            }),
    );
    critical.sort_by(|a, b| {
        a.speed_rpm
            .total_cmp(&b.speed_rpm)
            .then(a.track.cmp(&b.track))
    });
    Ok(critical)
}

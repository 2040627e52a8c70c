//! The Campbell diagram (MODEL.md §8–10; the paper's Eq. 18–20).
//!
//! Every Omega-independent matrix is projected once on the modal basis; for each speed
//! only the small reduced `m`, `c(Omega) = c_M m_a + c_K k_s + Omega (g + c_fe) + c_eta`
//! and `k(Omega) = k1 + Omega² k_fe` are formed and the companion form of
//! `(r² m + r c + k) q = 0` is solved densely. Modes are classified by Eq. 20, tracked
//! across speeds by the NC2O criterion with a one-to-one assignment, and the critical
//! speeds and instability onsets are refined between grid speeds.

mod critical;
mod divergence;
mod error;
mod follow;
mod reduce;
mod refine;
mod slope;
mod sweep;
mod track;

pub use error::CampbellError;
pub use follow::mode_at;
pub use reduce::{buckled_at_rest, physical_shape, LoadKnots, ReducedSystem};
pub use refine::analyse;
pub use sweep::{solve_speed, sweep, Mode, SpeedSolution, STABILITY_TOLERANCE};
pub use track::{assign, nc2o, nc2o_matrix, track_on};

use crate::modal::basis::ModalBasis;
use crate::model::dofs::Kind;
use crate::Model;

/// A crossing of a track with an excitation line `f = order * rpm / 60`.
#[derive(Debug, Clone, PartialEq)]
pub struct CriticalSpeed {
    pub track: usize,
    pub order: f64,
    pub speed_rpm: f64,
    pub frequency_hz: f64,
    pub kind: Kind,
}

/// A speed range where a track is unstable (alpha > 0).
#[derive(Debug, Clone, PartialEq)]
pub struct InstabilityRange {
    pub track: usize,
    pub kind: Kind,
    pub from_rpm: f64,
    /// End of the range (the last speed of the sweep when it stays unstable).
    pub to_rpm: f64,
    /// Whether `from_rpm` was refined (false when the track is unstable from the first speed).
    pub onset_refined: bool,
}

/// How violent an instability range is (the linear verdict): its largest growth rate
/// over the grid speeds inside the range and what it means for an engineer there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Severity {
    /// 1/s: the largest growth rate alpha of the track at the grid speeds in the range.
    pub max_growth_rate: f64,
    /// rpm: the grid speed where it is reached.
    pub at_rpm: f64,
    /// s: the e-folding time `1/alpha` there (the amplitude grows by e in that time).
    pub efolding_time_s: f64,
    /// `alpha · 60 / rpm`: the logarithmic growth per revolution of the string there (the
    /// amplitude grows by `exp` of it each turn); `None` at rest.
    pub growth_per_revolution: Option<f64>,
}

impl Severity {
    fn new(alpha: f64, rpm: f64) -> Severity {
        Severity {
            max_growth_rate: alpha,
            at_rpm: rpm,
            efolding_time_s: 1.0 / alpha,
            growth_per_revolution: (rpm > 0.0).then(|| alpha * 60.0 / rpm),
        }
    }
}

impl InstabilityRange {
    /// The severity of the range from the grid speeds of `campbell` inside it; `None`
    /// when no grid speed lies inside (a range between two grid speeds).
    fn grid_severity(&self, campbell: &Campbell) -> Option<Severity> {
        let mut best: Option<(f64, f64)> = None;
        for s in &campbell.speeds {
            if s.speed_rpm < self.from_rpm || s.speed_rpm > self.to_rpm {
                continue;
            }
            let Some(m) = s.modes.get(self.track) else {
                continue;
            };
            if m.growth_rate > 0.0 && best.is_none_or(|b| m.growth_rate > b.0) {
                best = Some((m.growth_rate, s.speed_rpm));
            }
        }
        best.map(|(alpha, rpm)| Severity::new(alpha, rpm))
    }
}

/// The severity of each instability range: from the grid speeds inside it, or for a
/// range between two grid speeds from the root followed to the range's middle (`None`
/// if it does not grow there).
pub fn severities(
    reduced: &ReducedSystem,
    energy: &crate::modal::kind::EnergySplit,
    campbell: &Campbell,
) -> Vec<Option<Severity>> {
    campbell
        .instabilities
        .iter()
        .map(|r| {
            r.grid_severity(campbell).or_else(|| {
                let mid = 0.5 * (r.from_rpm + r.to_rpm);
                let mode = mode_at(reduced, energy, campbell, r.track, mid).ok()?;
                (mode.growth_rate > 0.0).then(|| Severity::new(mode.growth_rate, mid))
            })
        })
        .collect()
}

/// The Campbell diagram: the tracked sweep and what is read from it.
#[derive(Debug, Clone)]
pub struct Campbell {
    pub speeds: Vec<SpeedSolution>,
    pub critical_speeds: Vec<CriticalSpeed>,
    pub instabilities: Vec<InstabilityRange>,
    /// How severe each range of `instabilities` is (`None`: no growth found in it).
    pub severity: Vec<Option<Severity>>,
    /// Buckled at rest: a real non-negative root at Omega = 0 (MODEL.md §7).
    pub buckled_at_rest: bool,
}

impl Campbell {
    /// Lowest speed at which any track becomes unstable.
    pub fn instability_onset_rpm(&self) -> Option<f64> {
        self.instabilities
            .iter()
            .map(|r| r.from_rpm)
            .fold(None, |a: Option<f64>, b| Some(a.map_or(b, |a| a.min(b))))
    }

    pub fn track_count(&self) -> usize {
        self.speeds.first().map(|s| s.modes.len()).unwrap_or(0)
    }
}

/// The whole Campbell stage: sweep, track, analyse, on one pool of `threads` workers. A
/// worker's panic is [`CampbellError::Pool`].
pub fn campbell(
    model: &Model,
    reduced: &ReducedSystem,
    basis: &ModalBasis,
    threads: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Campbell, CampbellError> {
    let energy = &basis.energy;
    let settings = &model.case.campbell;
    crate::parallel::on_pool(threads, || {
        let mut speeds = sweep(reduced, energy, &settings.speeds_rpm, threads, progress)?;
        track_on(&mut speeds, threads);
        let (mut critical_speeds, instabilities) = analyse(
            reduced,
            energy,
            &speeds,
            &settings.excitation_orders,
            threads,
        )?;
        let buckled = buckled_at_rest(reduced)?;
        if buckled {
            // A real root at rest (a buckled motion) meets every excitation line at
            // Omega = 0: that is no critical speed (the buckling issue).
            critical_speeds.retain(|c| !at_rest(c.speed_rpm, c.frequency_hz));
        }
        let mut c = Campbell {
            speeds,
            critical_speeds,
            instabilities,
            severity: Vec::new(),
            buckled_at_rest: buckled,
        };
        c.severity = severities(reduced, energy, &c);
        Ok(c)
    })?
}

/// A critical speed of a zero-frequency root at (numerically) zero speed.
fn at_rest(speed_rpm: f64, frequency_hz: f64) -> bool {
    speed_rpm.abs() < 1e-3 && frequency_hz.abs() < 1e-3
}

#[cfg(test)]
mod tests {
    use super::CampbellError;
    use crate::case::Case;
    use crate::parallel::PoolError;
    use crate::pipeline::Analysis;
    use std::path::Path;

    #[test]
    fn a_worker_panicking_in_the_sweep_is_an_error_not_a_missing_speed() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/friswell_5_9_1.toml");
        let a = Analysis::new(Case::from_file(&path).unwrap()).unwrap();
        let progress = |done: usize, _: usize| {
            if done == 7 {
                panic!("progress callback failed at speed {done}");
            }
        };
        let result = super::campbell(&a.model, &a.reduced, &a.basis, 2, &progress);
        match result {
            Err(e @ CampbellError::Pool(PoolError::Panicked(_))) => assert_eq!(
                e.to_string(),
                "campbell: a worker thread panicked: progress callback failed at speed 7"
            ),
            other => panic!("expected a worker panic, got {other:?}"),
        }
        // Without the panic the same call succeeds, on one worker or three alike.
        let one = super::campbell(&a.model, &a.reduced, &a.basis, 1, &|_, _| {}).unwrap();
        let three = super::campbell(&a.model, &a.reduced, &a.basis, 3, &|_, _| {}).unwrap();
        assert_eq!(one.speeds.len(), a.model.case.campbell.speeds_rpm.len());
        assert_eq!(one.critical_speeds, three.critical_speeds);
    }
}

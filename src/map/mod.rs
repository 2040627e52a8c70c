//! The operating map (`drillstring map`): for each WOB of `[map] wob` the whole pipeline
//! again (statics, basis, Campbell diagram, forced response), and at every
//! speed what decides whether to drill there. The WOB values run in parallel, one worker
//! each; inside a point the Campbell sweep and the forced response may use the other
//! workers when they are idle (the last points), and since neither depends on the thread
//! count a point is computed exactly as the single run of the case with that WOB,
//! whatever the number of threads.

use crate::case::units::Quantity;
use crate::case::Case;
use crate::parallel::{on_pool, PoolError};
use crate::pipeline::Run;
use crate::Error;
use rayon::prelude::*;

/// A failure of the operating map as a whole (a WOB whose run fails is a row of the map,
/// [`MapRow::failure`], not an error).
#[derive(Debug, thiserror::Error)]
pub enum MapError {
    #[error("{file}: map.wob: the case has no [map] wob list")]
    NoWob { file: String },
    /// The pool of workers over the WOB values (a worker's panic, or a pool that could
    /// not start).
    #[error("map: {0}")]
    Pool(#[from] PoolError),
    /// No WOB value could be computed: the first WOB's failure, of its own kind (a solver
    /// failure stays one).
    #[error("map: no WOB point could be computed; WOB {wob}: {source}")]
    NoPoint {
        /// The first WOB, in the case's units.
        wob: String,
        source: Box<Error>,
    },
}

/// Separation margin of `near_critical`: a speed within 10 % of a critical speed.
pub const CRITICAL_MARGIN: f64 = 0.10;

/// One speed of one WOB, or a WOB whose pipeline failed.
#[derive(Debug, Clone, PartialEq)]
pub struct MapRow {
    /// Why the point's run failed (one line), for the one row of a WOB that failed (its
    /// speed is then NaN and the values below 0 and false); `None` for a computed row.
    pub failure: Option<String>,
    pub wob: f64,
    pub speed_rpm: f64,
    /// Largest growth rate of the non-rigid modes (1/s).
    pub max_growth_rate: f64,
    /// A mode is unstable beyond `[response] growth_rate_limit`.
    pub unstable: bool,
    /// Largest summed alternating bending stress (Pa; 0 without excitations).
    pub max_bending_stress_pa: f64,
    /// Within [`CRITICAL_MARGIN`] of a critical speed of that WOB's Campbell diagram.
    pub near_critical: bool,
    /// The forced response's safe speed (stress below the limit, no growing mode, no
    /// resonance within the separation margin).
    pub safe: bool,
    /// Why the speed is not safe (the forced response's reasons; the growth alone
    /// without excitations).
    pub reasons: crate::response::Reasons,
}

/// The operating map: its rows, WOB by WOB and speed by speed, and the critical speeds
/// (rpm) of each WOB's Campbell diagram, as `(wob, speed_rpm)`.
#[derive(Debug, Clone, PartialEq)]
pub struct OperatingMap {
    pub rows: Vec<MapRow>,
    pub critical_speeds: Vec<(f64, f64)>,
}

/// The rows of one WOB: the pipeline run on the case with `loads.wob = wob` (the
/// Campbell sweep and the forced response on `threads` workers: their results do not
/// depend on the count), and that run's critical speeds (rpm).
pub fn map_point(case: &Case, wob: f64, threads: usize) -> Result<(Vec<MapRow>, Vec<f64>), Error> {
    let mut case = case.clone();
    case.loads.wob = wob;
    // A TOB table against rpm (a WOB table is refused with [map]): every knot at this WOB.
    if let Some(s) = case.speed_loads.as_mut() {
        for k in &mut s.knots {
            k.wob = wob;
        }
    }
    let mut run = Run::new(case)?;
    // The map reads neither the buckling stage nor the warnings: its critical-WOB
    // bisection is left out (the statics, and so every map value, are unchanged).
    run.skip_buckling = true;
    run.campbell(Some(threads), &|_, _| {})?;
    run.response(Some(threads))?;
    let c = run
        .campbell
        .as_ref()
        .ok_or(Error::Stage("Campbell diagram"))?;
    let limit = run.model.case.response.growth_rate_limit;
    let near = |rpm: f64| {
        c.critical_speeds
            .iter()
            .any(|s| (rpm - s.speed_rpm).abs() <= CRITICAL_MARGIN * s.speed_rpm)
    };
    let rows = c
        .speeds
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let modes = s.modes.iter().filter(|m| !m.rigid);
            let growth = modes
                .clone()
                .map(|m| m.growth_rate)
                .fold(f64::NEG_INFINITY, f64::max);
            let unstable = modes
                .into_iter()
                .any(|m| !m.stable() && m.growth_rate > limit);
            let (stress, safe, reasons) = match &run.response {
                Some(r) => (r.summed_stress[i], r.safe[i], r.reasons[i]),
                None => (
                    0.0,
                    !unstable,
                    crate::response::Reasons {
                        growth: unstable,
                        ..Default::default()
                    },
                ),
            };
            MapRow {
                failure: None,
                wob,
                speed_rpm: s.speed_rpm,
                max_growth_rate: if growth.is_finite() { growth } else { 0.0 },
                unstable,
                max_bending_stress_pa: stress,
                near_critical: near(s.speed_rpm),
                safe,
                reasons,
            }
        })
        .collect();
    Ok((
        rows,
        c.critical_speeds.iter().map(|s| s.speed_rpm).collect(),
    ))
}

impl MapRow {
    /// The row of a WOB whose run failed with `message`.
    pub fn failed(wob: f64, message: String) -> MapRow {
        MapRow {
            failure: Some(message),
            wob,
            speed_rpm: f64::NAN,
            max_growth_rate: 0.0,
            unstable: false,
            max_bending_stress_pa: 0.0,
            near_critical: false,
            safe: false,
            reasons: crate::response::Reasons::default(),
        }
    }
}

impl OperatingMap {
    /// The WOB values whose run failed, with the reason.
    pub fn failures(&self) -> impl Iterator<Item = (f64, &str)> {
        self.rows
            .iter()
            .filter_map(|r| r.failure.as_deref().map(|m| (r.wob, m)))
    }
}

/// The map of every WOB of `[map] wob`, WOB by WOB in the order given, on `threads`
/// workers. A WOB whose run fails (its statics, say, above lock-up) is one row with the
/// reason (`MapRow::failure`) and the others are computed as usual; only a map with no
/// point computed at all is an error.
pub fn operating_map(case: &Case, threads: usize) -> Result<OperatingMap, MapError> {
    if case.map_wob.is_empty() {
        return Err(MapError::NoWob {
            file: case.file.display().to_string(),
        });
    }
    let points: Vec<_> = on_pool(threads, || {
        case.map_wob
            .par_iter()
            .map(|&wob| map_point(case, wob, threads.max(1)))
            .collect()
    })?;
    if points.iter().all(Result::is_err) {
        // (`map_wob` is not empty: the first point is there, and failed.)
        let first = points.into_iter().next().and_then(Result::err);
        return Err(MapError::NoPoint {
            wob: case.units.written(Quantity::Force, case.map_wob[0]),
            source: Box::new(first.unwrap_or(Error::Stage("operating map"))),
        });
    }
    let mut map = OperatingMap {
        rows: Vec::new(),
        critical_speeds: Vec::new(),
    };
    for (&wob, point) in case.map_wob.iter().zip(points) {
        match point {
            Ok((rows, critical)) => {
                map.rows.extend(rows);
                map.critical_speeds
                    .extend(critical.into_iter().map(|rpm| (wob, rpm)));
            }
            Err(e) => map.rows.push(MapRow::failed(wob, e.to_string())),
        }
    }
    Ok(map)
}

//! The forced response (MODEL.md §12, docs/forced-response.md): the steady-state harmonic
//! response to each excitation of the case at every speed of the sweep, the bending
//! moment and stress along the string, and the speeds that are safe to drill at.
//!
//! - `load`: the complex load vector of an excitation;
//! - `solve`: the dynamic stiffness `−ω² M + iω C(Ω) + K(Ω)` on the full banded model or
//!   on the modal basis, factorized once per (speed, order);
//! - `recover`: orbits, bending moments and stresses at the nodes;
//! - `resonance`: the separation margins and amplification factors (MODEL.md §13);
//! - `windows`: the summed stress, the reasons a speed is not safe, the safe speeds and
//!   their ranges.

pub mod load;
pub mod recover;
pub mod resonance;
pub mod solve;
pub mod windows;

use crate::campbell::{Campbell, ReducedSystem};
use crate::case::{Excitation, ResponseModel};
use crate::modal::basis::ModalBasis;
use crate::modal::system::SystemMatrices;
use crate::Model;
use rayon::prelude::*;

pub use recover::NodeAmplitudes;
pub use resonance::{Resonance, ResponsePeak};
pub use windows::{Reasons, VerdictRange, WorstStress};

/// What can go wrong in the forced response.
#[derive(Debug, thiserror::Error)]
pub enum ResponseError {
    #[error(
        "forced response: the dynamic stiffness is singular at {speed_rpm} rpm for excitation \
         '{excitation}' ({frequency_hz} Hz): an undamped resonance or a free rigid motion at \
         that frequency; add damping or move the speed"
    )]
    Singular {
        excitation: String,
        speed_rpm: f64,
        frequency_hz: f64,
    },
    /// The pool of workers over the speeds (a worker's panic, or a pool that could not
    /// start).
    #[error("forced response: {0}")]
    Pool(#[from] crate::parallel::PoolError),
}

/// One excitation at one speed.
#[derive(Debug, Clone, PartialEq)]
pub struct Harmonic {
    /// `order × rpm / 60` (negative for a backward excitation).
    pub frequency_hz: f64,
    pub amplitudes: NodeAmplitudes,
}

/// The forced response over the sweep.
#[derive(Debug, Clone)]
pub struct Response {
    pub model: ResponseModel,
    pub speeds_rpm: Vec<f64>,
    pub excitations: Vec<Excitation>,
    /// `[speed][excitation]`.
    pub harmonics: Vec<Vec<Harmonic>>,
    /// The node of each probe of `[response] probes`.
    pub probe_nodes: Vec<usize>,
    /// Per speed: the largest over the nodes of the stress summed over the excitations.
    pub summed_stress: Vec<f64>,
    /// Per speed: the largest growth rate of the Campbell diagram (1/s; `None` without it).
    pub growth_rate: Vec<Option<f64>>,
    /// Per speed: the largest over the nodes of the summed stress over the node's limit.
    pub stress_ratio: Vec<f64>,
    /// Per speed: why it is not safe (stress, growth, resonance; none when safe).
    pub reasons: Vec<Reasons>,
    /// Per speed: the resonant mode of largest amplification factor, if any.
    pub resonances: Vec<Option<Resonance>>,
    /// Per speed: no reason holds (summed stress below the limit, no mode growing faster
    /// than allowed, no resonance within the margin).
    pub safe: Vec<bool>,
    /// Ranges `[from, to]` (rpm) of consecutive safe speeds of the sweep.
    pub safe_windows: Vec<(f64, f64)>,
    /// The whole sweep cut into runs of consecutive speeds with the same reasons.
    pub verdict_ranges: Vec<VerdictRange>,
    /// The peaks of the excitations' response curves and their half-power
    /// amplification factors.
    pub peaks: Vec<ResponsePeak>,
    pub worst: Option<WorstStress>,
    /// Pa: the smallest of `node_limits` (the one limit of the plots and the summary;
    /// `[response] stress_limit` when the case gives it).
    pub stress_limit: f64,
    /// Pa: the stress limit at every node (`windows::node_limits`).
    pub node_limits: Vec<f64>,
    /// Shown in the case's units.
    pub warnings: Vec<crate::case::Warning>,
}

/// The forced response of the case's excitations at every speed of its sweep, on the
/// model `how`, on `threads` workers (speeds in parallel; the result does not depend on
/// the thread count). `campbell` gives the growth rates for the safe speeds. With
/// speed-dependent loads the full model needs the knots' matrices:
/// [`respond_with_knots`] (what `Run::response` calls).
pub fn respond(
    model: &Model,
    system: &SystemMatrices,
    basis: &ModalBasis,
    reduced: &ReducedSystem,
    campbell: Option<&Campbell>,
    how: ResponseModel,
    threads: usize,
) -> Result<Response, ResponseError> {
    respond_with_knots(model, system, None, basis, reduced, campbell, how, threads)
}

/// [`respond`] with speed-dependent loads: the full model's stiffness of each speed
/// interpolated between the load knots' (`knots`; `system` is the first knot's). The
/// reduced model takes its knots from `reduced` itself.
#[allow(clippy::too_many_arguments)]
pub fn respond_with_knots(
    model: &Model,
    system: &SystemMatrices,
    knots: Option<solve::FullKnots>,
    basis: &ModalBasis,
    reduced: &ReducedSystem,
    campbell: Option<&Campbell>,
    how: ResponseModel,
    threads: usize,
) -> Result<Response, ResponseError> {
    let case = &model.case;
    let excitations = case.excitations.clone();
    let speeds_rpm = case.campbell.speeds_rpm.clone();
    let warnings: Vec<crate::case::Warning> = excitations
        .iter()
        .enumerate()
        .flat_map(|(i, x)| {
            [
                load::moved_warning(model, i, x),
                load::constrained_warning(model, i, x),
            ]
        })
        .flatten()
        .collect();
    let recovery = recover::Recovery::new(model);
    let full = match knots {
        None => solve::FullMatrices::new(model, system),
        Some(k) => solve::FullMatrices::with_knots(model, system, k),
    };
    let extra = (how == ResponseModel::Reduced).then(|| solve::ReducedResponse::new(system, basis));
    let reduced_pair = extra.as_ref().map(|e| (reduced, e));
    // The distinct orders, each factorized once per speed.
    let mut orders: Vec<f64> = Vec::new();
    for x in &excitations {
        if !orders.contains(&x.order) {
            orders.push(x.order);
        }
    }
    // Each worker keeps its last factorization's storage for the next one (`spare`).
    type Spare = solve::Spare;
    let at_speed = |rpm: f64, spare: &mut Spare| -> Result<Vec<Harmonic>, ResponseError> {
        let speed = rpm * std::f64::consts::PI / 30.0;
        let mut out: Vec<Option<Harmonic>> = vec![None; excitations.len()];
        for &order in &orders {
            let omega = order * speed;
            let frequency_hz = order * rpm / 60.0;
            let loads: Vec<(usize, Vec<faer::c64>)> = excitations
                .iter()
                .enumerate()
                .filter(|(_, x)| x.order == order)
                .map(|(i, x)| (i, load::load_vector(model, x, omega)))
                .collect();
            let nonzero = |f: &[faer::c64]| f.iter().any(|z| z.re != 0.0 || z.im != 0.0);
            // The non-zero loads, forward-substituted during the factorization.
            let mut forwarded: Vec<Vec<faer::c64>> = loads
                .iter()
                .filter(|(_, f)| nonzero(f))
                .map(|(_, f)| f.clone())
                .collect();
            let factor = if forwarded.is_empty() {
                None
            } else {
                let mut rhs: Vec<&mut [faer::c64]> =
                    forwarded.iter_mut().map(|f| f.as_mut_slice()).collect();
                let f = solve::factorize(
                    &full,
                    reduced_pair,
                    speed,
                    omega,
                    std::mem::take(spare),
                    &mut rhs,
                )
                .map_err(|_| ResponseError::Singular {
                    excitation: excitations[loads[0].0].name.clone(),
                    speed_rpm: rpm,
                    frequency_hz,
                })?;
                Some(f)
            };
            let mut forwarded = forwarded.into_iter();
            for (i, f) in loads {
                let x = match (&factor, nonzero(&f)) {
                    (Some(lu), true) => lu.solve(&f, forwarded.next().unwrap_or_default()),
                    _ => f,
                };
                let amplitudes = recovery.amplitudes(model, &x, excitations[i].phase_deg);
                out[i] = Some(Harmonic {
                    frequency_hz,
                    amplitudes,
                });
            }
            if let Some(f) = factor {
                *spare = f.into_storage();
            }
        }
        Ok(out.into_iter().flatten().collect())
    };
    let harmonics = crate::parallel::on_pool(threads, || {
        speeds_rpm
            .par_iter()
            .map_init(solve::Spare::default, |spare, &rpm| at_speed(rpm, spare))
            .collect::<Result<Vec<_>, _>>()
    })??;
    let probe_nodes = case
        .response
        .probes
        .iter()
        .map(|&md| model.mesh.node_nearest(md))
        .collect();
    let node_limits = windows::node_limits(model);
    // The one limit shown (plots, summary): the smallest along the string.
    let stress_limit = node_limits
        .iter()
        .copied()
        .reduce(f64::min)
        .unwrap_or(case.response.stress_limit);
    let mut response = Response {
        model: how,
        speeds_rpm,
        excitations,
        harmonics,
        probe_nodes,
        summed_stress: Vec::new(),
        growth_rate: Vec::new(),
        stress_ratio: Vec::new(),
        reasons: Vec::new(),
        resonances: Vec::new(),
        safe: Vec::new(),
        safe_windows: Vec::new(),
        verdict_ranges: Vec::new(),
        peaks: Vec::new(),
        worst: None,
        stress_limit,
        node_limits,
        warnings,
    };
    windows::judge(
        &mut response,
        model,
        campbell,
        case.response.growth_rate_limit,
    );
    // A stress over its limit is a warning (the terminal, summary.json, the report).
    if let Some(w) = &response.worst {
        let limit = response
            .node_limits
            .get(w.node)
            .copied()
            .unwrap_or(stress_limit);
        if w.stress_pa > limit {
            use crate::case::units::Quantity::{Depth, Pressure, Speed};
            response.warnings.push(
                crate::case::Warning::new("forced response: the alternating bending stress ")
                    .value(Pressure, w.stress_pa, 1)
                    .text(" at ")
                    .value(Speed, w.speed_rpm, 0)
                    .text(", MD ")
                    .value(Depth, w.md, 1)
                    .text(" is over its limit ")
                    .value(Pressure, limit, 1)
                    .text(" (the speeds over it are not safe: safe_windows.csv)"),
            );
        }
    }
    Ok(response)
}

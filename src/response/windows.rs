//! Which speeds are safe: the alternating bending stress of all the excitations summed at
//! each node (their amplitudes added: the peak they reach together when their phases
//! meet, an upper bound for excitations of different frequencies) stays below the limit
//! everywhere, and no mode of the Campbell diagram grows faster than
//! `[response] growth_rate_limit`. The limit is each node's own (`node_limits`): the
//! explicit `[response] stress_limit` everywhere when the case gives it, else the
//! `endurance_limit` of the material of the elements meeting at the node (the smaller of
//! the two), else 1e8 Pa; the speed is judged on the largest ratio stress / limit along
//! the string. A safe window is a run of consecutive safe speeds of
//! the sweep, from its first to its last speed.

use super::Response;
use crate::campbell::Campbell;
use crate::Model;

/// The largest summed stress of the sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorstStress {
    /// Pa.
    pub stress_pa: f64,
    pub speed_rpm: f64,
    pub md: f64,
    pub speed_index: usize,
    pub node: usize,
}

/// The stress limit (Pa) at every node: `[response] stress_limit` when the case gives it;
/// otherwise the smaller `endurance_limit` of the materials of the (one or two) elements
/// meeting at the node, an element whose material has none taking the fallback 1e8 Pa.
pub fn node_limits(model: &Model) -> Vec<f64> {
    let settings = &model.case.response;
    let nodes = model.mesh.nodes.len();
    if settings.stress_limit_given {
        return vec![settings.stress_limit; nodes];
    }
    let mut limits = vec![f64::INFINITY; nodes];
    for e in &model.mesh.elements {
        let limit = model
            .case
            .components
            .get(e.component)
            .and_then(|c| c.material.endurance_limit)
            .unwrap_or(settings.stress_limit);
        for n in [e.top, e.bottom] {
            limits[n] = limits[n].min(limit);
        }
    }
    for l in &mut limits {
        if !l.is_finite() {
            *l = settings.stress_limit;
        }
    }
    limits
}

/// The stress summed over the excitations at every node, at speed index `s`.
pub fn summed_stress_at(response: &Response, s: usize) -> Vec<f64> {
    let mut total: Vec<f64> = Vec::new();
    for h in &response.harmonics[s] {
        let stress = &h.amplitudes.bending_stress;
        if total.is_empty() {
            total = stress.clone();
        } else {
            for (t, x) in total.iter_mut().zip(stress) {
                *t += x;
            }
        }
    }
    total
}

/// The largest growth rate of the non-rigid modes at each speed of the Campbell diagram,
/// and whether one of them is unstable beyond `limit`.
fn growth_at(campbell: &Campbell, rpm: f64, limit: f64) -> Option<(f64, bool)> {
    let speed = campbell
        .speeds
        .iter()
        .find(|s| (s.speed_rpm - rpm).abs() <= 1e-9 * rpm.abs().max(1.0))?;
    let modes = speed.modes.iter().filter(|m| !m.rigid);
    let growth = modes
        .clone()
        .map(|m| m.growth_rate)
        .fold(f64::NEG_INFINITY, f64::max);
    let unstable = modes
        .into_iter()
        .any(|m| !m.stable() && m.growth_rate > limit);
    Some((if growth.is_finite() { growth } else { 0.0 }, unstable))
}

/// Fills the summed stress, the growth rates, the safe speeds, the windows and the worst
/// stress of `response`.
pub fn judge(response: &mut Response, model: &Model, campbell: Option<&Campbell>, limit: f64) {
    let n = response.speeds_rpm.len();
    response.summed_stress.clear();
    response.growth_rate.clear();
    response.safe.clear();
    response.stress_ratio.clear();
    let mut worst: Option<WorstStress> = None;
    for s in 0..n {
        let rpm = response.speeds_rpm[s];
        let total = summed_stress_at(response, s);
        let (node, stress) =
            total
                .iter()
                .enumerate()
                .fold((0, 0.0), |a, (k, &x)| if x > a.1 { (k, x) } else { a });
        if worst.is_none_or(|w| stress > w.stress_pa) {
            worst = Some(WorstStress {
                stress_pa: stress,
                speed_rpm: rpm,
                md: model.mesh.nodes[node].md,
                speed_index: s,
                node,
            });
        }
        let ratio = total
            .iter()
            .zip(&response.node_limits)
            .map(|(&x, &l)| x / l)
            .fold(0.0, f64::max);
        response.stress_ratio.push(ratio);
        let growth = campbell.and_then(|c| growth_at(c, rpm, limit));
        response.summed_stress.push(stress);
        response.growth_rate.push(growth.map(|g| g.0));
        let unstable = growth.is_some_and(|g| g.1);
        response.safe.push(ratio < 1.0 && !unstable);
    }
    let mut windows = Vec::new();
    let mut start: Option<usize> = None;
    for s in 0..=n {
        let safe = s < n && response.safe[s];
        match (safe, start) {
            (true, None) => start = Some(s),
            (false, Some(a)) => {
                windows.push((response.speeds_rpm[a], response.speeds_rpm[s - 1]));
                start = None;
            }
            _ => {}
        }
    }
    response.safe_windows = windows;
    response.worst = if response.excitations.is_empty() {
        None
    } else {
        worst
    };
}

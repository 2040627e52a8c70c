//! What a run says about stick-slip and bit bounce (docs/stick-slip.md), from the rows of
//! the time series over the last half of the run (the window; the first half is the
//! start-up):
//! - `stick_slip`: the bit stands still for part of the window: its speed falls below 2 %
//!   of the window's mean top speed (the regularized friction never stops it exactly);
//! - `severity` = (max − min) / (2 mean) of the bit rpm over the window (the industry's
//!   stick-slip index; 0 for steady rotation, about 1 for full stick-slip);
//! - `period_s`: the mean time between the upward crossings of the bit rpm through its
//!   window mean (`None` with fewer than two crossings: no oscillation to time);
//! - `surface_torque_swing`: max − min of the surface torque over the window;
//! - `bit_bounce`: the bit off bottom (depth of cut ≤ 0) at a row of the window, and its
//!   frequency from the upward crossings of the WOB through its window mean;
//! - `mean_rop`: the bit's descent over the window per second; `mse`: Teale's (1965)
//!   mechanical specific energy `MSE = W̄/A + (T Phi')‾/(A ROP)`, `A = pi a²`, the means
//!   over the window.

use super::Simulation;

/// The measures of a run (SI).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StickSlip {
    pub stick_slip: bool,
    pub severity: f64,
    pub period_s: Option<f64>,
    /// N·m.
    pub surface_torque_swing: f64,
    pub bit_bounce: bool,
    pub bit_bounce_frequency_hz: Option<f64>,
    /// m/s (`None` off bottom).
    pub mean_rop: Option<f64>,
    /// Pa (`None` off bottom or without descent).
    pub mse: Option<f64>,
    /// s: where the window starts.
    pub window_start: f64,
}

/// The mean time between upward crossings of `y` through `level` (linear between rows).
pub fn crossing_period(time: &[f64], y: &[f64], level: f64) -> Option<f64> {
    let mut crossings = Vec::new();
    for i in 1..y.len() {
        if y[i - 1] < level && y[i] >= level {
            let s = (level - y[i - 1]) / (y[i] - y[i - 1]);
            crossings.push(time[i - 1] + s * (time[i] - time[i - 1]));
        }
    }
    if crossings.len() < 2 {
        return None;
    }
    Some((crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64)
}

fn mean(y: &[f64]) -> f64 {
    if y.is_empty() {
        0.0
    } else {
        y.iter().sum::<f64>() / y.len() as f64
    }
}

fn range(y: &[f64]) -> (f64, f64) {
    y.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        })
}

/// The measures over the rows at `time >= start`; `bit_radius` when a bit law acts on
/// bottom (for the MSE).
pub fn measure(sim: &Simulation, start: f64, bit_radius: Option<f64>) -> StickSlip {
    let first = sim.time.partition_point(|&t| t < start);
    let time = &sim.time[first..];
    let mut out = StickSlip {
        window_start: time.first().copied().unwrap_or(start),
        ..StickSlip::default()
    };
    if time.len() < 2 {
        return out;
    }
    let bit = &sim.bit_rpm[first..];
    let top_mean = mean(&sim.top_rpm[first..]);
    let bit_mean = mean(bit);
    let (lo, hi) = range(bit);
    out.stick_slip = lo < 0.02 * top_mean.abs();
    out.severity = if bit_mean.abs() > 0.0 {
        (hi - lo) / (2.0 * bit_mean.abs())
    } else {
        0.0
    };
    out.period_s = if hi - lo > 1e-3 * top_mean.abs().max(1e-9) {
        crossing_period(time, bit, bit_mean)
    } else {
        None
    };
    let (tlo, thi) = range(&sim.surface_torque[first..]);
    out.surface_torque_swing = thi - tlo;
    if let Some(a) = bit_radius {
        let on = &sim.bit_on_bottom[first..];
        out.bit_bounce = on.iter().any(|&b| !b);
        let wob = &sim.wob[first..];
        if out.bit_bounce {
            out.bit_bounce_frequency_hz = crossing_period(time, wob, mean(wob)).map(|p| 1.0 / p);
        }
        let pos = &sim.bit_position[first..];
        let span = time[time.len() - 1] - time[0];
        let rop = (pos[pos.len() - 1] - pos[0]) / span;
        out.mean_rop = Some(rop);
        if rop > 0.0 {
            let area = std::f64::consts::PI * a * a;
            let power = mean(
                &sim.bit_torque[first..]
                    .iter()
                    .zip(bit)
                    .map(|(t, r)| t * r * std::f64::consts::PI / 30.0)
                    .collect::<Vec<f64>>(),
            );
            out.mse = Some(mean(wob) / area + power / (area * rop));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sine of period 0.4 s sampled at 1 ms: the crossing period to the sampling's
    /// interpolation error.
    #[test]
    fn period_of_a_sine() {
        let time: Vec<f64> = (0..5000).map(|i| i as f64 * 1e-3).collect();
        let y: Vec<f64> = time
            .iter()
            .map(|t| (2.0 * std::f64::consts::PI * t / 0.4 + 0.3).sin())
            .collect();
        let p = crossing_period(&time, &y, 0.0).expect("crossings");
        assert!((p - 0.4).abs() < 1e-6, "{p}");
    }
}

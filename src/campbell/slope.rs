//! The rate of change with the speed of each root (first-order eigenvalue perturbation of
//! the companion form): the growth rate's, for the search of flutter windows between grid
//! speeds (`refine.rs`: a growth rate that peaks above zero between two stable grid speeds
//! shows in the cubic Hermite interpolant of its values and slopes), and the frequency's,
//! for the crossings of an excitation line hidden inside a step (`critical.rs`).
//!
//! With the companion matrix `A(Omega) = [0 I; -m⁻¹ k, -m⁻¹ c]`, right and left vectors
//! `z = [q; r q]` and `w = [w1; w2]`: `dr/dOmega = wᴴ A' z / wᴴ z`, and
//! `A' z = [0; -m⁻¹ (k' q + r c' q)]`. `c` is linear and `k` quadratic in Omega (between
//! load knots), so central differences of `ReducedSystem::at_speed` give `c'` and `k'`
//! exactly up to rounding.

use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::{c64, Mat};

use super::{Mode, ReducedSystem};

/// `(d alpha / d rpm) + j (d f / d rpm)` (1/s and Hz per rpm) of each of `modes`, all at
/// `speed_rpm` (`dr/dOmega / 60`: `alpha = Re r / 2 pi`, `f = Im r / 2 pi` for the kept
/// root of a pair, `Omega = 2 pi rpm / 60`); `mass_lu` is the LU of `reduced.mass`. A
/// mode whose `wᴴ z` vanishes (a defective root) gets NaN parts.
pub(super) fn root_slopes(
    reduced: &ReducedSystem,
    mass_lu: &PartialPivLu<f64>,
    speed_rpm: f64,
    modes: &[Mode],
) -> Vec<c64> {
    let n = reduced.size();
    let omega = speed_rpm * std::f64::consts::PI / 30.0;
    let h = 1e-3 * omega.abs().max(1.0);
    let (c_hi, k_hi) = reduced.at_speed(omega + h);
    let (c_lo, k_lo) = reduced.at_speed(omega - h);
    let dc = Mat::<f64>::from_fn(n, n, |i, j| (c_hi[(i, j)] - c_lo[(i, j)]) / (2.0 * h));
    let dk = Mat::<f64>::from_fn(n, n, |i, j| (k_hi[(i, j)] - k_lo[(i, j)]) / (2.0 * h));
    // All modes at once: `u_j = k' q_j + r_j c' q_j`, then `m⁻¹ u` (one LU solve with
    // the real and imaginary parts of every mode as right-hand sides).
    let count = modes.len();
    let q = |part: fn(&c64) -> f64| Mat::<f64>::from_fn(n, count, |i, j| part(&modes[j].right[i]));
    let (q_re, q_im) = (q(|z| z.re), q(|z| z.im));
    let (kr, ki, cr, ci) = (&dk * &q_re, &dk * &q_im, &dc * &q_re, &dc * &q_im);
    let rhs = Mat::<f64>::from_fn(n, 2 * count, |i, col| {
        let j = col % count;
        let r = modes[j].root;
        // (kr + i ki) + (r.re + i r.im)(cr + i ci)
        if col < count {
            kr[(i, j)] + r.re * cr[(i, j)] - r.im * ci[(i, j)]
        } else {
            ki[(i, j)] + r.re * ci[(i, j)] + r.im * cr[(i, j)]
        }
    });
    let x = mass_lu.solve(rhs);
    modes
        .iter()
        .enumerate()
        .map(|(j, mode)| {
            let w2 = &mode.left[n..];
            let mut numerator = c64::new(0.0, 0.0);
            for (i, w) in w2.iter().enumerate() {
                numerator -= w.conj() * c64::new(x[(i, j)], x[(i, count + j)]);
            }
            let denominator = super::sweep::dot_h(&mode.left, &mode.right);
            if denominator.norm() == 0.0 {
                return c64::new(f64::NAN, f64::NAN);
            }
            // d r / d Omega (rad/s per rad/s), per rpm of Omega and in Hz of r: / 60.
            numerator / denominator / 60.0
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::campbell::{solve_speed, SpeedSolution};
    use crate::modal::kind::EnergySplit;

    /// Two coordinates with gyroscopic coupling, fluid damping and circulatory stiffness
    /// (the rotating-fluid terms of Eq. 12–13 in miniature): the growth rates move with
    /// the speed; their slopes against central differences of full solves.
    #[test]
    fn root_slopes_match_central_differences_of_the_roots() {
        let m = |a: [[f64; 2]; 2]| Mat::<f64>::from_fn(2, 2, |i, j| a[i][j]);
        let reduced = ReducedSystem {
            mass: m([[1.0, 0.1], [0.1, 1.2]]),
            structural_mass: m([[0.0; 2]; 2]),
            structural_stiffness: m([[0.0; 2]; 2]),
            stiffness: m([[40.0, 2.0], [2.0, 55.0]]),
            gyroscopic: m([[0.0, 0.3], [-0.3, 0.0]]),
            fluid_damping: m([[0.02, 0.1], [-0.1, 0.03]]),
            fluid_stiffness: m([[-0.01, 0.004], [-0.004, -0.012]]),
            support_damping: m([[0.05, 0.0], [0.0, 0.04]]),
            viscous: vec![0.0, 0.0],
            rigid: vec![false, false],
            rigid_root_floor: 0.0,
            rayleigh_mass: 0.0,
            rayleigh_stiffness: 0.0,
            load_knots: None,
        };
        let energy = EnergySplit {
            mass: [reduced.mass.clone(), m([[0.0; 2]; 2]), m([[0.0; 2]; 2])],
            stiffness: [
                reduced.stiffness.clone(),
                m([[0.0; 2]; 2]),
                m([[0.0; 2]; 2]),
            ],
        };
        let lu = reduced.mass.partial_piv_lu();
        let (mut largest, mut largest_f) = (0.0f64, 0.0f64);
        for rpm in [0.0, 17.0, 40.0] {
            let at = solve_speed(&reduced, &energy, rpm).expect("solves");
            let roots = root_slopes(&reduced, &lu, rpm, &at.modes);
            let d = 1e-4;
            let hi = solve_speed(&reduced, &energy, rpm + d).expect("solves");
            let lo = solve_speed(&reduced, &energy, rpm - d).expect("solves");
            for (k, mode) in at.modes.iter().enumerate() {
                // The same root at both neighbours: the nearest one.
                let near = |s: &SpeedSolution| {
                    s.modes
                        .iter()
                        .min_by(|a, b| {
                            (a.root - mode.root)
                                .norm()
                                .total_cmp(&(b.root - mode.root).norm())
                        })
                        .map(|m| (m.growth_rate, m.frequency_hz))
                        .expect("modes")
                };
                let fd = (near(&hi).0 - near(&lo).0) / (2.0 * d);
                let fd_f = (near(&hi).1 - near(&lo).1) / (2.0 * d);
                largest = largest.max(fd.abs());
                largest_f = largest_f.max(fd_f.abs());
                assert!(
                    (roots[k].re - fd).abs() <= 1e-6 * fd.abs().max(1e-6),
                    "{rpm} rpm, mode {k}: d alpha / d rpm {} against {fd}",
                    roots[k].re
                );
                // The frequency's central difference carries the rounding of f over
                // the step, about eps f / d = 2e-16 x 10 Hz / 1e-4 rpm = 2e-11 Hz/rpm.
                assert!(
                    (roots[k].im - fd_f).abs() <= 1e-6 * fd_f.abs() + 1e-10,
                    "{rpm} rpm, mode {k}: d f / d rpm {} against {fd_f}",
                    roots[k].im
                );
            }
        }
        // The growth rates and the frequencies do move with the speed.
        assert!(largest > 1e-4, "{largest}");
        assert!(largest_f > 1e-4, "{largest_f}");
    }
}

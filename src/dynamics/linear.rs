//! The linear part of the equations of motion about the static equilibrium (MODEL.md
//! §13): `M x'' + C(Omega) x' + K(Omega) x`, with
//! `C = c_M M_a + c_K (K_a + K_GF + K_GT) + C_s + Omega (C_ac + C_fe) + sqrt(Omega) C_eta1`
//! and `K = K_a + K_GF + K_GT + K_s + Omega² K_fe`: the Campbell's matrices (§7–8) without
//! the linearized contact stiffness `K_b`, since the wall acts through its nonlinear law
//! on the actual gap ([`super::wall`]). The viscous boundary-layer damping, which the
//! frequency domain takes at each frequency, is taken at the top's speed (the
//! synchronous whirl; docs/time-domain.md).

use crate::linalg::band::BandMatrix;
use crate::modal::system::SystemMatrices;
use crate::model::parts::Parts;
use crate::Model;

/// The speed-independent pieces, combined once.
pub struct Linear {
    pub mass: BandMatrix,
    /// `c_M M_a + c_K (K_a + K_GF + K_GT) + C_s`.
    damping: BandMatrix,
    /// `C_ac + C_fe` (times Omega).
    speed_damping: BandMatrix,
    /// `C_eta1` (times sqrt(Omega)).
    viscous: BandMatrix,
    /// `K_a + K_GF + K_GT + K_s`.
    stiffness: BandMatrix,
    /// `K_fe` (times Omega²).
    fluid_stiffness: BandMatrix,
}

impl Linear {
    pub fn new(model: &Model, system: &SystemMatrices) -> Linear {
        let d = &model.case.damping;
        let mut damping = system
            .support_damping
            .plus_scaled(&system.structural_mass, d.mass);
        if d.stiffness != 0.0 {
            damping = damping.plus_scaled(&system.structural_stiffness, d.stiffness);
        }
        let mut stiffness = system.structural_stiffness.clone();
        Parts::add_to(&model.parts.stiffness, &mut stiffness, &model.dofs);
        Linear {
            mass: system.mass.clone(),
            damping,
            speed_damping: system.gyroscopic.plus_scaled(&system.fluid_damping, 1.0),
            viscous: system.viscous_unit.clone(),
            stiffness,
            fluid_stiffness: system.fluid_stiffness.clone(),
        }
    }

    /// `C(Omega)` and `K(Omega)` (Omega in rad/s, the top's speed).
    pub fn at(&self, omega: f64) -> (BandMatrix, BandMatrix) {
        let c = self
            .damping
            .plus_scaled(&self.speed_damping, omega)
            .plus_scaled(&self.viscous, omega.abs().sqrt());
        let k = self
            .stiffness
            .plus_scaled(&self.fluid_stiffness, omega * omega);
        (c, k)
    }

    /// Adds `(mass, damping, stiffness)` on the diagonal of free dof `i` (the top
    /// drive's inertia and controller, `super::top`).
    pub fn add_diagonal(&mut self, i: usize, (mass, damping, stiffness): (f64, f64, f64)) {
        self.mass.add(i, i, mass);
        self.damping.add(i, i, damping);
        self.stiffness.add(i, i, stiffness);
    }
}

/// A band matrix stored by diagonals (`2b + 1` vectors of `n`), for the products of the
/// time step: `y += A x` is then `2b + 1` streams `y[i] += d[i] x[i + o]` over the whole
/// vector, which vectorize, instead of `n` dot products of `2b + 1` entries.
pub struct Diagonals {
    n: usize,
    half_bandwidth: usize,
    /// Diagonal `o = −b ..= b` at `(o + b) n`: entry `i` is `A[i][i + o]` (zero outside).
    data: Vec<f64>,
}

impl Diagonals {
    pub fn of(a: &BandMatrix) -> Diagonals {
        let (n, b) = (a.size(), a.half_bandwidth());
        let w = 2 * b + 1;
        let values = a.values();
        let mut data = vec![0.0; w * n];
        for i in 0..n {
            for k in 0..w {
                data[k * n + i] = values[i * w + k];
            }
        }
        Diagonals {
            n,
            half_bandwidth: b,
            data,
        }
    }

    /// The rows `i` of diagonal `k` (offset `o = k − b`) that have a column inside the
    /// matrix, and the diagonal's entries.
    fn diagonal(&self, k: usize) -> (std::ops::Range<usize>, &[f64]) {
        let (n, b) = (self.n, self.half_bandwidth);
        let lo = b.saturating_sub(k);
        let hi = (n + b).saturating_sub(k).min(n);
        (lo..hi, &self.data[k * n..(k + 1) * n])
    }
}

/// `y = A a + B b + C c` for three matrices of one shape (the linear forces
/// `M a + C v + K x` of a trial state in one pass over `y` a diagonal).
pub fn mul3(m: [&Diagonals; 3], x: [&[f64]; 3], y: &mut [f64]) {
    let (n, b) = (m[0].n, m[0].half_bandwidth);
    debug_assert!(m.iter().all(|d| d.n == n && d.half_bandwidth == b));
    y.iter_mut().for_each(|v| *v = 0.0);
    for k in 0..2 * b + 1 {
        let (rows, d0) = m[0].diagonal(k);
        let (_, d1) = m[1].diagonal(k);
        let (_, d2) = m[2].diagonal(k);
        if rows.is_empty() {
            continue;
        }
        // Column i + k − b of row i.
        let c0 = rows.start + k - b;
        let len = rows.len();
        let (y, d0, d1, d2) = (
            &mut y[rows.clone()],
            &d0[rows.clone()],
            &d1[rows.clone()],
            &d2[rows],
        );
        let (x0, x1, x2) = (
            &x[0][c0..c0 + len],
            &x[1][c0..c0 + len],
            &x[2][c0..c0 + len],
        );
        for (((((yi, a), b), c), p), (q, r)) in y
            .iter_mut()
            .zip(d0)
            .zip(d1)
            .zip(d2)
            .zip(x0)
            .zip(x1.iter().zip(x2))
        {
            *yi += a * p + b * q + c * r;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The diagonal product against the band matrix's own row product.
    #[test]
    fn mul3_matches_the_band_products() {
        let (n, b) = (40, 5);
        let mut seed = 7u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let mats: Vec<BandMatrix> = (0..3)
            .map(|_| {
                let mut a = BandMatrix::zeros(n, b);
                for i in 0..n {
                    for j in i.saturating_sub(b)..=(i + b).min(n - 1) {
                        a.add(i, j, next());
                    }
                }
                a
            })
            .collect();
        let xs: Vec<Vec<f64>> = (0..3).map(|_| (0..n).map(|_| next()).collect()).collect();
        let d: Vec<Diagonals> = mats.iter().map(Diagonals::of).collect();
        let mut y = vec![1.0; n];
        mul3([&d[0], &d[1], &d[2]], [&xs[0], &xs[1], &xs[2]], &mut y);
        for i in 0..n {
            let expected: f64 = (0..3).map(|m| mats[m].mul_vec(&xs[m])[i]).sum();
            assert!((y[i] - expected).abs() < 1e-13, "{i}: {} {expected}", y[i]);
        }
    }
}

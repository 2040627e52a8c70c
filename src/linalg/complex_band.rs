//! Complex band matrices in node order and their row-pivoted LU: the dynamic stiffness
//! `−ω² M + iω C + K` of the forced response (MODEL.md §12) on the full model.
//!
//! The storage and the algorithm are those of the real [`BandLu`](super::band::BandLu):
//! row `i` holds columns `i − kl ..= i + kl + ku` (room for the fill of partial
//! pivoting inside the band), and each row's last possibly non-zero column is tracked so
//! that the eliminations skip the zeros beyond it. The cost is `O(n kl (kl + 1))` complex
//! multiply-adds when no row is exchanged, `O(n kl (2 kl + 1))` at worst.

use super::band::{BandMatrix, FactorError};
use faer::c64;

/// A square complex matrix with `half_bandwidth` diagonals on each side of the main one.
#[derive(Debug, Clone, PartialEq)]
pub struct ComplexBand {
    n: usize,
    half_bandwidth: usize,
    /// Row-major: row `i` holds columns `i - b ..= i + b` at offsets `0 ..= 2b`.
    data: Vec<c64>,
}

const ZERO: c64 = c64 { re: 0.0, im: 0.0 };

/// `|re| + |im|`: the pivot size (as LAPACK's `zgbtrf` uses), cheaper than the modulus.
fn size(z: c64) -> f64 {
    z.re.abs() + z.im.abs()
}

impl ComplexBand {
    pub fn zeros(n: usize, half_bandwidth: usize) -> ComplexBand {
        ComplexBand {
            n,
            half_bandwidth,
            data: vec![ZERO; n * (2 * half_bandwidth + 1)],
        }
    }

    /// `sum_k a_k R_k + i sum_k b_k I_k` for real band matrices of one shape: `real`
    /// lists the `(R_k, a_k)`, `imaginary` the `(I_k, b_k)`.
    pub fn combination(
        real: &[(&BandMatrix, f64)],
        imaginary: &[(&BandMatrix, f64)],
    ) -> ComplexBand {
        let Some((first, _)) = real.first().or(imaginary.first()) else {
            return ComplexBand::zeros(0, 0);
        };
        let (n, b) = (first.size(), first.half_bandwidth());
        let mut out = ComplexBand::zeros(n, b);
        for (m, a) in real {
            assert!(
                m.size() == n && m.half_bandwidth() == b,
                "band shapes differ"
            );
            if *a != 0.0 {
                for (z, v) in out.data.iter_mut().zip(m.values()) {
                    z.re += a * v;
                }
            }
        }
        for (m, a) in imaginary {
            assert!(
                m.size() == n && m.half_bandwidth() == b,
                "band shapes differ"
            );
            if *a != 0.0 {
                for (z, v) in out.data.iter_mut().zip(m.values()) {
                    z.im += a * v;
                }
            }
        }
        out
    }

    pub fn size(&self) -> usize {
        self.n
    }

    fn index(&self, i: usize, j: usize) -> Option<usize> {
        let b = self.half_bandwidth;
        if i >= self.n || j >= self.n || j + b < i || j > i + b {
            return None;
        }
        Some(i * (2 * b + 1) + (j + b - i))
    }

    /// Entry `(i, j)`; zero outside the band.
    pub fn get(&self, i: usize, j: usize) -> c64 {
        self.index(i, j).map_or(ZERO, |k| self.data[k])
    }

    /// Adds `value` at `(i, j)`. Panics outside the band (the callers build the band).
    pub fn add(&mut self, i: usize, j: usize, value: c64) {
        match self.index(i, j) {
            Some(k) => self.data[k] += value,
            None => panic!(
                "entry ({i}, {j}) outside the band of half-width {}",
                self.half_bandwidth
            ),
        }
    }

    /// `max_i sum_j (|Re A_ij| + |Im A_ij|)`: the infinity norm, up to a factor √2.
    pub fn max_abs_row_sum(&self) -> f64 {
        let w = 2 * self.half_bandwidth + 1;
        self.data
            .chunks_exact(w.max(1))
            .map(|row| row.iter().map(|&z| size(z)).sum::<f64>())
            .fold(0.0, f64::max)
    }

    /// `max_i (|Re x_i| + |Im x_i|)`.
    pub fn max_abs(x: &[c64]) -> f64 {
        x.iter().map(|&z| size(z)).fold(0.0, f64::max)
    }

    /// `y = A x`.
    pub fn mul_vec(&self, x: &[c64]) -> Vec<c64> {
        let b = self.half_bandwidth;
        let w = 2 * b + 1;
        (0..self.n)
            .map(|i| {
                let row = &self.data[i * w..(i + 1) * w];
                let j0 = i.saturating_sub(b);
                let j1 = (i + b).min(self.n.saturating_sub(1));
                (j0..=j1).map(|j| row[j + b - i] * x[j]).sum()
            })
            .collect()
    }

    /// LU with partial pivoting (rows).
    pub fn lu(&self) -> Result<ComplexBandLu, FactorError> {
        self.lu_with_threshold(1.0)
    }

    /// LU with threshold partial pivoting: row `k` stays the pivot row unless its
    /// diagonal entry is below `threshold` times the largest entry of the column below it
    /// (`threshold = 1`: plain partial pivoting). A threshold of 0.1 (as sparse LU codes
    /// use) bounds each step's growth by 11 instead of 2 and exchanges far fewer rows,
    /// each of which widens the band of `U`; the caller checks the residual.
    pub fn lu_with_threshold(&self, threshold: f64) -> Result<ComplexBandLu, FactorError> {
        self.lu_in(threshold, None)
    }

    /// [`ComplexBand::lu_with_threshold`] in the storage of a previous factorization
    /// `spare` of the same shape, if given (no allocation). Its fill columns are not
    /// cleared: a row's columns past its last non-zero one are zeroed when an exchange
    /// first pushes the edge there, as in the real band LU, so the result is the same.
    pub fn lu_in(
        &self,
        threshold: f64,
        spare: Option<ComplexBandLu>,
    ) -> Result<ComplexBandLu, FactorError> {
        let n = self.n;
        let kl = self.half_bandwidth;
        let ku = self.half_bandwidth;
        let w = 2 * kl + ku + 1;
        let bw = 2 * kl + 1;
        let (mut a, mut pivots, mut multipliers, mut row_end) = match spare {
            Some(lu) if lu.n == n && lu.kl == kl && lu.ku == ku => {
                (lu.a, lu.pivots, lu.multipliers, lu.row_end)
            }
            _ => (
                vec![ZERO; n * w],
                vec![0usize; n],
                vec![ZERO; n * kl],
                vec![0usize; n],
            ),
        };
        for (row, band) in a.chunks_exact_mut(w).zip(self.data.chunks_exact(bw)) {
            row[..bw].copy_from_slice(band);
        }
        for (i, end) in row_end.iter_mut().enumerate() {
            *end = (i + kl).min(n - 1);
        }
        let at = |i: usize, j: usize| i * w + (j + kl - i);
        let scale = (0..n)
            .map(|i| size(a[at(i, i)]))
            .fold(0.0, f64::max)
            .max(f64::MIN_POSITIVE);
        for k in 0..n {
            let last_row = (k + kl).min(n - 1);
            let diagonal = size(a[at(k, k)]);
            let mut p = k;
            let mut best = diagonal;
            for i in k + 1..=last_row {
                let v = size(a[at(i, k)]);
                if v > best {
                    best = v;
                    p = i;
                }
            }
            if diagonal >= threshold * best && diagonal > 0.0 {
                p = k;
                best = diagonal;
            }
            pivots[k] = p;
            if best == 0.0 || !best.is_finite() || best < 1e-300 * scale {
                return Err(FactorError::Singular {
                    row: k,
                    pivot: best,
                });
            }
            let last_col = (k + kl + ku).min(n - 1);
            let len = last_col - k + 1;
            if p != k {
                let (head, tail) = a.split_at_mut(p * w);
                let row_k = &mut head[k * w + kl..k * w + kl + len];
                let off = k + kl - p;
                let row_p = &mut tail[off..off + len];
                row_k.swap_with_slice(row_p);
                row_end.swap(k, p);
            }
            let end_k = row_end[k].max(k);
            let used = end_k - k + 1;
            let (head, tail) = a.split_at_mut((k + 1) * w);
            let row_k = &head[k * w + kl..k * w + kl + used];
            let inverse_pivot = row_k[0].inv();
            for i in k + 1..=last_row {
                let off = (i - k - 1) * w + (k + kl - i);
                let row_i = &mut tail[off..off + used];
                if row_end[i] < end_k {
                    row_i[row_end[i] + 1 - k..].fill(ZERO);
                }
                let m = row_i[0] * inverse_pivot;
                multipliers[k * kl + (i - k - 1)] = m;
                row_i[0] = ZERO;
                if m != ZERO {
                    for (x, y) in row_i[1..].iter_mut().zip(&row_k[1..]) {
                        *x -= m * y;
                    }
                    row_end[i] = row_end[i].max(end_k);
                }
            }
        }
        Ok(ComplexBandLu {
            n,
            kl,
            ku,
            a,
            pivots,
            multipliers,
            row_end,
        })
    }
}

/// Row-pivoted LU of a complex band matrix.
#[derive(Debug, Clone)]
pub struct ComplexBandLu {
    n: usize,
    kl: usize,
    ku: usize,
    a: Vec<c64>,
    pivots: Vec<usize>,
    multipliers: Vec<c64>,
    row_end: Vec<usize>,
}

impl ComplexBandLu {
    /// How many rows were exchanged (each one widens the band of `U` it touches).
    pub fn exchanges(&self) -> usize {
        self.pivots
            .iter()
            .enumerate()
            .filter(|(k, p)| k != *p)
            .count()
    }

    /// Solves `A x = rhs` in place.
    pub fn solve_in_place(&self, x: &mut [c64]) {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        let w = 2 * kl + ku + 1;
        for k in 0..n {
            let p = self.pivots[k];
            if p != k {
                x.swap(k, p);
            }
            let xk = x[k];
            let end = (k + kl).min(n - 1);
            if xk != ZERO && end > k {
                let multipliers = &self.multipliers[k * kl..k * kl + (end - k)];
                for (xi, m) in x[k + 1..=end].iter_mut().zip(multipliers) {
                    *xi -= m * xk;
                }
            }
        }
        for k in (0..n).rev() {
            let end = self.row_end[k];
            let row = &self.a[k * w + kl..k * w + kl + (end - k) + 1];
            let mut s = x[k];
            for (r, xj) in row[1..].iter().zip(&x[k + 1..=end]) {
                s -= r * xj;
            }
            x[k] = s / row[0];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic pseudo-random complex band matrix.
    fn sample(n: usize, b: usize, shift: f64) -> ComplexBand {
        let mut a = ComplexBand::zeros(n, b);
        let mut seed = 987654321u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        for i in 0..n {
            for j in i.saturating_sub(b)..=(i + b).min(n - 1) {
                let v = c64::new(next(), next());
                a.add(i, j, v);
            }
            a.add(i, i, c64::new(shift, 0.0));
        }
        a
    }

    fn residual(a: &ComplexBand, x: &[c64], rhs: &[c64]) -> f64 {
        a.mul_vec(x)
            .iter()
            .zip(rhs)
            .map(|(p, q)| (p - q).norm())
            .fold(0.0, f64::max)
    }

    #[test]
    fn lu_solves_a_complex_band_system_that_needs_pivoting() {
        let mut a = sample(90, 5, 0.0);
        // Zero diagonals force row exchanges everywhere.
        for i in 0..90 {
            let aii = a.get(i, i);
            a.add(i, i, -aii);
        }
        let rhs: Vec<c64> = (0..90)
            .map(|i| c64::new((i as f64 * 0.3).cos(), (i as f64 * 0.7).sin()))
            .collect();
        let f = a.lu().expect("factor");
        let mut x = rhs.clone();
        f.solve_in_place(&mut x);
        assert!(residual(&a, &x, &rhs) < 1e-9, "{}", residual(&a, &x, &rhs));
    }

    #[test]
    fn lu_of_a_dense_matrix_as_a_full_band_solves_it() {
        // Half-bandwidth n - 1: a dense matrix (how the reduced response is solved).
        let n = 12;
        let a = sample(n, n - 1, 0.5);
        let rhs: Vec<c64> = (0..n).map(|i| c64::new(1.0, i as f64)).collect();
        let f = a.lu().expect("factor");
        let mut x = rhs.clone();
        f.solve_in_place(&mut x);
        assert!(residual(&a, &x, &rhs) < 1e-10, "{}", residual(&a, &x, &rhs));
    }

    #[test]
    fn a_factorization_in_reused_storage_gives_the_same_solution() {
        let mut a = sample(60, 3, 0.0);
        for i in 0..60 {
            let aii = a.get(i, i);
            a.add(i, i, -aii);
        }
        let rhs: Vec<c64> = (0..60).map(|i| c64::new(0.5, (i as f64).sin())).collect();
        let first = a.lu().expect("factor");
        let mut x1 = rhs.clone();
        first.solve_in_place(&mut x1);
        // Another matrix in the same storage, then the first one again.
        let other = sample(60, 3, 2.0)
            .lu_in(1.0, Some(first))
            .expect("factor other");
        let again = a.lu_in(1.0, Some(other)).expect("factor again");
        let mut x2 = rhs.clone();
        again.solve_in_place(&mut x2);
        assert!(residual(&a, &x1, &rhs) < 1e-9);
        assert_eq!(x1, x2);
    }

    #[test]
    fn a_singular_matrix_is_an_error() {
        let mut a = ComplexBand::zeros(4, 1);
        for i in 0..4 {
            a.add(i, i, c64::new(1.0, 1.0));
        }
        let a33 = a.get(3, 3);
        a.add(3, 3, -a33);
        assert!(matches!(a.lu(), Err(FactorError::Singular { row: 3, .. })));
    }
}

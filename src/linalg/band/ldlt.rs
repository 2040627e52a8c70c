//! The LDLᵀ of a symmetric band matrix: its solves and its inertia, the Sturm count of
//! the eigensolver's shifts.

use super::{dot, BandMatrix, FactorError};

impl BandMatrix<f64> {
    /// LDLᵀ of a symmetric band matrix (the lower triangle is read), without pivoting.
    /// Its inertia (the count of negative pivots) is the number of negative eigenvalues
    /// (Sylvester's law), which makes it the Sturm count of `K - sigma M`.
    pub fn ldlt(&self) -> Result<BandLdlt, FactorError> {
        let n = self.n;
        let b = self.half_bandwidth;
        let mut l = vec![0.0; n * b];
        let mut d = vec![0.0; n];
        let mut work = vec![0.0; b];
        let scale = self.max_abs().max(f64::MIN_POSITIVE);
        for i in 0..n {
            let k0 = i.saturating_sub(b);
            // work[k - k0] = L(i, k) d_k for k < i.
            let band_row = &self.data[i * (2 * b + 1)..(i + 1) * (2 * b + 1)];
            for j in k0..i {
                let mut s = band_row[j + b - i];
                let kk0 = k0.max(j.saturating_sub(b));
                if kk0 < j {
                    s -= dot(&work[kk0 - k0..j - k0], &l[j * b + kk0 + b - j..j * b + b]);
                }
                let lij = s / d[j];
                l[i * b + j + b - i] = lij;
                work[j - k0] = lij * d[j];
            }
            let mut di = band_row[b];
            if k0 < i {
                di -= dot(&work[..i - k0], &l[i * b + k0 + b - i..i * b + b]);
            }
            if di == 0.0 || !di.is_finite() || di.abs() < 1e-300 * scale {
                return Err(FactorError::Singular { row: i, pivot: di });
            }
            d[i] = di;
        }
        Ok(BandLdlt { n, b, l, d })
    }
}

/// `A = L D L^T` of a symmetric band matrix.
#[derive(Debug, Clone)]
pub struct BandLdlt {
    n: usize,
    b: usize,
    /// Row `i`: `L(i, k)` for `k = i-b .. i-1` at offsets `k + b - i` (contiguous).
    l: Vec<f64>,
    d: Vec<f64>,
}

impl BandLdlt {
    /// Number of negative pivots = number of negative eigenvalues of the matrix.
    pub fn negative_count(&self) -> usize {
        self.d.iter().filter(|&&x| x < 0.0).count()
    }

    /// Pivot growth: `max_i sum_k L_ik² |d_k|` (`L_ii = 1`), the largest diagonal entry
    /// of `|L| |D| |L|ᵀ`, which bounds all its entries. It equals the largest diagonal
    /// entry of `A` for a positive definite `A`; a large value flags an unstable
    /// factorization of an indefinite one.
    pub fn pivot_growth(&self) -> f64 {
        let b = self.b;
        (0..self.n)
            .map(|i| {
                let k0 = i.saturating_sub(b);
                let row = &self.l[i * b + k0 + b - i..i * b + b];
                row.iter()
                    .zip(&self.d[k0..i])
                    .map(|(l, d)| l * l * d.abs())
                    .sum::<f64>()
                    + self.d[i].abs()
            })
            .fold(0.0, |a: f64, g| if g > a || g.is_nan() { g } else { a })
    }

    /// Solves `A x = rhs` in place.
    pub fn solve_in_place(&self, x: &mut [f64]) {
        let (n, b) = (self.n, self.b);
        for i in 0..n {
            let k0 = i.saturating_sub(b);
            if k0 < i {
                let row = &self.l[i * b + k0 + b - i..i * b + b];
                x[i] -= dot(row, &x[k0..i]);
            }
        }
        for (xi, di) in x.iter_mut().zip(&self.d) {
            *xi /= di;
        }
        for i in (0..n).rev() {
            let k0 = i.saturating_sub(b);
            let xi = x[i];
            if k0 < i && xi != 0.0 {
                let row = &self.l[i * b + k0 + b - i..i * b + b];
                for (xk, lk) in x[k0..i].iter_mut().zip(row) {
                    *xk -= lk * xi;
                }
            }
        }
    }
}

impl BandLdlt {
    /// Solves `A x = rhs` for several right-hand sides at once. The substitutions are
    /// sequential in the row index; interleaving the right-hand sides gives the processor
    /// independent chains to work on.
    /// Two or more right-hand sides of a large matrix are split in two groups, one per
    /// thread (each solved exactly as alone).
    pub fn solve_many(&self, xs: &mut [Vec<f64>]) {
        if xs.len() >= 2 {
            let (first, second) = xs.split_at_mut(xs.len() / 2);
            crate::parallel::pair(
                self.n,
                || self.solve_group(first),
                || self.solve_group(second),
            );
        } else {
            self.solve_group(xs);
        }
    }

    fn solve_group(&self, xs: &mut [Vec<f64>]) {
        let (n, b) = (self.n, self.b);
        for i in 0..n {
            let k0 = i.saturating_sub(b);
            if k0 < i {
                let row = &self.l[i * b + k0 + b - i..i * b + b];
                for x in xs.iter_mut() {
                    x[i] -= dot(row, &x[k0..i]);
                }
            }
        }
        for x in xs.iter_mut() {
            for (xi, di) in x.iter_mut().zip(&self.d) {
                *xi /= di;
            }
        }
        for i in (0..n).rev() {
            let k0 = i.saturating_sub(b);
            if k0 < i {
                let row = &self.l[i * b + k0 + b - i..i * b + b];
                for x in xs.iter_mut() {
                    let xi = x[i];
                    if xi != 0.0 {
                        for (xk, lk) in x[k0..i].iter_mut().zip(row) {
                            *xk -= lk * xi;
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{residual, sample};

    #[test]
    fn ldlt_solves_and_counts_negative_eigenvalues() {
        let a = sample(60, 5, true, 0.0);
        let f = a.ldlt().expect("factor");
        let rhs: Vec<f64> = (0..60).map(|i| (i as f64).sin()).collect();
        let mut x = rhs.clone();
        f.solve_in_place(&mut x);
        assert!(residual(&a, &x, &rhs) < 1e-9);
        // Inertia against a dense symmetric eigensolver.
        let dense = faer::Mat::<f64>::from_fn(60, 60, |i, j| a.get(i, j));
        let eig = dense
            .self_adjoint_eigenvalues(faer::Side::Lower)
            .expect("eigen");
        let negatives = eig.iter().filter(|&&v| v < 0.0).count();
        assert_eq!(f.negative_count(), negatives);
    }

    #[test]
    fn block_products_and_solves_equal_the_single_ones() {
        let a = sample(50, 4, true, 6.0);
        let f = a.ldlt().expect("factor");
        let xs: Vec<Vec<f64>> = (0..3)
            .map(|r| (0..50).map(|i| ((i * (r + 2)) as f64).sin()).collect())
            .collect();
        let refs: Vec<&[f64]> = xs.iter().map(|x| &x[..]).collect();
        let products = a.mul_vecs(&refs);
        let mut solved = xs.clone();
        f.solve_many(&mut solved);
        for (r, x) in xs.iter().enumerate() {
            assert_eq!(products[r], a.mul_vec(x));
            let mut single = x.clone();
            f.solve_in_place(&mut single);
            assert_eq!(solved[r], single);
        }
    }
}

//! Real band matrices of one shape combined into a complex one with coefficients given at
//! each factorization, `sum_k a_k R_k + i sum_k b_k I_k`: the dynamic stiffness of the
//! forced response on the full model, formed and factorized in one pass over the rows.

use super::lu::{factor, Rows};
use super::scalar::{Kernel, Scalar, Simd};
use super::{BandMatrix, ComplexBand, ComplexBandLu, FactorError};
use faer::c64;

/// Real band matrices of one shape, stored row by row side by side, to be combined into
/// the complex band `sum_k a_k R_k + i sum_k b_k I_k` with coefficients given at each
/// factorization ([`ComplexBandLu::factor_terms`]). The rows are filled into the
/// factorization's storage just before the elimination reaches them, so that a row is
/// built, factorized and written once while it sits in the cache (the full-model forced
/// response factorizes one such combination per speed and order).
#[derive(Debug, Clone)]
pub struct BandTerms {
    n: usize,
    half_bandwidth: usize,
    real_count: usize,
    count: usize,
    /// Per row, in term order, each term's non-zero stretch of the band row: the term,
    /// its first offset in the row (`0 ..= 2b`) and its values (at `start ..` of
    /// `values`). A term zero on the whole row has none.
    segments: Vec<Segment>,
    /// Row `i`'s segments: `segments[row_segments[i]..row_segments[i + 1]]`.
    row_segments: Vec<usize>,
    values: Vec<f64>,
    /// The diagonal entry of row `i` of term `t` at `i * count + t`.
    diagonal: Vec<f64>,
    /// The last column of row `i` where any term is non-zero (at least `i`).
    profile_end: Vec<usize>,
}

#[derive(Debug, Clone, Copy)]
struct Segment {
    term: usize,
    offset: usize,
    len: usize,
    start: usize,
}

impl BandTerms {
    /// The terms `real` (real part) then `imaginary`, in the order given (the order of the
    /// sums of the tests' reference combination). Panics if the shapes differ.
    pub fn new(real: &[&BandMatrix], imaginary: &[&BandMatrix]) -> BandTerms {
        let all: Vec<&BandMatrix> = real.iter().chain(imaginary).copied().collect();
        let (n, b) = all
            .first()
            .map_or((0, 0), |m| (m.size(), m.half_bandwidth()));
        for m in &all {
            assert!(
                m.size() == n && m.half_bandwidth() == b,
                "band shapes differ"
            );
        }
        let bw = 2 * b + 1;
        let count = all.len();
        let mut segments = Vec::new();
        let mut row_segments = Vec::with_capacity(n + 1);
        let mut values = Vec::new();
        let mut diagonal = Vec::with_capacity(n * count);
        let mut profile_end = Vec::with_capacity(n);
        for i in 0..n {
            row_segments.push(segments.len());
            let mut end = i;
            for (term, m) in all.iter().enumerate() {
                let row = &m.values()[i * bw..(i + 1) * bw];
                diagonal.push(row[b]);
                let (Some(first), Some(last)) = (
                    row.iter().position(|&v| v != 0.0),
                    row.iter().rposition(|&v| v != 0.0),
                ) else {
                    continue;
                };
                end = end.max((i + last).saturating_sub(b).min(n - 1));
                segments.push(Segment {
                    term,
                    offset: first,
                    len: last - first + 1,
                    start: values.len(),
                });
                values.extend_from_slice(&row[first..=last]);
            }
            profile_end.push(end);
        }
        row_segments.push(segments.len());
        BandTerms {
            n,
            half_bandwidth: b,
            real_count: real.len(),
            count,
            segments,
            row_segments,
            values,
            diagonal,
            profile_end,
        }
    }

    pub fn size(&self) -> usize {
        self.n
    }

    /// The terms' count: the length of the coefficients of
    /// [`ComplexBandLu::factor_terms`].
    pub fn count(&self) -> usize {
        self.count
    }

    /// Row `i` of the combination with the coefficients `c` (zero ones left out, as in
    /// the tests' reference sum) into `re` and `im` (`2b + 1` entries each). Only the
    /// terms' non-zero stretches are added: a sum that starts at +0 never becomes −0 by
    /// rounding to nearest, so adding a zero product leaves it the same bits.
    fn combine_row(&self, simd: Simd, c: &[f64], i: usize, re: &mut [f64], im: &mut [f64]) {
        simd.run(CombineRow {
            terms: self,
            c,
            i,
            re,
            im,
        });
    }

    #[inline(always)]
    fn combine_row_body(&self, c: &[f64], i: usize, re: &mut [f64], im: &mut [f64]) {
        re.fill(0.0);
        im.fill(0.0);
        for g in &self.segments[self.row_segments[i]..self.row_segments[i + 1]] {
            let a = c[g.term];
            if a == 0.0 {
                continue;
            }
            let out = if g.term < self.real_count {
                &mut *re
            } else {
                &mut *im
            };
            let values = &self.values[g.start..g.start + g.len];
            for (z, v) in out[g.offset..g.offset + g.len].iter_mut().zip(values) {
                *z += a * v;
            }
        }
    }

    /// The diagonal entry `(i, i)` of the combination, as [`BandTerms::combine_row`]
    /// computes it.
    fn combine_diagonal(&self, c: &[f64], i: usize) -> c64 {
        let mut z = <c64 as Scalar>::ZERO;
        let d = &self.diagonal[i * self.count..(i + 1) * self.count];
        for (t, (&v, &a)) in d.iter().zip(c).enumerate() {
            if a == 0.0 {
                continue;
            }
            if t < self.real_count {
                z.re += a * v;
            } else {
                z.im += a * v;
            }
        }
        z
    }
}

/// [`BandTerms::combine_row`] as a [`Kernel`] (compiled for AVX2 where the CPU has it).
struct CombineRow<'a> {
    terms: &'a BandTerms,
    c: &'a [f64],
    i: usize,
    re: &'a mut [f64],
    im: &'a mut [f64],
}

impl Kernel for CombineRow<'_> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        self.terms
            .combine_row_body(self.c, self.i, self.re, self.im)
    }
}

impl ComplexBandLu {
    /// The LU with threshold pivoting (see [`super::lu`]: row `k` stays the pivot row
    /// unless its diagonal entry is below `threshold` times the largest of its column)
    /// of the combination of `terms` with the coefficients `c` (one a term), with that
    /// combination and its norm `max_i sum_j (|Re A_ij| + |Im A_ij|)` (the infinity norm
    /// up to a factor √2), in one pass over the rows: the numbers of the combination
    /// formed first then factorized (up to the sign of zero entries: the eliminations
    /// skip the columns past each row's non-zero profile). `spare`: the storage of a
    /// previous result. Each of `rhs` leaves forward-substituted:
    /// [`ComplexBandLu::back_substitute`] then solves it.
    pub fn factor_terms(
        terms: &BandTerms,
        c: &[f64],
        threshold: f64,
        spare: Option<(ComplexBandLu, ComplexBand)>,
        rhs: &mut [&mut [c64]],
    ) -> Result<(ComplexBandLu, ComplexBand, f64), FactorError> {
        factor_terms_with(Simd::detect(), terms, c, threshold, spare, rhs)
    }
}

/// [`ComplexBandLu::factor_terms`] with the kernels of `simd`.
fn factor_terms_with(
    simd: Simd,
    terms: &BandTerms,
    c: &[f64],
    threshold: f64,
    spare: Option<(ComplexBandLu, ComplexBand)>,
    rhs: &mut [&mut [c64]],
) -> Result<(ComplexBandLu, ComplexBand, f64), FactorError> {
    assert_eq!(c.len(), terms.count, "one coefficient a term");
    let (n, b) = (terms.n, terms.half_bandwidth);
    let bw = 2 * b + 1;
    let (lu, mut matrix) = match spare {
        Some((lu, m)) if m.n == n && m.half_bandwidth == b => (Some(lu), m),
        Some((lu, _)) => (Some(lu), ComplexBand::zeros(n, b)),
        None => (None, ComplexBand::zeros(n, b)),
    };
    let scale = (0..n)
        .map(|i| terms.combine_diagonal(c, i).size())
        .fold(0.0, f64::max);
    let mut norm = 0.0f64;
    // The planes of a working row are `w` apart.
    let w = 3 * b + 1;
    let rows = Rows {
        scale,
        end: |i: usize| terms.profile_end[i],
        fill: |i: usize, row: &mut [f64]| {
            let (re, im) = row.split_at_mut(w);
            let (re, im) = (&mut re[..bw], &mut im[..bw]);
            terms.combine_row(simd, c, i, re, im);
            let d = &mut matrix.data[i * bw..(i + 1) * bw];
            for ((z, &r), &m) in d.iter_mut().zip(&*re).zip(&*im) {
                *z = c64::new(r, m);
            }
            norm = norm.max(d.iter().map(|&z| z.size()).sum::<f64>());
        },
    };
    let lu = factor(simd, n, b, threshold, lu, rows, rhs)?;
    Ok((lu, matrix, norm))
}

#[cfg(test)]
mod tests {
    use super::super::tests::uniform;
    use super::*;

    /// `sum_k a_k R_k + i sum_k b_k I_k` for real band matrices of one shape: `real`
    /// lists the `(R_k, a_k)`, `imaginary` the `(I_k, b_k)`. The reference form of
    /// [`ComplexBandLu::factor_terms`]'s one-pass assembly.
    fn combination(real: &[(&BandMatrix, f64)], imaginary: &[(&BandMatrix, f64)]) -> ComplexBand {
        let (n, b) = (real[0].0.size(), real[0].0.half_bandwidth());
        let mut out = ComplexBand::zeros(n, b);
        for (m, a) in real {
            if *a != 0.0 {
                for (z, v) in out.data.iter_mut().zip(m.values()) {
                    z.re += a * v;
                }
            }
        }
        for (m, a) in imaginary {
            if *a != 0.0 {
                for (z, v) in out.data.iter_mut().zip(m.values()) {
                    z.im += a * v;
                }
            }
        }
        out
    }

    /// The LU of a complex band matrix with threshold pivoting: the kernel reading the
    /// matrix's rows.
    fn lu_in(
        a: &ComplexBand,
        threshold: f64,
        spare: Option<ComplexBandLu>,
    ) -> Result<ComplexBandLu, FactorError> {
        let (n, b) = (a.n, a.half_bandwidth);
        let (bw, w) = (2 * b + 1, 3 * b + 1);
        let scale = (0..n)
            .map(|i| a.data[i * bw + b].size())
            .fold(0.0, f64::max);
        let rows = Rows {
            scale,
            end: |i: usize| (i + b).min(n - 1),
            fill: |i: usize, row: &mut [f64]| {
                let (re, im) = row.split_at_mut(w);
                for ((r, m), z) in re.iter_mut().zip(im).zip(&a.data[i * bw..(i + 1) * bw]) {
                    (*r, *m) = (z.re, z.im);
                }
            },
        };
        factor(Simd::detect(), n, b, threshold, spare, rows, &mut [])
    }

    /// `max_i sum_j (|Re A_ij| + |Im A_ij|)`.
    fn max_abs_row_sum(a: &ComplexBand) -> f64 {
        let w = 2 * a.half_bandwidth + 1;
        a.data
            .chunks_exact(w)
            .map(|row| row.iter().map(|&z| z.size()).sum::<f64>())
            .fold(0.0, f64::max)
    }

    #[test]
    fn the_avx2_kernels_give_the_bits_of_the_portable_ones() {
        // Where the CPU has no AVX2 both runs are portable (and trivially equal).
        let n = 150;
        let b = 11;
        let k = profiled(n, b, 5, 0.0);
        let m = profiled(n, b, 6, 1.0);
        let c = profiled(n, b, 7, 0.0);
        let terms = BandTerms::new(&[&k, &m], &[&c]);
        let rhs: Vec<c64> = (0..n).map(|i| c64::new((i as f64).sin(), 0.5)).collect();
        let bits = |z: &c64| (z.re.to_bits(), z.im.to_bits());
        // Zero diagonals of K (mass 0.3): row exchanges happen.
        let coefficients = [1.0, 0.3, 0.7];
        let run = |simd: Simd| {
            let mut x = rhs.clone();
            let (lu, matrix, norm) =
                factor_terms_with(simd, &terms, &coefficients, 0.1, None, &mut [&mut x])
                    .expect("factor terms");
            lu.back_substitute(&mut x);
            (lu, matrix, norm, x)
        };
        let (lu1, d1, n1, x1) = run(Simd::detect());
        let (lu2, d2, n2, x2) = run(Simd::Portable);
        let exchanges = lu1.pivots.iter().enumerate().filter(|(k, p)| k != *p);
        assert!(exchanges.count() > 0, "the case should exchange rows");
        assert_eq!(lu1.pivots, lu2.pivots);
        assert_eq!(n1.to_bits(), n2.to_bits());
        assert!(d1
            .data
            .iter()
            .zip(&d2.data)
            .all(|(p, q)| bits(p) == bits(q)));
        assert!(lu1.u.iter().zip(&lu2.u).all(|(p, q)| bits(p) == bits(q)));
        assert!(lu1
            .multipliers
            .iter()
            .zip(&lu2.multipliers)
            .all(|(p, q)| bits(p) == bits(q)));
        assert!(x1.iter().zip(&x2).all(|(p, q)| bits(p) == bits(q)));
        assert!(
            residual(&d1, &x1, &rhs) < 1e-9,
            "{}",
            residual(&d1, &x1, &rhs)
        );
    }

    /// A deterministic pseudo-random complex band matrix.
    fn sample(n: usize, b: usize, shift: f64) -> ComplexBand {
        let mut a = ComplexBand::zeros(n, b);
        let mut seed = 987654321u64;
        let mut next = || uniform(&mut seed);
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
        let f = lu_in(&a, 1.0, None).expect("factor");
        let mut x = rhs.clone();
        f.solve_in_place(&mut x);
        assert!(residual(&a, &x, &rhs) < 1e-9, "{}", residual(&a, &x, &rhs));
    }

    #[test]
    fn a_factorization_in_reused_storage_gives_the_same_solution() {
        let mut a = sample(60, 3, 0.0);
        for i in 0..60 {
            let aii = a.get(i, i);
            a.add(i, i, -aii);
        }
        let rhs: Vec<c64> = (0..60).map(|i| c64::new(0.5, (i as f64).sin())).collect();
        let first = lu_in(&a, 1.0, None).expect("factor");
        let mut x1 = rhs.clone();
        first.solve_in_place(&mut x1);
        // Another matrix in the same storage, then the first one again.
        let other = lu_in(&sample(60, 3, 2.0), 1.0, Some(first)).expect("factor other");
        let again = lu_in(&a, 1.0, Some(other)).expect("factor again");
        let mut x2 = rhs.clone();
        again.solve_in_place(&mut x2);
        assert!(residual(&a, &x1, &rhs) < 1e-9);
        assert_eq!(x1, x2);
    }

    /// A real band matrix with a node-like profile: row `i` reaches column
    /// `6 (i / 6 + 2) - 1` (the end of the next 6-dof node), pseudo-random entries.
    fn profiled(n: usize, b: usize, seed: u64, diagonal: f64) -> BandMatrix {
        let mut m = BandMatrix::zeros(n, b);
        let mut seed = seed;
        let mut next = || uniform(&mut seed);
        for i in 0..n {
            let last = (6 * (i / 6 + 2) - 1).min(n - 1).min(i + b);
            for j in i.saturating_sub(b)..=last {
                if j + b >= i && (6 * (j / 6 + 2) - 1).min(j + b) >= i {
                    m.add(i, j, next());
                }
            }
            m.add(i, i, diagonal);
        }
        m
    }

    #[test]
    fn factor_terms_gives_the_numbers_of_combination_then_lu() {
        let n = 120;
        let b = 11;
        let k = profiled(n, b, 1, 4.0);
        let m = profiled(n, b, 2, 1.0);
        let c = profiled(n, b, 3, 0.0);
        let g = profiled(n, b, 4, 0.0);
        let rhs: Vec<c64> = (0..n).map(|i| c64::new(1.0, (i as f64).cos())).collect();
        let terms = BandTerms::new(&[&k, &m], &[&c, &g]);
        let mut spare = None;
        // Coefficients with a zero one (left out) and with enough mass to pivot.
        for coefficients in [
            [1.0, -3.7, 0.4, 0.0],
            [1.0, 0.0, 0.0, 0.0],
            [1.0, -9.0, 2.0, 1.5],
        ] {
            let [a0, a1, b0, b1] = coefficients;
            let direct = combination(&[(&k, a0), (&m, a1)], &[(&c, b0), (&g, b1)]);
            let lu = lu_in(&direct, 0.1, None).expect("factor");
            let mut forwarded = rhs.clone();
            let (fused, matrix, norm) = ComplexBandLu::factor_terms(
                &terms,
                &coefficients,
                0.1,
                spare.take(),
                &mut [&mut forwarded],
            )
            .expect("factor terms");
            assert_eq!(matrix, direct);
            assert_eq!(norm.to_bits(), max_abs_row_sum(&direct).to_bits());
            assert_eq!(fused.pivots, lu.pivots);
            let (mut x1, mut x2) = (rhs.clone(), rhs.clone());
            lu.solve_in_place(&mut x1);
            fused.solve_in_place(&mut x2);
            for (p, q) in x1.iter().zip(&x2) {
                assert_eq!(
                    (p.re.to_bits(), p.im.to_bits()),
                    (q.re.to_bits(), q.im.to_bits())
                );
            }
            assert!(residual(&direct, &x2, &rhs) < 1e-9);
            spare = Some((fused, matrix));
        }
    }

    #[test]
    fn a_singular_matrix_is_an_error() {
        let mut a = ComplexBand::zeros(4, 1);
        for i in 0..4 {
            a.add(i, i, c64::new(1.0, 1.0));
        }
        let a33 = a.get(3, 3);
        a.add(3, 3, -a33);
        assert!(matches!(
            lu_in(&a, 1.0, None),
            Err(FactorError::Singular { row: 3, .. })
        ));
    }
}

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
    /// lists the `(R_k, a_k)`, `imaginary` the `(I_k, b_k)`. The reference form of
    /// [`ComplexBandLu::factor_terms`]'s one-pass assembly, for its tests.
    #[cfg(test)]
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
        let (n, b) = (self.n, self.half_bandwidth);
        let bw = 2 * b + 1;
        let scale = (0..n)
            .map(|i| size(self.data[i * bw + b]))
            .fold(0.0, f64::max);
        factor_rows(
            n,
            b,
            threshold,
            spare,
            scale,
            |i| (i + b).min(n - 1),
            |i, re, im| {
                for ((r, m), z) in re.iter_mut().zip(im).zip(&self.data[i * bw..(i + 1) * bw]) {
                    (*r, *m) = (z.re, z.im);
                }
            },
            &mut [],
        )
    }
}

/// The row-pivoted band LU of an `n × n` matrix of half-bandwidth `kl` whose row `i`
/// (`2 kl + 1` entries, columns `i - kl ..= i + kl`, real and imaginary parts) `fill(i,
/// re, im)` writes, called in row order just before the elimination first reads that
/// row. `scale` is the largest diagonal entry's size (for the singularity test) and
/// `end(i)` the last column of row `i` that may be non-zero (`i + kl` at most); see
/// [`ComplexBand::lu_in`]. Each of `rhs` goes through the forward substitution of
/// [`ComplexBandLu::solve_in_place`] as the elimination goes (the same operations, while
/// the multipliers are in the cache); [`ComplexBandLu::back_substitute`] finishes it.
///
/// The rows being eliminated, `k ..= k + kl` at step `k`, live in a ring of `kl + 1`
/// rows or more (a power of two: row `i` in slot `i & (slots - 1)`, columns
/// `i - kl ..= i + kl + ku`), which stays in the cache; each row of `U` is copied out,
/// packed, when its step is done.
#[allow(clippy::too_many_arguments)]
fn factor_rows(
    n: usize,
    kl: usize,
    threshold: f64,
    spare: Option<ComplexBandLu>,
    scale: f64,
    end: impl Fn(usize) -> usize,
    mut fill: impl FnMut(usize, &mut [f64], &mut [f64]),
    rhs: &mut [&mut [c64]],
) -> Result<ComplexBandLu, FactorError> {
    let ku = kl;
    let w = 2 * kl + ku + 1;
    let bw = 2 * kl + 1;
    let slots = (kl + 1).next_power_of_two();
    let mask = slots - 1;
    let mut lu = match spare {
        Some(lu) if lu.n == n && lu.kl == kl && lu.ku == ku => lu,
        _ => ComplexBandLu {
            n,
            kl,
            ku,
            re: vec![0.0; slots * w],
            im: vec![0.0; slots * w],
            scratch: vec![0.0; 2 * w],
            pivots: vec![0usize; n],
            multipliers: vec![ZERO; n * kl],
            row_end: vec![0usize; n],
            u: Vec::with_capacity(n * (kl + 1)),
            u_start: Vec::with_capacity(n + 1),
        },
    };
    let ComplexBandLu {
        re,
        im,
        scratch,
        pivots,
        multipliers,
        row_end,
        u,
        u_start,
        ..
    } = &mut lu;
    for (i, e) in row_end.iter_mut().enumerate() {
        *e = end(i);
    }
    u.clear();
    u_start.clear();
    let at = |i: usize, j: usize| (i & mask) * w + (j + kl - i);
    let scale = scale.max(f64::MIN_POSITIVE);
    let eliminate = eliminator();
    let mut filled = 0;
    for k in 0..n {
        let last_row = (k + kl).min(n - 1);
        while filled <= last_row {
            let base = (filled & mask) * w;
            fill(filled, &mut re[base..base + bw], &mut im[base..base + bw]);
            filled += 1;
        }
        let s = |i: usize, j: usize| re[at(i, j)].abs() + im[at(i, j)].abs();
        let diagonal = s(k, k);
        let mut p = k;
        let mut best = diagonal;
        for i in k + 1..=last_row {
            let v = s(i, k);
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
            // Columns k ..= last_col of rows k and p (different slots).
            let (rk, rp) = (at(k, k), at(p, k));
            for part in [&mut *re, &mut *im] {
                let (low, high) = (rk.min(rp), rk.max(rp));
                let (head, tail) = part.split_at_mut(high);
                head[low..low + len].swap_with_slice(&mut tail[..len]);
            }
            row_end.swap(k, p);
        }
        let end_k = row_end[k].max(k);
        let used = end_k - k + 1;
        // Row k is final: packed into `u`, and into `scratch` for the elimination.
        let rk = at(k, k);
        u_start.push(u.len());
        let (kr, ki) = scratch.split_at_mut(w);
        kr[..used].copy_from_slice(&re[rk..rk + used]);
        ki[..used].copy_from_slice(&im[rk..rk + used]);
        u.extend(
            kr[..used]
                .iter()
                .zip(&ki[..used])
                .map(|(&a, &b)| c64::new(a, b)),
        );
        let step = Step {
            k,
            kl,
            w,
            mask,
            end_k,
            last_row,
        };
        let m = &mut multipliers[k * kl..(k + 1) * kl];
        // SAFETY: `eliminator` returns the AVX2 kernel only where the CPU has AVX2.
        unsafe { eliminate(&step, &kr[..used], &ki[..used], re, im, row_end, m) };
        for x in rhs.iter_mut() {
            if p != k {
                x.swap(k, p);
            }
            let xk = x[k];
            if xk != ZERO && last_row > k {
                for (xi, m) in x[k + 1..=last_row].iter_mut().zip(&m[..last_row - k]) {
                    *xi -= m * xk;
                }
            }
        }
    }
    u_start.push(u.len());
    Ok(lu)
}

/// Where step `k` of the elimination works: rows `k + 1 ..= last_row` (row `i` at slot
/// `i & mask` of the ring, rows of `w` entries) lose their column `k` against row `k`, whose last
/// non-zero column is `end_k`.
struct Step {
    k: usize,
    kl: usize,
    w: usize,
    mask: usize,
    end_k: usize,
    last_row: usize,
}

type Eliminate = unsafe fn(&Step, &[f64], &[f64], &mut [f64], &mut [f64], &mut [usize], &mut [c64]);

/// The elimination kernel for this CPU: the same operations, compiled for AVX2 where
/// it has it (four real or imaginary parts an instruction; no fused multiply-add, so
/// the results are the same bits).
fn eliminator() -> Eliminate {
    #[cfg(test)]
    if tests::PORTABLE.with(|p| p.get()) {
        return eliminate_portable;
    }
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            return eliminate_avx2;
        }
    }
    eliminate_portable
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn eliminate_avx2(
    step: &Step,
    kr: &[f64],
    ki: &[f64],
    re: &mut [f64],
    im: &mut [f64],
    row_end: &mut [usize],
    multipliers: &mut [c64],
) {
    eliminate(step, kr, ki, re, im, row_end, multipliers);
}

unsafe fn eliminate_portable(
    step: &Step,
    kr: &[f64],
    ki: &[f64],
    re: &mut [f64],
    im: &mut [f64],
    row_end: &mut [usize],
    multipliers: &mut [c64],
) {
    eliminate(step, kr, ki, re, im, row_end, multipliers);
}

/// Step `k` of the elimination on the ring (`re`, `im`), row `k` given apart (`kr`,
/// `ki`: its columns `k ..= end_k`): for each row `i` below, `m = a_ik / a_kk` into
/// `multipliers[i - k - 1]`, and `row_i -= m row_k` over the columns `k + 1 ..= end_k`,
/// as `*x -= m * y` on complex numbers computes it.
#[inline(always)]
fn eliminate(
    step: &Step,
    kr: &[f64],
    ki: &[f64],
    re: &mut [f64],
    im: &mut [f64],
    row_end: &mut [usize],
    multipliers: &mut [c64],
) {
    let Step {
        k,
        kl,
        w,
        mask,
        end_k,
        last_row,
    } = *step;
    let used = end_k - k + 1;
    let inverse_pivot = c64::new(kr[0], ki[0]).inv();
    let (kr, ki) = (&kr[1..used], &ki[1..used]);
    for i in k + 1..=last_row {
        let off = (i & mask) * w + (k + kl - i);
        let xr = &mut re[off..off + used];
        let xi = &mut im[off..off + used];
        if row_end[i] < end_k {
            xr[row_end[i] + 1 - k..].fill(0.0);
            xi[row_end[i] + 1 - k..].fill(0.0);
        }
        let m = c64::new(xr[0], xi[0]) * inverse_pivot;
        multipliers[i - k - 1] = m;
        xr[0] = 0.0;
        xi[0] = 0.0;
        if m != ZERO {
            let (mr, mi) = (m.re, m.im);
            let (xr, xi) = (&mut xr[1..], &mut xi[1..]);
            let len = kr.len();
            let (xr, xi, yr, yi) = (&mut xr[..len], &mut xi[..len], &kr[..len], &ki[..len]);
            for j in 0..len {
                let (a, b) = (yr[j], yi[j]);
                xr[j] -= mr * a - mi * b;
                xi[j] -= mr * b + mi * a;
            }
            row_end[i] = row_end[i].max(end_k);
        }
    }
}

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
    /// sums of `ComplexBand::combination` (its test reference)). Panics if the shapes differ.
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
    /// `ComplexBand::combination` (its test reference)) into `re` and `im` (`2b + 1` entries each). Only the
    /// terms' non-zero stretches are added: a sum that starts at +0 never becomes −0 by
    /// rounding to nearest, so adding a zero product leaves it the same bits.
    fn combine_row(&self, c: &[f64], i: usize, re: &mut [f64], im: &mut [f64]) {
        #[cfg(test)]
        if tests::PORTABLE.with(|p| p.get()) {
            return self.combine_row_body(c, i, re, im);
        }
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU has AVX2.
                return unsafe { self.combine_row_avx2(c, i, re, im) };
            }
        }
        self.combine_row_body(c, i, re, im);
    }

    /// [`BandTerms::combine_row`] compiled for AVX2 (no fused multiply-add: the same bits).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn combine_row_avx2(&self, c: &[f64], i: usize, re: &mut [f64], im: &mut [f64]) {
        self.combine_row_body(c, i, re, im);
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
        let mut z = ZERO;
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

/// Row-pivoted LU of a complex band matrix.
#[derive(Debug, Clone)]
pub struct ComplexBandLu {
    n: usize,
    kl: usize,
    ku: usize,
    /// The factorization's working rows (see `factor_rows`), real and imaginary parts
    /// apart, and a copy of the pivot row: kept for the next factorization.
    re: Vec<f64>,
    im: Vec<f64>,
    scratch: Vec<f64>,
    pivots: Vec<usize>,
    multipliers: Vec<c64>,
    row_end: Vec<usize>,
    /// Row `k` of `U`, columns `k ..= row_end[k]`: `u[u_start[k]..u_start[k + 1]]`.
    u: Vec<c64>,
    u_start: Vec<usize>,
}

impl ComplexBandLu {
    /// The LU with threshold pivoting ([`ComplexBand::lu_with_threshold`]) of the
    /// combination of `terms` with the coefficients `c` (one a term), with that
    /// combination and its [`ComplexBand::max_abs_row_sum`]: the numbers of
    /// `ComplexBand::combination` (its test reference) then [`ComplexBand::lu_in`] (up to the sign of zero
    /// entries: the eliminations skip the columns past each row's non-zero profile), in
    /// one pass over the rows. `spare`: the storage of a previous result. Each of `rhs`
    /// leaves forward-substituted: [`ComplexBandLu::back_substitute`] then solves it.
    pub fn factor_terms(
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
            .map(|i| size(terms.combine_diagonal(c, i)))
            .fold(0.0, f64::max);
        let mut norm = 0.0f64;
        let lu = factor_rows(
            n,
            b,
            threshold,
            lu,
            scale,
            |i| terms.profile_end[i],
            |i, re, im| {
                terms.combine_row(c, i, re, im);
                let d = &mut matrix.data[i * bw..(i + 1) * bw];
                for ((z, &r), &m) in d.iter_mut().zip(&*re).zip(&*im) {
                    *z = c64::new(r, m);
                }
                norm = norm.max(d.iter().map(|&z| size(z)).sum::<f64>());
            },
            rhs,
        )?;
        Ok((lu, matrix, norm))
    }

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
        let (n, kl) = (self.n, self.kl);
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
        self.back_substitute(x);
    }

    /// The second half of [`ComplexBandLu::solve_in_place`]: `U x = y` in place, for a
    /// `y` forward-substituted already (by [`ComplexBandLu::factor_terms`]).
    pub fn back_substitute(&self, x: &mut [c64]) {
        for k in (0..self.n).rev() {
            let row = &self.u[self.u_start[k]..self.u_start[k + 1]];
            let mut s = x[k];
            for (r, xj) in row[1..].iter().zip(&x[k + 1..]) {
                s -= r * xj;
            }
            x[k] = s / row[0];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    thread_local! {
        /// This thread's factorizations use the portable kernels, not the AVX2 ones.
        pub(super) static PORTABLE: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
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
        let run = |portable: bool| {
            PORTABLE.with(|p| p.set(portable));
            let mut x = rhs.clone();
            let (lu, matrix, norm) =
                ComplexBandLu::factor_terms(&terms, &coefficients, 0.1, None, &mut [&mut x])
                    .expect("factor terms");
            lu.back_substitute(&mut x);
            PORTABLE.with(|p| p.set(false));
            (lu, matrix, norm, x)
        };
        let (lu1, d1, n1, x1) = run(false);
        let (lu2, d2, n2, x2) = run(true);
        assert!(lu1.exchanges() > 0, "the case should exchange rows");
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

    /// A real band matrix with a node-like profile: row `i` reaches column
    /// `6 (i / 6 + 2) - 1` (the end of the next 6-dof node), pseudo-random entries.
    fn profiled(n: usize, b: usize, seed: u64, diagonal: f64) -> BandMatrix {
        let mut m = BandMatrix::zeros(n, b);
        let mut seed = seed;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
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
            let direct = ComplexBand::combination(&[(&k, a0), (&m, a1)], &[(&c, b0), (&g, b1)]);
            let lu = direct.lu_in(0.1, None).expect("factor");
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
            assert_eq!(norm.to_bits(), direct.max_abs_row_sum().to_bits());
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
        assert!(matches!(a.lu(), Err(FactorError::Singular { row: 3, .. })));
    }
}

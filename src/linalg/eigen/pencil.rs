//! The critical load factor of an affine symmetric band pencil `K(lambda) = K(0) +
//! lambda K1` (MODEL.md §12, the critical WOB of `crate::buckling::critical`): the
//! smallest `lambda` at which `K(lambda)` becomes singular, by a safeguarded Newton search
//! on its trusted inertia with block inverse iteration, and its mode; the next roots by
//! bisection.

use super::inertia::{inertia_near, trusted_ldlt_near};
use crate::linalg::band::{dot, BandLdlt, BandMatrix};

/// The smallest load factor that makes the pencil singular (MODEL.md §12, the critical
/// WOB): the first `lambda` in `(0, upper]` at which `K(lambda)` gains a negative
/// eigenvalue.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CriticalFactor {
    /// Found, to a relative `1e-7`.
    Found(f64),
    /// `K(0)` has negative eigenvalues already.
    UnstableWithout(usize),
    /// Still positive definite at `upper`.
    NoneBelow(f64),
    /// No trusted inertia at some `lambda` of the search.
    Undetermined,
}

/// Relative precision of the critical load factor.
const CRITICAL_PRECISION: f64 = 1e-7;

/// The critical load factor and its buckling mode.
#[derive(Debug, Clone)]
pub struct CriticalSearch {
    pub factor: CriticalFactor,
    /// With [`CriticalFactor::Found`]: the null vector of `K` at the critical
    /// factor (unit norm), from the positive definite end of the final bracket; `None`
    /// otherwise, or when its inverse iteration broke down.
    pub mode: Option<Vec<f64>>,
}

/// Half the width of the bracket that closes the search around a converged estimate, in
/// units of the estimate: the bracket is then `2 * CLOSING < CRITICAL_PRECISION` wide.
const CLOSING: f64 = 0.4 * CRITICAL_PRECISION;

/// Relative error of an estimate of the root below which the search closes the bracket
/// around it (well inside [`CLOSING`], so that both closing probes fall on their side).
const ESTIMATE_PRECISION: f64 = 1e-9;

/// Block inverse iterations at one probe, at most.
const ITERATIONS: usize = 12;

/// Vectors of the block inverse iteration: the pair of nearly equal roots of a string's
/// two planes.
const BLOCK: usize = 2;

/// `K(lambda) = K(0) + lambda K1`: `at(lambda)` builds `K(lambda)`, `k1` is `K1`.
pub struct Pencil<F: Fn(f64) -> BandMatrix> {
    pub at: F,
    pub k1: BandMatrix,
}

/// `K(lambda)` factorized: the trusted LDLᵀ of `K(lambda) + shift I` ([`inertia_near`]).
struct Probe {
    lambda: f64,
    count: usize,
    factor: BandLdlt,
    shift: f64,
}

/// An estimate of the critical factor from the Ritz values at a probe.
#[derive(Debug, Clone, Copy)]
struct Estimate {
    /// The smallest positive Ritz value: an upper bound of the critical factor.
    value: f64,
    /// Its error is estimated below [`ESTIMATE_PRECISION`].
    converged: bool,
    /// It estimates the critical factor: the probe is positive definite, or as many Ritz
    /// values lie below the probe as the probe's inertia counts roots there.
    usable: bool,
}

impl<F: Fn(f64) -> BandMatrix> Pencil<F> {
    /// The smallest positive root in `(0, upper]` ([`CriticalFactor`]) and its mode, by a
    /// safeguarded Newton search on the inertia.
    ///
    /// `K(lambda) = K(0) + lambda K1` is affine in `lambda`, and the
    /// critical factor is the smallest positive eigenvalue of the pencil `K(0) x = -lambda
    /// K1 x` (with `K(0)` positive definite the pencil is definite: its eigenvalues are real,
    /// and the number of them in `(0, lambda)` is the inertia of `K(lambda)`). Each probe
    /// factorizes `K(lambda)` once (a band LDLᵀ): its inertia moves one end of the bracket
    /// `[lo, hi]` (inertia 0 at `lo`, at least 1 at `hi`), and block inverse iteration on
    /// `K(lambda)^-1 K1` with the same factors (`Pencil::ritz`) gives the eigenvalues of
    /// the pencil nearest the probe as Ritz values, `lambda - x^T K(lambda) x / x^T K1 x`
    /// for one vector: the Newton step `-sigma / (d sigma / d lambda)` on the eigenvalue
    /// `sigma` of `K` along `x`. The next probe is the smallest Ritz value when it falls
    /// inside the bracket and estimates the first root (else the midpoint, and `upper`
    /// before any probe has found a negative eigenvalue; the midpoint too when two probes
    /// have not halved the bracket); once it has converged, two probes at
    /// `estimate * (1 -+ CLOSING)` close the bracket. Every answer is checked by the inertia
    /// counts as the bisection's was: the bracket's width is at most
    /// `CRITICAL_PRECISION * hi`, and the root returned is its midpoint.
    pub fn critical_search(&self, upper: f64) -> CriticalSearch {
        let fail = |factor| CriticalSearch { factor, mode: None };
        let n = self.k1.size();
        let first = match self.probe(0.0) {
            None => return fail(CriticalFactor::Undetermined),
            Some(p) if p.count > 0 => return fail(CriticalFactor::UnstableWithout(p.count)),
            Some(p) => p,
        };
        let mut x = start_block(n);
        let mut estimate = self.ritz(&first, &mut x);
        let (mut lo, mut hi, mut hi_probed) = (0.0, upper, false);
        let mut lo_probe = first;
        // The width of the bracket two probes ago: a search that does not halve it in two
        // probes bisects.
        let mut widths = [f64::INFINITY; 2];
        for _ in 0..200 {
            let usable = estimate.filter(|e| e.usable);
            if hi_probed && hi - lo <= CRITICAL_PRECISION * hi {
                if usable.is_none() {
                    x = start_block(n);
                }
                let mode = self
                    .ritz(&lo_probe, &mut x)
                    .and_then(|_| x.into_iter().next());
                return CriticalSearch {
                    factor: CriticalFactor::Found(0.5 * (lo + hi)),
                    mode,
                };
            }
            let width = hi - lo;
            let bisect = if hi_probed { 0.5 * (lo + hi) } else { upper };
            let stalled = width > 0.5 * widths[0];
            widths = [widths[1], width];
            let inside = |v: f64| v > lo && v < hi;
            // The trial, and the count expected there when it closes the bracket.
            let (trial, expected) = match usable {
                Some(e) if e.converged && inside(e.value * (1.0 - CLOSING)) => {
                    (e.value * (1.0 - CLOSING), Some(false))
                }
                Some(e) if e.converged && inside(e.value * (1.0 + CLOSING)) => {
                    (e.value * (1.0 + CLOSING), Some(true))
                }
                Some(e) if !stalled && inside(e.value) => (e.value, None),
                _ => (bisect, None),
            };
            let Some(p) = self.probe(trial) else {
                return fail(CriticalFactor::Undetermined);
            };
            let negative = p.count > 0;
            if negative {
                hi = trial;
                hi_probed = true;
            } else if trial == upper {
                return fail(CriticalFactor::NoneBelow(upper));
            } else {
                lo = trial;
            }
            if p.count > BLOCK {
                // More roots below the probe than the block holds: no estimate of the
                // critical one from here.
                estimate = None;
            } else if expected != Some(negative) {
                // (A closing probe on its side leaves the estimate as it was.) Vectors that
                // converged to roots above the critical one (an estimate that was not
                // usable) would hold the iteration there: start afresh.
                if usable.is_none() {
                    x = start_block(n);
                }
                estimate = self.ritz(&p, &mut x);
            }
            if !negative {
                lo_probe = p;
            }
        }
        fail(CriticalFactor::Undetermined)
    }

    fn probe(&self, lambda: f64) -> Option<Probe> {
        let (factor, shift) = trusted_ldlt_near(&(self.at)(lambda))?;
        Some(Probe {
            lambda,
            count: factor.negative_count(),
            factor,
            shift,
        })
    }

    /// Block inverse iteration `(K(lambda) + shift I) Y = K1 X` from the block `xs` (left
    /// in `xs`, the Ritz vectors, unit norm, ascending Ritz values) with Rayleigh–Ritz on
    /// the definite pencil `(K(0), -K1)` at every step: `Y^T K(0) Y = Y^T K1 X - shift
    /// Y^T Y - lambda Y^T K1 Y` and `Y^T K1 Y` need no product with `K`. The block
    /// converges to the modes of the pencil's eigenvalues nearest the probe, at the rate
    /// `|lambda_j - lambda| / |lambda_{BLOCK+1} - lambda|`: a pair of nearly equal roots
    /// (the two planes of a string) is resolved by the Ritz values, not by the iteration.
    /// A Ritz value is never below the root it approximates (the pencil is definite:
    /// min-max). The error of the smallest is taken from its last two changes, which
    /// shrink geometrically. `None` when the iteration breaks down (a block that `K(0)`
    /// does not hold positive definite, or a non-finite vector).
    fn ritz(&self, probe: &Probe, xs: &mut [Vec<f64>]) -> Option<Estimate> {
        let (p, n) = (xs.len(), self.k1.size());
        let mut k1x: Vec<Vec<f64>> = xs.iter().map(|x| self.k1.mul_vec(x)).collect();
        let mut ys = k1x.clone();
        let mut k1y = vec![vec![0.0; n]; p];
        let mut last: Option<f64> = None;
        let mut change: Option<f64> = None;
        let mut estimate = None;
        for _ in 0..ITERATIONS {
            for (y, k) in ys.iter_mut().zip(&k1x) {
                y.copy_from_slice(k);
            }
            probe.factor.solve_many(&mut ys);
            for (y, k) in ys.iter().zip(k1y.iter_mut()) {
                self.k1.mul_vec_into(y, k);
            }
            let scale: Vec<f64> = ys.iter().map(|y| 1.0 / dot(y, y).sqrt()).collect();
            if !scale.iter().all(|c| c.is_finite() && *c > 0.0) {
                return None;
            }
            // G = Y^T K(0) Y and H = -Y^T K1 Y of the scaled block, symmetrized.
            let products = |a: &[Vec<f64>], b: &[Vec<f64>]| -> Vec<Vec<f64>> {
                (0..p)
                    .map(|i| (0..p).map(|j| dot(&a[i], &b[j])).collect())
                    .collect()
            };
            let (y_k1y, y_k1x) = (products(&ys, &k1y), products(&ys, &k1x));
            let mut g = vec![vec![0.0; p]; p];
            let mut h = vec![vec![0.0; p]; p];
            for i in 0..p {
                for j in 0..=i {
                    let c = 0.5 * scale[i] * scale[j];
                    let load = c * (y_k1y[i][j] + y_k1y[j][i]);
                    let yy = if i == j {
                        1.0
                    } else {
                        scale[i] * scale[j] * dot(&ys[i], &ys[j])
                    };
                    let at_probe = c * (y_k1x[i][j] + y_k1x[j][i]) - probe.shift * yy;
                    g[i][j] = at_probe - probe.lambda * load;
                    g[j][i] = g[i][j];
                    h[i][j] = -load;
                    h[j][i] = -load;
                }
            }
            let (nu, w) = small_definite_eigen(&g, &h)?;
            // Ascending roots `1 / nu` (`nu <= 0`: a root at infinity or a negative one,
            // no buckling under a growing WOB).
            let root = |k: usize| {
                if nu[k] > 0.0 {
                    1.0 / nu[k]
                } else {
                    f64::INFINITY
                }
            };
            let mut order: Vec<usize> = (0..p).collect();
            order.sort_by(|&a, &b| root(a).total_cmp(&root(b)));
            // The Ritz vectors `Y w` and their images `K1 Y w`, unit norm.
            for (slot, &k) in order.iter().enumerate() {
                let (x, kx) = (&mut xs[slot], &mut k1x[slot]);
                x.iter_mut().for_each(|v| *v = 0.0);
                kx.iter_mut().for_each(|v| *v = 0.0);
                for i in 0..p {
                    let c = w[i][k] * scale[i];
                    x.iter_mut().zip(&ys[i]).for_each(|(a, b)| *a += c * b);
                    kx.iter_mut().zip(&k1y[i]).for_each(|(a, b)| *a += c * b);
                }
                let norm = dot(x, x).sqrt();
                if !(norm > 0.0 && norm.is_finite()) {
                    return None;
                }
                x.iter_mut().for_each(|v| *v /= norm);
                kx.iter_mut().for_each(|v| *v /= norm);
            }
            let value = root(order[0]);
            if !value.is_finite() {
                return None;
            }
            let below = order.iter().filter(|&&k| root(k) < probe.lambda).count();
            let now = last.map(|previous| (value - previous).abs());
            // The error left after a change `now` when the changes shrink by `q < 1` an
            // iteration: `now q / (1 - q)`.
            let converged = match (now, change) {
                (Some(0.0), _) => true,
                (Some(now), Some(before)) => {
                    let q = now / before;
                    q < 0.5 && now * q / (1.0 - q) <= ESTIMATE_PRECISION * value
                }
                _ => false,
            };
            change = now;
            last = Some(value);
            estimate = Some(Estimate {
                value,
                converged,
                usable: below == probe.count,
            });
            if converged {
                break;
            }
        }
        estimate
    }

    /// The first `count` roots in `(0, upper]`, where `K(lambda)`
    /// becomes singular (the `j`-th: where its inertia reaches `j`), ascending; fewer when
    /// the range holds fewer, empty when `K(0)` is not positive definite or a count
    /// is not trusted. The buckling loads of the higher modes, for checks of which mode
    /// buckles first.
    pub fn critical_factors(&self, upper: f64, count: usize) -> Vec<f64> {
        let inertia_at = |lambda: f64| inertia_near(&(self.at)(lambda));
        if inertia_at(0.0) != Some(0) {
            return Vec::new();
        }
        let Some(top) = inertia_at(upper) else {
            return Vec::new();
        };
        let mut roots = Vec::new();
        for j in 1..=count.min(top) {
            let (mut lo, mut hi) = (roots.last().copied().unwrap_or(0.0) * (1.0 - 1e-12), upper);
            while hi - lo > CRITICAL_PRECISION * hi {
                let mid = 0.5 * (lo + hi);
                match inertia_at(mid) {
                    Some(c) if c >= j => hi = mid,
                    Some(_) => lo = mid,
                    None => return roots,
                }
            }
            roots.push(0.5 * (lo + hi));
        }
        roots
    }
}

/// `h w = nu g w` for a small symmetric positive definite `g` (Cholesky `g = L L^T`, then
/// the symmetric eigenproblem of `L^-1 h L^-T`): the values `nu` and the vectors `w` as
/// columns (`w[i][k]`), `g`-orthonormal. `None` when `g` is not positive definite or `h`
/// not finite.
///
/// The Cholesky and the triangular solves are written out rather than faer's: faer's
/// round differently, which moves the search's probes and the critical WOB it returns in
/// the ninth digit (inside `CRITICAL_PRECISION`, but not the same bytes).
fn small_definite_eigen(g: &[Vec<f64>], h: &[Vec<f64>]) -> Option<(Vec<f64>, Vec<Vec<f64>>)> {
    let p = g.len();
    if !h.iter().flatten().all(|v| v.is_finite()) {
        return None;
    }
    let mut l = vec![vec![0.0; p]; p];
    for i in 0..p {
        for j in 0..=i {
            let s: f64 = g[i][j] - (0..j).map(|k| l[i][k] * l[j][k]).sum::<f64>();
            if i == j {
                if !(s > 0.0 && s.is_finite()) {
                    return None;
                }
                l[i][i] = s.sqrt();
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    // Columns of L^-1 h, then rows: c = L^-1 h L^-T.
    let forward = |b: &[f64]| {
        let mut x = vec![0.0; p];
        for i in 0..p {
            x[i] = (b[i] - (0..i).map(|k| l[i][k] * x[k]).sum::<f64>()) / l[i][i];
        }
        x
    };
    let lh: Vec<Vec<f64>> = (0..p)
        .map(|j| forward(&(0..p).map(|i| h[i][j]).collect::<Vec<_>>()))
        .collect(); // lh[j] = column j of L^-1 h
    let c: Vec<Vec<f64>> = (0..p)
        .map(|i| forward(&(0..p).map(|j| lh[j][i]).collect::<Vec<_>>()))
        .collect(); // c[i] = column i of L^-1 (L^-1 h)^T = row i of c (symmetric)
    let m = faer::Mat::<f64>::from_fn(p, p, |i, j| 0.5 * (c[i][j] + c[j][i]));
    let eig = m.self_adjoint_eigen(faer::Side::Lower).ok()?;
    let nu: Vec<f64> = (0..p).map(|k| eig.S()[k]).collect();
    let u = eig.U();
    // w = L^-T u.
    let mut w = vec![vec![0.0; p]; p];
    for k in 0..p {
        for i in (0..p).rev() {
            let s: f64 = u[(i, k)] - (i + 1..p).map(|r| l[r][i] * w[r][k]).sum::<f64>();
            w[i][k] = s / l[i][i];
        }
    }
    Some((nu, w))
}

/// `BLOCK` start vectors of inverse iteration (unit norm), pseudo-random so that no mode
/// of the string is left out by a symmetry: the first with entries in `[0.5, 1.5)`, the
/// others in `[-0.5, 0.5)`.
fn start_block(n: usize) -> Vec<Vec<f64>> {
    (0..BLOCK as u64)
        .map(|b| {
            let x: Vec<f64> = (0..n as u64)
                .map(|i| {
                    // SplitMix64 of (vector, index): uniform in [0, 1).
                    let mut z = (b << 40 ^ i)
                        .wrapping_add(1)
                        .wrapping_mul(0x9E37_79B9_7F4A_7C15);
                    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
                    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
                    let u = (z ^ (z >> 31)) as f64 / 2f64.powi(64);
                    if b == 0 {
                        0.5 + u
                    } else {
                        u - 0.5
                    }
                })
                .collect();
            let norm = dot(&x, &x).sqrt();
            x.into_iter().map(|v| v / norm).collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::eigen::inertia::FACTORIZATIONS;
    use crate::linalg::eigen::test_matrices::{chain, product};
    use std::f64::consts::PI;

    /// [`Pencil::critical_search`] on `K(lambda) = k0 + lambda k1`, and the factorizations it took.
    fn search_pencil(k0: &BandMatrix, k1: &BandMatrix, upper: f64) -> (CriticalSearch, usize) {
        let pencil = Pencil {
            at: |lambda: f64| k0.plus_scaled(k1, lambda),
            k1: k1.clone(),
        };
        FACTORIZATIONS.with(|n| n.set(0));
        let found = pencil.critical_search(upper);
        (found, FACTORIZATIONS.with(|n| n.get()))
    }

    /// The search found `exact` to its precision (the bracket is at most 1e-7 wide and
    /// holds the root; the answer is its midpoint) in at most six factorizations.
    fn assert_found_in_few(found: &CriticalSearch, factorizations: usize, exact: f64) {
        let CriticalFactor::Found(lambda) = found.factor else {
            panic!("{:?}", found.factor)
        };
        assert!(
            (lambda - exact).abs() <= 0.5 * CRITICAL_PRECISION * exact,
            "{lambda} against {exact}"
        );
        println!("{lambda} against {exact}: {factorizations} factorizations");
        assert!(factorizations <= 6, "{factorizations} factorizations");
    }

    /// The discrete pinned beam-column: `D = tridiag(-1, 2, -1)` of size n (the second
    /// difference), `K(lambda) = D² - lambda D` (bending `EI y''''` and the geometric
    /// stiffness of a compression `lambda`, in units `EI = h = 1`). `D`'s eigenvectors
    /// `sin(k pi i / (n + 1))` are the pencil's, with the roots `lambda_k = mu_k = 2 - 2
    /// cos(k pi / (n + 1))`, the Euler loads of the chain (in the limit `n -> inf`,
    /// `lambda_1 (n + 1)² -> pi²`: Timoshenko & Gere 1961, §2.1). The search must find
    /// `lambda_1` to its precision in a handful of factorizations (bisection on this range
    /// takes 31), with its half-sine mode, and keep the bisection's answers at the ends.
    #[test]
    fn critical_search_finds_the_euler_load_of_a_chain_in_few_factorizations() {
        let n = 200;
        let d = chain(n, 0.0);
        let k0 = product(&d, &d);
        // -D in the band of D².
        let mut k1 = BandMatrix::zeros(n, 2);
        for i in 0..n {
            for j in i.saturating_sub(1)..(i + 2).min(n) {
                k1.add(i, j, -d.get(i, j));
            }
        }
        let mu = |k: f64| 2.0 - 2.0 * (k * PI / (n as f64 + 1.0)).cos();
        let (exact, second) = (mu(1.0), mu(2.0));
        let upper = 10.0 * second;
        let (found, factorizations) = search_pencil(&k0, &k1, upper);
        assert_found_in_few(&found, factorizations, exact);
        let mode = found.mode.expect("mode");
        let sine: Vec<f64> = (1..=n)
            .map(|i| (PI * i as f64 / (n as f64 + 1.0)).sin())
            .collect();
        let cos = dot(&mode, &sine).abs() / dot(&sine, &sine).sqrt();
        assert!(1.0 - cos < 1e-10, "1 - cos = {:.1e}", 1.0 - cos);

        let (below, _) = search_pencil(&k0, &k1, 0.5 * exact);
        assert_eq!(below.factor, CriticalFactor::NoneBelow(0.5 * exact));
        assert!(below.mode.is_none());
        // Past the first root (K(0) taken between the first two): one negative eigenvalue.
        let past = k0.plus_scaled(&k1, 0.5 * (exact + second));
        let (unstable, _) = search_pencil(&past, &k1, upper);
        assert_eq!(unstable.factor, CriticalFactor::UnstableWithout(1));
    }

    /// Two chains interleaved (dofs `2i` and `2i + 1`: the two planes of a string), the
    /// second slightly stiffer: `K(lambda) = diag(tridiag(-1, 2 + c_p, -1)) - lambda I`,
    /// roots `c_p + 2 - 2 cos(k pi / (n + 1))`. The first root is the first plane's, about
    /// 1e-4 (relative) below the second's: a pair that inverse iteration alone does not
    /// separate but the Ritz values of the block do, in as few factorizations as a single
    /// root, and the mode is the first plane's.
    #[test]
    fn critical_search_resolves_a_nearly_double_root() {
        let n = 150;
        let c = [0.01, 0.01 * (1.0 + 1e-4)];
        let mut k0 = BandMatrix::zeros(2 * n, 2);
        for (p, cp) in c.iter().enumerate() {
            for i in 0..n {
                k0.add(2 * i + p, 2 * i + p, 2.0 + cp);
                if i + 1 < n {
                    k0.add(2 * i + p, 2 * i + 2 + p, -1.0);
                    k0.add(2 * i + 2 + p, 2 * i + p, -1.0);
                }
            }
        }
        let mut k1 = BandMatrix::zeros(2 * n, 2);
        (0..2 * n).for_each(|i| k1.add(i, i, -1.0));
        let root = |cp: f64, k: f64| cp + 2.0 - 2.0 * (k * PI / (n as f64 + 1.0)).cos();
        let exact = root(c[0], 1.0);
        let pair = root(c[1], 1.0);
        assert!(pair - exact < 1e-4 * exact && pair - exact > 10.0 * CRITICAL_PRECISION * exact);
        let (found, factorizations) = search_pencil(&k0, &k1, 10.0 * root(c[1], 2.0));
        assert_found_in_few(&found, factorizations, exact);
        let mode = found.mode.expect("mode");
        let second: f64 = mode.iter().skip(1).step_by(2).map(|v| v * v).sum();
        assert!(
            second < 1e-6,
            "{second:.1e} of the mode in the second plane"
        );
    }
}

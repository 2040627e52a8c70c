//! The lowest eigenpairs of a large symmetric banded pencil `K phi = w^2 M phi`
//! (MODEL.md §7, Eq. 17).
//!
//! Method: block shift-invert Krylov subspace with full M-reorthogonalization, thick
//! (Ritz-vector) restarts and Rayleigh–Ritz on `K` itself. The operator is
//! `(K - sigma M)^-1 M` on a band LDLᵀ factorization, reused for every application. A
//! round pipe has double lateral eigenvalues; a block of four vectors finds both copies,
//! and the count is confirmed by the inertia (Sturm count) of `K - s M` at a shift `s`
//! between the last wanted eigenvalue and the next one.

use crate::linalg::band::{BandLdlt, BandMatrix, FactorError};
use crate::parallel::pair;
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatMut, MatRef, Par, Side};

#[derive(Debug, thiserror::Error)]
pub enum ModalError {
    #[error("modal basis: no usable shift: {0}")]
    Shift(FactorError),
    #[error(
        "modal basis: the model has only {dofs} free dofs, fewer than the {wanted} modes asked"
    )]
    TooFewDofs { dofs: usize, wanted: usize },
    #[error("modal basis: the eigensolver did not converge in {cycles} cycles (worst relative residual {residual:e} on mode {mode})")]
    NotConverged {
        cycles: usize,
        residual: f64,
        mode: usize,
    },
    #[error("modal basis: the Sturm count finds {expected} eigenvalues below {shift:e} but the solver found {found}; a mode was missed")]
    SturmMismatch {
        shift: f64,
        expected: usize,
        found: usize,
    },
    #[error("modal basis: dense eigensolver failed on the Rayleigh–Ritz problem")]
    Dense,
    /// A worker of the Campbell stage panicked (its message).
    #[error("campbell: a worker thread panicked: {0}")]
    WorkerPanicked(String),
    #[error("campbell: could not start a pool of {threads} worker threads: {message}")]
    WorkerPool { threads: usize, message: String },
}

/// Eigenpairs in ascending order; vectors M-orthonormal, on the free dofs. The `count`
/// asked for, converged to the solver's tolerance, then up to two more (loosely).
#[derive(Debug, Clone)]
pub struct Eigenpairs {
    /// `w^2` (rad²/s²); may be negative for a prestressed, indefinite `K`.
    pub values: Vec<f64>,
    pub vectors: Vec<Vec<f64>>,
    /// The shift of the operator.
    pub shift: f64,
    /// The Sturm check: (shift, eigenvalues below it).
    pub sturm: (f64, usize),
    /// Restart cycles used.
    pub cycles: usize,
    /// Largest relative residual of the shift-invert operator, `|Op x - nu x|_M / |nu|`.
    pub max_residual: f64,
}

/// Deterministic pseudo-random numbers for start vectors (reproducible results).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    }
}

use crate::linalg::band::dot;

fn axpy(y: &mut [f64], a: f64, x: &[f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += a * xi;
    }
}

/// `a^T b` of two tall matrices with the same rows: the products of the two fixed halves
/// of the rows, in parallel for a large subspace (see [`crate::parallel`]), summed. These
/// products read the whole subspace and are bound by memory traffic, which two cores
/// share better than one streams it.
fn tall_transpose_product(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Mat<f64> {
    let half = a.nrows() / 2;
    let rest = a.nrows() - half;
    let (top, bottom) = pair(
        a.nrows(),
        || a.subrows(0, half).transpose() * b.subrows(0, half),
        || a.subrows(half, rest).transpose() * b.subrows(half, rest),
    );
    top + bottom
}

/// `dst = alpha a c` (`Accum::Replace`) or `dst += alpha a c` (`Accum::Add`) for a tall
/// `a`, by the two halves of its rows (in parallel for a large subspace).
fn tall_product_into(
    dst: MatMut<'_, f64>,
    accum: Accum,
    a: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    alpha: f64,
) {
    let half = a.nrows() / 2;
    let rest = a.nrows() - half;
    let (top, bottom) = dst.split_at_row_mut(half);
    pair(
        a.nrows(),
        || matmul(top, accum, a.subrows(0, half), c, alpha, Par::Seq),
        || matmul(bottom, accum, a.subrows(half, rest), c, alpha, Par::Seq),
    );
}

/// The subspace: M-orthonormal vectors with their images by K and M, stored as the
/// first `len` columns of dense `n × capacity` matrices so that the Gram–Schmidt and
/// Rayleigh–Ritz products run as matrix products.
struct Subspace {
    v: Mat<f64>,
    kv: Mat<f64>,
    mv: Mat<f64>,
    len: usize,
}

impl Subspace {
    fn new(n: usize, capacity: usize) -> Subspace {
        Subspace {
            v: Mat::zeros(n, capacity),
            kv: Mat::zeros(n, capacity),
            mv: Mat::zeros(n, capacity),
            len: 0,
        }
    }

    /// Appends a block of vectors: first made M-orthogonal to the subspace as a block
    /// (two passes of block Gram–Schmidt, matrix products that read the subspace once per
    /// block instead of once per vector: this stage is bound by memory traffic), then to
    /// each other one by one. Returns the columns added.
    fn push_block(&mut self, ws: Vec<Vec<f64>>, k: &BandMatrix, m: &BandMatrix) -> Vec<usize> {
        let rows = self.v.nrows();
        let p = ws.len().min(self.v.ncols() - self.len);
        if p == 0 {
            return Vec::new();
        }
        let mut w = Mat::<f64>::from_fn(rows, p, |i, j| ws[j][i]);
        let norms0: Vec<f64> = (0..p)
            .map(|j| dot(w.col_as_slice(j), w.col_as_slice(j)).sqrt())
            .collect();
        if self.len > 0 {
            for _ in 0..2 {
                let c = tall_transpose_product(self.mv.as_ref().subcols(0, self.len), w.as_ref());
                tall_product_into(
                    w.as_mut(),
                    Accum::Add,
                    self.v.as_ref().subcols(0, self.len),
                    c.as_ref(),
                    -1.0,
                );
            }
        }
        // M W for the block, kept up to date through the in-block orthogonalization.
        let columns: Vec<Vec<f64>> = (0..p).map(|j| w.col_as_slice(j).to_vec()).collect();
        let mut images = m.mul_vecs(&columns.iter().map(|c| &c[..]).collect::<Vec<_>>());
        let mut accepted: Vec<(Vec<f64>, Vec<f64>)> = Vec::new();
        for ((mut x, mut mx), &norm0) in columns.into_iter().zip(images.drain(..)).zip(&norms0) {
            // Deflation is judged against the norm before any projection.
            if norm0 == 0.0 || !norm0.is_finite() {
                continue;
            }
            for _ in 0..2 {
                for (v, mv) in &accepted {
                    let c = dot(mv, &x);
                    axpy(&mut x, -c, v);
                    axpy(&mut mx, -c, mv);
                }
            }
            if dot(&x, &x).sqrt() < 1e-10 * norm0 {
                continue;
            }
            let norm = dot(&x, &mx).max(0.0).sqrt();
            if norm == 0.0 || !norm.is_finite() {
                continue;
            }
            for (a, b) in x.iter_mut().zip(mx.iter_mut()) {
                *a /= norm;
                *b /= norm;
            }
            accepted.push((x, mx));
        }
        let kx = k.mul_vecs(&accepted.iter().map(|(x, _)| &x[..]).collect::<Vec<_>>());
        let mut added = Vec::new();
        for ((x, mx), kx) in accepted.iter().zip(&kx) {
            let q = self.len;
            self.v.col_as_slice_mut(q).copy_from_slice(x);
            self.mv.col_as_slice_mut(q).copy_from_slice(mx);
            self.kv.col_as_slice_mut(q).copy_from_slice(kx);
            self.len += 1;
            added.push(q);
        }
        added
    }

    fn len(&self) -> usize {
        self.len
    }

    fn column(&self, j: usize) -> Vec<f64> {
        self.v.col_as_slice(j).to_vec()
    }

    /// Replaces the subspace by `V Y[:, ..keep]` (Ritz vectors), with their images.
    fn restart(&mut self, y: &Mat<f64>, keep: usize) {
        let len = self.len;
        let ys = y.as_ref().subrows(0, len).subcols(0, keep);
        let mut new = Mat::<f64>::zeros(self.v.nrows(), keep);
        for x in [&mut self.v, &mut self.kv, &mut self.mv] {
            tall_product_into(
                new.as_mut(),
                Accum::Replace,
                x.as_ref().subcols(0, len),
                ys,
                1.0,
            );
            x.as_mut().subcols_mut(0, keep).copy_from(&new);
        }
        self.len = keep;
    }
}

/// Rigid-body modes to keep out of the eigensolver (see `rigid`): the operator works in
/// their M-orthogonal complement, where the stiffness is regular.
#[derive(Debug, Clone, Default)]
pub struct Deflation {
    /// M-orthonormal rigid-body modes (free dofs).
    pub modes: Vec<Vec<f64>>,
    /// Their images `M r`.
    pub mass_images: Vec<Vec<f64>>,
    /// Grounding springs `(free dof, stiffness)` that make `K` regular at shift 0
    /// without changing `K^-1 f` for an `f` orthogonal to the modes (up to a rigid motion,
    /// which the projection removes).
    pub grounds: Vec<(usize, f64)>,
}

impl Deflation {
    /// `P x = x - sum_j r_j (M r_j . x)`: the M-orthogonal projection off the rigid modes.
    fn project(&self, x: &mut [f64]) {
        for (r, mr) in self.modes.iter().zip(&self.mass_images) {
            let c = dot(mr, x);
            axpy(x, -c, r);
        }
    }

    /// `P^T f = f - sum_j M r_j (r_j . f)`: a load with no work on the rigid modes
    /// (`P^T M x = M P x`).
    fn project_load(&self, f: &mut [f64]) {
        for (r, mr) in self.modes.iter().zip(&self.mass_images) {
            let c = dot(r, f);
            axpy(f, -c, mr);
        }
    }
}

/// Factorizes `K - s M` for the operator shift: 0 when `K` (grounded where rigid modes
/// are deflated) is positive definite, otherwise the first of -1, -10, -100, ... below
/// every eigenvalue.
fn choose_shift(
    k: &BandMatrix,
    m: &BandMatrix,
    deflation: &Deflation,
) -> Result<(f64, BandLdlt), ModalError> {
    let mut last_error = None;
    let mut shift = 0.0;
    for attempt in 0..16 {
        let mut a = k.plus_scaled(m, -shift);
        if shift == 0.0 {
            for &(i, g) in &deflation.grounds {
                a.add(i, i, g);
            }
        }
        match a.ldlt() {
            Ok(f) if f.negative_count() == 0 => return Ok((shift, f)),
            Ok(_) => {}
            Err(e) => last_error = Some(e),
        }
        shift = -(10f64.powi(attempt));
    }
    Err(ModalError::Shift(
        last_error.unwrap_or(FactorError::Singular { row: 0, pivot: 0.0 }),
    ))
}

/// The `count` lowest eigenpairs of the symmetric pencil `(k, m)` (`m` positive definite).
pub fn lowest_eigenpairs(
    k: &BandMatrix,
    m: &BandMatrix,
    count: usize,
) -> Result<Eigenpairs, ModalError> {
    lowest_eigenpairs_deflated(k, m, count, &Deflation::default())
}

/// The `count` lowest eigenpairs of `(k, m)` in the M-orthogonal complement of the
/// deflated rigid-body modes (whose eigenvalue is 0); the Sturm check counts them too.
pub fn lowest_eigenpairs_deflated(
    k: &BandMatrix,
    m: &BandMatrix,
    count: usize,
    deflation: &Deflation,
) -> Result<Eigenpairs, ModalError> {
    // The dimension of the complement of the deflated modes.
    let size = k.size();
    let n = size.saturating_sub(deflation.modes.len());
    // Two extra pairs beyond the wanted ones give the Sturm check a gap to sit in.
    let wanted = (count + 2).min(n);
    if count > n {
        return Err(ModalError::TooFewDofs {
            dofs: n,
            wanted: count,
        });
    }
    let (shift, factor) = choose_shift(k, m, deflation)?;
    // The operator `P (K - shift M)^-1 M`, on a block of vectors at once (`P` projects
    // off the deflated rigid modes).
    // The operator from the images `M x` (the subspace keeps them: no second band product).
    let op_from_images = |mut ys: Vec<Vec<f64>>| -> Vec<Vec<f64>> {
        for y in ys.iter_mut() {
            deflation.project_load(y);
        }
        factor.solve_many(&mut ys);
        for y in ys.iter_mut() {
            deflation.project(y);
        }
        ys
    };
    let op_many = |xs: &[&[f64]]| -> Vec<Vec<f64>> { op_from_images(m.mul_vecs(xs)) };
    let block = 4.min(n);
    let max_dim = (2 * wanted + 2 * block).max(wanted + 6 * block).min(n);
    // The operator is applied through a factorization of a matrix whose condition number
    // reaches 1e11 on a long string: its rounding floors the residual near 1e-8. Ritz values
    // of a symmetric pencil are accurate to the square of the residual (1e-12 here).
    let tolerance = 1e-6;
    let mut rng = Lcg(0x5eed_1234_abcd_0001);
    // A block of the operator applied to pseudo-random vectors (start and restarts).
    let random_block = |rng: &mut Lcg| -> Vec<Vec<f64>> {
        let xs: Vec<Vec<f64>> = (0..block)
            .map(|_| (0..size).map(|_| rng.next()).collect())
            .collect();
        op_many(&xs.iter().map(|x| &x[..]).collect::<Vec<_>>())
    };
    let mut space = Subspace::new(size, max_dim);
    let mut next_block: Vec<Vec<f64>> = random_block(&mut rng);
    let max_cycles = 200;
    let mut extra_random = 0;
    for cycle in 1..=max_cycles {
        // Expand the subspace block by block.
        let mut empty_blocks = 0;
        while space.len() < max_dim {
            let added = space.push_block(std::mem::take(&mut next_block), k, m);
            if added.is_empty() {
                // Invariant subspace reached: continue from fresh random vectors, unless
                // they are rejected too (the numerical rank of M is exhausted).
                empty_blocks += 1;
                if space.len() >= n || empty_blocks > 4 {
                    break;
                }
                next_block = random_block(&mut rng);
                continue;
            }
            let images: Vec<Vec<f64>> = added
                .iter()
                .map(|&j| space.mv.col_as_slice(j).to_vec())
                .collect();
            next_block = op_from_images(images);
        }
        // Rayleigh–Ritz on K (the basis is M-orthonormal).
        let dim = space.len();
        let vt_kv = tall_transpose_product(
            space.v.as_ref().subcols(0, dim),
            space.kv.as_ref().subcols(0, dim),
        );
        let h = Mat::<f64>::from_fn(dim, dim, |i, j| 0.5 * (vt_kv[(i, j)] + vt_kv[(j, i)]));
        let eig = h
            .self_adjoint_eigen(Side::Lower)
            .map_err(|_| ModalError::Dense)?;
        let y = eig.U().to_owned();
        let theta: Vec<f64> = (0..dim).map(|i| eig.S()[i]).collect();
        let keep = (wanted + block).min(dim);
        // The Ritz vectors replace the subspace (a thick restart keeps them all).
        space.restart(&y, keep);
        let x: Vec<Vec<f64>> = (0..keep).map(|j| space.column(j)).collect();
        // Residual of the operator's eigenproblem (as ARPACK measures it):
        // |Op x - nu x|_M / |nu| with nu = 1 / (theta - shift). A residual of K x - theta
        // M x itself cannot go below the rounding of K x (K spans ten decades here).
        // Only the wanted pairs are judged: the `block` Ritz vectors kept beyond them need
        // no residual (each costs an operator application).
        let judged = wanted.min(keep);
        // The restart carried the images `M x` along (`space.mv`).
        let mut images = op_from_images(
            (0..judged)
                .map(|j| space.mv.col_as_slice(j).to_vec())
                .collect(),
        );
        for (j, y) in images.iter_mut().enumerate() {
            axpy(y, -1.0 / (theta[j] - shift), &x[j]);
        }
        let m_images = m.mul_vecs(&images.iter().map(|v| &v[..]).collect::<Vec<_>>());
        let residuals: Vec<f64> = (0..judged)
            .map(|j| {
                let nu = 1.0 / (theta[j] - shift);
                dot(&images[j], &m_images[j]).max(0.0).sqrt() / nu.abs()
            })
            .collect();
        // The two modes beyond the `count` asked for only place the Sturm check's shift
        // and tell whether the last asked one has a twin: they need no more than a loose
        // residual (after a wide gap, a stiff mode's residual can sit at the rounding of a
        // factorization that spans 10 decades).
        let unconverged: Vec<usize> = (0..wanted)
            .filter(|&j| residuals[j] > if j < count { tolerance } else { 1e-4 })
            .collect();
        if unconverged.is_empty() {
            // Sturm check between the wanted eigenvalues and the next distinct one.
            let check = sturm_check(k, m, &theta[..wanted], count)?;
            if let Some((s, below)) = check {
                let rigid = if s > 0.0 { deflation.modes.len() } else { 0 };
                let found = rigid + theta[..wanted].iter().filter(|&&t| t < s).count();
                if below != found {
                    if extra_random < 3 {
                        // A copy was missed: widen the space with new random directions.
                        extra_random += 1;
                        next_block = random_block(&mut rng);
                        continue;
                    }
                    return Err(ModalError::SturmMismatch {
                        shift: s,
                        expected: below,
                        found,
                    });
                }
            }
            let max_residual = residuals[..count].iter().cloned().fold(0.0, f64::max);
            let sturm = check.unwrap_or((f64::NAN, count));
            return Ok(Eigenpairs {
                values: theta[..wanted].to_vec(),
                vectors: x.into_iter().take(wanted).collect(),
                shift,
                sturm,
                cycles: cycle,
                max_residual,
            });
        }
        if cycle == max_cycles {
            let (mode, residual) = unconverged
                .iter()
                .map(|&j| (j, residuals[j]))
                .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
            return Err(ModalError::NotConverged {
                cycles: max_cycles,
                residual,
                mode: mode + 1,
            });
        }
        // Thick restart: keep the Ritz vectors, continue from the unconverged ones.
        let restart_from: Vec<Vec<f64>> = unconverged
            .iter()
            .take(block)
            .map(|&j| space.mv.col_as_slice(j).to_vec())
            .collect();
        next_block = op_from_images(restart_from);
    }
    unreachable!("the loop returns")
}

/// The inertia of `K - s M` at a shift `s` in the first clear gap after the `count`-th
/// eigenvalue: returns `(s, number of eigenvalues below s)`, or `None` when the computed
/// values leave no gap to test in.
fn sturm_check(
    k: &BandMatrix,
    m: &BandMatrix,
    theta: &[f64],
    count: usize,
) -> Result<Option<(f64, usize)>, ModalError> {
    for j in count.saturating_sub(1)..theta.len().saturating_sub(1) {
        let (a, b) = (theta[j], theta[j + 1]);
        let scale = a.abs().max(b.abs()).max(1e-30);
        if b - a > 1e-6 * scale {
            let s = 0.5 * (a + b);
            let f = k.plus_scaled(m, -s).ldlt().map_err(ModalError::Shift)?;
            return Ok(Some((s, f.negative_count())));
        }
    }
    Ok(None)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fixed–free chain of springs and masses with a doubled copy (two uncoupled
    /// identical chains interleaved), so that every eigenvalue is double.
    fn doubled_chain(n: usize) -> (BandMatrix, BandMatrix) {
        let mut k = BandMatrix::zeros(2 * n, 2);
        let mut m = BandMatrix::zeros(2 * n, 2);
        for c in 0..2 {
            for i in 0..n {
                let d = 2 * i + c;
                k.add(d, d, if i + 1 < n { 2.0 } else { 1.0 });
                if i + 1 < n {
                    k.add(d, d + 2, -1.0);
                    k.add(d + 2, d, -1.0);
                }
                m.add(d, d, 1.0);
            }
        }
        (k, m)
    }

    #[test]
    fn finds_both_copies_of_double_eigenvalues() {
        let n = 400;
        let (k, m) = doubled_chain(n);
        let pairs = lowest_eigenpairs(&k, &m, 10).expect("converges");
        for (j, &lambda) in pairs.values.iter().take(10).enumerate() {
            let mode = j / 2 + 1;
            let exact = 4.0
                * ((2 * mode - 1) as f64 * std::f64::consts::PI / (2.0 * (2 * n + 1) as f64))
                    .sin()
                    .powi(2);
            assert!(
                (lambda - exact).abs() < 1e-9 * exact,
                "{j}: {lambda} vs {exact}"
            );
        }
        assert_eq!(pairs.sturm.1, 10);
    }
}

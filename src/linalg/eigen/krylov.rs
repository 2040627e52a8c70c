//! The lowest eigenpairs of a large symmetric banded pencil `K phi = w^2 M phi`
//! (MODEL.md §7, Eq. 17).
//!
//! Method: block shift-invert Krylov subspace with full M-reorthogonalization, thick
//! (Ritz-vector) restarts and the standard shift-invert Rayleigh–Ritz (ARPACK's mode 3):
//! the operator is `Op = (K - sigma M)^-1 M` on a band LDLᵀ factorization, the subspace
//! keeps the image `Op v` of each of its vectors from the expansion, the Ritz values `nu`
//! of `Op` give `theta = sigma + 1 / nu`, and convergence is judged on the same operator.
//! The iteration never multiplies by `K`: its products lose five or six digits on a
//! long string whose lowest `w²` is ten decades below its axial stiffness.
//!
//! A round pipe has double lateral eigenvalues; a block of four vectors finds both
//! copies, and the count is confirmed by the inertia (Sturm count) of `K - s M` at a
//! shift `s` between the last wanted eigenvalue and the next one (see [`sturm_count`]).
//!
//! When the residuals stop falling (stagnation), the solver escalates: it accepts pairs
//! whose backward error on the pencil is at the rounding of the matrices, then solves a
//! small problem densely ([`super::dense`]), then doubles its block. A
//! small problem asking for a large fraction of its dofs goes to the dense solver at
//! once. docs/model-notes.md describes the solver and its fallback.

use super::dense;
use super::inertia::sturm_count;
use super::{axpy, Deflation};
use crate::linalg::band::{dot, BandLdlt, BandMatrix, FactorError};
use crate::parallel::pair;
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatMut, MatRef, Par, Side};

/// A failure of the modal basis: its eigensolver (shift, convergence, Sturm check) or
/// the modes `[campbell] kinds` asks for.
#[derive(Debug, thiserror::Error)]
pub enum ModalError {
    #[error("modal basis: no usable shift: {0}")]
    Shift(FactorError),
    #[error(
        "modal basis: the model has only {dofs} free dofs, fewer than the {wanted} modes asked"
    )]
    TooFewDofs { dofs: usize, wanted: usize },
    #[error("modal basis: the Sturm count finds {expected} eigenvalues below {shift:e} but the solver found {found}; a mode was missed")]
    SturmMismatch {
        shift: f64,
        expected: usize,
        found: usize,
    },
    /// The dense symmetric eigenproblem of the Krylov subspace's Rayleigh–Ritz step.
    #[error("modal basis: dense eigensolver failed on the Rayleigh–Ritz problem")]
    Dense,
    /// `[campbell] kinds` asks for more modes of a kind than the lowest `modes` hold.
    #[error("modal basis: [campbell] kinds asks for {wanted} {kind} modes, but the lowest {modes} modes hold only {found}; lower campbell.kinds.{kind}")]
    KindsNotFound {
        kind: &'static str,
        wanted: usize,
        found: usize,
        modes: usize,
    },
    /// The iterative solver stagnated and every escalation was tried.
    #[error("modal basis: the eigensolver did not converge: {tried}; worst relative residual {residual:e} on mode {mode} after {cycles} cycles")]
    Stalled {
        cycles: usize,
        residual: f64,
        mode: usize,
        /// What was run, in order.
        tried: String,
    },
    #[error("modal basis: the dense eigensolver ({dofs} dofs) failed: {reason}")]
    DenseFallback { dofs: usize, reason: String },
    #[error("modal basis: no shift between {below:e} and {above:e} gives a Sturm count (each LDLᵀ of K - s M there is singular or inaccurate)")]
    SturmShift { below: f64, above: f64 },
}

/// Eigenpairs in ascending order; vectors M-orthonormal, on the free dofs. The `count`
/// asked for, converged to the solver's tolerance, then (loosely) two more, or as many
/// as reach the Sturm check's shift (a cluster the count cuts) and one above it.
#[derive(Debug, Clone)]
pub struct Eigenpairs {
    /// `w^2` (rad²/s²); may be negative for a prestressed, indefinite `K`.
    pub values: Vec<f64>,
    pub vectors: Vec<Vec<f64>>,
    /// The shift of the operator.
    pub shift: f64,
    /// The Sturm check: (shift, eigenvalues below it).
    pub sturm: (f64, usize),
    /// Restart cycles used (0: solved densely).
    pub cycles: usize,
    /// Largest relative residual of the shift-invert operator, `|Op x - nu x|_M / |nu|`.
    pub max_residual: f64,
}

/// Relative residual of the operator for the asked pairs. The operator is applied
/// through a factorization of a matrix whose condition number reaches 1e11 on a long
/// string: its rounding floors the residual near 1e-8. Ritz values of a symmetric pencil
/// are accurate to the square of the residual (1e-12 here).
const TOLERANCE: f64 = 1e-6;
/// The pairs beyond the `count` asked for only place the Sturm check's shift and tell
/// whether the last asked one has a twin: a loose residual is enough.
const LOOSE_TOLERANCE: f64 = 1e-4;
/// Problems of at most this many dofs (in the complement of the rigid modes) are solved
/// densely when they ask for more than a quarter of their modes, or when the iterative
/// solver stagnates: a few seconds at this size.
const DENSE_LIMIT: usize = 3000;
/// Cycles without the worst unconverged residual halving before escalation.
const PATIENCE: usize = 8;
/// Backward error of a pair on the pencil, `|K x - theta M x| / (||K| x| + |theta| ||M| x|)`,
/// at which it is converged to the rounding of the matrices themselves (a band product
/// of 23 terms a row rounds at about 5e-15 of these sums).
const BACKWARD_ERROR: f64 = 1e-12;

/// Whether `r` is a residual within `tol`: a NaN or infinite residual never is.
fn within(r: f64, tol: f64) -> bool {
    r <= tol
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

/// The subspace: M-orthonormal vectors with their images by M and by the operator,
/// stored as the first `len` columns of dense `n × capacity` matrices so that the
/// Gram–Schmidt and Rayleigh–Ritz products run as matrix products.
struct Subspace {
    v: Mat<f64>,
    mv: Mat<f64>,
    /// `Op v`, computed once when `v` joins the subspace (it is also the next block of
    /// the expansion), carried through the restarts.
    w: Mat<f64>,
    len: usize,
}

impl Subspace {
    fn new(n: usize, capacity: usize) -> Subspace {
        Subspace {
            v: Mat::zeros(n, capacity),
            mv: Mat::zeros(n, capacity),
            w: Mat::zeros(n, capacity),
            len: 0,
        }
    }

    fn capacity(&self) -> usize {
        self.v.ncols()
    }

    /// Widens the storage to `capacity` columns, keeping the subspace.
    fn grow(&mut self, capacity: usize) {
        if capacity <= self.capacity() {
            return;
        }
        let (rows, len) = (self.v.nrows(), self.len);
        for x in [&mut self.v, &mut self.mv, &mut self.w] {
            let mut wider = Mat::<f64>::zeros(rows, capacity);
            wider
                .as_mut()
                .subcols_mut(0, len)
                .copy_from(x.as_ref().subcols(0, len));
            *x = wider;
        }
    }

    /// Appends a block of vectors: first made M-orthogonal to the subspace as a block
    /// (two passes of block Gram–Schmidt, matrix products that read the subspace once per
    /// block instead of once per vector: this stage is bound by memory traffic), then to
    /// each other one by one. Returns the columns added; their operator images are to be
    /// set with [`Subspace::set_images`].
    fn push_block(&mut self, ws: Vec<Vec<f64>>, m: &BandMatrix) -> Vec<usize> {
        let rows = self.v.nrows();
        let p = ws.len().min(self.capacity() - self.len);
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
            let left = dot(&x, &x).sqrt();
            if left.is_nan() || left < 1e-10 * norm0 {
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
        let mut added = Vec::new();
        for (x, mx) in &accepted {
            let q = self.len;
            self.v.col_as_slice_mut(q).copy_from_slice(x);
            self.mv.col_as_slice_mut(q).copy_from_slice(mx);
            self.len += 1;
            added.push(q);
        }
        added
    }

    /// The images `M v` of some columns.
    fn mass_images(&self, columns: &[usize]) -> Vec<Vec<f64>> {
        columns
            .iter()
            .map(|&j| self.mv.col_as_slice(j).to_vec())
            .collect()
    }

    fn set_images(&mut self, columns: &[usize], images: &[Vec<f64>]) {
        for (&j, image) in columns.iter().zip(images) {
            self.w.col_as_slice_mut(j).copy_from_slice(image);
        }
    }

    /// Replaces the subspace by `V Y[:, ..keep]` (Ritz vectors), with their images.
    fn restart(&mut self, y: MatRef<'_, f64>, keep: usize) {
        let len = self.len;
        let ys = y.subrows(0, len).subcols(0, keep);
        let mut new = Mat::<f64>::zeros(self.v.nrows(), keep);
        for x in [&mut self.v, &mut self.mv, &mut self.w] {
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

/// The operator `P (K - shift M)^-1 P^T M` (`P` projects off the deflated rigid modes),
/// on blocks of vectors.
struct Operator<'a> {
    m: &'a BandMatrix,
    deflation: &'a Deflation,
    shift: f64,
    factor: BandLdlt,
}

impl Operator<'_> {
    /// The operator from the images `M x` (the subspace keeps them: no band product).
    fn apply_to_images(&self, mut ys: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
        for y in ys.iter_mut() {
            self.deflation.project_load(y);
        }
        self.factor.solve_many(&mut ys);
        for y in ys.iter_mut() {
            self.deflation.project(y);
        }
        ys
    }

    fn apply(&self, xs: &[&[f64]]) -> Vec<Vec<f64>> {
        self.apply_to_images(self.m.mul_vecs(xs))
    }

    /// The eigenvalue of the pencil from one of the operator (`+inf` for a null one).
    fn value(&self, nu: f64, scale: f64) -> f64 {
        if nu.abs() > 1e-14 * scale {
            self.shift + 1.0 / nu
        } else {
            f64::INFINITY
        }
    }
}

/// Relative residuals `|Op x - nu x|_M / |nu|` of the first `judged` columns of a
/// subspace that holds Ritz vectors with Ritz values `nu`: `Op x` is the carried image.
fn operator_residuals(space: &Subspace, m: &BandMatrix, nu: &[f64], judged: usize) -> Vec<f64> {
    let r: Vec<Vec<f64>> = (0..judged)
        .map(|j| {
            let mut r = space.w.col_as_slice(j).to_vec();
            axpy(&mut r, -nu[j], space.v.col_as_slice(j));
            r
        })
        .collect();
    let mr = m.mul_vecs(&r.iter().map(|v| &v[..]).collect::<Vec<_>>());
    (0..judged)
        .map(|j| dot(&r[j], &mr[j]).max(0.0).sqrt() / nu[j].abs())
        .collect()
}

/// Backward errors `|K x - theta M x| / (||K| |x|| + |theta| ||M| |x||)` of some pairs on
/// the pencil itself: how far from the rounding of the matrices each pair is.
fn backward_errors(k: &BandMatrix, m: &BandMatrix, pairs: &[(f64, &[f64])]) -> Vec<f64> {
    let (k_abs, m_abs) = (k.abs(), m.abs());
    pairs
        .iter()
        .map(|&(theta, x)| {
            let kx = k.mul_vec(x);
            let mx = m.mul_vec(x);
            let x_abs: Vec<f64> = x.iter().map(|v| v.abs()).collect();
            let (kx_abs, mx_abs) = (k_abs.mul_vec(&x_abs), m_abs.mul_vec(&x_abs));
            let mut r = kx;
            axpy(&mut r, -theta, &mx);
            let mut bound = kx_abs;
            axpy(&mut bound, theta.abs(), &mx_abs);
            dot(&r, &r).sqrt() / dot(&bound, &bound).sqrt()
        })
        .collect()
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
/// Asking for more modes than the complement has is an error ([`ModalError::TooFewDofs`]).
pub fn lowest_eigenpairs_deflated(
    k: &BandMatrix,
    m: &BandMatrix,
    count: usize,
    deflation: &Deflation,
) -> Result<Eigenpairs, ModalError> {
    // The dimension of the complement of the deflated modes.
    let n = k.size().saturating_sub(deflation.modes.len());
    if count > n {
        return Err(ModalError::TooFewDofs {
            dofs: n,
            wanted: count,
        });
    }
    let (shift, factor) = choose_shift(k, m, deflation)?;
    let op = Operator {
        m,
        deflation,
        shift,
        factor,
    };
    // Two extra pairs beyond the wanted ones give the Sturm check a gap to sit in.
    let wanted = (count + 2).min(n);
    if n <= DENSE_LIMIT && 4 * wanted > n {
        return dense_pairs(k, m, count, &op, n);
    }
    krylov(k, m, count, &op, n)
}

/// The pairs by the dense solver ([`dense`]): the whole spectrum, so that the
/// Sturm check always has a gap (or a shift above every eigenvalue).
fn dense_pairs(
    k: &BandMatrix,
    m: &BandMatrix,
    count: usize,
    op: &Operator,
    n: usize,
) -> Result<Eigenpairs, ModalError> {
    let wanted = (count + 2).min(n);
    let mut dense = dense::lowest(m, op.deflation, op.shift, &op.factor, wanted)
        .map_err(|reason| ModalError::DenseFallback { dofs: n, reason })?;
    let Some(check) = sturm_check(k, m, &dense.values, count, true)? else {
        unreachable!("the whole spectrum leaves a shift above it")
    };
    // Every pair below the shift (a cluster may reach past the two extra ones), and the
    // next one.
    let keep_out = wanted.max(check.computed_below + 1).min(dense.values.len());
    if keep_out > dense.vectors.len() {
        dense = dense::lowest(m, op.deflation, op.shift, &op.factor, keep_out)
            .map_err(|reason| ModalError::DenseFallback { dofs: n, reason })?;
    }
    let images = op.apply(
        &dense.vectors[..count]
            .iter()
            .map(|x| &x[..])
            .collect::<Vec<_>>(),
    );
    let mut max_residual = 0.0f64;
    for (j, mut r) in images.into_iter().enumerate() {
        let nu = 1.0 / (dense.values[j] - op.shift);
        axpy(&mut r, -nu, &dense.vectors[j]);
        let res = m.bilinear(&r, &r).max(0.0).sqrt() / nu.abs();
        if !within(res, max_residual) {
            max_residual = res;
        }
    }
    let sturm = (check.shift, check.below);
    let rigid = if sturm.0 > 0.0 {
        op.deflation.modes.len()
    } else {
        0
    };
    let found = rigid + dense.values.iter().filter(|&&t| t < sturm.0).count();
    if found != sturm.1 {
        return Err(ModalError::SturmMismatch {
            shift: sturm.0,
            expected: sturm.1,
            found,
        });
    }
    dense.vectors.truncate(keep_out);
    Ok(Eigenpairs {
        values: dense.values[..keep_out].to_vec(),
        vectors: dense.vectors,
        shift: op.shift,
        sturm,
        cycles: 0,
        max_residual,
    })
}

/// The block shift-invert Krylov solver, with its escalation on stagnation: expand the
/// subspace, Rayleigh–Ritz, judge the residuals, escalate a stagnation, check a
/// converged set against the Sturm count, restart.
fn krylov(
    k: &BandMatrix,
    m: &BandMatrix,
    count: usize,
    op: &Operator,
    n: usize,
) -> Result<Eigenpairs, ModalError> {
    let mut run = Krylov::new(k, m, count, op, n);
    loop {
        run.cycle += 1;
        run.expand();
        let ritz = run.rayleigh_ritz()?;
        let keep = (run.wanted + run.block).min(ritz.theta.len());
        // The Ritz vectors replace the subspace (a thick restart keeps them all), their
        // operator images with them: the residuals need no operator application.
        run.space.restart(ritz.y.as_ref(), keep);
        let judged = run.wanted.min(keep);
        let residuals = operator_residuals(&run.space, m, &ritz.nu, judged);
        let mut unconverged = run.unconverged(&residuals, judged);
        if !unconverged.is_empty() {
            if let Some(done) = run.on_stagnation(&mut unconverged, &residuals, &ritz.theta, judged)
            {
                return done;
            }
        }
        if unconverged.is_empty() {
            match run.on_converged(&ritz.theta, &residuals)? {
                Some(pairs) => return Ok(pairs),
                None => continue,
            }
        }
        run.restart_from(&unconverged);
    }
}

/// The state of a [`krylov`] run.
struct Krylov<'a> {
    k: &'a BandMatrix,
    m: &'a BandMatrix,
    op: &'a Operator<'a>,
    /// The pairs asked for, the pairs computed (two more, or more to close a cluster),
    /// the dofs.
    count: usize,
    wanted: usize,
    n: usize,
    block: usize,
    max_dim: usize,
    max_cycles: usize,
    /// What was tried, for the error message.
    tried: Vec<String>,
    rng: Lcg,
    space: Subspace,
    next_block: Vec<Vec<f64>>,
    extra_random: usize,
    /// The smallest worst residual so far and the cycles since it last halved.
    best: f64,
    stalled: usize,
    cycle: usize,
}

/// The Rayleigh–Ritz pairs of a cycle, in ascending order of the pencil's eigenvalue:
/// `theta` (the pencil's), `nu` (the operator's) and the coordinates `y` of the Ritz
/// vectors on the subspace.
struct Ritz {
    theta: Vec<f64>,
    nu: Vec<f64>,
    y: Mat<f64>,
}

impl<'a> Krylov<'a> {
    fn new(
        k: &'a BandMatrix,
        m: &'a BandMatrix,
        count: usize,
        op: &'a Operator<'a>,
        n: usize,
    ) -> Krylov<'a> {
        let size = k.size();
        let wanted = (count + 2).min(n);
        let block = 4.min(n);
        let max_dim = Krylov::dims(wanted, block, n, size);
        // Each cycle converges about a block of pairs on a well-separated spectrum; the
        // stagnation test stops a hopeless run long before this limit.
        let max_cycles = 100 + 20 * wanted.div_ceil(block);
        let tried = vec![format!(
            "block shift-invert Krylov (block {block}, subspace {max_dim}, shift {:e}, {n} dofs)",
            op.shift
        )];
        let mut run = Krylov {
            k,
            m,
            op,
            count,
            wanted,
            n,
            block,
            max_dim,
            max_cycles,
            tried,
            rng: Lcg(0x5eed_1234_abcd_0001),
            space: Subspace::new(size, max_dim),
            next_block: Vec::new(),
            extra_random: 0,
            best: f64::INFINITY,
            stalled: 0,
            cycle: 0,
        };
        run.next_block = run.random_block();
        run
    }

    /// The subspace dimension for `wanted` pairs and blocks of `block`.
    fn dims(wanted: usize, block: usize, n: usize, size: usize) -> usize {
        (2 * wanted + 2 * block)
            .max(wanted + 6 * block)
            .min(n)
            .min(size)
    }

    /// Widens the subspace for the current `wanted` and `block`.
    fn widen(&mut self) {
        self.max_dim = Krylov::dims(self.wanted, self.block, self.n, self.k.size());
        self.space.grow(self.max_dim);
    }

    /// A block of the operator applied to pseudo-random vectors (start and restarts).
    fn random_block(&mut self) -> Vec<Vec<f64>> {
        let size = self.k.size();
        let xs: Vec<Vec<f64>> = (0..self.block)
            .map(|_| (0..size).map(|_| self.rng.next()).collect())
            .collect();
        self.op
            .apply(&xs.iter().map(|x| &x[..]).collect::<Vec<_>>())
    }

    /// Expands the subspace block by block; each new vector's operator image is the
    /// next block (and is kept for the Rayleigh–Ritz step).
    fn expand(&mut self) {
        let mut empty_blocks = 0;
        while self.space.len < self.max_dim {
            let added = self
                .space
                .push_block(std::mem::take(&mut self.next_block), self.m);
            if added.is_empty() {
                // Invariant subspace reached: continue from fresh random vectors, unless
                // they are rejected too (the numerical rank of M is exhausted).
                empty_blocks += 1;
                if self.space.len >= self.n || empty_blocks > 4 {
                    break;
                }
                self.next_block = self.random_block();
                continue;
            }
            let images = self.op.apply_to_images(self.space.mass_images(&added));
            self.space.set_images(&added, &images);
            self.next_block = images;
        }
    }

    /// Rayleigh–Ritz on the operator (the basis is M-orthonormal, the operator
    /// M-symmetric): V^T M Op V.
    fn rayleigh_ritz(&self) -> Result<Ritz, ModalError> {
        let space = &self.space;
        let dim = space.len;
        let t = tall_transpose_product(
            space.mv.as_ref().subcols(0, dim),
            space.w.as_ref().subcols(0, dim),
        );
        let h = Mat::<f64>::from_fn(dim, dim, |i, j| 0.5 * (t[(i, j)] + t[(j, i)]));
        let eig = h
            .self_adjoint_eigen(Side::Lower)
            .map_err(|_| ModalError::Dense)?;
        let scale = (0..dim).map(|i| eig.S()[i].abs()).fold(0.0, f64::max);
        let mut order: Vec<usize> = (0..dim).collect();
        let theta_all: Vec<f64> = (0..dim).map(|i| self.op.value(eig.S()[i], scale)).collect();
        order.sort_by(|&a, &b| theta_all[a].total_cmp(&theta_all[b]));
        let u = eig.U();
        Ok(Ritz {
            y: Mat::<f64>::from_fn(dim, dim, |i, j| u[(i, order[j])]),
            theta: order.iter().map(|&i| theta_all[i]).collect(),
            nu: order.iter().map(|&i| eig.S()[i]).collect(),
        })
    }

    /// The wanted pairs not yet converged: the asked ones to [`TOLERANCE`], the extra
    /// ones to [`LOOSE_TOLERANCE`], and those the subspace is too small to hold.
    fn unconverged(&self, residuals: &[f64], judged: usize) -> Vec<usize> {
        let tolerance = |j: usize| {
            if j < self.count {
                TOLERANCE
            } else {
                LOOSE_TOLERANCE
            }
        };
        let mut unconverged: Vec<usize> = (0..judged)
            .filter(|&j| !within(residuals[j], tolerance(j)))
            .collect();
        // The subspace is smaller than the pairs wanted: not converged.
        unconverged.extend(judged..self.wanted);
        unconverged
    }

    /// Counts a cycle that did not halve the worst residual; after [`PATIENCE`] such
    /// cycles (or the last one) escalates: pairs at the rounding of the matrices are
    /// converged (`unconverged` cleared), a small problem is solved densely (returned), a
    /// larger block and subspace are tried, or the run fails (returned).
    fn on_stagnation(
        &mut self,
        unconverged: &mut Vec<usize>,
        residuals: &[f64],
        theta: &[f64],
        judged: usize,
    ) -> Option<Result<Eigenpairs, ModalError>> {
        let (mode, residual) = unconverged
            .iter()
            .map(|&j| {
                let r = residuals.get(j).copied().unwrap_or(f64::INFINITY);
                (j, if r.is_nan() { f64::INFINITY } else { r })
            })
            .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
        if residual < 0.5 * self.best {
            (self.best, self.stalled) = (residual, 0);
        } else {
            self.stalled += 1;
        }
        if self.stalled < PATIENCE && self.cycle < self.max_cycles {
            return None;
        }
        // Escalation 1: pairs at the rounding of the matrices are converged.
        let pairs: Vec<(f64, &[f64])> = unconverged
            .iter()
            .filter(|&&j| j < judged)
            .map(|&j| (theta[j], self.space.v.col_as_slice(j)))
            .collect();
        let errors = backward_errors(self.k, self.m, &pairs);
        if pairs.len() == unconverged.len() && errors.iter().all(|&e| within(e, BACKWARD_ERROR)) {
            unconverged.clear();
        } else if self.n <= DENSE_LIMIT {
            // Escalation 2: a small problem is solved densely.
            return Some(dense_pairs(self.k, self.m, self.count, self.op, self.n));
        } else if self.block < 16 && self.cycle < self.max_cycles {
            // Escalation 3: a larger block and subspace (a cluster wider than the block
            // converges slowly).
            self.block = (2 * self.block).min(self.n);
            self.widen();
            self.tried.push(format!(
                "stagnated at {residual:.1e} (mode {}) after cycle {}: block {}, subspace {}",
                mode + 1,
                self.cycle,
                self.block,
                self.max_dim
            ));
            (self.best, self.stalled) = (residual, 0);
        } else {
            self.tried
                .push(format!("stagnated after cycle {}", self.cycle));
            return Some(Err(ModalError::Stalled {
                cycles: self.cycle,
                residual,
                mode: mode + 1,
                tried: self.tried.join(", then "),
            }));
        }
        None
    }

    /// Every wanted pair converged: the Sturm check between the wanted eigenvalues and
    /// the next distinct one. The pairs when it agrees; `None` to run more cycles (the
    /// count widened where no gap follows the last asked pair, or new random directions
    /// where a copy was missed).
    fn on_converged(
        &mut self,
        theta: &[f64],
        residuals: &[f64],
    ) -> Result<Option<Eigenpairs>, ModalError> {
        let (k, m, count, wanted, n) = (self.k, self.m, self.count, self.wanted, self.n);
        let Some(check) = sturm_check(k, m, &theta[..wanted], count, wanted == n)? else {
            // No gap after the last asked pair: widen the count.
            self.wanted = (wanted + self.block).min(n);
            self.widen();
            self.next_block = self.random_block();
            return Ok(None);
        };
        let (s, below) = (check.shift, check.below);
        let rigid = if s > 0.0 {
            self.op.deflation.modes.len()
        } else {
            0
        };
        let found = rigid + theta[..wanted].iter().filter(|&&t| t < s).count();
        if below != found {
            if self.extra_random < 3 {
                // A copy was missed: widen the space with new random directions.
                self.extra_random += 1;
                self.next_block = self.random_block();
                return Ok(None);
            }
            if n <= DENSE_LIMIT {
                return dense_pairs(k, m, count, self.op, n).map(Some);
            }
            return Err(ModalError::SturmMismatch {
                shift: s,
                expected: below,
                found,
            });
        }
        let max_residual = residuals[..count].iter().cloned().fold(0.0, f64::max);
        // Every pair below the shift (a cluster may reach past the two extra ones), and
        // the next one.
        let keep_out = (count + 2).max(check.computed_below + 1).min(wanted);
        Ok(Some(Eigenpairs {
            values: theta[..keep_out].to_vec(),
            vectors: (0..keep_out)
                .map(|j| self.space.v.col_as_slice(j).to_vec())
                .collect(),
            shift: self.op.shift,
            sturm: (s, below),
            cycles: self.cycle,
            max_residual,
        }))
    }

    /// Thick restart: keep the Ritz vectors, continue from the operator images of the
    /// unconverged ones (carried by the restart: no operator application).
    fn restart_from(&mut self, unconverged: &[usize]) {
        self.next_block = unconverged
            .iter()
            .filter(|&&j| j < self.space.len)
            .take(self.block)
            .map(|&j| self.space.w.col_as_slice(j).to_vec())
            .collect();
        if self.next_block.is_empty() {
            self.next_block = self.random_block();
        }
    }
}

/// Relative gap below which two eigenvalues are one (near-)double eigenvalue, such as
/// the two copies of a whirling pair: a cluster the basis keeps whole
/// ([`crate::modal::basis`]) and the Sturm check never splits.
pub const PAIR_TOLERANCE: f64 = 1e-4;

/// Whether `a <= b` (ascending neighbours) are one eigenvalue up to [`PAIR_TOLERANCE`].
pub fn same_eigenvalue(a: f64, b: f64) -> bool {
    (b - a).abs() <= PAIR_TOLERANCE * a.abs().max(b.abs())
}

/// The Sturm check: a shift `s` in the first gap after the `count`-th of the computed
/// eigenvalues `theta` that is not inside a cluster ([`same_eigenvalue`]), with the
/// number of eigenvalues of the pencil below it (from [`sturm_count`]) and how many of
/// `theta` lie below the gap. When `theta` is the whole spectrum and has no gap there,
/// the shift is placed above it. `None`: no gap among the computed values (the caller
/// computes more).
fn sturm_check(
    k: &BandMatrix,
    m: &BandMatrix,
    theta: &[f64],
    count: usize,
    whole_spectrum: bool,
) -> Result<Option<SturmCheck>, ModalError> {
    for j in count.saturating_sub(1)..theta.len().saturating_sub(1) {
        let (a, b) = (theta[j], theta[j + 1]);
        if !same_eigenvalue(a, b) {
            let (shift, below) = sturm_shift(k, m, a, b)?;
            return Ok(Some(SturmCheck {
                shift,
                below,
                computed_below: j + 1,
            }));
        }
    }
    if whole_spectrum {
        let last = theta.last().copied().unwrap_or(0.0);
        let (shift, below) = sturm_shift(k, m, last, last + last.abs().max(1.0))?;
        return Ok(Some(SturmCheck {
            shift,
            below,
            computed_below: theta.len(),
        }));
    }
    Ok(None)
}

/// [`sturm_count`] in the gap `(below, above)`, or the error that no shift there gives one.
fn sturm_shift(
    k: &BandMatrix,
    m: &BandMatrix,
    below: f64,
    above: f64,
) -> Result<(f64, usize), ModalError> {
    sturm_count(k, m, below, above).ok_or(ModalError::SturmShift { below, above })
}

/// A Sturm check's shift, the pencil's eigenvalues below it (inertia), and the computed
/// eigenvalues below it (those the caller returns, with one more above the gap).
struct SturmCheck {
    shift: f64,
    below: usize,
    computed_below: usize,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::eigen::PIVOT_GROWTH;

    /// A fixed–free chain of springs and masses with a doubled copy (two uncoupled
    /// identical chains interleaved), so that every eigenvalue is double.
    fn doubled_chain(n: usize) -> (BandMatrix, BandMatrix) {
        spring_chain(n, 2, 0.0)
    }

    /// `copies` interleaved fixed–free chains of `n` unit springs and masses (dof
    /// `copies i + c` is mass `i` of chain `c`), with `shift` taken off K's diagonal.
    fn spring_chain(n: usize, copies: usize, shift: f64) -> (BandMatrix, BandMatrix) {
        let mut k = BandMatrix::zeros(copies * n, copies);
        let mut m = BandMatrix::zeros(copies * n, copies);
        for c in 0..copies {
            for i in 0..n {
                let d = copies * i + c;
                k.add(d, d, if i + 1 < n { 2.0 } else { 1.0 } - shift);
                if i + 1 < n {
                    k.add(d, d + copies, -1.0);
                    k.add(d + copies, d, -1.0);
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

    #[test]
    fn a_nan_or_infinite_residual_is_never_converged() {
        assert!(within(1e-7, TOLERANCE));
        assert!(!within(f64::NAN, TOLERANCE));
        assert!(!within(f64::INFINITY, TOLERANCE));
        assert!(!within(f64::NAN, f64::INFINITY));
    }

    /// The spring chain of `doubled_chain` (one copy) with `M = I`, minus `c I`: an
    /// indefinite `K` whose leading entry `K_00 - s` vanishes at `s = 2 - c`.
    fn shifted_chain(n: usize, c: f64) -> (BandMatrix, BandMatrix) {
        spring_chain(n, 1, c)
    }

    #[test]
    fn sturm_count_of_an_indefinite_matrix_moves_off_a_zero_or_tiny_pivot() {
        let (n, c) = (60, 1.5);
        let (k, m) = shifted_chain(n, c);
        let dense = faer::Mat::<f64>::from_fn(n, n, |i, j| k.get(i, j));
        let eig = dense
            .self_adjoint_eigenvalues(faer::Side::Lower)
            .expect("eigen");
        let below = |s: f64| eig.iter().filter(|&&v| v < s).count();
        // A gap whose midpoint zeroes the first pivot (K_00 - s = 0 at s = 0.5), then one
        // whose midpoint leaves it at 1e-13 (an element growth of 1e13).
        for (a, b) in [(0.4, 0.6), (0.5 - 1e-13 - 0.1, 0.5 - 1e-13 + 0.1)] {
            let s_mid = 0.5 * (a + b);
            let plain = k.plus_scaled(&m, -s_mid).ldlt();
            if let Ok(f) = &plain {
                assert!(f.pivot_growth() > PIVOT_GROWTH * k.max_abs());
            }
            let (s, count) = sturm_count(&k, &m, a, b).expect("a usable shift");
            assert!(s > a && s < b && s != s_mid, "{s}");
            assert_eq!(count, below(s), "at {s}");
        }
        // Eigenvalues on both sides of the shifts: the matrix is indefinite there.
        assert!(below(0.5) > 0 && below(0.5) < n);
    }

    /// `copies` uncoupled identical chains interleaved: every eigenvalue `copies`-fold.
    fn copied_chain(n: usize, copies: usize) -> (BandMatrix, BandMatrix) {
        spring_chain(n, copies, 0.0)
    }

    #[test]
    fn no_gap_widens_the_count_instead_of_skipping_the_check() {
        // Every eigenvalue fourfold: one mode asked, three computed, all equal, no gap.
        let (k, m) = copied_chain(300, 4);
        let pairs = lowest_eigenpairs(&k, &m, 1).expect("converges");
        assert!(pairs.sturm.0.is_finite(), "{:?}", pairs.sturm);
        assert_eq!(pairs.sturm.1, 4, "{:?}", pairs.sturm);
        // Every pair below the shift is returned, and one above it.
        assert_eq!(pairs.values.len(), 5);
        assert!(pairs.values[3] < pairs.sturm.0 && pairs.values[4] > pairs.sturm.0);
    }

    /// Robustness seeds 5 and 40: the `count`-th eigenvalue is one of a near-double pair
    /// (relative gap 2e-6, inside [`PAIR_TOLERANCE`]) whose twin the basis keeps; the
    /// Sturm shift fell between the two, one below the basis size. It must lie after the
    /// pair, with the twin among the pairs returned, on the Krylov and the dense path.
    #[test]
    fn the_sturm_shift_never_splits_a_near_double_pair() {
        for (chain, path_cycles) in [(400, true), (8, false)] {
            let (k, mut m) = doubled_chain(chain);
            // The second chain's masses 1 / (1 + 2e-6): its eigenvalues 2e-6 higher.
            for i in 0..chain {
                m.add(2 * i + 1, 2 * i + 1, 1.0 / (1.0 + 2e-6) - 1.0);
            }
            let pairs = lowest_eigenpairs(&k, &m, 3).expect("converges");
            assert_eq!(pairs.cycles > 0, path_cycles, "{chain}");
            let (shift, below) = pairs.sturm;
            assert_eq!(
                below, 4,
                "{chain}: shift {shift:e}, values {:?}",
                pairs.values
            );
            assert!(
                pairs.values[3] < shift && pairs.values[4] > shift,
                "{chain}"
            );
            assert!(same_eigenvalue(pairs.values[2], pairs.values[3]));
            assert_eq!(pairs.vectors.len(), pairs.values.len());
        }
    }

    #[test]
    fn dense_path_agrees_with_the_krylov_path() {
        let (k, m) = doubled_chain(60);
        // 40 of 120 modes: dense at once; 8: Krylov.
        let dense = lowest_eigenpairs(&k, &m, 40).expect("dense");
        let krylov = lowest_eigenpairs(&k, &m, 8).expect("krylov");
        assert_eq!(dense.cycles, 0);
        assert!(krylov.cycles > 0);
        for j in 0..8 {
            let (a, b) = (dense.values[j], krylov.values[j]);
            assert!((a - b).abs() < 1e-10 * b, "{j}: {a} vs {b}");
        }
        let below = dense.values.iter().filter(|&&t| t < dense.sturm.0).count();
        assert!(below >= 40 && below <= dense.values.len());
    }

    #[test]
    fn more_modes_than_dofs_is_an_error_not_a_cut() {
        let (k, m) = doubled_chain(5);
        assert!(lowest_eigenpairs(&k, &m, 10).is_ok());
        match lowest_eigenpairs(&k, &m, 11) {
            Err(ModalError::TooFewDofs {
                dofs: 10,
                wanted: 11,
            }) => {}
            other => panic!("{other:?}"),
        }
    }
}

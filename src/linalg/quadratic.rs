//! The small dense quadratic eigenproblem of the reduced system (Eq. 19).

use faer::Mat;

/// A quadratic eigenproblem that could not be solved.
#[derive(Debug, thiserror::Error)]
pub enum QuadraticError {
    #[error("the real Schur form of the companion matrix did not converge")]
    Schur,
    #[error("a left eigenvector is not finite (a defective or ill-balanced companion matrix)")]
    LeftVector,
}

/// Roots of the small dense quadratic eigenproblem `(r² m + r c + k) q = 0` of Eq. 19,
/// through the companion form `A z = r z`, `z = [q; r q]`,
/// `A = [[0, I], [-m⁻¹ k, -m⁻¹ c]]`.
#[derive(Debug, Clone)]
pub struct QuadraticEigen {
    pub roots: Vec<faer::c64>,
    /// Right eigenvectors `z` of `A` (columns).
    pub right: Mat<faer::c64>,
    /// Left eigenvectors `w` of `A` (`w^H A = r w^H`, columns).
    pub left: Mat<faer::c64>,
}

/// The companion matrix `[[0, I], [-m⁻¹ k, -m⁻¹ c]]` of Eq. 19 (`z = [q; r q]`).
pub fn companion(m: &Mat<f64>, c: &Mat<f64>, k: &Mat<f64>) -> Mat<f64> {
    use faer::linalg::solvers::Solve;
    let n = m.nrows();
    let lu = m.partial_piv_lu();
    let minv_k = lu.solve(k);
    let minv_c = lu.solve(c);
    Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| {
        if i < n {
            if j == i + n {
                1.0
            } else {
                0.0
            }
        } else if j < n {
            -minv_k[(i - n, j)]
        } else {
            -minv_c[(i - n, j - n)]
        }
    })
}

/// Solves Eq. 19 for all `2n` roots with their left and right eigenvectors.
///
/// The real companion matrix is reduced in real arithmetic (faer's real Hessenberg–QR,
/// several times faster than a complex one), which gives the left eigenvectors from the
/// same Schur form as the right ones (their back-substitution costs a tenth of the
/// inverse of the right eigenvector matrix). Each left vector is scaled so that
/// `w_i^H z_i = 1` (`w^H A = r w^H`).
pub fn quadratic_eigen(
    m: &Mat<f64>,
    c: &Mat<f64>,
    k: &Mat<f64>,
) -> Result<QuadraticEigen, QuadraticError> {
    use faer::c64;
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::linalg::evd::{self, ComputeEigenvectors, EvdParams};
    let n = m.nrows();
    // Balance the companion matrix by the similarity `S = diag(W, I)`, `W = diag(w_i)`,
    // `w_i = sqrt(|k_ii / m_ii|)` (each coordinate's own frequency): the displacement part
    // of the state is measured in velocity units, so that a basis spanning many decades of
    // frequency does not leave the eigensolver's rounding at the level of the largest
    // `k_ii` (unbalanced, that rounding makes conservative systems look unstable by a damping
    // ratio of 1e-8).
    let scale: Vec<f64> = (0..n)
        .map(|i| {
            let w = (k[(i, i)] / m[(i, i)]).abs().sqrt();
            if w.is_finite() && w > 0.0 {
                w
            } else {
                1.0
            }
        })
        .collect();
    let a = companion(m, c, k);
    let dim = 2 * n;
    let s = |p: usize| if p < n { scale[p] } else { 1.0 };
    let balanced = Mat::<f64>::from_fn(dim, dim, |i, j| a[(i, j)] * s(i) / s(j));
    let mut u_right = Mat::<f64>::zeros(dim, dim);
    let mut u_left = Mat::<f64>::zeros(dim, dim);
    let mut s_re = faer::diag::Diag::<f64>::zeros(dim);
    let mut s_im = faer::diag::Diag::<f64>::zeros(dim);
    let params = <EvdParams as faer::Auto<f64>>::auto();
    let mut buffer = MemBuffer::new(evd::evd_scratch::<f64>(
        dim,
        ComputeEigenvectors::Yes,
        ComputeEigenvectors::Yes,
        faer::Par::Seq,
        params.into(),
    ));
    evd::evd_real(
        balanced.as_ref(),
        s_re.as_mut(),
        s_im.as_mut(),
        Some(u_left.as_mut()),
        Some(u_right.as_mut()),
        faer::Par::Seq,
        MemStack::new(&mut buffer),
        params.into(),
    )
    .map_err(|_| QuadraticError::Schur)?;
    // Real Schur form to complex pairs: a complex pair `j, j + 1` (positive imaginary part
    // first) has the vectors `u_j ± i u_{j+1}`, for the left vectors as for the right
    // ones. Back to `z = [q; r q]`: right vectors `S^-1 z'`, left vectors `S w'`.
    let roots: Vec<c64> = (0..dim).map(|i| c64::new(s_re[i], s_im[i])).collect();
    let mut right = Mat::<c64>::zeros(dim, dim);
    let mut left = Mat::<c64>::zeros(dim, dim);
    let mut j = 0;
    while j < dim {
        if s_im[j] == 0.0 || j + 1 == dim {
            for p in 0..dim {
                right[(p, j)] = c64::new(u_right[(p, j)] / s(p), 0.0);
                left[(p, j)] = c64::new(u_left[(p, j)] * s(p), 0.0);
            }
            j += 1;
        } else {
            for p in 0..dim {
                let (zr, zi) = (u_right[(p, j)] / s(p), u_right[(p, j + 1)] / s(p));
                let (wr, wi) = (u_left[(p, j)] * s(p), u_left[(p, j + 1)] * s(p));
                right[(p, j)] = c64::new(zr, zi);
                right[(p, j + 1)] = c64::new(zr, -zi);
                left[(p, j)] = c64::new(wr, wi);
                left[(p, j + 1)] = c64::new(wr, -wi);
            }
            j += 2;
        }
    }
    // Scale each left vector so that w_i^H z_i = 1.
    for i in 0..dim {
        let mut wz = c64::new(0.0, 0.0);
        for p in 0..dim {
            wz += left[(p, i)].conj() * right[(p, i)];
        }
        // (f w)^H z = conj(f) w^H z = 1.
        let factor = wz.conj().inv();
        for p in 0..dim {
            left[(p, i)] *= factor;
        }
    }
    if left
        .as_ref()
        .col_iter()
        .flat_map(|col| col.iter().copied().collect::<Vec<_>>())
        .any(|z: c64| !z.re.is_finite() || !z.im.is_finite())
    {
        return Err(QuadraticError::LeftVector);
    }
    Ok(QuadraticEigen { roots, right, left })
}

#[cfg(test)]
mod quadratic_tests {
    use super::*;

    #[test]
    fn left_and_right_vectors_of_a_coupled_gyroscopic_system() {
        // Three coordinates with damping, gyroscopic and circulatory (non-symmetric)
        // coupling: complex pairs and, overdamped, real roots.
        for damping in [0.05, 10.0] {
            let n = 3;
            let m =
                Mat::<f64>::from_fn(n, n, |i, j| if i == j { 1.0 + 0.5 * i as f64 } else { 0.1 });
            let g = [[0.0, 0.7, -0.2], [-0.7, 0.0, 0.4], [0.2, -0.4, 0.0]];
            let c = Mat::<f64>::from_fn(n, n, |i, j| g[i][j] + if i == j { damping } else { 0.0 });
            let k = Mat::<f64>::from_fn(n, n, |i, j| {
                [[4.0, -1.0, 0.3], [-1.0, 9.0, 0.5], [0.1, 0.5, 25.0]][i][j]
            });
            let q = quadratic_eigen(&m, &c, &k).expect("eigen");
            let a = companion(&m, &c, &k);
            let dim = 2 * n;
            for i in 0..dim {
                let r = q.roots[i];
                let mut right_residual = 0.0;
                let mut left_residual = 0.0;
                for p in 0..dim {
                    let mut az = faer::c64::new(0.0, 0.0);
                    let mut wa = faer::c64::new(0.0, 0.0);
                    for j in 0..dim {
                        az += q.right[(j, i)] * a[(p, j)];
                        wa += q.left[(j, i)].conj() * a[(j, p)];
                    }
                    right_residual += (az - r * q.right[(p, i)]).norm_sqr();
                    left_residual += (wa - r * q.left[(p, i)].conj()).norm_sqr();
                }
                assert!(
                    right_residual.sqrt() < 1e-12 * r.norm().max(1.0),
                    "right {i}"
                );
                assert!(left_residual.sqrt() < 1e-10 * r.norm().max(1.0), "left {i}");
                for j in 0..dim {
                    let mut wz = faer::c64::new(0.0, 0.0);
                    for p in 0..dim {
                        wz += q.left[(p, i)].conj() * q.right[(p, j)];
                    }
                    let expected = if i == j { 1.0 } else { 0.0 };
                    assert!((wz - expected).norm() < 1e-10, "w_{i}^H z_{j} = {wz}");
                }
            }
        }
    }

    #[test]
    fn quadratic_roots_of_a_damped_oscillator_and_left_vectors() {
        // Two uncoupled oscillators: r² + 2 zeta w r + w² = 0.
        let m = Mat::<f64>::from_fn(2, 2, |i, j| if i == j { 1.0 } else { 0.0 });
        let c = Mat::<f64>::from_fn(2, 2, |i, j| if i == j { 0.2 } else { 0.0 });
        let k = Mat::<f64>::from_fn(2, 2, |i, j| if i == j { [4.0, 9.0][i] } else { 0.0 });
        let q = quadratic_eigen(&m, &c, &k).expect("eigen");
        for w in [2.0f64, 3.0] {
            let zeta = 0.1 / w;
            let expected = faer::c64::new(-zeta * w, w * (1.0 - zeta * zeta).sqrt());
            assert!(q.roots.iter().any(|r| (r - expected).norm() < 1e-12), "{w}");
        }
        // w_i^H z_j = 0 for i != j.
        for i in 0..4 {
            for j in 0..4 {
                if i == j {
                    continue;
                }
                let mut s = faer::c64::new(0.0, 0.0);
                for p in 0..4 {
                    s += q.left[(p, i)].conj() * q.right[(p, j)];
                }
                assert!(s.norm() < 1e-10, "{i} {j}: {s}");
            }
        }
    }
}

//! Rigid-body motions of a string or rotor that nothing holds (docs/model-notes.md,
//! "Free rotors").
//!
//! The beam elements resist no rigid motion, so the elastic stiffness `K_a` of a string
//! with too few constraints is singular. Its null space is made of rigid motions of the
//! whole string (it is one chain of elements): the six motions `d(x) = t + theta × (x -
//! x_top)`, combined so that they vanish at every constrained dof, and only those on
//! which no support, contact or prestress does work. They are found here exactly, from
//! the geometry, not from a threshold on small eigenvalues: a 2000 m string has real
//! modes well below 0.01 Hz, and those must never be mistaken for rigid-body modes.

use crate::linalg::band::{dot, BandMatrix};
use crate::linalg::vec3;
use crate::model::dofs::DofMap;
use crate::model::mesh::Mesh;
use faer::{Mat, Side};

/// Relative energy under which a rigid motion counts as unheld: the energy of the
/// holding terms (supports, contacts, prestress; never `K_a`, which is zero on rigid
/// motions analytically) against the same form with absolute values (its rounding
/// scale).
const UNHELD: f64 = 1e-10;

/// The six rigid motions of the mesh (translations along X, Y, Z, rotations about X, Y,
/// Z through the top node), on the free dofs, and for each its values on the
/// constrained dofs.
fn six_motions(mesh: &Mesh, dofs: &DofMap) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let origin = mesh.nodes[0].position;
    let mut free = vec![vec![0.0; dofs.free_count()]; 6];
    let mut constrained = vec![Vec::new(); 6];
    for (k, node) in mesh.nodes.iter().enumerate() {
        let frame = &mesh.node_frames[k];
        let arm = vec3::sub(node.position, origin);
        for (m, (f, c)) in free.iter_mut().zip(constrained.iter_mut()).enumerate() {
            let mut axis = [0.0; 3];
            axis[m % 3] = 1.0;
            let (translation, rotation) = if m < 3 {
                (axis, [0.0; 3])
            } else {
                (vec3::cross(axis, arm), axis)
            };
            // Nodal components: the frame's rows are its axes in global coordinates.
            let t = vec3::mul_vec(frame, translation);
            let r = vec3::mul_vec(frame, rotation);
            for d in 0..6 {
                let value = if d < 3 { t[d] } else { r[d - 3] };
                match dofs.free_index[6 * k + d] {
                    Some(i) => f[i] = value,
                    None => c.push(value),
                }
            }
        }
    }
    (free, constrained)
}

/// Orthonormal basis (columns) of the null space of the small matrix `a` (rows × 6).
fn null_space(rows: &[Vec<f64>], width: usize) -> Vec<Vec<f64>> {
    // Null space of A = eigenvectors of A^T A with a zero eigenvalue.
    let ata = Mat::<f64>::from_fn(width, width, |i, j| {
        rows.iter().map(|r| r[i] * r[j]).sum::<f64>()
    });
    let scale = (0..width).map(|i| ata[(i, i)]).fold(0.0, f64::max);
    if scale == 0.0 {
        return (0..width)
            .map(|i| (0..width).map(|j| if i == j { 1.0 } else { 0.0 }).collect())
            .collect();
    }
    let Ok(eig) = ata.self_adjoint_eigen(Side::Lower) else {
        return Vec::new();
    };
    (0..width)
        .filter(|&i| eig.S()[i] <= 1e-12 * scale)
        .map(|i| (0..width).map(|j| eig.U()[(j, i)]).collect())
        .collect()
}

/// The rigid motions the constraints allow, on the free dofs (linearly independent).
pub fn admissible_motions(mesh: &Mesh, dofs: &DofMap) -> Vec<Vec<f64>> {
    let (free, constrained) = six_motions(mesh, dofs);
    let n_constrained = constrained[0].len();
    // Rows: one per constrained dof, the six motions' values there.
    let rows: Vec<Vec<f64>> = (0..n_constrained)
        .map(|r| (0..6).map(|m| constrained[m][r]).collect())
        .collect();
    null_space(&rows, 6)
        .iter()
        .map(|c| {
            let mut v = vec![0.0; dofs.free_count()];
            for (m, &cm) in c.iter().enumerate() {
                for (x, f) in v.iter_mut().zip(&free[m]) {
                    *x += cm * f;
                }
            }
            v
        })
        .filter(|v| dot(v, v) > 0.0)
        .collect()
}

/// The rigid motions that are free: admissible, and without energy in `holding` (the
/// supports, contacts and prestress). M-orthonormal, sorted so that each is as nearly as
/// possible pure axial, pure torsional or lateral.
pub fn free_motions(
    mesh: &Mesh,
    dofs: &DofMap,
    holding: &BandMatrix,
    mass: &BandMatrix,
) -> Vec<Vec<f64>> {
    let motions = admissible_motions(mesh, dofs);
    if motions.is_empty() {
        return Vec::new();
    }
    let p = motions.len();
    let holding_abs = holding.abs();
    let hv: Vec<Vec<f64>> = motions.iter().map(|x| holding.mul_vec(x)).collect();
    let mv: Vec<Vec<f64>> = motions.iter().map(|x| mass.mul_vec(x)).collect();
    let e = Mat::<f64>::from_fn(p, p, |i, j| {
        0.5 * (dot(&motions[i], &hv[j]) + dot(&motions[j], &hv[i]))
    });
    let s = Mat::<f64>::from_fn(p, p, |i, j| dot(&motions[i], &mv[j]));
    // Rounding scale of the holding energy of each motion.
    let scale = motions
        .iter()
        .zip(&mv)
        .map(|(x, mx)| {
            let ax: Vec<f64> = x.iter().map(|v| v.abs()).collect();
            holding_abs.bilinear(&ax, &ax) / dot(x, mx).max(1e-300)
        })
        .fold(0.0, f64::max);
    // Generalized eigenproblem E y = mu S y through S = L L^T.
    let Some(whitened) = whiten(&s) else {
        return Vec::new();
    };
    let h = whitened.transpose() * &e * &whitened;
    let h = Mat::<f64>::from_fn(p, p, |i, j| 0.5 * (h[(i, j)] + h[(j, i)]));
    let Ok(eig) = h.self_adjoint_eigen(Side::Lower) else {
        return Vec::new();
    };
    let unheld: Vec<usize> = (0..p)
        .filter(|&i| eig.S()[i].abs() <= UNHELD * scale)
        .collect();
    if unheld.is_empty() {
        return Vec::new();
    }
    // M-orthonormal combinations of the motions spanning the unheld ones.
    let combos = &whitened * eig.U();
    let mut free: Vec<Vec<f64>> = unheld
        .iter()
        .map(|&c| {
            let mut v = vec![0.0; dofs.free_count()];
            for m in 0..p {
                let a = combos[(m, c)];
                for (x, y) in v.iter_mut().zip(&motions[m]) {
                    *x += a * y;
                }
            }
            v
        })
        .collect();
    separate_kinds(&mut free, dofs, mass);
    free
}

/// `W` with `W^T S W = I` for a symmetric positive definite `S` (`W = U diag(1/sqrt(s))`).
fn whiten(s: &Mat<f64>) -> Option<Mat<f64>> {
    let p = s.nrows();
    let eig = s.self_adjoint_eigen(Side::Lower).ok()?;
    let top = (0..p).map(|i| eig.S()[i]).fold(0.0, f64::max);
    if (0..p).any(|i| eig.S()[i] <= 1e-14 * top) {
        return None;
    }
    Some(Mat::<f64>::from_fn(p, p, |i, j| {
        eig.U()[(i, j)] / eig.S()[j].sqrt()
    }))
}

/// Rotates an M-orthonormal set of rigid motions so that axial translation (w), spin
/// (rz) and lateral motion come apart: the eigenvectors of the kinetic energy weighted
/// 1 on w, 2 on rz and 0 on the lateral dofs.
fn separate_kinds(motions: &mut [Vec<f64>], dofs: &DofMap, mass: &BandMatrix) {
    let p = motions.len();
    if p < 2 {
        return;
    }
    let weight: Vec<f64> = dofs
        .full_index
        .iter()
        .enumerate()
        .map(|(i, &full)| {
            let w = match full % 6 {
                2 => 1.0,
                5 => 2.0,
                _ => 0.0,
            };
            w * mass.get(i, i)
        })
        .collect();
    let d = Mat::<f64>::from_fn(p, p, |i, j| {
        motions[i]
            .iter()
            .zip(&motions[j])
            .zip(&weight)
            .map(|((a, b), w)| a * b * w)
            .sum::<f64>()
    });
    let Ok(eig) = d.self_adjoint_eigen(Side::Lower) else {
        return;
    };
    let old: Vec<Vec<f64>> = motions.to_vec();
    for (c, target) in motions.iter_mut().enumerate() {
        for x in target.iter_mut() {
            *x = 0.0;
        }
        for (m, src) in old.iter().enumerate() {
            let a = eig.U()[(m, c)];
            for (x, y) in target.iter_mut().zip(src) {
                *x += a * y;
            }
        }
    }
    // Re-normalize (the rotation is orthogonal only in the Euclidean sense of the
    // coefficients; the motions are M-orthonormal, so it keeps them so).
    for v in motions.iter_mut() {
        let norm = mass.bilinear(v, v).max(0.0).sqrt();
        if norm > 0.0 {
            for x in v.iter_mut() {
                *x /= norm;
            }
        }
    }
}

/// `k` free dofs to hold (by grounding springs) so that the stiffness becomes regular
/// without changing the solution of a load with no component along the motions: the
/// rows of the motions (n × k) chosen by Gaussian elimination with complete pivoting.
pub fn pin_dofs(motions: &[Vec<f64>]) -> Vec<usize> {
    let k = motions.len();
    if k == 0 {
        return Vec::new();
    }
    let n = motions[0].len();
    let mut a: Vec<Vec<f64>> = (0..n)
        .map(|i| motions.iter().map(|m| m[i]).collect())
        .collect();
    let mut pins = Vec::new();
    let mut used_cols = vec![false; k];
    for _ in 0..k {
        let mut best = (0usize, 0usize, 0.0f64);
        for (i, row) in a.iter().enumerate() {
            for (j, &v) in row.iter().enumerate() {
                if !used_cols[j] && v.abs() > best.2 {
                    best = (i, j, v.abs());
                }
            }
        }
        let (pi, pj, pv) = best;
        if pv == 0.0 {
            break;
        }
        pins.push(pi);
        used_cols[pj] = true;
        let pivot_row = a[pi].clone();
        for row in a.iter_mut() {
            let f = row[pj] / pivot_row[pj];
            for (x, y) in row.iter_mut().zip(&pivot_row) {
                *x -= f * y;
            }
        }
    }
    pins
}

//! Mode kind by energy ratios (MODEL.md §9, the paper's Eq. 20).
//!
//! In each element's own frame the element dofs split into flexural (u, v, rx, ry),
//! torsional (rz) and longitudinal (w) parts, and the Timoshenko element's `M_a^e` and
//! `K_a^e` are block-diagonal over that split. So the sums over elements of Eq. 20 are
//! quadratic forms of the reduced coordinates `q` with small matrices projected once on
//! the basis: `sum_e E_ci^e = |r|²/2 q^H M_i q`, `sum_e E_di^e = 1/2 q^H K_i q`, and
//! `N_i = q^H M_i q / sum_j q^H M_j q + q^H K_i q / sum_j q^H K_j q` (the `|r|²` cancels).
//! Done in element frames: nodal frames mix axial and lateral dofs where the well curves.

use crate::fe::assembly::{self, Coupling};
use crate::fe::element;
use crate::linalg::band::BandMatrix;
use crate::linalg::projection::RowBasis;
use crate::model::dofs::Kind;
use crate::model::parts::Parts;
use crate::Model;
use faer::{c64, Mat, MatRef};

/// The kind of one mode and its three energy ratios (each in [0, 2], summing to 2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeKind {
    pub kind: Kind,
    pub n_f: f64,
    pub n_t: f64,
    pub n_l: f64,
}

/// Element-frame dof indices of each part.
const FLEXURAL: [usize; 8] = [0, 1, 3, 4, 6, 7, 9, 10];
const TORSIONAL: [usize; 2] = [5, 11];
const LONGITUDINAL: [usize; 2] = [2, 8];

/// `N_i` of Eq. 20 from the kinetic and strain energies of the three parts.
fn ratios(kinetic: [f64; 3], strain: [f64; 3]) -> ModeKind {
    let (tk, ts): (f64, f64) = (kinetic.iter().sum(), strain.iter().sum());
    let ratio = |i: usize| {
        (if tk > 0.0 { kinetic[i] / tk } else { 0.0 }) + if ts > 0.0 { strain[i] / ts } else { 0.0 }
    };
    let (n_f, n_t, n_l) = (ratio(0), ratio(1), ratio(2));
    let kind = if n_f >= n_t && n_f >= n_l {
        Kind::Flexural
    } else if n_t >= n_l {
        Kind::Torsional
    } else {
        Kind::Longitudinal
    };
    ModeKind {
        kind,
        n_f,
        n_t,
        n_l,
    }
}

/// Elements projected together by one matrix product in [`element_energies`].
const ENERGY_CHUNK: usize = 256;

/// `sum_e Q_pᵀ A_pp Q_p` over the elements of `range`, for `A = M_a^e` and `K_a^e` (in
/// that order) and the three parts `p`, with `Q_e = T_e Phi_e` (12 × m) the element's
/// dofs of every mode in its own frame. The rows `Q_p` and `A_pp Q_p` of a chunk of
/// elements are stacked, and each chunk adds one matrix product per matrix and part:
/// the same arithmetic as element by element, at the speed of a matrix product.
fn element_energies(
    model: &Model,
    basis: &RowBasis,
    range: std::ops::Range<usize>,
) -> [[Mat<f64>; 3]; 2] {
    use faer::linalg::matmul::matmul;
    let parts: [&[usize]; 3] = [&FLEXURAL, &TORSIONAL, &LONGITUDINAL];
    let (mesh, dofs) = (&model.mesh, &model.dofs);
    let m = basis.modes();
    let mut sums: [[Mat<f64>; 3]; 2] =
        std::array::from_fn(|_| std::array::from_fn(|_| Mat::zeros(m, m)));
    // Row-major stacks: part p of element k of the chunk is rows k |p| ..; q_e is one
    // element's 12 rows.
    let mut q: [Vec<f64>; 3] =
        std::array::from_fn(|p| vec![0.0; ENERGY_CHUNK * parts[p].len() * m]);
    let mut aq: [[Vec<f64>; 3]; 2] = std::array::from_fn(|_| q.clone());
    let mut q_e = vec![0.0; 12 * m];
    let mut start = range.start;
    while start < range.end {
        let end = (start + ENERGY_CHUNK).min(range.end);
        for (k, e) in (start..end).enumerate() {
            let el = &mesh.elements[e];
            let t = assembly::element_transform(mesh, e, Coupling::Full);
            let top = 6 * el.top;
            // Q_e = T_e Phi_e: row r is sum_c t[r][c] Phi[dof c].
            q_e.fill(0.0);
            for r in 0..12 {
                let row = &mut q_e[r * m..(r + 1) * m];
                for c in 0..12 {
                    let (coefficient, Some(i)) = (t[r][c], dofs.free_index[top + c]) else {
                        continue;
                    };
                    if coefficient != 0.0 {
                        for (x, y) in row.iter_mut().zip(basis.row(i)) {
                            *x += coefficient * y;
                        }
                    }
                }
            }
            let matrices = [
                element::mass(&el.section, el.length),
                element::stiffness(&el.section, el.length),
            ];
            for (p, dofs_p) in parts.iter().enumerate() {
                let width = dofs_p.len();
                for (ri, &r) in dofs_p.iter().enumerate() {
                    let row = (k * width + ri) * m;
                    q[p][row..row + m].copy_from_slice(&q_e[r * m..(r + 1) * m]);
                    for (a, out) in matrices.iter().zip(aq.iter_mut()) {
                        let out = &mut out[p][row..row + m];
                        out.fill(0.0);
                        for &c in dofs_p.iter() {
                            let v = a[r][c];
                            if v != 0.0 {
                                for (x, y) in out.iter_mut().zip(&q_e[c * m..(c + 1) * m]) {
                                    *x += v * y;
                                }
                            }
                        }
                    }
                }
            }
        }
        for (p, dofs_p) in parts.iter().enumerate() {
            let rows = (end - start) * dofs_p.len();
            let qp = MatRef::from_row_major_slice(&q[p][..rows * m], rows, m);
            for (sum, aq) in sums.iter_mut().zip(&aq) {
                let aqp = MatRef::from_row_major_slice(&aq[p][..rows * m], rows, m);
                matmul(
                    sum[p].as_mut(),
                    faer::Accum::Add,
                    qp.transpose(),
                    aqp,
                    1.0,
                    faer::Par::Seq,
                );
            }
        }
        start = end;
    }
    sums
}

/// The six reduced energy matrices of Eq. 20.
#[derive(Debug, Clone)]
pub struct EnergySplit {
    /// Kinetic: flexural, torsional, longitudinal.
    pub mass: [Mat<f64>; 3],
    /// Strain: flexural, torsional, longitudinal.
    pub stiffness: [Mat<f64>; 3],
}

impl EnergySplit {
    /// Projects the part matrices of `M_a` and `K_a` on the basis (free-dof vectors),
    /// element by element: the element's 12 dofs of every mode in its own frame,
    /// `Q_e = T_e Phi_e` (12 × m), then `Q_pᵀ (A_pp Q_p)` for each part `p` of the split,
    /// accumulated. No band matrix of the parts is assembled: the work is `O(n m²)` in
    /// small dense pieces, and the element matrices are split exactly (no rounding of a
    /// sum of parts).
    pub fn new(model: &Model, phi: &[Vec<f64>]) -> EnergySplit {
        let dofs = &model.dofs;
        let basis = RowBasis::new(phi);
        // The two halves of the string on two threads (fixed halves: the same sums on any
        // machine), then added.
        let elements = model.mesh.elements.len();
        let half = elements / 2;
        let (top, bottom) = crate::parallel::pair(
            model.dofs.free_count(),
            || element_energies(model, &basis, 0..half),
            || element_energies(model, &basis, half..elements),
        );
        let [mut mass, mut stiffness] = top;
        for (sum, part) in mass
            .iter_mut()
            .chain(stiffness.iter_mut())
            .zip(bottom.iter().flatten())
        {
            *sum += part;
        }
        // Disks (kinetic) and supports (strain), split by dof the same way.
        let lumped = &model.parts;
        let kinds = [Kind::Flexural, Kind::Torsional, Kind::Longitudinal];
        let split =
            |acc: &[Mat<f64>; 3], list: &[(usize, crate::model::parts::Mat6)]| -> [Mat<f64>; 3] {
                std::array::from_fn(|i| {
                    let mut total = acc[i].clone();
                    let of_kind = Parts::of_kind(list, kinds[i]);
                    if !of_kind.is_empty() {
                        let mut band = BandMatrix::zeros(dofs.free_count(), dofs.half_bandwidth);
                        Parts::add_to(&of_kind, &mut band, dofs);
                        total += basis.project(&band);
                    }
                    total
                })
            };
        EnergySplit {
            mass: split(&mass, &lumped.mass),
            stiffness: split(&stiffness, &lumped.stiffness),
        }
    }

    /// Eq. 20 for reduced coordinates `q`.
    pub fn classify(&self, q: &[c64]) -> ModeKind {
        // q^H A q for a real symmetric A: a^T A a + b^T A b with q = a + i b.
        let (re, im): (Vec<f64>, Vec<f64>) = q.iter().map(|z| (z.re, z.im)).unzip();
        let form = |a: &Mat<f64>| -> f64 {
            let mut s = 0.0;
            for j in 0..q.len() {
                let col = a.col(j);
                let (mut sr, mut si) = (0.0, 0.0);
                for i in 0..q.len() {
                    sr += col[i] * re[i];
                    si += col[i] * im[i];
                }
                s += sr * re[j] + si * im[j];
            }
            s.abs()
        };
        let kinetic = [
            form(&self.mass[0]),
            form(&self.mass[1]),
            form(&self.mass[2]),
        ];
        let strain = [
            form(&self.stiffness[0]),
            form(&self.stiffness[1]),
            form(&self.stiffness[2]),
        ];
        ratios(kinetic, strain)
    }

    /// Eq. 20 for many modes at once (the quadratic forms as matrix products).
    pub fn classify_many(&self, modes: &[&[c64]]) -> Vec<ModeKind> {
        let n = self.mass[0].nrows();
        let count = modes.len();
        let re = Mat::<f64>::from_fn(n, count, |i, j| modes[j][i].re);
        let im = Mat::<f64>::from_fn(n, count, |i, j| modes[j][i].im);
        let forms = |a: &Mat<f64>| -> Vec<f64> {
            let ar = a * &re;
            let ai = a * &im;
            (0..count)
                .map(|j| {
                    let mut s = 0.0;
                    for i in 0..n {
                        s += re[(i, j)] * ar[(i, j)] + im[(i, j)] * ai[(i, j)];
                    }
                    s.abs()
                })
                .collect()
        };
        let kinetic: Vec<Vec<f64>> = self.mass.iter().map(forms).collect();
        let strain: Vec<Vec<f64>> = self.stiffness.iter().map(forms).collect();
        (0..count)
            .map(|j| {
                ratios(
                    [kinetic[0][j], kinetic[1][j], kinetic[2][j]],
                    [strain[0][j], strain[1][j], strain[2][j]],
                )
            })
            .collect()
    }

    /// The kind of a rigid-body basis mode `m` (`q = e_m`): from its kinetic energy
    /// alone, as it has no strain energy (only rounding), each ratio counted twice so
    /// that they still sum to 2.
    pub fn classify_rigid_mode(&self, m: usize) -> ModeKind {
        let kinetic = [0, 1, 2].map(|i| self.mass[i][(m, m)].abs());
        ratios(kinetic, kinetic)
    }

    /// The kind of basis mode `m` at rest (`q = e_m`).
    pub fn classify_basis_mode(&self, m: usize, size: usize) -> ModeKind {
        let q: Vec<c64> = (0..size)
            .map(|i| c64::new(if i == m { 1.0 } else { 0.0 }, 0.0))
            .collect();
        self.classify(&q)
    }
}

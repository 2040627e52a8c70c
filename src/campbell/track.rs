//! Mode tracking across speeds (MODEL.md §10): the NC2O criterion between the modes of
//! two speeds and the one-to-one assignment that maximizes it.

use faer::{c64, Mat};
use rayon::prelude::*;

use super::sweep::dot_h;
use super::{Mode, SpeedSolution};
use crate::parallel::on_pool;

/// NC2O (Mogenier et al.): normalized cross complex orthogonality of mode `a` and mode
/// `b` from the bi-orthogonality of left and right eigenvectors; 1 for the same mode,
/// 0 for two different modes of the same system.
pub fn nc2o(a: &Mode, b: &Mode) -> f64 {
    let cross = dot_h(&a.left, &b.right).norm() * dot_h(&b.left, &a.right).norm();
    let own = dot_h(&a.left, &a.right).norm() * dot_h(&b.left, &b.right).norm();
    if own > 0.0 {
        cross / own
    } else {
        0.0
    }
}

/// NC2O of every mode of `a` against every mode of `b`, with the cross products
/// `W_a^H Z_b` and `W_b^H Z_a` as two matrix products.
pub fn nc2o_matrix(a: &[Mode], b: &[Mode]) -> Vec<Vec<f64>> {
    let dim = a.first().map(|m| m.right.len()).unwrap_or(0);
    let stack = |modes: &[Mode], left: bool| {
        Mat::<c64>::from_fn(dim, modes.len(), |p, j| {
            if left {
                modes[j].left[p]
            } else {
                modes[j].right[p]
            }
        })
    };
    let (wa, za, wb, zb) = (
        stack(a, true),
        stack(a, false),
        stack(b, true),
        stack(b, false),
    );
    let ab = wa.adjoint() * &zb;
    let ba = wb.adjoint() * &za;
    let own_a: Vec<f64> = a.iter().map(|m| dot_h(&m.left, &m.right).norm()).collect();
    let own_b: Vec<f64> = b.iter().map(|m| dot_h(&m.left, &m.right).norm()).collect();
    (0..a.len())
        .map(|i| {
            (0..b.len())
                .map(|j| {
                    let own = own_a[i] * own_b[j];
                    if own > 0.0 {
                        ab[(i, j)].norm() * ba[(j, i)].norm() / own
                    } else {
                        0.0
                    }
                })
                .collect()
        })
        .collect()
}

/// One-to-one assignment maximizing the total score (Hungarian algorithm, O(n³)).
/// `score[i][j]`: row i (previous speed) against column j (next speed). Returns for
/// each row the column assigned to it.
pub fn assign(score: &[Vec<f64>]) -> Vec<usize> {
    let n = score.len();
    if n == 0 {
        return Vec::new();
    }
    let cost = |i: usize, j: usize| 1.0 - score[i][j];
    // Potentials formulation (1-based with a dummy row/column 0).
    let inf = f64::INFINITY;
    let mut u = vec![0.0; n + 1];
    let mut v = vec![0.0; n + 1];
    let mut p = vec![0usize; n + 1];
    let mut way = vec![0usize; n + 1];
    for i in 1..=n {
        p[0] = i;
        let mut j0 = 0;
        let mut minv = vec![inf; n + 1];
        let mut used = vec![false; n + 1];
        loop {
            used[j0] = true;
            let i0 = p[j0];
            let mut delta = inf;
            let mut j1 = 0;
            for j in 1..=n {
                if !used[j] {
                    let cur = cost(i0 - 1, j - 1) - u[i0] - v[j];
                    if cur < minv[j] {
                        minv[j] = cur;
                        way[j] = j0;
                    }
                    if minv[j] < delta {
                        delta = minv[j];
                        j1 = j;
                    }
                }
            }
            for j in 0..=n {
                if used[j] {
                    u[p[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
            if p[j0] == 0 {
                break;
            }
        }
        loop {
            let j1 = way[j0];
            p[j0] = p[j1];
            j0 = j1;
            if j0 == 0 {
                break;
            }
        }
    }
    let mut out = vec![0; n];
    for j in 1..=n {
        if p[j] > 0 {
            out[p[j] - 1] = j - 1;
        }
    }
    out
}

/// The modes of consecutive speeds, re-ordered so that index `t` is track `t`. The NC2O
/// matrices of consecutive speeds (independent of the tracks' order: it only permutes
/// their rows) are computed on `threads` workers first (one after the other when no pool
/// can be started); the assignments, which chain from speed to speed, follow in order.
/// The same result for any number of threads. A worker's panic propagates to the caller
/// ([`super::campbell`] turns it into an error).
pub fn track_on(solutions: &mut [SpeedSolution], threads: usize) {
    let steps: Vec<usize> = (1..solutions.len()).collect();
    let score_of = |&s: &usize| nc2o_matrix(&solutions[s - 1].modes, &solutions[s].modes);
    let scores: Vec<Vec<Vec<f64>>> = on_pool(threads, || steps.par_iter().map(score_of).collect())
        .unwrap_or_else(|_| steps.iter().map(score_of).collect());
    // order[t]: the solver's index, at the current speed, of track t's mode.
    let mut order: Vec<usize> = (0..solutions.first().map_or(0, |s| s.modes.len())).collect();
    for (&s, raw) in steps.iter().zip(&scores) {
        let score: Vec<Vec<f64>> = order.iter().map(|&i| raw[i].clone()).collect();
        order = assign(&score);
        let modes = std::mem::take(&mut solutions[s].modes);
        solutions[s].modes = order.iter().map(|&j| modes[j].clone()).collect();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn assignment_finds_the_best_permutation() {
        let score = vec![
            vec![0.1, 0.9, 0.0],
            vec![0.8, 0.2, 0.1],
            vec![0.0, 0.3, 0.7],
        ];
        assert_eq!(assign(&score), vec![1, 0, 2]);
        // The greedy choice (row 0 takes its best) is not always the optimum.
        let score = vec![vec![0.9, 0.8], vec![0.85, 0.1]];
        assert_eq!(assign(&score), vec![1, 0]);
    }
}

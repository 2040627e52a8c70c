//! The Newton tangent's geometric terms: a fixed base plus sparse matrices scaled by
//! coefficients that change at every iteration.

use super::BandMatrix;

/// `base + sum_e c_e G_e` for fixed sparse matrices `G_e` (an element's geometric
/// stiffness per unit axial force) and coefficients `c_e` that change at every Newton
/// iteration: the positions of the entries in the band are found once, and each sum is a
/// copy of `base` and a stream of multiply-adds, each half of the rows on its own thread.
#[derive(Debug, Clone)]
pub struct ScaledSum {
    n: usize,
    half_bandwidth: usize,
    /// For each half of the rows: (position in the half's data, coefficient, value), in
    /// the order the entries were given.
    halves: [Vec<(u32, u32, f64)>; 2],
    /// The first row of the second half.
    split: usize,
}

impl ScaledSum {
    /// `entries`: (row, column, coefficient index, value), all inside the band of a
    /// matrix shaped like `shape`.
    pub fn new(
        shape: &BandMatrix,
        entries: impl Iterator<Item = (usize, usize, usize, f64)>,
    ) -> ScaledSum {
        let split = shape.n / 2;
        let w = 2 * shape.half_bandwidth + 1;
        let mut halves: [Vec<(u32, u32, f64)>; 2] = [Vec::new(), Vec::new()];
        for (i, j, c, value) in entries {
            let Some(at) = shape.index(i, j) else {
                panic!(
                    "entry ({i}, {j}) outside the band of half-width {}",
                    shape.half_bandwidth
                );
            };
            let (half, offset) = if i < split { (0, 0) } else { (1, split * w) };
            // 32 bits hold a position in half a band of up to 370 million dofs (a string
            // of 60 000 km at 1 m elements, terabytes of matrices): kept small, as these
            // lists are streamed at every iteration.
            halves[half].push(((at - offset) as u32, c as u32, value));
        }
        ScaledSum {
            n: shape.n,
            half_bandwidth: shape.half_bandwidth,
            halves,
            split,
        }
    }

    /// `out = base + sum_e c_e G_e`.
    pub fn evaluate(&self, base: &BandMatrix, coefficients: &[f64], out: &mut BandMatrix) {
        assert!(base.n == self.n && base.half_bandwidth == self.half_bandwidth);
        out.n = self.n;
        out.half_bandwidth = self.half_bandwidth;
        out.data.resize(base.data.len(), 0.0);
        let at = self.split * (2 * self.half_bandwidth + 1);
        let (top, bottom) = out.data.split_at_mut(at);
        let (base_top, base_bottom) = base.data.split_at(at);
        let fill = |data: &mut [f64], base: &[f64], entries: &[(u32, u32, f64)]| {
            data.copy_from_slice(base);
            for &(k, c, value) in entries {
                data[k as usize] += coefficients[c as usize] * value;
            }
        };
        crate::parallel::pair(
            self.n,
            || fill(top, base_top, &self.halves[0]),
            || fill(bottom, base_bottom, &self.halves[1]),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::sample;
    use super::*;

    #[test]
    fn scaled_sum_and_split_rows_assemble_what_single_additions_do() {
        let (n, b) = (40, 5);
        let base = sample(n, b, false, 1.0);
        // Entries of three "elements" spread over the whole matrix, across the split.
        let entries: Vec<(usize, usize, usize, f64)> = (0..n)
            .flat_map(|i| {
                (i.saturating_sub(b)..=(i + b).min(n - 1))
                    .filter(move |j| (i + j) % 3 != 0)
                    .map(move |j| (i, j, (i + 2 * j) % 3, 0.1 * (i as f64) - 0.05 * j as f64))
            })
            .collect();
        let coefficients = [2.0, -0.5, 3.25];
        let mut expected = base.clone();
        for &(i, j, c, v) in &entries {
            expected.add(i, j, coefficients[c] * v);
        }
        let sum = ScaledSum::new(&base, entries.iter().copied());
        let mut out = BandMatrix::zeros(1, 1);
        sum.evaluate(&base, &coefficients, &mut out);
        for i in 0..n {
            for j in 0..n {
                assert!(
                    (out.get(i, j) - expected.get(i, j)).abs() < 1e-14,
                    "({i}, {j})"
                );
            }
        }
        // Blocks added to the two halves of the rows, as the parallel assembly does.
        let block = [[1.0, 2.0], [3.0, 4.0]];
        let mut whole = BandMatrix::zeros(n, b);
        let mut halves = BandMatrix::zeros(n, b);
        let split = 20;
        for top in [3, 30] {
            let idx = [Some(top), Some(top + 1)];
            whole.add_block(&idx, &block);
            let (mut upper, mut lower) = halves.split_rows_mut(split);
            if top + 1 < split {
                upper.add_block(&idx, &block);
            } else {
                lower.add_block(&idx, &block);
            }
        }
        assert_eq!(whole, halves);
    }
}

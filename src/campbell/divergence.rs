//! The speeds at which a real root of Eq. 19 passes through zero (divergence): the real
//! solutions Omega of `det k(Omega) = 0`, every one in a speed range at once, whatever the
//! speed grid (docs/model-notes.md, "Divergence speeds").
//!
//! A root `r = 0` of `(r² m + r c(Omega) + k(Omega)) q = 0` is a null vector of
//! `k(Omega) = K1(Omega) + Omega² k_f`. Between two load knots (or everywhere without
//! them) `K1` is linear in Omega, so with `delta = Omega - Omega_c` from a point inside a
//! piece, `k = T + delta B + delta² k_f` (`T = k(Omega_c)`, `B = dK1/dOmega + 2 Omega_c k_f`):
//! a quadratic eigenproblem in `delta`, solved for `mu = 1 / delta` as the eigenvalues of
//! the companion matrix of `mu² T + mu B + k_f`, so that a singular `k_f` (fluid on part of
//! the string only) gives `mu = 0` (no speed) instead of an infinite eigenvalue.

use super::CampbellError;
use faer::Mat;

use super::ReducedSystem;

/// Imaginary part, relative to the modulus, below which an eigenvalue `delta` counts as
/// real: the real Schur form gives a simple real eigenvalue in a 1×1 block, exactly real;
/// a near-double one (the two bending planes of a nearly axisymmetric string) may come as
/// a 2×2 block with an imaginary part of order `sqrt(eps)` (the check at rest, `buckled_at_rest`, uses the
/// same bound). A complex one taken for real costs a check and finds nothing.
const REAL_TOLERANCE: f64 = 1e-6;

/// Every speed (rpm) in `lowest..=highest` where a root of the reduced system that is not
/// a rigid-body coordinate's is zero, sorted, each once (the two copies of a double
/// crossing are one speed).
/// Rigid-body coordinates are left out: their stiffness is zero at every speed, which would
/// make `det k` vanish identically.
pub fn divergence_speeds(
    reduced: &ReducedSystem,
    lowest: f64,
    highest: f64,
) -> Result<Vec<f64>, CampbellError> {
    let rad = std::f64::consts::PI / 30.0;
    // Pieces on which K1 is linear in Omega: between the load knots inside the range.
    let mut breaks = vec![lowest];
    if let Some(knots) = &reduced.load_knots {
        breaks.extend(
            knots
                .rpm
                .iter()
                .copied()
                .filter(|&r| r > lowest && r < highest),
        );
    }
    breaks.push(highest);
    let keep: Vec<usize> = (0..reduced.size())
        .filter(|&i| !reduced.rigid.get(i).copied().unwrap_or(false))
        .collect();
    let n = keep.len();
    let mut speeds = Vec::new();
    if n == 0 || highest <= lowest || highest.is_nan() || lowest.is_nan() {
        return Ok(speeds);
    }
    let sub = |a: &Mat<f64>| Mat::<f64>::from_fn(n, n, |i, j| a[(keep[i], keep[j])]);
    let fluid = sub(&reduced.fluid_stiffness);
    for piece in breaks.windows(2) {
        let (w0, w1) = (piece[0] * rad, piece[1] * rad);
        if w1 <= w0 {
            continue;
        }
        // `K1` at both ends of the piece (exactly linear in between).
        let k1_start = sub(&reduced.stiffness_at(w0).0);
        let k1_end = sub(&reduced.stiffness_at(w1).0);
        let slope =
            Mat::<f64>::from_fn(n, n, |i, j| (k1_end[(i, j)] - k1_start[(i, j)]) / (w1 - w0));
        // Expanded about a point inside the piece (its middle, or off it should `k` be
        // singular there: a divergence exactly at that speed).
        let mut found = None;
        for fraction in [0.5, 0.381_966, 0.618_034] {
            let wc = w0 + fraction * (w1 - w0);
            found = roots_about(&k1_start, &slope, &fluid, w0, wc)?;
            if found.is_some() {
                break;
            }
        }
        let Some(deltas) = found else {
            return Err(CampbellError::Divergence(format!(
                "the reduced stiffness is singular across {:.3}-{:.3} rpm",
                piece[0], piece[1]
            )));
        };
        for (wc, delta) in deltas {
            let rpm = (wc + delta) / rad;
            // The piece's ends belong to it (a crossing exactly at a knot is found twice;
            // the duplicates are merged below).
            if rpm >= piece[0] && rpm <= piece[1] {
                speeds.push(rpm);
            }
        }
    }
    speeds.sort_by(f64::total_cmp);
    speeds.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * b.abs().max(1.0));
    Ok(speeds)
}

/// The real roots `delta` of `det(T + delta B + delta² k_f) = 0` about `wc` (rad/s), with
/// `T = k(wc)` and `B = dK1/dOmega + 2 wc k_f` from `K1 = k1_start + (Omega - w0) slope`,
/// each with `wc`: the eigenvalues `mu = 1 / delta` of the companion matrix of
/// `mu² T + mu B + k_f` (a standard eigenproblem: one LU of `T`, no QZ, which is slow on
/// a pencil with many infinite eigenvalues such as the 10 km case's; docs/performance.md).
/// `None` when `T` is singular to working precision.
fn roots_about(
    k1_start: &Mat<f64>,
    slope: &Mat<f64>,
    fluid: &Mat<f64>,
    w0: f64,
    wc: f64,
) -> Result<Option<Vec<(f64, f64)>>, CampbellError> {
    let n = k1_start.nrows();
    let t = Mat::<f64>::from_fn(n, n, |i, j| {
        k1_start[(i, j)] + (wc - w0) * slope[(i, j)] + wc * wc * fluid[(i, j)]
    });
    let b = Mat::<f64>::from_fn(n, n, |i, j| slope[(i, j)] + 2.0 * wc * fluid[(i, j)]);
    // Scale the coordinates to a unit diagonal of T (the modes' own ω² span many
    // decades); the eigenvalues do not change.
    let scale: Vec<f64> = (0..n)
        .map(|i| {
            let d = t[(i, i)].abs();
            if d.is_finite() && d > 0.0 {
                1.0 / d.sqrt()
            } else {
                1.0
            }
        })
        .collect();
    let scaled = |a: &Mat<f64>| Mat::<f64>::from_fn(n, n, |i, j| a[(i, j)] * scale[i] * scale[j]);
    let (t, b, f) = (scaled(&t), scaled(&b), scaled(fluid));
    let finite =
        |m: &Mat<f64>| (0..m.ncols()).all(|j| m.col_as_slice(j).iter().all(|x| x.is_finite()));
    if !finite(&t) || !finite(&b) || !finite(&f) {
        return Err(CampbellError::Divergence(
            "the reduced stiffness is not finite".to_string(),
        ));
    }
    let companion = crate::linalg::quadratic::companion(&t, &b, &f);
    if !finite(&companion) {
        return Ok(None);
    }
    let mu = companion
        .eigenvalues()
        .map_err(|e| CampbellError::Divergence(format!("eigenvalues failed ({e:?})")))?;
    Ok(Some(
        mu.into_iter()
            // mu = 0 is delta = infinity (the singular part of k_f): no speed.
            .filter(|m| m.norm() > 0.0 && m.im.abs() <= REAL_TOLERANCE * m.norm())
            .map(|m| (wc, 1.0 / m.re))
            .filter(|(_, d)| d.is_finite())
            .collect(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::campbell::LoadKnots;

    /// A reduced system of stiffness `stiffness`, fluid stiffness `fluid` (per Omega²) and
    /// unit mass, with the coordinates `rigid` marked rigid-body.
    fn system(stiffness: Mat<f64>, fluid: Mat<f64>, rigid: Vec<bool>) -> ReducedSystem {
        let n = stiffness.nrows();
        let zero = Mat::<f64>::zeros(n, n);
        ReducedSystem {
            mass: Mat::from_fn(n, n, |i, j| if i == j { 1.0 } else { 0.0 }),
            structural_mass: zero.clone(),
            structural_stiffness: zero.clone(),
            stiffness,
            gyroscopic: zero.clone(),
            fluid_damping: zero.clone(),
            fluid_stiffness: fluid,
            support_damping: zero,
            viscous: vec![0.0; n],
            rigid,
            rigid_root_floor: 0.0,
            rayleigh_mass: 0.0,
            rayleigh_stiffness: 0.0,
            load_knots: None,
        }
    }

    fn rpm(omega: f64) -> f64 {
        omega * 30.0 / std::f64::consts::PI
    }

    /// Two coupled coordinates softened by the speed, `k = S - Omega² diag(f1, f2)`, and a
    /// rigid-body one (zero stiffness at every speed, left out): `det k = 0` is
    /// `(k1 - f1 x)(k2 - f2 x) - e² = 0` in `x = Omega²`, whose two roots are the
    /// closed-form divergence speeds.
    #[test]
    fn the_divergence_speeds_of_a_coupled_pair_are_the_roots_of_its_determinant() {
        let (k1, k2, e, f1, f2) = (40.0, 250.0, 30.0, 0.5, 0.8);
        let stiffness = Mat::from_fn(3, 3, |i, j| match (i, j) {
            (0, 0) => k1,
            (1, 1) => k2,
            (0, 1) | (1, 0) => e,
            _ => 0.0,
        });
        let fluid = Mat::from_fn(3, 3, |i, j| match (i, j) {
            (0, 0) => -f1,
            (1, 1) => -f2,
            _ => 0.0,
        });
        let reduced = system(stiffness, fluid, vec![false, false, true]);
        // f1 f2 x² - (k1 f2 + k2 f1) x + (k1 k2 - e²) = 0.
        let (a, b, c) = (f1 * f2, -(k1 * f2 + k2 * f1), k1 * k2 - e * e);
        let disc = (b * b - 4.0 * a * c).sqrt();
        let exact = [
            rpm(((-b - disc) / (2.0 * a)).sqrt()),
            rpm(((-b + disc) / (2.0 * a)).sqrt()),
        ];
        let found = divergence_speeds(&reduced, 0.0, 300.0).expect("solves");
        assert_eq!(found.len(), 2, "{found:?} against {exact:?}");
        for (f, x) in found.iter().zip(exact) {
            assert!((f - x).abs() < 1e-9 * x, "{f} against {x}");
        }
        // A range that holds only the first.
        let middle = 0.5 * (exact[0] + exact[1]);
        let found = divergence_speeds(&reduced, 0.0, middle).expect("solves");
        assert_eq!(found.len(), 1);
        assert!((found[0] - exact[0]).abs() < 1e-9 * exact[0]);
    }

    /// Speed-dependent loads: `K1` interpolated linearly in rpm between knots at 0, 100
    /// and 200 rpm, with the fluid softening on top. One coordinate: `det k = 0` on the
    /// piece between the second and third knots is `(1 - t) a + t b - f Omega² = 0`, a
    /// quadratic in Omega solved here in closed form; the first piece has none.
    #[test]
    fn the_divergence_speeds_follow_the_load_knots() {
        let one = |v: f64| Mat::from_fn(1, 1, |_, _| v);
        let (k0, ka, kb, f) = (5.0, 4.0, -2.0, 1e-4);
        let mut reduced = system(one(k0), one(-f), vec![false]);
        reduced.load_knots = Some(LoadKnots {
            rpm: vec![0.0, 100.0, 200.0],
            stiffness: vec![one(k0), one(ka), one(kb)],
            structural_stiffness: vec![one(0.0), one(0.0), one(0.0)],
        });
        // On 100-200 rpm: k(r) = ka + (kb - ka)(r - 100)/100 - f (pi r / 30)².
        let s = (std::f64::consts::PI / 30.0).powi(2);
        let (a, b, c) = (-f * s, (kb - ka) / 100.0, ka - (kb - ka));
        let r = (-b - (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
        let r = if (100.0..=200.0).contains(&r) {
            r
        } else {
            (-b + (b * b - 4.0 * a * c).sqrt()) / (2.0 * a)
        };
        assert!((100.0..=200.0).contains(&r), "{r}");
        let found = divergence_speeds(&reduced, 0.0, 200.0).expect("solves");
        assert_eq!(found.len(), 1, "{found:?} against {r}");
        assert!((found[0] - r).abs() < 1e-9 * r, "{} against {r}", found[0]);
    }
}

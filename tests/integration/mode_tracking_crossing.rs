//! # Mode tracking through a crossing of a torsional and a flexural curve
//!
//! **Reference.** An overhung rotor: a cantilever shaft carrying a thin disk at its free
//! end, the textbook example of gyroscopic splitting (Lalanne & Ferraris, *Rotordynamics
//! Prediction in Engineering*, 2nd ed. 1998; Friswell et al., *Dynamics of Rotating
//! Machines*, 2010). The disk's
//! polar inertia makes the gyroscopic effect strong: each bending pair splits into a
//! backward whirl that falls and a forward whirl that rises with speed. The torsion of
//! the shaft with the disk on it does not depend on the speed (in a straight,
//! axisymmetric rotor torsion and bending are uncoupled), so its curve in the Campbell
//! diagram is flat, and where the first forward whirl rises through it the two curves
//! truly cross (no veering: the modes are exactly orthogonal).
//!
//! **Goal.** Check the tracking of campbell::track_on (NC2O of Mogenier et al. with the
//! one-to-one assignment campbell::assign, MODEL.md §10): every track keeps its kind
//! over the whole range (the torsional track stays T, each flexural track stays F), the
//! torsional track stays at its frequency at rest, every flexural track is monotone
//! (forward up, backward down) and smooth (no jump), i.e. the two crossing curves are
//! not swapped at the crossing. A unit-level check of campbell::assign against brute
//! force on random 6 × 6 score matrices goes with it.
//!
//! **Sketch.**
//!
//! ```text
//!   MD 0      ##########  top: all six dofs fixed (clamped)
//!                 ||
//!                 ||      solid shaft, D = 0.05 m, 0.5 m, 20 elements
//!                 ||
//!   MD 0.5    ==========  disk, D = 0.5 m, 0.02 m thick, 2 elements (the "bit" end, free)
//! ```
//!
//! **Boundary conditions.** Top node clamped; the disk end free. A 1 m "hole", contact
//! off, gravity 0, no fluid, no damping.
//!
//! **Parameters.** Steel rho = 7860 kg/m³, E = 2.1e11 Pa, nu = 0.3, beta = 0.9. Disk
//! mass 30.9 kg, polar inertia 0.965 kg·m². Speeds 0 to 20 000 rpm by 250 rpm; a basis of
//! 8 modes.
//!
//! **Expected numbers** (measured, for orientation; the checks do not depend on them):
//! at rest F1 31.57 Hz (pair), T 51.00 Hz, F2 171.57 Hz (pair), L 789.9 Hz, F3 913.5 Hz
//! (pair). The first forward whirl reaches 47.6 Hz at 10 000 rpm and 55.0 Hz at
//! 20 000 rpm: it crosses the torsional curve between 13 500 and 13 750 rpm (50.92 ->
//! 51.12 Hz against 51.00 Hz). The second backward whirl falls from 171.6 Hz to 84.1 Hz
//! and stays above it; the second forward whirl rises to 652 Hz.
//!
//! **Tolerances.**
//! - Torsional track: within 1e-8 relative of its frequency at rest at every speed. The
//!   gyroscopic matrix has no torsional terms, so what is left is the rounding of the
//!   dense companion-form eigensolver, whose matrix holds `m⁻¹ k` up to (2 pi 913 Hz)²
//!   = 3.3e7 s⁻² next to roots of 320 rad/s: measured up to 1.5e-9.
//! - Monotonicity of the flexural tracks: strict, at every step.
//! - Smoothness: `|f(i+1) − 2 f(i) + f(i−1)| <= 0.1 max(|f(i+1) − f(i)|, |f(i) − f(i−1)|)`
//!   plus 1e-9 f. A swap of a flat and a rising curve turns a step of 0 into a step of
//!   slope × 250 rpm (or the reverse), a second difference as large as the first: a ratio
//!   near 1. On the true curves the ratio is `f'' h / f'`: measured at most 0.041 (the
//!   second pair near rest, where it is most curved).
//! - assign: the total score of its permutation equals the brute-force maximum over all
//!   720 permutations to 1e-12 (sums of six numbers in [0, 1]).

use crate::common;

use drillstring::campbell;
use drillstring::model::dofs::Kind;

const CASE: &str = r#"
name = "mode_tracking_crossing"

[well]
stations = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]

[[well.sections]]
bottom_md = 1.0
diameter = 1.0
friction = 0.0

[materials.steel]
density = 7860.0
young_modulus = 2.1e11
poisson_ratio = 0.3
shear_factor = 0.9

[contact]
enabled = false

[loads]
gravity = 0.0

# From the free end upward: the disk, then the shaft up to the clamp.
[[string]]
type = "collar"
name = "disk"
length = 0.02
od = 0.5
id = 0.0
elements = 2

[[string]]
type = "pipe"
name = "shaft"
length = 0.5
od = 0.05
id = 0.0
elements = 20

[[constraints]]
at = "top"
dofs = ["u", "v", "w", "rx", "ry", "rz"]

[campbell]
speeds_rpm = { from = 0.0, to = 20000.0, step = 250.0 }
modes = 8
"#;

#[test]
fn tracks_keep_their_kind_and_stay_smooth_through_the_crossing() {
    let analysis = common::analysis("mode_tracking_crossing.toml", CASE);
    let c = common::campbell(&analysis);
    let (basis, reduced) = (&analysis.basis, &analysis.reduced);
    let rest = basis.frequencies_hz();
    let kinds: Vec<Kind> = basis.kinds.iter().map(|k| k.kind).collect();
    println!("basis at rest: {rest:.3?}\n               {kinds:?}");

    let tracks = c.track_count();
    let series =
        |t: usize| -> Vec<f64> { c.speeds.iter().map(|s| s.modes[t].frequency_hz).collect() };
    let kind_at_rest: Vec<Kind> = c.speeds[0].modes.iter().map(|m| m.kind.kind).collect();

    // Each track keeps its kind.
    for t in 0..tracks {
        for s in &c.speeds {
            assert_eq!(
                s.modes[t].kind.kind, kind_at_rest[t],
                "track {t} changes kind at {} rpm",
                s.speed_rpm
            );
        }
    }

    // The torsional track is flat.
    let torsional: Vec<usize> = (0..tracks)
        .filter(|&t| kind_at_rest[t] == Kind::Torsional)
        .collect();
    assert_eq!(torsional.len(), 1);
    let t_track = torsional[0];
    let f_t = series(t_track);
    for (s, f) in c.speeds.iter().zip(&f_t) {
        assert!(
            common::relative_error(*f, f_t[0]).abs() < 1e-8,
            "T track at {} rpm: {f} Hz",
            s.speed_rpm
        );
    }

    // The first forward whirl crosses it.
    let last = c.speeds.len() - 1;
    let (forward, _) = common::pair_tracks(&c, rest[0], 1e-6, last);
    let f_fw = series(forward);
    let crossing = (0..last)
        .find(|&i| f_fw[i] < f_t[i] && f_fw[i + 1] > f_t[i + 1])
        .expect("the first forward whirl crosses the torsional curve");
    println!(
        "crossing between {} and {} rpm: forward {:.4} -> {:.4} Hz, torsion {:.4} Hz",
        c.speeds[crossing].speed_rpm,
        c.speeds[crossing + 1].speed_rpm,
        f_fw[crossing],
        f_fw[crossing + 1],
        f_t[crossing]
    );

    // The solver's own order (by frequency) swaps there, so only the tracking keeps the
    // track ids: the test is not passed by the untracked order.
    let position_of_t = |rpm: f64| {
        campbell::solve_speed(reduced, &basis.energy, rpm)
            .expect("solve")
            .modes
            .iter()
            .position(|m| m.kind.kind == Kind::Torsional)
            .expect("a torsional mode")
    };
    assert_ne!(
        position_of_t(c.speeds[crossing].speed_rpm),
        position_of_t(c.speeds[crossing + 1].speed_rpm)
    );

    // Every flexural track is monotone and smooth; pairs split into one rising, one falling.
    let mut rising = 0;
    let mut falling = 0;
    for t in (0..tracks).filter(|&t| kind_at_rest[t] == Kind::Flexural) {
        let f = series(t);
        let up = f[last] > f[0];
        if up {
            rising += 1;
        } else {
            falling += 1;
        }
        let mut worst = 0.0f64;
        for i in 1..f.len() {
            let step = f[i] - f[i - 1];
            assert!(
                if up { step > 0.0 } else { step < 0.0 },
                "track {t} not monotone at {} rpm",
                c.speeds[i].speed_rpm
            );
            if i + 1 < f.len() {
                let second = f[i + 1] - 2.0 * f[i] + f[i - 1];
                let first = (f[i + 1] - f[i]).abs().max(step.abs());
                worst = worst.max(second.abs() / first);
                assert!(
                    second.abs() <= 0.1 * first + 1e-9 * f[i],
                    "track {t} jumps at {} rpm: {:.4} {:.4} {:.4} Hz",
                    c.speeds[i].speed_rpm,
                    f[i - 1],
                    f[i],
                    f[i + 1]
                );
            }
        }
        println!(
            "track {t} F {}: {:.3} -> {:.3} Hz, largest |second difference| / |first| {worst:.3}",
            if up { "forward " } else { "backward" },
            f[0],
            f[last]
        );
    }
    assert_eq!(rising, falling, "as many forward as backward whirls");
}

/// Deterministic pseudo-random numbers in [0, 1).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Every permutation of `0..n` (Heap's algorithm).
fn permutations(n: usize) -> Vec<Vec<usize>> {
    fn heap(k: usize, p: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
        if k == 1 {
            out.push(p.clone());
            return;
        }
        for i in 0..k {
            heap(k - 1, p, out);
            let j = if k.is_multiple_of(2) { i } else { 0 };
            p.swap(j, k - 1);
        }
    }
    let mut out = Vec::new();
    heap(n, &mut (0..n).collect(), &mut out);
    out
}

#[test]
fn hungarian_assignment_matches_brute_force() {
    let n = 6;
    let all = permutations(n);
    assert_eq!(all.len(), 720);
    let mut rng = Lcg(0x0123_4567_89ab_cdef);
    for trial in 0..300 {
        // Half the trials look like NC2O matrices (a near-permutation with noise), half are
        // uniform noise.
        let hidden = &all[(rng.next() * 720.0) as usize];
        let score: Vec<Vec<f64>> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        let noise = rng.next();
                        if trial % 2 == 0 && hidden[i] == j {
                            0.5 + 0.5 * noise
                        } else if trial % 2 == 0 {
                            0.6 * noise
                        } else {
                            noise
                        }
                    })
                    .collect()
            })
            .collect();
        let total = |p: &[usize]| -> f64 { p.iter().enumerate().map(|(i, &j)| score[i][j]).sum() };
        let best = all
            .iter()
            .map(|p| total(p))
            .fold(f64::NEG_INFINITY, f64::max);
        let got = campbell::assign(&score);
        let mut seen = got.clone();
        seen.sort_unstable();
        assert_eq!(
            seen,
            (0..n).collect::<Vec<_>>(),
            "trial {trial}: not a permutation: {got:?}"
        );
        assert!(
            (total(&got) - best).abs() < 1e-12,
            "trial {trial}: {} against the optimum {best}",
            total(&got)
        );
    }
}

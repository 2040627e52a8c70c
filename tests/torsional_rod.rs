//! # Torsional vibration of a fixed–free shaft
//!
//! **Reference.** The clamped–free shaft in torsion: S. S. Rao, *Vibration of Continuous
//! Systems*, 2nd ed., Wiley 2019, §10.2 (torsional vibration of uniform shafts, fixed–free
//! end conditions), the 1D wave equation `rho Ip phi_tt = G Ip phi_zz`:
//! `f_n = (2n - 1) c / (4 L)`, `c = sqrt(G / rho)`, `G = E / (2 (1 + nu))`. For a circular
//! section the torsion constant is `Ip`, so this is exact for the 1D model. The
//! finite-element answer is known in closed form too (the dispersion relation of a
//! uniform chain of linear elements with consistent mass, e.g. T. J. R. Hughes, *The Finite
//! Element Method*, Dover 2000, §9.2; derived below).
//!
//! **Goal.** The torsional part of the element (MODEL.md §3: `G Ip / l` and the consistent
//! inertia `rho Ip l / 6 [2, 1; 1, 2]` on `rz`) and the pipeline that carries it (case →
//! mesh → statics → prestressed basis → mode kinds): the three lowest torsional modes of
//! the basis, picked by their kind (Eq. 20), must be the shaft's, and converge as h².
//!
//! **Sketch** (a straight vertical "well", node 0 at the top):
//!
//! ```text
//!   ///////  node 0, MD 0: all six dofs fixed (clamped)
//!      |
//!      |     solid steel shaft, D = 0.2 m, L = 5 m, N equal elements
//!      |
//!      o     bit node, MD 5 m: free
//! ```
//!
//! **Boundary conditions.** Top: u, v, w, rx, ry, rz fixed. Bottom: free. Gravity 0, no
//! fluid, no contact, no WOB/TOB, so there is no prestress and the basis pencil is
//! `(K_a, M_a)`. Lateral and longitudinal modes are in the basis too (the third torsional
//! mode is basis mode 19 on every mesh used); the torsional ones are those of kind `T`,
//! and each has all its energy in `rz` (`N_T = 2`).
//!
//! **Parameters.** E = 2.1e11 Pa, rho = 7860 kg/m³, nu = 0.3 (G = 8.0769e10 Pa); L = 5 m;
//! c = 3205.60 m/s.
//!
//! **Expected numbers.**
//!
//! - Continuum: f_1, f_2, f_3 = c/(4L) × (1, 3, 5) = 160.280, 480.840, 801.400 Hz.
//! - Finite elements, N elements of length h = L/N: a mode `rz_j = sin(j theta)` of the
//!   interior equation `G Ip / h (2 - 2 cos theta) = w² rho Ip h / 6 (4 + 2 cos theta)`
//!   satisfies the free end (a symmetry plane of a fixed–fixed shaft of 2N elements) when
//!   `theta_n = (2n - 1) pi / (2N)`, so exactly
//!   `f_n^h = (c / (2 pi h)) sqrt(6 (1 - cos theta_n) / (2 + cos theta_n))`.
//!   Its error `f_n^h / f_n - 1 = theta_n² / 24 + O(theta_n⁴)` is the same as for the
//!   axial rod (it depends on theta only): 1.03e-3, 9.28e-3, 2.59e-2 on 10 elements,
//!   1.61e-5, 1.45e-4, 4.02e-4 on 80 elements; each halving of h divides it by 4.001 to
//!   4.017.
//!
//! **Tolerances and why.**
//!
//! - Basis frequency against the exact FE value: 1e-9 relative. Torsion of a straight
//!   string is uncoupled from bending and stretching (all frames are the identity), so the
//!   only error is the eigensolver's; its Ritz values are accurate to the square of its
//!   residual tolerance 1e-6 (src/modal.rs), far below 1e-9.
//! - Continuum on 80 elements: 0.1 % (the brief); the expected error is 4.0e-4 at n = 3.
//! - Convergence: the ratio of errors between N and 2N elements within 4 ± 0.05: the
//!   O(theta⁴) term moves it from 4 by at most 0.017 on these meshes.

use drillstring::basis::{ModalBasis, SystemMatrices};
use drillstring::case::Case;
use drillstring::kind::Kind;
use drillstring::{statics, Model};
use std::f64::consts::PI;
use std::path::Path;

const LENGTH: f64 = 5.0;
const DIAMETER: f64 = 0.2;
const DENSITY: f64 = 7860.0;
const YOUNG: f64 = 2.1e11;
/// Modes asked of the basis: enough to reach the third torsional mode on every mesh.
const MODES: usize = 40;

/// The case: a clamped–free solid shaft in a wide straight vertical hole, `elements` long.
fn shaft_case(elements: usize) -> String {
    format!(
        r#"
name = "torsional_rod"

[well]
stations = [[0.0, 0.0, 0.0], [{LENGTH}, 0.0, 0.0]]

[[well.sections]]
name = "wide hole"
bottom_md = {LENGTH}
diameter = 10.0
friction = 0.0

[materials.steel]
density = {DENSITY}
young_modulus = {YOUNG:e}
poisson_ratio = {POISSON}

[contact]
enabled = false

[loads]
gravity = 0.0

[[string]]
type = "pipe"
name = "shaft"
length = {LENGTH}
od = {DIAMETER}
id = 0.0
elements = {elements}

[[constraints]]
at = "top"
dofs = ["u", "v", "w", "rx", "ry", "rz"]

[campbell]
modes = {MODES}
"#
    )
}

/// The three lowest torsional frequencies (Hz) of the basis on `elements` elements.
fn torsional_frequencies(elements: usize) -> [f64; 3] {
    let text = shaft_case(elements);
    let case = Case::from_str_in(&text, Path::new("torsional_rod.toml"), Path::new("."))
        .expect("valid case");
    let model = Model::new(case).expect("model");
    let st = statics::solve(&model.case, &model.mesh, &model.dofs).expect("statics");
    let sys = SystemMatrices::new(&model, &st);
    let basis = ModalBasis::new(&model, &sys).expect("basis");
    let f = basis.frequencies_hz();
    let indices: Vec<usize> = (0..basis.len())
        .filter(|&m| basis.kinds[m].kind == Kind::Torsional)
        .collect();
    assert!(
        indices.len() >= 3,
        "{elements} elements: only {} torsional modes among {} basis modes; ask more",
        indices.len(),
        basis.len()
    );
    // A pure torsional mode of a straight shaft has all its energy in rz: N_T = 2.
    for &m in &indices {
        assert!(
            basis.kinds[m].n_t > 2.0 - 1e-9,
            "mode {m}: N_T = {}",
            basis.kinds[m].n_t
        );
    }
    println!(
        "N = {elements:3}: torsional modes at basis positions {:?}",
        &indices[..3]
    );
    [f[indices[0]], f[indices[1]], f[indices[2]]]
}

const POISSON: f64 = 0.3;

/// `c = sqrt(G / rho)`, `G = E / (2 (1 + nu))`.
fn wave_speed() -> f64 {
    (YOUNG / (2.0 * (1.0 + POISSON)) / DENSITY).sqrt()
}

/// `f_n = (2n - 1) c / (4 L)`.
fn continuum(n: usize) -> f64 {
    (2 * n - 1) as f64 * wave_speed() / (4.0 * LENGTH)
}

/// The exact eigenfrequency of the chain of `elements` linear elements.
fn discrete(n: usize, elements: usize) -> f64 {
    let h = LENGTH / elements as f64;
    let theta = (2 * n - 1) as f64 * PI / (2.0 * elements as f64);
    wave_speed() / (2.0 * PI * h) * (6.0 * (1.0 - theta.cos()) / (2.0 + theta.cos())).sqrt()
}

#[test]
fn torsional_modes_of_a_fixed_free_shaft_converge_as_h_squared() {
    let meshes = [10usize, 20, 40, 80];
    let mut errors = Vec::new();
    for &elements in &meshes {
        let f = torsional_frequencies(elements);
        let mut e = [0.0; 3];
        for n in 1..=3 {
            let exact_fe = discrete(n, elements);
            assert!(
                (f[n - 1] / exact_fe - 1.0).abs() < 1e-9,
                "{elements} elements, n = {n}: {} Hz vs exact FE {} Hz",
                f[n - 1],
                exact_fe
            );
            e[n - 1] = f[n - 1] / continuum(n) - 1.0;
            println!(
                "N = {elements:3}, n = {n}: f = {:10.4} Hz, continuum {:10.4} Hz, error {:+.3e} \
                 (against the exact FE value {:+.1e})",
                f[n - 1],
                continuum(n),
                e[n - 1],
                f[n - 1] / exact_fe - 1.0
            );
            // Consistent inertia and linear shapes: the FE frequency is above the exact one.
            assert!(e[n - 1] > 0.0);
        }
        errors.push(e);
    }
    // Fine mesh: within 0.1 % of the continuum.
    for n in 1..=3 {
        assert!(errors[3][n - 1] < 1e-3, "n = {n}: {:e}", errors[3][n - 1]);
    }
    // h²: halving h divides the error by 4.
    for k in 0..meshes.len() - 1 {
        for n in 1..=3 {
            let ratio = errors[k][n - 1] / errors[k + 1][n - 1];
            println!(
                "n = {n}: error({}) / error({}) = {ratio:.4}",
                meshes[k],
                meshes[k + 1]
            );
            assert!(
                (ratio - 4.0).abs() < 0.05,
                "n = {n}, {} -> {}: {ratio}",
                meshes[k],
                meshes[k + 1]
            );
        }
    }
}

//! # Longitudinal vibration of a fixed–free rod
//!
//! **Reference.** The clamped–free bar: S. S. Rao, *Vibration of Continuous Systems*,
//! 2nd ed., Wiley 2019, §9.3 (longitudinal vibration of a bar fixed at one end and free at
//! the other), or any text on the 1D wave equation `rho u_tt = E u_zz`:
//! `f_n = (2n - 1) c / (4 L)`, `c = sqrt(E / rho)`. The finite-element answer itself is
//! also known in closed form (the dispersion relation of a uniform chain of linear
//! elements with consistent mass, e.g. T. J. R. Hughes, *The Finite Element Method*,
//! Dover 2000, §9.2; derived below).
//!
//! **Goal.** The axial part of the element (MODEL.md §3: `E S / l` and the consistent mass
//! `rho S l / 6 [2, 1; 1, 2]`) and the whole pipeline that carries it (case → mesh →
//! statics → prestressed basis → mode kinds): the three lowest longitudinal modes of the
//! basis, picked by their kind (Eq. 20), must be the rod's, and converge as h².
//!
//! **Sketch** (a straight vertical "well", node 0 at the top):
//!
//! ```text
//!   ///////  node 0, MD 0: all six dofs fixed (clamped)
//!      |
//!      |     solid steel rod, D = 0.2 m, L = 5 m, N equal elements
//!      |
//!      o     bit node, MD 5 m: free
//! ```
//!
//! **Boundary conditions.** Top: u, v, w, rx, ry, rz fixed. Bottom: free. Gravity 0, no
//! fluid, no contact, no WOB/TOB, so there is no prestress and the basis pencil is
//! `(K_a, M_a)`. Lateral and torsional modes are in the basis too (26 of them lie below
//! the third longitudinal mode, which is basis mode 27 on every mesh used); the
//! longitudinal ones are those of kind `L`, and each has all its energy in `w`
//! (`N_L = 2`).
//!
//! **Parameters.** E = 2.1e11 Pa, rho = 7860 kg/m³, nu = 0.3; L = 5 m; c = 5168.90 m/s.
//!
//! **Expected numbers.**
//!
//! - Continuum: f_1, f_2, f_3 = c/(4L) × (1, 3, 5) = 258.445, 775.335, 1292.225 Hz.
//! - Finite elements, N elements of length h = L/N: a mode `w_j = sin(j theta)` of the
//!   interior equation `E S / h (2 - 2 cos theta) = w² rho S h / 6 (4 + 2 cos theta)`
//!   satisfies the free end (a symmetry plane of a fixed–fixed rod of 2N elements) when
//!   `theta_n = (2n - 1) pi / (2N)`, so exactly
//!   `f_n^h = (c / (2 pi h)) sqrt(6 (1 - cos theta_n) / (2 + cos theta_n))`.
//!   Its error `f_n^h / f_n - 1 = theta_n² / 24 + O(theta_n⁴)`: 1.03e-3, 9.28e-3, 2.59e-2
//!   on 10 elements, 1.61e-5, 1.45e-4, 4.02e-4 on 80 elements; each halving of h
//!   divides it by 4.001 to 4.017 (n = 3, from 10 to 20 elements, is the farthest from 4).
//!
//! **Tolerances and why.**
//!
//! - Basis frequency against the exact FE value: 1e-9 relative. The axial problem of a
//!   straight string is uncoupled from bending and torsion (all frames are the identity),
//!   so the only error is the eigensolver's; its Ritz values are accurate to the square of
//!   its residual tolerance 1e-6 (src/modal.rs), far below 1e-9.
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
/// Modes asked of the basis: enough to reach the third longitudinal mode on every mesh.
const MODES: usize = 40;

/// The case: a clamped–free solid rod in a wide straight vertical hole, `elements` long.
fn rod_case(elements: usize) -> String {
    format!(
        r#"
name = "axial_rod"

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
poisson_ratio = 0.3

[contact]
enabled = false

[loads]
gravity = 0.0

[[string]]
type = "pipe"
name = "rod"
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

/// The three lowest longitudinal frequencies (Hz) of the basis on `elements` elements.
fn longitudinal_frequencies(elements: usize) -> [f64; 3] {
    let text = rod_case(elements);
    let case =
        Case::from_str_in(&text, Path::new("axial_rod.toml"), Path::new(".")).expect("valid case");
    let model = Model::new(case).expect("model");
    let st = statics::solve(&model.case, &model.mesh, &model.dofs).expect("statics");
    let sys = SystemMatrices::new(&model, &st);
    let basis = ModalBasis::new(&model, &sys).expect("basis");
    let f = basis.frequencies_hz();
    let indices: Vec<usize> = (0..basis.len())
        .filter(|&m| basis.kinds[m].kind == Kind::Longitudinal)
        .collect();
    assert!(
        indices.len() >= 3,
        "{elements} elements: only {} longitudinal modes among {} basis modes; ask more",
        indices.len(),
        basis.len()
    );
    // A pure axial mode of a straight rod has all its energy in w: N_L = 2.
    for &m in &indices {
        assert!(
            basis.kinds[m].n_l > 2.0 - 1e-9,
            "mode {m}: N_L = {}",
            basis.kinds[m].n_l
        );
    }
    println!(
        "N = {elements:3}: longitudinal modes at basis positions {:?}",
        &indices[..3]
    );
    [f[indices[0]], f[indices[1]], f[indices[2]]]
}

fn wave_speed() -> f64 {
    (YOUNG / DENSITY).sqrt()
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
fn longitudinal_modes_of_a_fixed_free_rod_converge_as_h_squared() {
    let meshes = [10usize, 20, 40, 80];
    let mut errors = Vec::new();
    for &elements in &meshes {
        let f = longitudinal_frequencies(elements);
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
            // Consistent mass and linear shapes: the FE frequency is above the exact one.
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

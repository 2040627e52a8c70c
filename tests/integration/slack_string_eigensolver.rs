//! # The eigensolver on slack strings (issue 13, item 2)
//!
//! **Reference.** Two independent computations of the lowest eigenvalues of the same
//! basis pencil `sym(K1) phi = w² M phi` (MODEL.md §7): the crate's banded solver
//! (`ModalBasis`), and, here, a dense one written from faer's dense kernels only:
//! Cholesky `M = L Lᵀ`, the dense Cholesky solve `X = K^-1 L`, and the eigenvalues
//! `nu = 1 / w²` of the symmetric `Lᵀ X`. The inverse is decomposed, not `L^-1 K L^-T`:
//! a dense EVD is accurate to the rounding of its largest eigenvalue, and on `K` that is
//! the axial stiffness, ten to twelve decades above the lowest `w²` of these strings. For
//! the uniform tube, also the closed form of a clamped–pinned Euler–Bernoulli beam with
//! no axial force: `w_n = (beta_n L)² sqrt(EI / (rho A)) / L²`, `tan(beta L) = tanh(beta L)`
//! (`beta_n L` = 3.926602, 7.068583, 10.210176; each a double eigenvalue, two planes).
//!
//! **Tolerances.** The lowest `w²` of these pencils are sensitive to the rounding of
//! `K` itself: a relative perturbation `eps` of each entry moves `w²_j` by up to
//! `eps |phi_j|ᵀ |K| |phi_j| / w²_j` relative (first order, `phi_j` M-normalized), and
//! that bound reaches 5e-4 for the first pair of the drill pipe with tool joints (a
//! 0.3 m tool joint has bending entries `12 EI / h³` ≈ 1e9 against `w²` ≈ 6e-6). Both
//! computations factorize `K` in double precision, each with its own rounding, so they
//! may differ by twice that bound: the check is `|w²_j − w²_dense| <= 4 eps
//! |phi_j|ᵀ|K||phi_j| + 1e-9 w²_j` (measured: 4.7e-6 against a bound of 4.7e-4 on that pair; 8.3e-7
//! against 1.5e-4 on the second mode of the curved string). The dense EVD of the inverse errs
//! by `eps nu_max` absolute, i.e. `eps w²/w²_1` relative: 1e-7 at the 400th mode of the
//! 568-dof model (`w²/w²_1` ≈ 9e8), for which the check adds `1e-6 w²_j` instead of
//! `1e-9 w²_j`. Against the closed form: 1e-4 relative on the frequency,
//! the rotary inertia (Rayleigh correction `(r_g beta)²` ≈ 1e-8 here) and shear being
//! negligible, and the discretization error of a cubic element `O((beta h)⁴)` ≈ 1e-7
//! for 5 m elements.
//!
//! **Goal.** Cases that reproduce the reported failures of the eigensolver, which ran
//! Rayleigh–Ritz on `K` (whose products lose five or six digits on the kinked nodal
//! frames of a curved string) while judging convergence on the shift-invert operator:
//!
//! | case | before (previous build) | after |
//! |---|---|---|
//! | curved well, gravity 0, no WOB, 1150 m / 230 elements, 10 modes | "did not converge in 200 cycles (worst relative residual 2.7e-6 on mode 1)", 5.0 s | converges (Krylov), 0.07 s |
//! | vertical well, gravity 0, 600 m of drill pipe with tool joints, 10 modes | "did not converge in 200 cycles (worst relative residual 1.6e-6 on mode 1)", 7.4 s | converges (Krylov), 0.15 s |
//! | uniform tube, 95 elements (568 free dofs), 400 modes | "did not converge in 200 cycles (worst relative residual 4.4e-6 on mode 1)", 148 s | dense path: 0.08 s for the basis, 5.6 s for the command |
//!
//! (times of `drillstring modal` on the case, release build, shared 2-core machine.)
//! Each asserts convergence, the Sturm count at a finite shift, and the frequencies.

use crate::common;

use faer::linalg::solvers::Solve;
use faer::{Mat, Side};

/// The ascending eigenvalues of `(k, m)` by the dense computation of the header (`k`
/// positive definite: the cases are clamped at the top and unloaded).
fn dense_eigenvalues(analysis: &drillstring::Analysis) -> Vec<f64> {
    let k = analysis.system.stiffness.symmetric_part();
    let m = &analysis.system.mass;
    let n = k.size();
    let kd = Mat::<f64>::from_fn(n, n, |i, j| k.get(i, j));
    let md = Mat::<f64>::from_fn(n, n, |i, j| m.get(i, j));
    let l = md
        .llt(Side::Lower)
        .expect("M positive definite")
        .L()
        .to_owned();
    let x = kd.llt(Side::Lower).expect("K positive definite").solve(&l);
    let s = l.transpose() * &x;
    let s = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (s[(i, j)] + s[(j, i)]));
    let nu = s
        .self_adjoint_eigenvalues(Side::Lower)
        .expect("eigenvalues");
    let mut w2: Vec<f64> = nu.iter().map(|&v| 1.0 / v).collect();
    w2.sort_by(f64::total_cmp);
    w2
}

/// Runs the pipeline on `text` and checks the basis against the dense reference: the
/// asked eigenvalues within `tolerance`, the Sturm count at a finite shift equal to the
/// dense count below it. Returns the analysis.
fn check_against_dense(
    file: &str,
    text: &str,
    modes: usize,
    tolerance: f64,
) -> drillstring::Analysis {
    let analysis = common::analysis(file, text);
    let basis = &analysis.basis;
    assert!(
        basis.eigenvalues.len() >= modes,
        "{file}: {} modes",
        basis.eigenvalues.len()
    );
    assert!(
        basis.max_residual <= 1e-6,
        "{file}: residual {}",
        basis.max_residual
    );
    let dense = dense_eigenvalues(&analysis);
    let k_abs = analysis.system.stiffness.symmetric_part().abs();
    for (j, (&got, &want)) in basis.eigenvalues.iter().zip(&dense).take(modes).enumerate() {
        let phi: Vec<f64> = basis.vectors[j].iter().map(|v| v.abs()).collect();
        let rounding = 4.0 * f64::EPSILON * k_abs.bilinear(&phi, &phi);
        assert!(
            (got - want).abs() <= rounding + tolerance * want.abs(),
            "{file}: mode {}: {got:e} vs dense {want:e} (rounding bound {rounding:e})",
            j + 1
        );
    }
    let (shift, below) = basis.sturm;
    assert!(shift.is_finite(), "{file}: Sturm shift {shift}");
    assert_eq!(
        below,
        dense.iter().filter(|&&w| w < shift).count(),
        "{file}: Sturm count at {shift:e}"
    );
    assert!(
        below >= modes,
        "{file}: {below} eigenvalues below the Sturm shift"
    );
    analysis
}

const MATERIAL: &str = r#"
[materials.steel]
density = 7860.0
young_modulus = 2.1e11
poisson_ratio = 0.3

[loads]
gravity = 0.0
wob = 0.0
"#;

#[test]
fn curved_unloaded_string_of_230_elements() {
    let text = format!(
        r#"
name = "slack_curved"
[well]
stations = [[0.0, 0.0, 0.0], [100.0, 0.0, 0.0], [400.0, 60.0, 0.0], [700.0, 60.0, 90.0], [1200.0, 90.0, 90.0]]
[[well.sections]]
name = "hole"
bottom_md = 1200.0
diameter = 0.2159
friction = 0.3
{MATERIAL}
[[string]]
type = "pipe"
length = 1150.0
od = 0.127
id = 0.1086
elements = 230
[campbell]
speeds_rpm = [0.0]
modes = 10
"#
    );
    check_against_dense("slack_curved.toml", &text, 10, 1e-9);
}

#[test]
fn vertical_unloaded_drill_pipe_with_tool_joints() {
    let text = format!(
        r#"
name = "slack_vertical"
[well]
stations = [[0.0, 0.0, 0.0], [600.0, 0.0, 0.0]]
[[well.sections]]
name = "hole"
bottom_md = 600.0
diameter = 0.2159
friction = 0.3
{MATERIAL}
[[string]]
type = "bit"
length = 0.3
od = 0.2159
id = 0.0714
[[string]]
type = "drill_pipe"
length = 9.5
od = 0.127
id = 0.1086
elements = 5
tool_joint = {{ length = 0.3, od = 0.162, id = 0.095 }}
[campbell]
speeds_rpm = [0.0]
modes = 10
"#
    );
    check_against_dense("slack_vertical.toml", &text, 10, 1e-9);
}

#[test]
fn four_hundred_modes_of_a_568_dof_tube_and_the_clamped_pinned_closed_form() {
    let (od, id, length) = (0.127f64, 0.1086f64, 475.0f64);
    let text = format!(
        r#"
name = "many_modes"
[well]
stations = [[0.0, 0.0, 0.0], [500.0, 0.0, 0.0]]
[[well.sections]]
name = "hole"
bottom_md = 500.0
diameter = 0.2159
friction = 0.3
{MATERIAL}
[[string]]
type = "pipe"
length = {length}
od = {od}
id = {id}
elements = 95
[campbell]
speeds_rpm = [0.0]
modes = 400
"#
    );
    let analysis = check_against_dense("many_modes.toml", &text, 400, 1e-6);
    assert_eq!(analysis.model.dofs.free_count(), 568);
    // Clamped top, pinned bit (the default constraints), no axial force.
    let (ei, mass) = {
        let pi = std::f64::consts::PI;
        let i = pi / 64.0 * (od.powi(4) - id.powi(4));
        let a = pi / 4.0 * (od * od - id * id);
        (2.1e11 * i, 7860.0 * a)
    };
    let f = analysis.basis.frequencies_hz();
    for (n, beta_l) in [3.926602f64, 7.068583, 10.210176].into_iter().enumerate() {
        let exact =
            beta_l * beta_l / (length * length) * (ei / mass).sqrt() / (2.0 * std::f64::consts::PI);
        for copy in 0..2 {
            let got = f[2 * n + copy];
            assert!(
                (got - exact).abs() <= 1e-4 * exact,
                "lateral mode {} copy {copy}: {got} Hz vs {exact} Hz",
                n + 1
            );
        }
    }
}

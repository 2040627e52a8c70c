//! Helpers shared by the integration tests: building a case from TOML text, running the
//! pipeline (statics → `SystemMatrices` → `ModalBasis` → `ReducedSystem` → Campbell),
//! picking modes and tracks, the section properties of a round tube, and running the CLI
//! binary in a temporary directory. Each test file uses a subset (hence `dead_code`).
//! `heavy_column`: an independent solution of the hanging heavy column's buckling, the
//! reference of the critical WOB (it uses nothing of the crate); `jeffcott`: the Jeffcott
//! rotor of the forced-response tests. The harness of the input-error tests
//! ([`run_check`], [`expect_check_error`]) is here too.
#![allow(dead_code)]

pub mod heavy_column;
pub mod jeffcott;

use drillstring::campbell::Campbell;
use drillstring::case::Case;
use drillstring::modal::basis::ModalBasis;
use drillstring::modal::kind::ModeKind;
use drillstring::model::dofs::Kind;
use drillstring::statics::{self, StaticSolution};
use drillstring::{Analysis, Model};
use std::f64::consts::PI;
use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Workers of the Campbell sweep in the tests.
pub const THREADS: usize = 2;

/// Parses a case from its TOML `text`; `file` names it in error messages, relative paths
/// in it are resolved from the current directory.
pub fn case_from_toml(file: &str, text: &str) -> Case {
    Case::from_str_in(text, Path::new(file), Path::new(".")).expect("valid case")
}

/// The mesh and the static equilibrium of a case.
pub fn statics_of(file: &str, text: &str) -> (Model, StaticSolution) {
    let model = Model::new(case_from_toml(file, text)).expect("mesh");
    let st = statics::solve(&model.case, &model.mesh, &model.dofs).expect("converges");
    (model, st)
}

/// The pipeline up to the reduced system: statics, system matrices, modal basis, reduction.
pub fn analysis(file: &str, text: &str) -> Analysis {
    Analysis::new(case_from_toml(file, text)).expect("analysis")
}

/// The Campbell diagram over the case's speeds.
pub fn campbell(analysis: &Analysis) -> Campbell {
    analysis.campbell(THREADS).expect("campbell")
}

/// Positions in the basis (ascending frequency) of the modes of `kind`.
pub fn modes_of_kind(basis: &ModalBasis, kind: Kind) -> Vec<usize> {
    (0..basis.len())
        .filter(|&m| basis.kinds[m].kind == kind)
        .collect()
}

/// Frequencies (Hz, ascending) of the basis modes of `kind`.
pub fn frequencies_of_kind(basis: &ModalBasis, kind: Kind) -> Vec<f64> {
    let f = basis.frequencies_hz();
    modes_of_kind(basis, kind)
        .into_iter()
        .map(|m| f[m])
        .collect()
}

/// The three lowest frequencies (Hz) of the basis modes of `kind` on a mesh of `elements`
/// elements, each with all its energy in the dofs of that kind: `energy(mode) > 2 - 1e-9`
/// (`N_L` or `N_T` = 2, Eq. 20, for the axial or the torsional modes of a straight string).
pub fn three_lowest_pure_modes(
    basis: &ModalBasis,
    kind: Kind,
    energy: impl Fn(&ModeKind) -> f64,
    elements: usize,
) -> [f64; 3] {
    let f = basis.frequencies_hz();
    let indices = modes_of_kind(basis, kind);
    assert!(
        indices.len() >= 3,
        "{elements} elements: only {} {kind:?} modes among {} basis modes; ask more",
        indices.len(),
        basis.len()
    );
    for &m in &indices {
        assert!(
            energy(&basis.kinds[m]) > 2.0 - 1e-9,
            "mode {m}: {:?}",
            basis.kinds[m]
        );
    }
    println!(
        "N = {elements:3}: {kind:?} modes at basis positions {:?}",
        &indices[..3]
    );
    [f[indices[0]], f[indices[1]], f[indices[2]]]
}

/// The two tracks of a whirling pair: those within `tolerance × f0` of `f0` at the first
/// speed, as (forward, backward), the forward one being the higher at speed index
/// `order_at`.
pub fn pair_tracks(c: &Campbell, f0: f64, tolerance: f64, order_at: usize) -> (usize, usize) {
    let first = &c.speeds[0].modes;
    let tracks: Vec<usize> = (0..first.len())
        .filter(|&t| (first[t].frequency_hz - f0).abs() < tolerance * f0)
        .collect();
    assert_eq!(tracks.len(), 2, "the pair at {f0} Hz has two tracks");
    let at = &c.speeds[order_at].modes;
    if at[tracks[0]].frequency_hz > at[tracks[1]].frequency_hz {
        (tracks[0], tracks[1])
    } else {
        (tracks[1], tracks[0])
    }
}

/// `a / b - 1`.
pub fn relative_error(a: f64, b: f64) -> f64 {
    a / b - 1.0
}

/// Cross-section area of a round tube, `pi (re² - ri²)`.
pub fn tube_area(od: f64, id: f64) -> f64 {
    PI * ((0.5 * od).powi(2) - (0.5 * id).powi(2))
}

/// Second moment of area of a round tube, `pi (re⁴ - ri⁴) / 4`.
pub fn tube_inertia(od: f64, id: f64) -> f64 {
    PI * ((0.5 * od).powi(4) - (0.5 * id).powi(4)) / 4.0
}

/// Top clamped (all six dofs), bit free.
pub const CLAMPED_TOP: &str = r#"
[[constraints]]
at = "top"
dofs = ["u", "v", "w", "rx", "ry", "rz"]
"#;

/// Pinned ends: top u, v, w, rz held, bit u, v held (rotations free for bending).
pub const PINNED_ENDS: &str = r#"
[[constraints]]
at = "top"
dofs = ["u", "v", "w", "rz"]

[[constraints]]
at = "bit"
dofs = ["u", "v"]
"#;

/// A single uniform steel pipe in a straight vertical hole of the same length: no
/// gravity, no contact, hole friction 0. `loads` and `extra` are TOML lines added to the
/// `[loads]` table and after the constraints (further tables: `[fluid]`, `[campbell]`…).
pub struct StraightPipe<'a> {
    pub name: &'a str,
    pub length: f64,
    pub hole: f64,
    pub od: f64,
    pub id: f64,
    pub elements: usize,
    pub density: f64,
    pub young_modulus: f64,
    pub poisson_ratio: f64,
    pub shear_factor: f64,
    pub constraints: &'a str,
    pub loads: &'a str,
    pub extra: &'a str,
}

impl StraightPipe<'_> {
    /// Steel (7860 kg/m³, 2.1e11 Pa, 0.3, shear factor 0.9); the geometry, name and
    /// constraints are to be set.
    pub const STEEL: StraightPipe<'static> = StraightPipe {
        name: "",
        length: 0.0,
        hole: 0.0,
        od: 0.0,
        id: 0.0,
        elements: 0,
        density: 7860.0,
        young_modulus: 2.1e11,
        poisson_ratio: 0.3,
        shear_factor: 0.9,
        constraints: "",
        loads: "",
        extra: "",
    };

    /// The case file.
    pub fn toml(&self) -> String {
        let StraightPipe {
            name,
            length,
            hole,
            od,
            id,
            elements,
            density,
            young_modulus,
            poisson_ratio,
            shear_factor,
            constraints,
            loads,
            extra,
        } = self;
        format!(
            r#"
name = "{name}"

[well]
stations = [[0.0, 0.0, 0.0], [{length:?}, 0.0, 0.0]]

[[well.sections]]
bottom_md = {length:?}
diameter = {hole:?}
friction = 0.0

[materials.steel]
density = {density:?}
young_modulus = {young_modulus:?}
poisson_ratio = {poisson_ratio:?}
shear_factor = {shear_factor:?}

[contact]
enabled = false

[loads]
gravity = 0.0
{loads}

[[string]]
type = "pipe"
length = {length:?}
od = {od:?}
id = {id:?}
elements = {elements}
{constraints}
{extra}
"#
        )
    }
}

/// A fresh, unique, existing directory under the system's temporary directory.
pub fn temp_dir(label: &str) -> PathBuf {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0);
    let dir = std::env::temp_dir().join(format!(
        "drillstring-test-{}-{nanos}-{label}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// Runs the `drillstring` binary of this build with `args`, from the crate root (where
/// `cases/` is).
pub fn run_drillstring<S: AsRef<OsStr>>(args: impl IntoIterator<Item = S>) -> Output {
    Command::new(env!("CARGO_BIN_EXE_drillstring"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .expect("the drillstring binary runs")
}

/// Writes the case (and a survey, `survey.csv`) into a fresh directory and runs
/// `drillstring check` on it: the exit status and the standard error (never a panic).
pub fn run_check(name: &str, case: &str, survey: &str) -> (i32, String) {
    let dir = temp_dir(&format!("check_{name}"));
    let case_path = dir.join("case.toml");
    std::fs::write(&case_path, case).expect("write case");
    std::fs::write(dir.join("survey.csv"), survey).expect("write survey");
    let out = run_drillstring([OsStr::new("check"), case_path.as_os_str()]);
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(
        !stderr.contains("panicked"),
        "{name}: the program panicked: {stderr}"
    );
    (out.status.code().unwrap_or(-1), stderr)
}

/// [`run_check`] refuses the case: exit status 1, one line of standard error naming the
/// file (`case.toml`) and holding each of `words`.
pub fn expect_check_error(name: &str, case: &str, survey: &str, words: &[&str]) {
    let (code, stderr) = run_check(name, case, survey);
    assert_eq!(code, 1, "{name}: exit status {code}, stderr: {stderr}");
    assert!(
        stderr.contains("case.toml"),
        "{name}: the file is not named: {stderr}"
    );
    for w in words {
        assert!(stderr.contains(w), "{name}: '{w}' missing from: {stderr}");
    }
    assert_eq!(
        stderr.trim().lines().count(),
        1,
        "{name}: not one line: {stderr}"
    );
}

/// A fixed–free 1D wave problem (a rod in tension-compression, a shaft in torsion) of
/// length `length` and wave speed `wave_speed`, modelled by linear elements with
/// consistent mass (the headers of `axial_rod.rs` and `torsional_rod.rs`).
pub struct FixedFreeChain {
    pub length: f64,
    pub wave_speed: f64,
}

impl FixedFreeChain {
    /// The continuum: `f_n = (2n - 1) c / (4 L)`.
    pub fn continuum(&self, n: usize) -> f64 {
        (2 * n - 1) as f64 * self.wave_speed / (4.0 * self.length)
    }

    /// The exact eigenfrequency of the chain of `elements` linear elements:
    /// `f_n^h = (c / (2 pi h)) sqrt(6 (1 - cos theta_n) / (2 + cos theta_n))`,
    /// `theta_n = (2n - 1) pi / (2N)`.
    pub fn discrete(&self, n: usize, elements: usize) -> f64 {
        let h = self.length / elements as f64;
        let theta = (2 * n - 1) as f64 * PI / (2.0 * elements as f64);
        self.wave_speed / (2.0 * PI * h) * (6.0 * (1.0 - theta.cos()) / (2.0 + theta.cos())).sqrt()
    }

    /// The checks of both headers on the three lowest frequencies, `frequencies(N)` on N =
    /// 10, 20, 40, 80 elements: each within 1e-9 of the exact FE value and above the
    /// continuum (consistent mass and linear shapes), within 0.1 % of the continuum on 80
    /// elements, and the ratio of errors between N and 2N elements within 4 ± 0.05 (h²).
    pub fn assert_converges_as_h_squared(&self, frequencies: impl Fn(usize) -> [f64; 3]) {
        let meshes = [10usize, 20, 40, 80];
        let mut errors = Vec::new();
        for &elements in &meshes {
            let f = frequencies(elements);
            let mut e = [0.0; 3];
            for n in 1..=3 {
                let exact_fe = self.discrete(n, elements);
                assert!(
                    relative_error(f[n - 1], exact_fe).abs() < 1e-9,
                    "{elements} elements, n = {n}: {} Hz vs exact FE {} Hz",
                    f[n - 1],
                    exact_fe
                );
                e[n - 1] = relative_error(f[n - 1], self.continuum(n));
                println!(
                    "N = {elements:3}, n = {n}: f = {:10.4} Hz, continuum {:10.4} Hz, error \
                     {:+.3e} (against the exact FE value {:+.1e})",
                    f[n - 1],
                    self.continuum(n),
                    e[n - 1],
                    relative_error(f[n - 1], exact_fe)
                );
                // Consistent mass (inertia) and linear shapes: the FE frequency is above the
                // exact one.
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
}

/// The Campbell diagram's instability onset of `a` (rpm), checked to be a zero of the
/// growth rate by full solves of the reduced system 1e-3 rpm either side of it: every
/// non-rigid root stable below, one unstable above (`label` names the run in messages).
#[allow(dead_code)]
pub fn checked_onset(a: &Analysis, label: &str) -> f64 {
    let c = a.campbell(THREADS).expect("campbell");
    let onset = c.instability_onset_rpm().expect("an unstable range");
    println!("{label}: onset {onset:.6} rpm");
    assert_eq!(
        unstable_roots(a, onset - 1e-3),
        0,
        "{label}: unstable below {onset}"
    );
    assert!(
        unstable_roots(a, onset + 1e-3) > 0,
        "{label}: stable above {onset}"
    );
    onset
}

/// The unstable non-rigid roots of `a`'s reduced system at `rpm`, by a full solve.
#[allow(dead_code)]
pub fn unstable_roots(a: &Analysis, rpm: f64) -> usize {
    drillstring::campbell::solve_speed(&a.reduced, &a.basis.energy, rpm)
        .expect("solve")
        .modes
        .iter()
        .filter(|m| !m.rigid && !m.stable())
        .count()
}

/// The critical speeds of `file` with its speed grid `original` replaced by `grid`,
/// each one checked on its line by its own numbers and by a dense solve at its speed.
pub fn critical_speeds_on_a_grid(
    file: &str,
    original: &str,
    grid: &str,
) -> Vec<drillstring::campbell::CriticalSpeed> {
    let text = std::fs::read_to_string(file).expect("case file");
    assert!(text.contains(original), "{file}: no {original}");
    let text = text.replace(original, grid);
    // Relative paths in the case (a survey file) are the case's directory's.
    let dir = Path::new(file).parent().unwrap_or(Path::new("."));
    let case = Case::from_str_in(&text, Path::new(file), dir).expect("valid case");
    let a = Analysis::new(case).expect("analysis");
    let c = a.campbell(THREADS).expect("campbell");
    assert!(
        !c.critical_speeds.is_empty(),
        "{file}, {grid}: no critical speed"
    );
    for x in &c.critical_speeds {
        let line = x.order * x.speed_rpm / 60.0;
        assert!(
            (x.frequency_hz - line).abs() < 1e-9 * x.frequency_hz,
            "{file}, {grid}: track {} at {} rpm has f = {} Hz, the line {line} Hz",
            x.track,
            x.speed_rpm,
            x.frequency_hz
        );
        let dense = drillstring::campbell::solve_speed(&a.reduced, &a.basis.energy, x.speed_rpm)
            .expect("solve");
        let nearest = dense
            .modes
            .iter()
            .filter(|m| !m.rigid)
            .map(|m| (m.frequency_hz - x.frequency_hz).abs())
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest < 1e-8 * x.frequency_hz,
            "{file}, {grid}: no root of f = {} Hz at {} rpm (nearest {nearest:e} off)",
            x.frequency_hz,
            x.speed_rpm
        );
    }
    c.critical_speeds
}

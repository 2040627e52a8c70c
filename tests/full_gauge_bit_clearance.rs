//! # A full-gauge bit one rounding under the hole is a full-gauge bit
//!
//! **Reference.** MODEL.md §3 (outer fluid, Eq. 12–13): "an element as wide as the hole (a
//! full-gauge bit or stabilizer blade) has no annulus and gets no outer-fluid terms". The
//! annulus formulas diverge as the radial gap `h` closes: the added mass
//! `m_a = rho_f pi Rfi² (Rfi² + Rfe²) / (Rfe² − Rfi²)` as `1/h`, and Chen, Wambsganss &
//! Jendrzejczyk's viscous damping `∝ (1 + g³) / (1 − g²)²`, `g = Rfi / Rfe`, as `1/h²`.
//! Found in session 7: the paper S well's bit has the hole's diameter (0.2159 m); written
//! one rounding smaller (0.21589999999999998, a 1.4e-17 m radial gap) its viscous damping
//! was of order 1e30 and the Campbell diagram said "buckled at rest" (unstable from 0 rpm);
//! with a 5e-8 m gap the onset moved to 5.30 rpm. The test for "fills the hole" was exact
//! for the damping and 1e-9 relative for the added mass.
//!
//! **Goal.** One test for both (`fe::element::fills_hole`: a radial gap below 1e-5 of the
//! hole radius, 1 µm here), so that the results are continuous in the bit's diameter:
//! the paper S well with its bit at the hole's diameter, one rounding under it, and 1e-7 m
//! under it (all three fill the hole), and 2e-6 m and 2e-4 m under it (an annulus of 1 and
//! 100 µm), has the same instability onset and the same first critical speed.
//!
//! **Tolerance.** 1e-5 rpm on the onset (the refinement's final bracket: a change of the
//! contact clearance at the node above the bit of 1e-17 m moves the last regula falsi
//! iterate inside it) for the three that fill the hole; 1e-3 rpm for the two with an
//! annulus (a 0.3 m bit whose node is held on the axis: its annular fluid hardly moves a
//! mode). Measured: 5.008102, 5.008102, 5.008099; 5.008036 and 5.007838 rpm; the first
//! critical speed 1.062544 rpm (1.062531 and 1.062493 with the annulus)
//! (`cargo test --release --test full_gauge_bit_clearance -- --nocapture`).

mod common;

use common::{analysis, THREADS};

const HOLE: &str = "od = 0.2159                           # full gauge:";

/// The paper S well with its bit's OD `od` (m): onset and the first critical speed (rpm).
fn run(od: f64) -> (f64, f64) {
    let file = "cases/paper_s_well.toml";
    let text = std::fs::read_to_string(file).expect("case");
    assert!(text.contains(HOLE), "the bit line changed");
    let text = text
        .replace(HOLE, &format!("od = {od:?} # full gauge:"))
        .replace("survey = \"", "survey = \"cases/");
    let a = analysis(file, &text);
    let c = a.campbell(THREADS).expect("campbell");
    assert!(!c.buckled_at_rest, "od {od:?}: buckled at rest");
    let onset = c.instability_onset_rpm().expect("unstable");
    let first = c
        .critical_speeds
        .iter()
        .map(|s| s.speed_rpm)
        .fold(f64::INFINITY, f64::min);
    println!("od {od:?}: onset {onset:.6} rpm, first critical speed {first:.6} rpm");
    (onset, first)
}

#[test]
fn the_campbell_diagram_is_continuous_in_the_bit_diameter() {
    let hole = 0.2159_f64;
    let (onset, first) = run(hole);
    for (od, tolerance) in [
        (f64::from_bits(hole.to_bits() - 1), 1e-5),
        (hole - 1e-7, 1e-5),
        (hole - 2e-6, 1e-3),
        (hole - 2e-4, 1e-3),
    ] {
        let (o, f) = run(od);
        assert!(
            (o - onset).abs() < tolerance,
            "od {od:?}: onset {o} against {onset}"
        );
        assert!(
            (f - first).abs() < 1e-3,
            "od {od:?}: critical {f} against {first}"
        );
    }
}

//! An instability window narrower than the speed grid is still found.
//!
//! Reference problem: the paper's 3D well (MODEL.md §11). Its lowest backward whirl is
//! pushed down by the outer fluid until its frequency touches zero near 38 rpm; there the
//! conjugate pair becomes two real roots and one is positive (divergence) over a window of
//! about 0.65 rpm, while every speed of the case's 10 rpm grid (30, 40 rpm) is stable.
//!
//! Goal: the onset reported from the 10 rpm grid equals the onset found on a 1 rpm grid
//! (where the window is bracketed by grid points and refined directly). Both are refined
//! to a thousandth of their bracket, so they agree to 1e-2 rpm; the window's end too.

use drillstring::case::Case;
use drillstring::Analysis;
use std::path::Path;

fn onset(step: f64) -> (f64, f64) {
    let mut case = Case::from_file(Path::new("cases/paper_3d_well.toml")).expect("case");
    case.campbell.speeds_rpm = (0..=((60.0 / step).round() as usize))
        .map(|k| step * k as f64)
        .collect();
    let analysis = Analysis::new(case).expect("analysis");
    let c = analysis.campbell(2).expect("campbell");
    let first = c
        .instabilities
        .iter()
        .min_by(|a, b| a.from_rpm.total_cmp(&b.from_rpm))
        .expect("an unstable range below 60 rpm");
    (first.from_rpm, first.to_rpm)
}

#[test]
fn a_divergence_window_between_grid_speeds_is_found() {
    let (fine_from, fine_to) = onset(1.0);
    let (coarse_from, coarse_to) = onset(10.0);
    println!("1 rpm grid: {fine_from:.4}-{fine_to:.4} rpm; 10 rpm grid: {coarse_from:.4}-{coarse_to:.4} rpm");
    // The window lies strictly between the coarse grid speeds 30 and 40 rpm.
    assert!(fine_from > 30.0 && fine_to < 40.0, "{fine_from} {fine_to}");
    assert!(
        (coarse_from - fine_from).abs() < 1e-2,
        "{coarse_from} vs {fine_from}"
    );
    assert!(
        (coarse_to - fine_to).abs() < 1e-2,
        "{coarse_to} vs {fine_to}"
    );
}

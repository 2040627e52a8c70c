//! # Past buckling where Newton finds no straight equilibrium: the buckled search still runs
//!
//! **Reference.** Issue 13 (Newton: "a buckled string ... must at least be reported as
//! 'the straight equilibrium is unstable', not as a residual") and issue 14 (a buckled
//! string is well-posed); robustness seed 226 of the 500-case suite
//! (`tests/cases/horizontal_past_buckling_seed226.toml`): a 2030 m well, vertical to the
//! KOP at 1250 m, built at 8.8 deg/30 m to 90 deg at 1556.8 m, horizontal to TD; a 5 in
//! aluminium drill pipe (ID 0.1086 m, E = 73 GPa, 2780 kg/m3, no mud) on a 42 m steel
//! BHA; WOB 28.6 kN, rotating (friction circumferential, no axial drag). Before the fix
//! Newton stalled at a relative residual of 3.4e-4 (994 iterations) and the case failed
//! with "did not converge".
//!
//! **Why it is past buckling** (closed forms, computed below from the case's numbers):
//! rotating, the axial force changes only by the weight's axial component, so the
//! compression at the KOP is the WOB less the build section's weight along it,
//! `F_kop = WOB - w R` (the horizontal part adds nothing, `R = 307 m / (pi/2)` the build
//! radius, `w = rho A g` of the pipe): about 10.5 kN. Above the KOP the pipe is vertical;
//! Lubinski's critical compression at the foot of a heavy vertical column,
//! `1.94 (EI w^2)^(1/3)`, is about 3.0 kN. The vertical pipe just above the KOP is
//! therefore buckled, and a straight equilibrium there is unstable.
//!
//! **Goal.** The statics returns the buckled equilibrium in contact with the wall: stable
//! (no negative eigenvalue of its tangent), converged (relative residual within the
//! documented 1e-7), buckled over the vertical pipe just above the KOP, where its
//! compression is above Lubinski's critical; below the buckled range its axial force is the
//! closed form's within 2 % (measured -1.1 % and -0.6 %: the stiff string's bending and the
//! helix's end above); the critical WOB is not invented from a tangent that is no equilibrium, and
//! says why.

use crate::common;

use common::case_from_toml;
use drillstring::Run;
use std::f64::consts::PI;

const FILE: &str = "tests/cases/horizontal_past_buckling_seed226.toml";

#[test]
fn the_buckled_search_runs_when_newton_finds_no_straight_equilibrium() {
    // The closed forms.
    let (od, id, e, rho, g) = (0.127_f64, 0.1086_f64, 73e9, 2780.0, 9.81);
    let area = PI / 4.0 * (od * od - id * id);
    let inertia = PI / 64.0 * (od.powi(4) - id.powi(4));
    let w = rho * area * g;
    let radius = (1556.82 - 1250.0) / (PI / 2.0);
    let wob = 28_600.0;
    let f_kop = wob - w * radius;
    let lubinski = 1.94 * (e * inertia * w * w).cbrt();
    println!("F_kop {f_kop:.0} N, Lubinski {lubinski:.0} N");
    assert!(
        f_kop > 2.0 * lubinski,
        "the reference case is past buckling"
    );

    let text = std::fs::read_to_string(FILE).expect("case file");
    let mut run = Run::new(case_from_toml(FILE, &text)).expect("model");
    let st = run.statics().expect("the buckled case is solved").clone();
    let buckling = run.buckling.clone().expect("buckling stage");
    let stability = &st.stability;
    assert!(
        !stability.straight_found,
        "Newton found a straight equilibrium"
    );
    assert!(stability.buckled, "not buckled");
    assert_eq!(stability.search_failure, None);
    assert_eq!(
        stability.negative,
        Some(0),
        "the buckled equilibrium is unstable"
    );
    assert!(st.residual <= 1e-7, "relative residual {}", st.residual);

    // Buckled over the vertical pipe just above the KOP.
    let ranges = &buckling.buckled_ranges;
    println!("buckled ranges {ranges:?}");
    // The helix ends within half its local pitch `2π sqrt(2 EI / F_kop)` (29 m) above the
    // KOP: the range spans the elements whose contact point swings or turns (issue 25).
    let half_pitch = PI * (2.0 * e * inertia / f_kop).sqrt();
    assert!(
        ranges
            .iter()
            .any(|r| r.0 < 1200.0 && r.1 > 1250.0 - half_pitch),
        "no buckled range just above the KOP: {ranges:?}"
    );

    // The axial force against the closed form `F(s) = WOB - w R (1 - sin I(s))` in the
    // build below the buckled range (in it, the friction of the rotating helix has an
    // axial part the closed form leaves out: the compression there is up to 10 % lower),
    // and above Lubinski's critical compression at the KOP, as the closed form says.
    let mesh = &run.model.mesh;
    let force_at = |md: f64| {
        let e = mesh
            .elements
            .iter()
            .position(|el| el.md_top <= md && md <= el.md_bottom)
            .expect("an element at that MD");
        -st.axial_force[e]
    };
    for md in [1500.0, 1530.0] {
        let inclination = (md - 1250.0) / radius;
        let closed = wob - w * radius * (1.0 - inclination.sin());
        let computed = force_at(md);
        println!("compression at MD {md} m: {computed:.0} N (closed form {closed:.0} N)");
        assert!(
            (computed - closed).abs() < 0.02 * closed,
            "compression at MD {md} m: {computed} N, closed form {closed} N"
        );
    }
    let at_kop = force_at(1250.0);
    println!("compression at the KOP: {at_kop:.0} N (closed form {f_kop:.0} N)");
    assert!(at_kop > 2.0 * lubinski, "compression at the KOP {at_kop} N");

    // No critical WOB from the start's tangent, and a reason.
    let critical = &buckling.critical;
    assert_eq!(critical.value, None);
    let reason = critical.reason.as_deref().unwrap_or("");
    assert!(reason.contains("no straight equilibrium"), "{reason}");
}

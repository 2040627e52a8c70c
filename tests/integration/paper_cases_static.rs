//! # Static equilibrium of the paper's two wells
//!
//! **Source.** The paper's test case (`reference/paper.txt`, Sect. 4), as reconstructed
//! in MODEL.md §11 and written in `cases/paper_s_well.toml` and `cases/paper_3d_well.toml`:
//! 2000 m string (PDC bit, two stabilizers, 20 collars, 200 joints of 5 in drill pipe),
//! 1811 elements, in the 2D S well and in the 3D build-and-turn well, WOB 49050 N,
//! TOB 4905 N.m, mud 1200 kg/m³, contact kc 1e7 N/m, lambda 7e7 1/m.
//! The paper gives no static numbers to compare with (only "contact forces largest in the
//! curved parts"), so the expected values are those of the exact statics of a rod under
//! its bit loads and its weight, plus the torque-and-drag balance (Johancsik et al.,
//! SPE 11380, 1984) for the torque.
//!
//! **Goal.** The robustness deliverable of MODEL.md §6 on the real problem: both wells
//! converge with and without friction, with physically consistent results:
//! - the contact law is respected: no node penetrates the wall by more than its own
//!   elastic indentation `normal_force / kc` (the regularized stop is `kc G` in contact);
//! - contacts exist in the curved sections (build and drop of the S well; the
//!   build-and-turn of the 3D well);
//! - friction changes the torque but not the axial force (the static friction of Eq. 15 is
//!   tangential, around the wall: a rotating string has no axial drag in this model);
//! - the bit element carries `-WOB` and `-TOB`;
//! - the hook load is the buoyed weight projected on the vertical minus WOB.
//!
//! **Sketch.**
//!
//! ```text
//!   S well:   0 |-- vertical --| 300 (build 3°/30 m) 600 |-- hold 30° --| 1100
//!             (drop 2°/30 m) 1550 |-- vertical --| 2000      casings to 300 m, 1200 m
//!   3D well:  0 |-- vertical --| 200 (build 3°/30 m + turn to azimuth 90°) 800
//!             |-- hold 60° East --| 2000                      casings to 200 m, 900 m
//!   string (both): surface ### clamped ... drill pipe ... collars, string stabilizer
//!             (gauge u = v = 0), collars, near-bit stabilizer (u = v = 0), bit (u = v = 0)
//! ```
//!
//! **Boundary conditions.** The paper's: six dofs of the surface node; `u, v` of the bit
//! node and of the two gauge nodes.
//!
//! **Expected numbers and tolerances.**
//! - Convergence (`statics::solve` returns `Ok`) in the four runs; iterations, residual and
//!   lambda continuation stages are printed.
//! - Contact law: for every node, `gap - normal_force / kc < 1e-6 m`, and < 1e-8 m at the
//!   nodes with a clearance of 1 mm or more. With `f = Kc(G) G + kc/(pi² lambda)` and
//!   `Kc -> kc` for `lambda G >> 1`, a node in contact has `G = f / kc` up to
//!   `1/(pi² lambda)` ~ 1.4e-9 m; a node off the wall has `G < 0`. The exception is the
//!   node at the top of the full-gauge bit, whose clearance is zero: the contact law's
//!   taper near the axis (`src/fe/contact.rs`: zero force below `r1 = j/4`,
//!   `j = max(j0, 20 µm)`) leaves it a dead zone of 5 µm, where it sits with a gap but no
//!   force (measured: 4.8e-7 m); hence the looser bound on all nodes. The largest
//!   penetration (~ 4e-4 m = 4 kN / kc) is printed with the largest `normal_force / kc`.
//! - Contacts in the curved sections: at least one contact node in each (S well: MD 300–600
//!   and 1100–1550; 3D well: MD 200–800).
//! - Axial force with and without friction: every element within 1e-3 of the largest
//!   axial force (the hook load). Friction enters the axial balance only through the
//!   change of frame at the chord kinks (a tangential nodal force in the upper element's
//!   frame has a component `~ kink angle` along the lower element: 3°/30 m over a 1.9 m
//!   element is 3e-3 rad) and through the slightly different normal forces
//!   (`1/sqrt(1 + mu²)`), so the difference is of order `mu N × 3e-3` per contact node:
//!   newtons against 100 kN.
//! - Bit element: `F0 = -WOB + q t_z l / 2` to 1e-9 relative (half the bit's own axial
//!   weight sits on the bit node with WOB; q = 2130 N/m, l = 0.3 m: 320 N at most, so
//!   `F0 = -WOB` within 0.7 %); `T0 = -TOB` to 1e-8 (the bit node has no friction torque,
//!   its u and v being held, so the bit element carries TOB alone).
//! - Hook load. With no axial drag, the tension at the top is the sum of the axial
//!   components of the buoyed weight minus WOB, `sum_e q_e (TVD_bottom - TVD_top) - WOB`
//!   (the contact forces are perpendicular to the string); the check is 0.5 %. The
//!   remainder (measured: 0.10 % on the S well, 0.12–0.13 % on the 3D well, where the bit
//!   is at 60°) is what the linear model puts along the string at the chord kinks (a
//!   contact force is written in the frame of the upper chord, so it has a component
//!   `~ f × kink angle` along the lower one) and through the lateral reactions at the
//!   gauge nodes and the bit; it was not split further. Coarser bounds, which hold
//!   whatever the contacts do: `W_b cos(I_max) - WOB <= hook load <= W_b - WOB`, with
//!   `W_b = sum q_e l_e` and `I_max` the largest inclination (30° or 60°).
//!
//! **Measured** at the time of writing (`cargo test --release --test integration paper_cases_static:: --
//! --nocapture`; iteration counts move as the solver is tuned):
//!
//! | well, friction | iterations | residual | contacts | max gap | hook load | surface torque |
//! |---|---|---|---|---|---|---|
//! | S, off  | 22–34 | 9.7e-10 | 310 | 4.048e-4 m | 529350 N | 4905.00 N.m |
//! | S, on   | 35–54 | 9.5e-10 | 310 | 3.968e-4 m | 529350 N | 11881.97 N.m |
//! | 3D, off | 49–56 | 4.9e-10 | 815 | 4.055e-4 m | 331591 N | 4905.00 N.m |
//! | 3D, on  | 46–52 | 4.8e-10 | 811 | 4.013e-4 m | 331576 N | 15746.92 N.m |
//!
//! Contact nodes in the curved sections: S well 94 in the build and 64 in the drop (both
//! friction settings); 3D well 156 (154 with friction) in the build-and-turn.
//! No lambda continuation was needed; each solve takes 0.1–0.3 s. Largest normal force
//! 4.05 kN (S well at MD 579 m, the end of the build; 3D well at MD 208.7 m, just below
//! the kick-off and the shoe of casing 1). Hook load / (projected weight − WOB) = 0.99901
//! (S) and 0.99877 / 0.99872 (3D). Bit element `F0` = −48730.46 N (S) and −48890.23 N
//! (3D), `T0` = −4905 N.m. Friction changes the axial force by at most 0.24 N (S) and
//! 15.4 N (3D, at the casing-1 shoe, MD 207 m): 4.5e-7 and 4.7e-5 of the hook load; it adds
//! 6976.97 N.m (S) and 10841.92 N.m (3D) of torque, equal to the friction torques.

use drillstring::{case::Case, statics, Model};
use std::path::Path;

struct Run {
    model: Model,
    st: statics::StaticSolution,
}

fn solve(file: &str, friction: bool) -> Run {
    let mut case = Case::from_file(Path::new(file)).expect("valid case");
    case.statics.friction = friction;
    let model = Model::new(case).expect("mesh");
    let t = std::time::Instant::now();
    let st = match statics::solve(&model.case, &model.mesh, &model.dofs) {
        Ok(st) => st,
        Err(e) => panic!("{file}, friction {friction}: {e}"),
    };
    println!(
        "{file}, friction {friction}: {} nodes, {} iterations, residual {:.3e}, lambda \
         stages {:?}, {:.2} s; {} contact nodes, max penetration {:.4e} m, hook load {:.1} N, \
         surface torque {:.2} N.m",
        model.mesh.nodes.len(),
        st.iterations,
        st.residual,
        st.lambda_stages,
        t.elapsed().as_secs_f64(),
        st.contact_count(),
        st.max_penetration,
        st.hook_load,
        st.surface_torque
    );
    Run { model, st }
}

/// The checks of one run; `curved` lists the MD ranges of the curved sections.
fn check_run(run: &Run, curved: &[(f64, f64)]) {
    let (model, st) = (&run.model, &run.st);
    let case = &model.case;
    let mesh = &model.mesh;
    let kc = case.contact.stiffness;
    let (wob, tob) = (case.loads.wob, case.loads.tob);
    assert!(st.residual < 1e-7);

    // Contact law: penetration of the order of the elastic indentation.
    let mut worst_excess = f64::NEG_INFINITY;
    let mut largest_indentation: f64 = 0.0;
    let mut largest_force = (0.0, 0usize);
    for (k, c) in st.contacts.iter().enumerate() {
        if !st.contact_candidates[k] {
            continue;
        }
        worst_excess = worst_excess.max(c.gap - c.normal_force / kc);
        largest_indentation = largest_indentation.max(c.normal_force / kc);
        if c.normal_force > largest_force.0 {
            largest_force = (c.normal_force, k);
        }
    }
    println!(
        "  largest gap - f/kc = {worst_excess:.3e} m; largest penetration {:.4e} m, largest \
         f/kc {largest_indentation:.4e} m; largest normal force {:.1} N at node {} (MD {:.1} m)",
        st.max_penetration, largest_force.0, largest_force.1, mesh.nodes[largest_force.1].md
    );
    assert!(worst_excess < 1e-6);
    let excess_with_clearance = st
        .contacts
        .iter()
        .enumerate()
        .filter(|&(k, _)| st.contact_candidates[k] && mesh.nodes[k].clearance >= 1e-3)
        .map(|(_, c)| c.gap - c.normal_force / kc)
        .fold(f64::NEG_INFINITY, f64::max);
    println!("  largest gap - f/kc at nodes with clearance >= 1 mm: {excess_with_clearance:.3e} m");
    assert!(excess_with_clearance < 1e-8);
    assert!(st.max_penetration <= largest_indentation + 1e-6);

    // Contacts in every curved section.
    for &(from, to) in curved {
        let n = (0..mesh.nodes.len())
            .filter(|&k| {
                let md = mesh.nodes[k].md;
                md >= from && md <= to && st.contacts[k].gap > 0.0
            })
            .count();
        println!("  contact nodes in MD {from}-{to} m: {n}");
        assert!(n > 0, "no contact in the curved section MD {from}-{to} m");
    }

    // The bit element carries -WOB and -TOB.
    let e = mesh.elements.len() - 1;
    let el = &mesh.elements[e];
    let q = statics::buoyed_weight(case, &el.section);
    let expected = -wob + 0.5 * q * el.frame[2][2] * el.length;
    println!(
        "  bit element: F0 {:.4} N (-WOB + q t_z l/2 = {expected:.4} N), T0 {:.6} N.m",
        st.axial_force[e], st.torque[e]
    );
    assert!((st.axial_force[e] - expected).abs() < 1e-9 * wob);
    assert!((st.axial_force[e] + wob).abs() < 0.007 * wob);
    assert!((st.torque[e] + tob).abs() < 1e-8 * tob);

    // Hook load: buoyed weight projected on the vertical, minus WOB.
    let mut projected = 0.0;
    let mut total = 0.0;
    for el in &mesh.elements {
        let q = statics::buoyed_weight(case, &el.section);
        projected += q * (mesh.nodes[el.bottom].position[2] - mesh.nodes[el.top].position[2]);
        total += q * el.length;
    }
    let max_inc = mesh
        .elements
        .iter()
        .map(|el| el.frame[2][2].clamp(-1.0, 1.0).acos())
        .fold(0.0f64, f64::max);
    let estimate = projected - wob;
    println!(
        "  hook load {:.1} N; buoyed weight {total:.1} N, projected on TVD {projected:.1} N, \
         minus WOB {estimate:.1} N (ratio {:.5}); I_max {:.2} deg",
        st.hook_load,
        st.hook_load / estimate,
        max_inc.to_degrees()
    );
    assert!((st.hook_load / estimate - 1.0).abs() < 0.005);
    assert!(st.hook_load <= total - wob);
    assert!(st.hook_load >= total * max_inc.cos() - wob);
}

/// Both friction settings of one case, and the comparison of their axial forces.
fn check_case(file: &str, curved: &[(f64, f64)]) {
    let without = solve(file, false);
    check_run(&without, curved);
    let with = solve(file, true);
    check_run(&with, curved);

    // Friction changes the torque, not the axial force.
    let scale = without
        .st
        .axial_force
        .iter()
        .fold(0.0f64, |a, f| a.max(f.abs()));
    let (mut worst, mut at) = (0.0f64, 0usize);
    for (e, (a, b)) in with
        .st
        .axial_force
        .iter()
        .zip(&without.st.axial_force)
        .enumerate()
    {
        if (a - b).abs() > worst {
            worst = (a - b).abs();
            at = e;
        }
    }
    let tob = with.model.case.loads.tob;
    let friction_sum: f64 = with.st.contacts.iter().map(|c| c.friction_torque).sum();
    println!(
        "{file}: largest axial force change from friction {worst:.3} N at element {at} (MD \
         {:.1} m), {:.3e} of the largest axial force {scale:.1} N; surface torque {:.2} N.m \
         without friction, {:.2} N.m with (TOB + {:.2}, friction torques {:.2})",
        with.model.mesh.elements[at].md_top,
        worst / scale,
        without.st.surface_torque,
        with.st.surface_torque,
        with.st.surface_torque - tob,
        friction_sum.abs()
    );
    assert!(worst < 1e-3 * scale);
    assert!((without.st.surface_torque - tob).abs() < 1e-8 * tob);
    assert!(
        with.st.surface_torque > tob * 1.05,
        "friction must add torque"
    );
    assert!((with.st.surface_torque - tob - friction_sum.abs()).abs() < 1e-6 * friction_sum.abs());
}

#[test]
fn s_well_static_equilibrium() {
    check_case(
        "cases/paper_s_well.toml",
        &[(300.0, 600.0), (1100.0, 1550.0)],
    );
}

#[test]
fn three_d_well_static_equilibrium() {
    check_case("cases/paper_3d_well.toml", &[(200.0, 800.0)]);
}

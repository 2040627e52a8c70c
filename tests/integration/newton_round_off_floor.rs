//! # Newton on strings with no wall: the residual's round-off floor
//!
//! **Source.** Rounding-error analysis of a matrix-vector product (Higham, *Accuracy and
//! Stability of Numerical Algorithms*, 2nd ed., SIAM 2002, §3.1 and §3.6): the computed
//! `K d - F` of a band row of `m = 2b + 1` terms is in error by up to `gamma_m |K| |d|`,
//! statistically `sqrt(m) eps |K| |d|`, and `d` itself holds only `eps` of each
//! component, so no iterate has a computed residual below about `eps || |K| |d| ||`.
//! The normwise backward error (Rigal and Gaches, 1967) is then of rounding size: the
//! iterate is the exact equilibrium of data perturbed by a few ulps.
//!
//! **Goal.** Issue 13, Newton item: with `[contact] enabled = false` a string in an
//! inclined hole sags laterally by metres to kilometres (nothing holds it but its
//! bending stiffness and tension), `|K| |d|` is ten to twelve decades above the loads, and
//! the residual stalls at 1e-7–1e-3 of `|F_s|` however long Newton runs (before this
//! fix: 200 iterations and an error, with the residual fluctuating at 0.2–1.0 of
//! `eps || |K| |d| ||`). The statics accept an equilibrium whose residual is at that floor
//! and has stopped decreasing; on well-scaled cases (the paper's wells with contacts) the
//! floor is below 1e-7 and the acceptance is unchanged.
//!
//! **Cases.** The paper's S well (`cases/paper_s_well.toml`, 1811 elements) with contact
//! disabled, with and without tension stiffening; robustness seeds 21 (slant well, BHA on
//! supports) and 37 (build-and-turn well, WOB at 90 % of critical) in `tests/cases/`.
//!
//! **Expected.**
//! - Each converges, in at most 10 Newton iterations (measured 4, 2, 4, 7; before: no
//!   convergence in 200).
//! - Its reported floor is above 1e-7 (these are the cases the fixed acceptance could
//!   not pass) and its residual is at most the floor.
//! - The paper's S well with contacts keeps a floor below 1e-7 (measured 1.9e-8) and a
//!   residual below 1e-7: the acceptance there is the documented one.

use drillstring::case::Case;
use drillstring::statics::{self, StaticSolution};
use drillstring::Model;
use std::path::Path;

/// The statics of a case given as text, its relative paths (the survey) resolved from
/// the folder of `file`.
fn statics_of(file: &str, text: &str) -> StaticSolution {
    let path = Path::new(file);
    let dir = path.parent().unwrap_or(Path::new("."));
    let model = Model::new(Case::from_str_in(text, path, dir).expect("valid case")).expect("mesh");
    statics::solve(&model.case, &model.mesh, &model.dofs).expect("converges")
}

fn converges_at_the_floor(file: &str, text: &str) {
    let st = statics_of(file, text);
    println!(
        "{file}: {} iterations, residual {:.2e}, round-off floor {:.2e}",
        st.iterations, st.residual, st.residual_floor
    );
    assert!(st.iterations <= 10, "{file}: {} iterations", st.iterations);
    assert!(
        st.residual_floor > 1e-7,
        "{file}: floor {:e}",
        st.residual_floor
    );
    assert!(
        st.residual <= st.residual_floor,
        "{file}: residual {:e} above the floor {:e}",
        st.residual,
        st.residual_floor
    );
}

fn paper_s_well() -> String {
    std::fs::read_to_string("cases/paper_s_well.toml").expect("case file")
}

fn without_contact(text: &str) -> String {
    text.replace("[contact]\n", "[contact]\nenabled = false\n")
}

#[test]
fn s_well_without_contact_converges_at_the_floor() {
    converges_at_the_floor("cases/paper_s_well.toml", &without_contact(&paper_s_well()));
}

#[test]
fn s_well_without_contact_or_tension_stiffening_converges_at_the_floor() {
    let text = without_contact(&paper_s_well())
        .replace("tension_stiffening = true ", "tension_stiffening = false");
    assert!(text.contains("tension_stiffening = false"));
    converges_at_the_floor("cases/paper_s_well.toml", &text);
}

#[test]
fn slant_bha_without_contact_converges_at_the_floor() {
    let file = "tests/cases/slant_bha_no_contact.toml";
    converges_at_the_floor(file, &std::fs::read_to_string(file).expect("case file"));
}

#[test]
fn build_turn_near_critical_wob_without_contact_converges_at_the_floor() {
    let file = "tests/cases/build_turn_near_critical_wob_no_contact.toml";
    converges_at_the_floor(file, &std::fs::read_to_string(file).expect("case file"));
}

#[test]
fn s_well_with_contacts_keeps_the_fixed_acceptance() {
    let st = statics_of("cases/paper_s_well.toml", &paper_s_well());
    assert!(st.residual_floor < 1e-7, "floor {:e}", st.residual_floor);
    assert!(st.residual < 1e-7, "residual {:e}", st.residual);
}

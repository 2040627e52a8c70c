//! Bad forced-response input: every mistake in `[[excitations]]` or `[response]` is one
//! line naming the file and the key, never a panic or a silently changed value.
//!
//! Reference: the contract of `docs/case-format.md` (the `[[excitations]]` and
//! `[response]` keys) and of `shared/CASE_FORMAT.md` (messages name the file and key).
//! The case is parsed and meshed in the library (the CLI turns the same error into its
//! one line and exit status 1, as `tests/integration/bad_input.rs` checks for the other keys).

use drillstring::case::{Case, ConstraintAt, ExcitationKind, ResponseModel};
use drillstring::Model;
use std::path::Path;

const BASE: &str = r#"
name = "response input"
[well]
stations = [[0.0, 0.0, 0.0], [100.0, 0.0, 0.0]]
[[well.sections]]
bottom_md = 100.0
diameter = 0.3
friction = 0.2
[materials.steel]
density = 7860.0
young_modulus = 2.1e11
poisson_ratio = 0.3
[[string]]
type = "collar"
length = 50.0
od = 0.16
id = 0.07
elements = 10
"#;

/// The error message of the case with `extra` appended (parsed, then meshed).
fn error_of(extra: &str) -> String {
    let text = format!("{BASE}\n{extra}");
    match Case::from_str_in(&text, Path::new("resp.toml"), Path::new(".")) {
        Err(e) => e.to_string(),
        Ok(case) => match Model::new(case) {
            Err(e) => e.to_string(),
            Ok(_) => panic!("accepted: {extra}"),
        },
    }
}

fn assert_names(extra: &str, words: &[&str]) {
    let message = error_of(extra);
    assert!(message.starts_with("resp.toml: "), "{message}");
    assert!(!message.contains('\n'), "one line: {message}");
    for w in words {
        assert!(message.contains(w), "'{w}' not in: {message}");
    }
}

#[test]
fn a_valid_response_input_has_the_documented_defaults() {
    let text = format!(
        "{BASE}\n[[excitations]]\nkind = \"unbalance\"\nat = 45.0\nmass_eccentricity = 0.05\n\
         [[excitations]]\nkind = \"bit_lateral\"\norder = -3\namplitude = 2000.0\nphase_deg = 30.0\n\
         [response]\nprobes = [10.0]\n"
    );
    let case = Case::from_str_in(&text, Path::new("resp.toml"), Path::new(".")).expect("valid");
    let (u, l) = (&case.excitations[0], &case.excitations[1]);
    assert_eq!(
        (u.kind, u.at, u.order, u.amplitude),
        (ExcitationKind::Unbalance, ConstraintAt::Md(45.0), 1.0, 0.05)
    );
    assert_eq!(u.name, "unbalance");
    assert_eq!(
        (l.kind, l.at, l.order, l.phase_deg),
        (ExcitationKind::Lateral, ConstraintAt::Bit, -3.0, 30.0)
    );
    assert_eq!(case.response.stress_limit, 1e8);
    assert_eq!(case.response.growth_rate_limit, 0.0);
    assert_eq!(case.response.model, ResponseModel::Full);
    assert_eq!(case.response.probes, vec![10.0]);
}

#[test]
fn each_mistake_is_one_line_naming_the_key() {
    assert_names(
        "[[excitations]]\nkind = \"whirl\"\namplitude = 1.0",
        &["excitations[1].kind", "whirl"],
    );
    assert_names(
        "[[excitations]]\nkind = \"bit_axial\"",
        &["excitations[1].amplitude", "missing"],
    );
    assert_names(
        "[[excitations]]\nkind = \"unbalance\"",
        &["excitations[1].mass_eccentricity", "missing"],
    );
    assert_names(
        "[[excitations]]\nkind = \"unbalance\"\namplitude = 3.0",
        &["excitations[1].amplitude", "mass_eccentricity"],
    );
    assert_names(
        "[[excitations]]\nkind = \"bit_axial\"\namplitude = 3.0\nmass_eccentricity = 1.0",
        &["excitations[1].mass_eccentricity"],
    );
    assert_names(
        "[[excitations]]\nkind = \"bit_axial\"\namplitude = -3.0",
        &["excitations[1].amplitude", "positive"],
    );
    assert_names(
        "[[excitations]]\nkind = \"bit_lateral\"\norder = 0\namplitude = 3.0",
        &["excitations[1].order", "non-zero"],
    );
    assert_names(
        "[[excitations]]\nkind = \"bit_axial\"\norder = -1\namplitude = 3.0",
        &["excitations[1].order", "positive"],
    );
    assert_names(
        "[[excitations]]\nkind = \"bit_torsional\"\namplitude = 3.0\nat = \"middle\"",
        &["excitations[1].at", "middle"],
    );
    assert_names(
        "[[excitations]]\nkind = \"bit_lateral\"\namplitude = 3.0\nat = 80.0",
        &["excitations[1] 'bit_lateral'.at", "beyond the string"],
    );
    assert_names(
        "[[excitations]]\nname = \"a\"\nkind = \"bit_axial\"\namplitude = 3.0\n[[excitations]]\nname = \"a\"\nkind = \"bit_torsional\"\namplitude = 3.0",
        &["excitations[2].name", "two excitations"],
    );
    assert_names(
        "[[excitations]]\nkind = \"bit_axial\"\namplitude = 3.0\nfrequency = 2.0",
        &["frequency"],
    );
    assert_names(
        "[response]\nprobes = [1.0]",
        &["response", "no [[excitations]]"],
    );
    let one = "[[excitations]]\nkind = \"bit_axial\"\namplitude = 3.0\n";
    assert_names(
        &format!("{one}[response]\nprobes = [70.0]"),
        &["response.probes[1]", "beyond the string"],
    );
    assert_names(
        &format!("{one}[response]\nprobes = [-1.0]"),
        &["response.probes[1]"],
    );
    assert_names(
        &format!("{one}[response]\nstress_limit = 0.0"),
        &["response.stress_limit", "positive"],
    );
    assert_names(
        &format!("{one}[response]\ngrowth_rate_limit = -0.1"),
        &["response.growth_rate_limit"],
    );
    assert_names(
        &format!("{one}[response]\nmodel = \"modal\""),
        &["response.model", "modal"],
    );
}

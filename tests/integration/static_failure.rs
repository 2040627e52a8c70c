//! A static solve that cannot converge is reported as such, and nothing is written as if
//! it were a result.
//!
//! Reference: the issue's contract for non-convergence ("exit 1 with the reason and the
//! worst nodes; never write unconverged results as results") and CASE_FORMAT.md (exit
//! status 1 when a solver fails, message naming the node).
//!
//! Problem: the paper's S well (MODEL.md §11) allowed a single Newton iteration
//! (`[static] max_iterations = 1`): the contact set of 310 nodes cannot be found in one
//! step, so every continuation stage stops at its limit. The CLI must exit 1 with one
//! line that says "did not converge", names the worst nodes with their MD, and write no
//! static_nodes.csv / static_elements.csv / summary.json.

use crate::common;

#[test]
fn one_newton_iteration_is_not_enough_and_says_so() {
    let dir = common::temp_dir("static_failure");
    let text = std::fs::read_to_string("cases/paper_s_well.toml").expect("case");
    let text = text
        .replace("max_iterations = 200", "max_iterations = 1")
        .replace(
            "survey = \"paper_s_well_survey.csv\"",
            &format!(
                "survey = \"{}\"",
                std::fs::canonicalize("cases/paper_s_well_survey.csv")
                    .expect("survey")
                    .display()
            ),
        );
    assert!(
        text.contains("max_iterations = 1"),
        "the case sets max_iterations"
    );
    let case = dir.join("one_iteration.toml");
    std::fs::write(&case, text).expect("write case");
    let out_dir = dir.join("out");
    let out = common::run_drillstring([
        std::ffi::OsStr::new("static"),
        case.as_os_str(),
        std::ffi::OsStr::new("-o"),
        out_dir.as_os_str(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("did not converge"), "{stderr}");
    assert!(stderr.contains("worst nodes: node "), "{stderr}");
    assert!(stderr.contains("MD "), "{stderr}");
    assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
    for name in ["static_nodes.csv", "static_elements.csv", "summary.json"] {
        assert!(!out_dir.join(name).exists(), "{name} was written");
    }
}

/// With contact disabled there is no contact law to continue on: a solve that does not
/// converge says so, names the iterations run in all, and mentions no lambda stage
/// (issue 13, item 3: the message spoke of a lambda continuation stage that does not
/// apply). The paper's S well with `[contact] enabled = false` and a single Newton
/// iteration (tension stiffening makes the problem nonlinear, so one is not enough).
#[test]
fn without_contact_the_message_has_no_lambda_stage() {
    let text = std::fs::read_to_string("cases/paper_s_well.toml").expect("case");
    let survey = std::fs::canonicalize("cases/paper_s_well_survey.csv").expect("survey");
    let text = text
        .replace("max_iterations = 200", "max_iterations = 1")
        .replace("[contact]\n", "[contact]\nenabled = false\n")
        .replace(
            "survey = \"paper_s_well_survey.csv\"",
            &format!("survey = \"{}\"", survey.display()),
        );
    assert!(text.contains("enabled = false") && text.contains("max_iterations = 1"));
    let case = common::case_from_toml("no_contact.toml", &text);
    let model = drillstring::Model::new(case).expect("model");
    let e = drillstring::statics::solve(&model.case, &model.mesh, &model.dofs)
        .expect_err("one iteration does not converge");
    let message = e.to_string();
    assert!(message.contains("did not converge"), "{message}");
    assert!(message.contains("contact disabled"), "{message}");
    assert!(
        message.contains("after 1 Newton iterations in all"),
        "{message}"
    );
    assert!(!message.contains("lambda"), "{message}");
}

//! # `[simulate] top` and `bit`: input errors
//!
//! **Reference.** The contract of `docs/case-format.md` (`[simulate]`, keys `top`, `bit`,
//! `friction.ratio`) and docs/stick-slip.md: `check` refuses a bad value with one line
//! naming the key; what only the run can judge (the bit mode against the static
//! equilibrium, the static WOB against the wear flats' force) stops `simulate` with one
//! line naming the key, never a panic.
//!
//! **Case.** `common::jeffcott` (on bottom by default) with a `[simulate]` table, each test
//! changing one key.

use crate::common::{self, expect_check_error, jeffcott};
use std::ffi::OsStr;

fn case(simulate: &str) -> String {
    jeffcott::case_text(
        "stick_slip_bad_input",
        2,
        0.0,
        &format!(
            "[simulate]\nduration = 0.1\ntime_step = 1e-3\noutput_interval = 1e-2\n{simulate}\n"
        ),
    )
}

const BIT: &str = "radius = 0.108, blades = 4, epsilon = 60e6, zeta = 0.6, sigma = 60e6, wear_length = 0.011, mu = 0.6, gamma = 1.0";

#[test]
fn check_refuses_bad_top_and_bit_values_naming_the_key() {
    let good = format!(
        "speed_rpm = 100.0\ntop = {{ mode = \"pi\", inertia = 10.0, kp = 1.0, ki = 2.0 }}\nbit = {{ mode = \"wob\", {BIT} }}"
    );
    let (code, stderr) = common::run_check("stick_slip_good", &case(&good), "");
    assert_eq!(code, 0, "{stderr}");
    for (name, text, words) in [
        (
            "top mode",
            "speed_rpm = 100.0\ntop = { mode = \"torque\" }".to_string(),
            &["simulate.top.mode"][..],
        ),
        (
            "pi without ki",
            "speed_rpm = 100.0\ntop = { mode = \"pi\", inertia = 10.0, kp = 1.0 }".to_string(),
            &["simulate.top.ki", "required"][..],
        ),
        (
            "gain with speed",
            "speed_rpm = 100.0\ntop = { mode = \"speed\", kp = 1.0 }".to_string(),
            &["simulate.top.kp"][..],
        ),
        (
            "two set-points",
            "speed_rpm = 100.0\ntop = { mode = \"pi\", inertia = 1.0, kp = 1.0, ki = 1.0, speed_rpm = 50.0 }".to_string(),
            &["simulate.top.speed_rpm", "both"][..],
        ),
        (
            "bit mode",
            "speed_rpm = 100.0\nbit = { mode = \"drill\" }".to_string(),
            &["simulate.bit.mode"][..],
        ),
        (
            "rop without rop",
            format!("speed_rpm = 100.0\nbit = {{ mode = \"rop\", {BIT} }}"),
            &["simulate.bit.rop", "required"][..],
        ),
        (
            "law key missing",
            "speed_rpm = 100.0\nbit = { mode = \"wob\", radius = 0.1 }".to_string(),
            &["simulate.bit.blades", "required"][..],
        ),
        (
            "blades",
            format!("speed_rpm = 100.0\nbit = {{ mode = \"wob\", {} }}", BIT.replace("blades = 4", "blades = 2.5")),
            &["simulate.bit.blades", "whole"][..],
        ),
        (
            "ratio",
            "speed_rpm = 100.0\nfriction = { ratio = 1.5 }".to_string(),
            &["simulate.friction.ratio"][..],
        ),
    ] {
        expect_check_error(name, &case(&text), "", words);
    }
}

#[test]
fn simulate_refuses_a_bit_mode_the_statics_do_not_allow() {
    for (name, text, word) in [
        (
            "off bottom on bottom",
            "speed_rpm = 100.0\nbit = { mode = \"off_bottom\" }".to_string(),
            "simulate.bit.mode",
        ),
        (
            "at rest on bottom",
            format!("speed_rpm = 0.0\nbit = {{ mode = \"wob\", {BIT} }}"),
            "simulate.speed_rpm",
        ),
    ] {
        let dir = common::temp_dir(&format!("stick_slip_{}", name.replace(' ', "_")));
        let path = dir.join("case.toml");
        std::fs::write(&path, case(&text)).expect("write");
        let out = common::run_drillstring([
            OsStr::new("simulate"),
            path.as_os_str(),
            OsStr::new("-o"),
            dir.join("out").as_os_str(),
        ]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!stderr.contains("panicked"), "{name}: {stderr}");
        assert_ne!(out.status.code(), Some(0), "{name}: must fail");
        assert!(stderr.contains(word), "{name}: {stderr}");
    }
}

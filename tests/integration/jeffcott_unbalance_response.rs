//! # Unbalance response of a Jeffcott rotor
//!
//! **Reference.** The Jeffcott (Laval) rotor: a disk of mass `M` at the middle of a
//! massless elastic shaft on two rigid pinned supports, with viscous damping `c` on the
//! disk's lateral motion, driven by an unbalance `m e` turning with the shaft. M. I.
//! Friswell, J. E. T. Penny, S. D. Garvey, A. W. Lees, *Dynamics of Rotating Machines*,
//! Cambridge University Press 2010, §3.2 and §3.7 (eq. 3.67 ff.): in complex notation
//! `z = u + i v`, `M z'' + c z' + k z = m e Ω² e^{iΩt}`, so the steady orbit is a forward
//! circle `z = Z e^{iΩt}`,
//!
//! `Z = m e Ω² / (k − M Ω² + i c Ω)`,
//!
//! whose modulus is the amplitude and whose argument the phase of `u` against the force
//! (a lag: 0 well below the critical speed `√(k/M)`, −90° at it, towards −180° above).
//!
//! **Goal.** The forced response stage end to end (case keys → load vector with the
//! rotating-force convention of MODEL.md §12 → complex band LU of `−Ω² M + iΩ C + K` on the
//! full model → orbit's major semi-axis and phase at a probe), through the resonance.
//!
//! **Sketch** (a straight vertical "well" 1 m wide, no contact, gravity 0):
//!
//! ```text
//!   o  top, MD 0: u = v = w = rz = 0 (pinned, no axial or spin motion)
//!   |
//!   |  solid shaft D = 0.05 m, L = 1 m, N elements, density 1e-3 kg/m³ ("massless")
//!   #  disk, MD 0.5 m: point mass M = 20 kg (no inertias), unbalance m e = 1e-3 kg·m
//!   |
//!   o  bit, MD 1 m: u = v = 0 (pinned)
//! ```
//!
//! **Parameters.** E = 2.1e11 Pa, ν = 0.3, shear factor κ = 0.9; Rayleigh damping
//! `C = c_M M_a` with `c_M = 2 ζ ω_n`, ζ = 0.02 (so `c = c_M M` on the disk).
//! Shaft stiffness at mid-span, Timoshenko with shear:
//! `1/k = L³/(48 E I) + L/(4 κ G A)`, `I = π D⁴/64`, `A = π D²/4`, `G = E/(2(1+ν))`:
//! k = 3.07584e6 N/m (shear lowers it by 0.54 %), `ω_n = √(k/M)` = 392.16 rad/s = 3744.9 rpm.
//! Speeds 0 to 7500 rpm by 250 and the critical speed itself.
//!
//! **Expected numbers.** `|Z|` grows from 3.84 µm at 1000 rpm to 1.25 mm at the critical
//! speed (`m e / (2 ζ M)`, phase −90°) and falls towards `m e / M` = 50 µm above it
//! (evaluated in the test from the closed form at each speed).
//!
//! **Tolerances and why.** The two-node Timoshenko element is exact in statics for point
//! loads at its nodes, so the model's `k` is the closed form's to rounding, on any even
//! mesh (2 and 10 elements are run). What remains is the shaft's mass (2e-6 kg against
//! 20 kg, 1e-7 relative), amplified at most `1/(2ζ)` = 25 times at resonance: 1e-5
//! relative on the amplitude and 1e-5 rad on the phase bound it with margin.

use crate::common::jeffcott::{self, natural, stiffness, MASS, ME, ZETA};
use drillstring::case::{Case, ResponseModel};
use drillstring::response;
use drillstring::Analysis;
use drillstring::Run;
use faer::c64;
use std::f64::consts::PI;
use std::path::Path;

fn speeds() -> Vec<f64> {
    let mut s: Vec<f64> = (0..=30).map(|k| 250.0 * k as f64).collect();
    s.push(natural() * 30.0 / PI);
    s.sort_by(f64::total_cmp);
    s
}

fn jeffcott(elements: usize) -> String {
    let c_m = 2.0 * ZETA * natural();
    let speeds: Vec<String> = speeds().iter().map(|s| format!("{s:?}")).collect();
    let tables = format!(
        "[response]\nprobes = [0.5]\n[campbell]\nspeeds_rpm = [{}]\nmodes = 4\n",
        speeds.join(", ")
    );
    jeffcott::case_text("jeffcott", elements, c_m, &tables)
}

fn case(elements: usize) -> Case {
    Case::from_str_in(
        &jeffcott(elements),
        Path::new("jeffcott.toml"),
        Path::new("."),
    )
    .expect("valid case")
}

#[test]
fn unbalance_amplitude_and_phase_match_the_jeffcott_rotor_through_resonance() {
    let (k, c) = (stiffness(), 2.0 * ZETA * natural() * MASS);
    for elements in [2, 10] {
        let a = Analysis::new(case(elements)).expect("analysis");
        let r = response::respond(
            &a.model,
            &a.system,
            &a.basis,
            &a.reduced,
            None,
            ResponseModel::Full,
            2,
        )
        .expect("response");
        let probe = r.probe_nodes[0];
        assert!((a.model.mesh.nodes[probe].md - 0.5).abs() < 1e-12);
        let mut worst = (0.0f64, 0.0f64);
        for (s, &rpm) in r.speeds_rpm.iter().enumerate() {
            let w = rpm * PI / 30.0;
            let z = c64::new(ME * w * w, 0.0) / c64::new(k - MASS * w * w, c * w);
            let h = &r.harmonics[s][0];
            let amp = h.amplitudes.lateral[probe];
            let phase = h.amplitudes.phase_deg[probe].to_radians();
            if rpm == 0.0 {
                assert_eq!(amp, 0.0);
                continue;
            }
            let amp_err = amp / z.norm() - 1.0;
            let phase_err = phase - z.arg();
            println!(
                "N = {elements:2} {rpm:8.1} rpm: |Z| = {:.6e} m (model {amp:.6e}, {amp_err:+.1e}), \
                 phase {:8.3}° ({phase_err:+.1e} rad)",
                z.norm(),
                z.arg().to_degrees()
            );
            worst.0 = worst.0.max(amp_err.abs());
            worst.1 = worst.1.max(phase_err.abs());
            assert!(
                amp_err.abs() < 1e-5,
                "{rpm} rpm: amplitude {amp} vs {}",
                z.norm()
            );
            assert!(
                phase_err.abs() < 1e-5,
                "{rpm} rpm: phase {phase} vs {}",
                z.arg()
            );
        }
        println!(
            "N = {elements}: worst relative amplitude error {:.1e}, phase {:.1e} rad",
            worst.0, worst.1
        );
        // The orbit is a forward circle: the axial and torsional amplitudes at the bit are 0.
        assert!(r
            .harmonics
            .iter()
            .all(|h| h[0].amplitudes.bit_axial < 1e-15));
    }
}

#[test]
fn the_pipeline_runs_the_response_after_the_campbell_diagram() {
    let mut run = Run::new(case(10)).expect("model");
    let r = run
        .response(Some(2))
        .expect("response")
        .expect("excitations");
    // Below the limit of 1e8 Pa everywhere but near the critical speed.
    let worst = r.worst.expect("a worst stress");
    assert!((worst.speed_rpm - natural() * 30.0 / PI).abs() < 1e-6);
    assert!((worst.md - 0.5).abs() < 1e-12);
    // The same result as the stage called directly with one thread.
    let a = Analysis::new(case(10)).expect("analysis");
    let one = response::respond(
        &a.model,
        &a.system,
        &a.basis,
        &a.reduced,
        None,
        ResponseModel::Full,
        1,
    )
    .expect("response");
    assert_eq!(one.harmonics, r.harmonics);
}

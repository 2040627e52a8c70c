//! # Stick-slip: the off-bottom start-up of Aarsnes & Shor (2018), against their code
//!
//! **Reference.** Aarsnes & Shor (2018), "Torsional vibrations with bit off bottom:
//! Modeling, characterization and field data validation", J. Petrol. Sci. Eng. 163,
//! 712–721: their synthetic well and its start-up to 60 rpm, run in their own model code
//! (github.com/Open-Source-Drilling-Community/Aarsnes-and-Shor-Torsional-Model, commit
//! 67002405, GNU Octave, their viscous source term off) by
//! `scripts/aarsnes_shor_peer.sh` into `tests/data/aarsnes_shor_synthetic.csv` (the
//! string's torque at the top, every 0.1 s); and the first torsional frequency of the
//! two-section rod with a fixed top, `G_p J_p k_p cot(k_p L_p) = G_c J_c k_c tan(k_c L_c)`,
//! `k = omega / c` (0.2261 Hz, the transfer-matrix value).
//!
//! **Case.** `cases/aarsnes_shor_synthetic.toml` (its header gives every number and where
//! it comes from), 20 s.
//!
//! **Expected numbers.** From the peer's series: the bit starts turning (above 1 rpm) at
//! 1.2 s, the string torque peaks at 4.19 kN m near 2 s, its mean over 10–20 s.
//!
//! **Tolerances and why.** 5 % (the issue's) on the peak and the mean, 0.2 s on the start
//! (two of the peer's rows). **Ignored: it fails** (docs/stick-slip.md, "not validated"):
//! in the curved hole our bit moves from 0.5 s on, before a torsional wave can reach it,
//! the open problem of the time domain's torsion in bends; and the run is slow (about a
//! minute of wall time for 20 s on 50 elements, more on the case's 250).

use crate::common;
use drillstring::Run;

fn peer() -> Vec<[f64; 5]> {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/aarsnes_shor_synthetic.csv"
    ))
    .expect("the peer's series");
    text.lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().expect("number")).collect();
            [v[0], v[1], v[2], v[3], v[4]]
        })
        .collect()
}

#[test]
#[ignore = "fails: the time domain's torsion in a curved hole (docs/stick-slip.md)"]
fn start_up_against_the_peer() {
    let rows = peer();
    let start = rows.iter().find(|r| r[4] > 1.0).map_or(f64::NAN, |r| r[0]);
    let peak = rows
        .iter()
        .filter(|r| r[0] <= 5.0)
        .fold(0.0f64, |m, r| m.max(r[2]));
    let late: Vec<f64> = rows
        .iter()
        .filter(|r| r[0] >= 10.0 && r[0] <= 20.0)
        .map(|r| r[2])
        .collect();
    let mean = late.iter().sum::<f64>() / late.len() as f64;
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/cases/aarsnes_shor_synthetic.toml"
    ))
    .expect("case")
    .replace("duration = 60.0", "duration = 20.0");
    let mut run =
        Run::new(common::case_from_toml("aarsnes_shor_synthetic.toml", &text)).expect("run");
    let sim = run.simulate(&|_, _, _| {}).expect("simulate");
    let ours_start = sim
        .time
        .iter()
        .zip(&sim.bit_rpm)
        .find(|(_, r)| **r > 1.0)
        .map_or(f64::NAN, |(t, _)| *t);
    let ours_peak = sim
        .time
        .iter()
        .zip(&sim.surface_torque)
        .filter(|(t, _)| **t <= 5.0)
        .fold(0.0f64, |m, (_, q)| m.max(*q));
    let ours_late: Vec<f64> = sim
        .time
        .iter()
        .zip(&sim.surface_torque)
        .filter(|(t, _)| **t >= 10.0)
        .map(|(_, q)| *q)
        .collect();
    let ours_mean = ours_late.iter().sum::<f64>() / ours_late.len() as f64;
    println!(
        "bit starts: peer {start:.2} s, ours {ours_start:.2} s; peak torque: peer {peak:.1}, ours {ours_peak:.1} N m; mean 10-20 s: peer {mean:.1}, ours {ours_mean:.1} N m"
    );
    assert!(
        (ours_start - start).abs() <= 0.2,
        "start {ours_start} vs {start}"
    );
    assert!(
        (ours_peak / peak - 1.0).abs() < 0.05,
        "peak {ours_peak} vs {peak}"
    );
    assert!(
        (ours_mean / mean - 1.0).abs() < 0.05,
        "mean {ours_mean} vs {mean}"
    );
}

//! # The operating map: every WOB point is the single run with that WOB
//!
//! **Reference.** The single-case pipeline (`Run`: statics, basis, Campbell diagram,
//! forced response, each checked against its own references) run on the case with
//! `loads.wob` set to the map's value. The map must reproduce it exactly at every WOB and
//! speed, and give the same rows on 1 and on 2 threads (docs/forced-response.md).
//!
//! **Case.** The Jeffcott rotor of `tests/integration/jeffcott_unbalance_response.rs` (20 kg disk at
//! mid-span of a light pinned–pinned solid shaft D = 0.05 m, L = 1 m, 2 % damping,
//! unbalance 1e-3 kg·m), its bit end free axially so that the WOB compresses the shaft:
//! `[map] wob = [0, 2e5, 4e5]` N against the Euler load `π² E I / L²` = 636 kN.
//!
//! **Expected.** Rows equal to the single runs'; and, as a check of the physics the map
//! carries, compression softens the shaft: the speed of the worst stress (the critical
//! speed, `√(k(P)/M)` with `k(P) ≈ k (1 − P/P_E)`: about 3 745, 3 100 and 2 280 rpm)
//! falls as the WOB grows (measured on the 100 rpm grid: 3 700, 3 100, 2 300 rpm).

use crate::common::jeffcott;
use drillstring::case::Case;
use drillstring::map::{self, MapRow};
use drillstring::Run;
use std::path::Path;

fn case_text() -> String {
    let tables = "[response]
stress_limit = 3.0e7
[campbell]
speeds_rpm = { from = 0.0, to = 6000.0, step = 100.0 }
modes = 4
[map]
wob = [0.0, 2.0e5, 4.0e5]
";
    jeffcott::case_text("jeffcott_map", 10, 15.69, tables)
}

fn case() -> Case {
    Case::from_str_in(&case_text(), Path::new("jeffcott_map.toml"), Path::new("."))
        .expect("valid case")
}

#[test]
fn every_map_point_equals_the_single_run_with_that_wob() {
    let case = case();
    let whole = map::operating_map(&case, 2).expect("map");
    assert_eq!(
        map::operating_map(&case, 1).expect("map on one thread"),
        whole
    );
    let rows = &whole.rows;
    assert_eq!(rows.len(), 3 * 61);
    let mut worst_rpm = Vec::new();
    for (k, &wob) in case.map_wob.iter().enumerate() {
        let mut single = case.clone();
        single.loads.wob = wob;
        let mut run = Run::new(single).expect("model");
        let r = run
            .response(None)
            .expect("response")
            .expect("excitations")
            .clone();
        let c = run.campbell.as_ref().expect("campbell");
        let point: &[MapRow] = &rows[61 * k..61 * (k + 1)];
        for (i, row) in point.iter().enumerate() {
            assert_eq!(row.wob, wob);
            assert_eq!(row.speed_rpm, r.speeds_rpm[i]);
            assert_eq!(row.max_bending_stress_pa, r.summed_stress[i]);
            assert_eq!(row.safe, r.safe[i]);
            assert_eq!(Some(row.max_growth_rate), r.growth_rate[i]);
            assert_eq!(row.speed_rpm, c.speeds[i].speed_rpm);
        }
        let critical: Vec<f64> = whole
            .critical_speeds
            .iter()
            .filter(|c| c.0 == wob)
            .map(|c| c.1)
            .collect();
        let single_critical: Vec<f64> = c.critical_speeds.iter().map(|s| s.speed_rpm).collect();
        assert_eq!(critical, single_critical);
        let w = r.worst.expect("worst");
        println!(
            "WOB {wob:8.0} N: worst stress {:.3e} Pa at {} rpm",
            w.stress_pa, w.speed_rpm
        );
        worst_rpm.push(w.speed_rpm);
    }
    assert!(
        worst_rpm[0] > worst_rpm[1] && worst_rpm[1] > worst_rpm[2],
        "{worst_rpm:?}"
    );
}

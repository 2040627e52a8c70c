//! The static solves of a set of rig operations started cold (each from the string on the
//! axis) and warm (from an earlier operation's solution of the same friction angle,
//! `torque_drag::WarmStarts`, as `torque_drag::analyse` does): seconds, Newton iterations
//! and the hook loads of both (docs/torque-drag.md, "Cost").
//!
//! `cargo bench --bench td_warm_start -- [CASE]` (default `cases/horizontal_td.toml`).

use drillstring::torque_drag::{case_for, solve_operation_from, WarmStarts};
use drillstring::Model;
use std::path::Path;
use std::time::Instant;

fn main() {
    let file = std::env::args()
        .skip(1)
        .find(|a| !a.starts_with('-'))
        .unwrap_or_else(|| "cases/horizontal_td.toml".into());
    let model = match Model::from_file(Path::new(&file)) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("{file}: {e}");
            std::process::exit(1);
        }
    };
    println!("{file}: {} elements", model.mesh.elements.len());
    let operations = model.case.statics.operations.clone();
    let mut totals = [0.0; 2];
    for (k, warm_start) in [false, true].into_iter().enumerate() {
        let mut warm = WarmStarts::default();
        for &op in &operations {
            let case = case_for(&model.case, op);
            let clock = Instant::now();
            let start = if warm_start {
                warm.start(&case, &model.mesh)
            } else {
                None
            };
            let started = start.is_some();
            let result = solve_operation_from(&case, &model.mesh, start);
            let seconds = clock.elapsed().as_secs_f64();
            totals[k] += seconds;
            match result {
                Ok(st) => {
                    println!(
                        "{:>5} {:<22} {seconds:7.2} s {:5} iterations, hook load {:.3} kN",
                        if started { "warm" } else { "cold" },
                        op.name(),
                        st.iterations,
                        st.hook_load / 1e3
                    );
                    warm.keep(&case, &model.mesh, &st);
                }
                Err(e) => println!(
                    "{:>5} {:<22} {seconds:7.2} s failed: {e}",
                    if started { "warm" } else { "cold" },
                    op.name()
                ),
            }
        }
    }
    println!(
        "total: every solve cold {:.2} s, warm starts {:.2} s",
        totals[0], totals[1]
    );
}

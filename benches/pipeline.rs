//! Benchmark of the pipeline stages (`cargo bench`): the paper's S well at several mesh
//! densities (500 → 20 000 elements), the Campbell sweep at 10 and 100 modes, and a
//! 10 km string. Prints a Markdown table; each figure is the minimum of a few runs on one
//! thread of the sweep (statics, assembly and the basis are sequential anyway).

use drillstring::basis::{ModalBasis, SystemMatrices};
use drillstring::campbell::{self, ReducedSystem};
use drillstring::case::{Case, Section, Station};
use drillstring::{statics, Model};
use std::path::Path;
use std::time::Instant;

fn paper_case() -> Case {
    Case::from_file(Path::new("cases/paper_s_well.toml")).expect("cases/paper_s_well.toml")
}

struct Times {
    elements: usize,
    dofs: usize,
    static_s: f64,
    iterations: usize,
    basis_s: f64,
    campbell_s: f64,
}

fn min_of<T>(runs: usize, mut f: impl FnMut() -> (f64, T)) -> (f64, T) {
    let mut best = f();
    for _ in 1..runs {
        let r = f();
        if r.0 < best.0 {
            best = r;
        }
    }
    best
}

fn run(case: Case, runs: usize, threads: usize) -> Times {
    let model = Model::new(case).expect("model");
    let (static_s, st) = min_of(runs, || {
        let t = Instant::now();
        let st = statics::solve(&model.case, &model.mesh, &model.dofs).expect("static");
        (t.elapsed().as_secs_f64(), st)
    });
    let (basis_s, (system, basis)) = min_of(runs, || {
        let t = Instant::now();
        let system = SystemMatrices::new(&model, &st);
        let basis = ModalBasis::new(&model, &system).expect("basis");
        (t.elapsed().as_secs_f64(), (system, basis))
    });
    let (campbell_s, _) = min_of(runs, || {
        let t = Instant::now();
        let reduced = ReducedSystem::new(&model, &system, &basis);
        let c =
            campbell::campbell(&model, &reduced, &basis, threads, &|_, _| {}).expect("campbell");
        (t.elapsed().as_secs_f64(), c.speeds.len())
    });
    Times {
        elements: model.mesh.elements.len(),
        dofs: model.dofs.free_count(),
        static_s,
        iterations: st.iterations,
        basis_s,
        campbell_s,
    }
}

fn ten_km_case() -> Case {
    let mut case = paper_case();
    case.name = "10 km build-and-hold".into();
    let station = |md: f64, inc: f64| Station {
        md,
        inc_deg: inc,
        azi_deg: 0.0,
    };
    case.stations = vec![
        station(0.0, 0.0),
        station(1000.0, 0.0),
        station(1600.0, 40.0),
        station(10000.0, 40.0),
    ];
    case.sections = vec![
        Section {
            name: "casing".into(),
            bottom_md: 2500.0,
            diameter: 0.2224,
            friction: 0.2,
        },
        Section {
            name: "open hole".into(),
            bottom_md: 10000.0,
            diameter: 0.2159,
            friction: 0.3,
        },
    ];
    case
}

fn main() {
    // `cargo bench` passes --bench; ignore arguments.
    let threads = 1;
    println!("| case | elements | free dofs | static (s) | Newton iterations | assembly + 10-mode basis (s) | Campbell 10 modes x 61 speeds (s) |");
    println!("|---|---|---|---|---|---|---|");
    {
        // The S well drilled only to 1000 m (casing 2 to its end), 1 element per body.
        let mut case = paper_case();
        case.sections.truncate(2);
        if let Some(last) = case.sections.last_mut() {
            last.bottom_md = 1000.0;
        }
        if let Some(dp) = case.components.last_mut() {
            dp.elements = 1;
        }
        let t = run(case, 3, threads);
        println!(
            "| S well drilled to 1000 m, 1 element per pipe body | {} | {} | {:.4} | {} | {:.4} | {:.4} |",
            t.elements, t.dofs, t.static_s, t.iterations, t.basis_s, t.campbell_s
        );
    }
    for body_elements in [1usize, 5, 12, 25, 50, 100] {
        let mut case = paper_case();
        if let Some(dp) = case.components.last_mut() {
            dp.elements = body_elements;
        }
        let t = run(case, 3, threads);
        println!(
            "| S well, {} elements per pipe body | {} | {} | {:.4} | {} | {:.4} | {:.4} |",
            body_elements, t.elements, t.dofs, t.static_s, t.iterations, t.basis_s, t.campbell_s
        );
    }
    let t = run(ten_km_case(), 1, threads);
    println!(
        "| 10 km build-and-hold string | {} | {} | {:.4} | {} | {:.4} | {:.4} |",
        t.elements, t.dofs, t.static_s, t.iterations, t.basis_s, t.campbell_s
    );
    println!();
    println!("| paper S well, Campbell | modes | speeds | threads | time (s) |");
    println!("|---|---|---|---|---|");
    for (modes, step, threads) in [(10usize, 10.0, 1usize), (100, 1.0, 1), (100, 1.0, 2)] {
        let mut case = paper_case();
        case.campbell.modes = modes;
        case.campbell.speeds_rpm = (0..=((600.0 / step) as usize))
            .map(|k| step * k as f64)
            .collect();
        let speeds = case.campbell.speeds_rpm.len();
        let t = run(case, 1, threads);
        println!(
            "| basis + sweep + tracking + critical speeds | {} | {} | {} | {:.3} |",
            modes,
            speeds,
            threads,
            t.basis_s + t.campbell_s
        );
    }
}

//! The CLI's commands: `check` and `well` here; `static`, `modal` and `campbell` through
//! the library's `report::outputs` (shared with the Python package), then the terminal
//! summary.

use crate::summary;
use crate::{Common, OutputUnits};
use drillstring::case::Case;
use drillstring::report::outputs::{Command, Options, Outputs};
use drillstring::report::{self, plot};
use drillstring::{Error, Model, Run};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

fn output_dir(common: &Common, model: &Model) -> PathBuf {
    common
        .output
        .clone()
        .unwrap_or_else(|| Path::new("out").join(&model.case.name))
}

/// The case file with `--modes` applied (the size of the modal basis).
fn case_with_modes(common: &Common, modes: Option<usize>) -> Result<Case, Error> {
    let mut case = Case::from_file(&common.case)?;
    if let Some(modes) = modes {
        if modes == 0 {
            return Err(Error::Input("--modes must be at least 1".into()));
        }
        case.campbell.modes = modes;
    }
    Ok(case)
}

/// `check`: the case validated, its mesh and well summarized.
pub fn check(case: &Path) -> Result<(), Error> {
    let mut run = Run::new(Case::from_file(case)?)?;
    // Everything a command will need of the case, before any solve: the positions on
    // the string (excitations, probes, parts: `Run::new`), the broomstick's bit depths
    // and readings.
    drillstring::torque_drag::broomstick::check(&run.model).map_err(Error::Input)?;
    print!("{}", summary::check(&run.model));
    // The critical WOB needs the static equilibrium: solved here (the case is valid
    // whatever it gives; a failure is reported, not an error of `check`).
    match run.statics() {
        Ok(_) => match &run.buckling {
            Some(b) => println!(
                "buckling   {}",
                summary::buckling_line(b, &run.model.case.units)
            ),
            None => println!("buckling   not computed"),
        },
        Err(e) => println!("buckling   not computed: {e}"),
    }
    Ok(())
}

/// `well`: the trajectory figure and the mesh table.
pub fn well(common: &Common) -> Result<(), Error> {
    let model = Model::from_file(&common.case)?;
    let dir = output_dir(common, &model);
    report::create_dir(&dir)?;
    let table = report::csv::mesh_nodes(&model);
    let table = match common.output_units {
        OutputUnits::Si => table,
        OutputUnits::Case => report::units::csv_in_units(&table, &model.case.units),
    };
    report::write_file(&dir, "mesh_nodes.csv", &table)?;
    let path = dir.join("well_trajectory.svg");
    plot::well_trajectory(&model, &path)?;
    println!("well drawn: {}", path.display());
    Ok(())
}

/// `static`: the static equilibrium and its files.
pub fn static_equilibrium(common: &Common, section_md: Option<f64>) -> Result<(), Error> {
    let options = Options {
        section_md,
        ..Options::default()
    };
    execute(common, None, Command::Static, options)
}

/// `td`: torque and drag of the operations and the broomstick plot.
pub fn torque_drag(common: &Common) -> Result<(), Error> {
    execute(common, None, Command::Td, Options::default())
}

/// `simulate`: statics, then the time-domain run of `[simulate]`.
pub fn simulate(common: &Common) -> Result<(), Error> {
    execute(common, None, Command::Simulate, Options::default())
}

/// `modal`: statics, then the prestressed modal basis.
pub fn modal(common: &Common, modes: Option<usize>, section_md: Option<f64>) -> Result<(), Error> {
    let options = Options {
        section_md,
        ..Options::default()
    };
    execute(common, modes, Command::Modal, options)
}

/// `campbell`: everything, with the Campbell diagram and the mode shapes asked for.
pub fn campbell(
    common: &Common,
    modes: Option<usize>,
    section_md: Option<f64>,
    threads: Option<usize>,
    mode_shapes: &[usize],
    speed: f64,
) -> Result<(), Error> {
    let options = Options {
        section_md,
        threads,
        mode_shapes: mode_shapes.to_vec(),
        speed,
        ..Options::default()
    };
    execute(common, modes, Command::Campbell, options)
}

/// Reads the case, runs the command of the library (`report::outputs`, shared with the
/// Python package) into the output directory, and prints the run summary.
fn execute(
    common: &Common,
    modes: Option<usize>,
    command: Command,
    mut options: Options,
) -> Result<(), Error> {
    let run = Run::new(case_with_modes(common, modes)?)?;
    let dir = output_dir(common, &run.model);
    options.plots = !common.no_plots;
    options.case_units = common.output_units == OutputUnits::Case;
    let (stage, items) = match command {
        Command::Td => ("broomstick", "bit depths"),
        _ => ("Campbell", "speeds"),
    };
    let terminal = std::io::stderr().is_terminal();
    let show =
        terminal && (command == Command::Td || run.model.case.campbell.speeds_rpm.len() > 20);
    let simulating = command == Command::Simulate;
    let clock = std::time::Instant::now();
    let progress = move |done: usize, total: usize| {
        if simulating {
            // Simulated milliseconds: seconds done and the real-time factor so far.
            let (t, d) = (done as f64 / 1e3, total as f64 / 1e3);
            let wall = clock.elapsed().as_secs_f64().max(1e-9);
            let width = 40;
            let filled = (width as f64 * t / d.max(1e-9)).round().min(width as f64) as usize;
            eprint!(
                "\rsimulate [{}{}] {t:.2}/{d:.2} s simulated, {:.2} s wall",
                "#".repeat(filled),
                " ".repeat(width - filled),
                wall
            );
            if done >= total {
                eprintln!();
            }
            return;
        }
        if show && (done.is_multiple_of(5) || done == total) {
            let width = 40;
            let filled = width * done / total.max(1);
            eprint!(
                "\r{stage} [{}{}] {done}/{total} {items}",
                "#".repeat(filled),
                " ".repeat(width - filled)
            );
            if done == total {
                eprintln!();
            }
        }
    };
    let out = Outputs::execute(run, command, options, Some(dir.clone()), &progress)?;
    let mut text = summary::run(&out.run, &dir);
    if let Some(b) = &out.broomstick {
        // Before the closing "time ...; files in ..." line.
        let cut = text.trim_end().rfind('\n').map(|i| i + 1).unwrap_or(0);
        text.insert_str(cut, &summary::broomstick(b, &out.run.model.case.units));
    }
    print!("{text}");
    Ok(())
}

/// `report`: everything the case asks for (statics, buckling, modal basis, Campbell),
/// the files of each stage, and `report.html` showing them on one self-contained page.
/// A stage that fails still leaves a report of the stages before it (then the error).
pub fn report(
    common: &Common,
    modes: Option<usize>,
    section_md: Option<f64>,
    threads: Option<usize>,
) -> Result<(), Error> {
    let run = Run::new(case_with_modes(common, modes)?)?;
    let dir = output_dir(common, &run.model);
    let options = Options {
        section_md,
        threads,
        plots: !common.no_plots,
        case_units: common.output_units == OutputUnits::Case,
        ..Options::default()
    };
    let reproduce = report::html::Reproduce {
        program: format!("drillstring {}", env!("CARGO_PKG_VERSION")),
        command: command_line(),
        inputs: report::html::input_files(&common.case)?,
    };
    let out = Outputs::report(run, options, dir.clone(), reproduce)?;
    print!("{}", summary::run(&out.run, &dir));
    println!("report: {}", dir.join("report.html").display());
    Ok(())
}

/// The command line as a shell would take it back (arguments with spaces or shell
/// characters single-quoted), the program named `drillstring`.
fn command_line() -> String {
    let quote = |a: String| {
        let plain = !a.is_empty()
            && a.chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c));
        if plain {
            a
        } else {
            format!("'{}'", a.replace('\'', "'\\''"))
        }
    };
    std::iter::once("drillstring".to_string())
        .chain(std::env::args().skip(1).map(quote))
        .collect::<Vec<_>>()
        .join(" ")
}

/// `map`: the operating map over `[map] wob` (map.csv).
pub fn map(common: &Common, modes: Option<usize>, threads: Option<usize>) -> Result<(), Error> {
    let case = case_with_modes(common, modes)?;
    let clock = std::time::Instant::now();
    let dir = common
        .output
        .clone()
        .unwrap_or_else(|| Path::new("out").join(&case.name));
    let out = report::outputs::map(
        case,
        threads,
        Some(dir.clone()),
        !common.no_plots,
        common.output_units == OutputUnits::Case,
    )?;
    for line in out.warnings() {
        eprintln!("warning: {line}");
    }
    let (case, rows) = (&out.case, &out.map.rows);
    let safe = rows.iter().filter(|r| r.safe).count();
    println!(
        "map: {} WOB values x {} speeds, {safe} safe points, {} WOB value(s) failed; {:.3} s; \
         files in {}",
        case.map_wob.len(),
        case.campbell.speeds_rpm.len(),
        out.map.failures().count(),
        clock.elapsed().as_secs_f64(),
        dir.display()
    );
    Ok(())
}

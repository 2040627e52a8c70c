//! What each command runs and writes: the stages of the pipeline, then their files
//! (CSV, JSON, figures) in the output directory.

use crate::summary;
use crate::Common;
use drillstring::case::Case;
use drillstring::report::{self, plot, Summary};
use drillstring::{Error, Model, Run};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

fn io(e: report::OutputError) -> Error {
    Error::Output(e.to_string())
}

fn plot_err(e: plot::PlotError) -> Error {
    Error::Output(e.to_string())
}

/// MD (m) of the paper's cross-section figure (Fig. 8), the default of `--section-md`.
const PAPER_SECTION_MD: f64 = 113.0;

/// The result of a stage that has run.
fn done<'a, T>(result: &'a Option<T>, stage: &'static str) -> Result<&'a T, Error> {
    result.as_ref().ok_or(Error::Stage(stage))
}

fn output_dir(common: &Common, model: &Model) -> PathBuf {
    common
        .output
        .clone()
        .unwrap_or_else(|| Path::new("out").join(&model.case.name))
}

/// `check`: the case validated, its mesh and well summarized.
pub fn check(case: &Path) -> Result<(), Error> {
    let mut run = Run::new(Case::from_file(case)?)?;
    print!("{}", summary::check(&run.model));
    // The critical WOB needs the static equilibrium: solved here (the case is valid
    // whatever it gives; a failure is reported, not an error of `check`).
    match run.statics() {
        Ok(_) => match &run.buckling {
            Some(b) => println!("buckling   {}", summary::buckling_line(b)),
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
    report::create_dir(&dir).map_err(io)?;
    report::write_file(&dir, "mesh_nodes.csv", &report::csv::mesh_nodes(&model)).map_err(io)?;
    let path = dir.join("well_trajectory.svg");
    plot::well_trajectory(&model, &path).map_err(plot_err)?;
    println!("well drawn: {}", path.display());
    Ok(())
}

/// `static`: the static equilibrium and its files.
pub fn static_equilibrium(common: &Common, section_md: Option<f64>) -> Result<(), Error> {
    let mut out = Outputs::start(common)?;
    out.statics(section_md)?;
    out.finish()
}

/// `modal`: statics, then the prestressed modal basis.
pub fn modal(common: &Common, section_md: Option<f64>) -> Result<(), Error> {
    let mut out = Outputs::start(common)?;
    out.statics(section_md)?;
    out.modal()?;
    out.finish()
}

/// `campbell`: everything, with the Campbell diagram and the mode shapes asked for.
pub fn campbell(
    common: &Common,
    section_md: Option<f64>,
    threads: Option<usize>,
    mode_shapes: &[usize],
    speed: f64,
) -> Result<(), Error> {
    let mut out = Outputs::start(common)?;
    out.statics(section_md)?;
    out.modal()?;
    out.campbell(threads, mode_shapes, speed)?;
    out.response(threads)?;
    out.finish()
}

/// `map`: the operating map over `[map] wob` (map.csv).
pub fn map(common: &Common, threads: Option<usize>) -> Result<(), Error> {
    let mut case = Case::from_file(&common.case)?;
    if let Some(modes) = common.modes {
        if modes == 0 {
            return Err(Error::Input("--modes must be at least 1".into()));
        }
        case.campbell.modes = modes;
    }
    if threads == Some(0) {
        return Err(Error::Input("--threads must be at least 1".into()));
    }
    let threads =
        threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let clock = std::time::Instant::now();
    let map = drillstring::map::operating_map(&case, threads)?;
    let rows = &map.rows;
    let dir = common
        .output
        .clone()
        .unwrap_or_else(|| Path::new("out").join(&case.name));
    report::create_dir(&dir).map_err(io)?;
    report::write_file(&dir, "map.csv", &report::csv::map(rows)).map_err(io)?;
    if !common.no_plots {
        plot::operating_map(&case, &map, &dir.join("map.svg")).map_err(plot_err)?;
    }
    let safe = rows.iter().filter(|r| r.safe).count();
    println!(
        "map: {} WOB values x {} speeds, {safe} safe points; {:.3} s; files in {}",
        case.map_wob.len(),
        case.campbell.speeds_rpm.len(),
        clock.elapsed().as_secs_f64(),
        dir.display()
    );
    Ok(())
}

/// A run of the pipeline and the files written from it.
struct Outputs {
    run: Run,
    dir: PathBuf,
    plots: bool,
}

impl Outputs {
    fn start(common: &Common) -> Result<Outputs, Error> {
        let mut case = Case::from_file(&common.case)?;
        if let Some(modes) = common.modes {
            if modes == 0 {
                return Err(Error::Input("--modes must be at least 1".into()));
            }
            case.campbell.modes = modes;
        }
        let run = Run::new(case)?;
        let dir = output_dir(common, &run.model);
        Ok(Outputs {
            run,
            dir,
            plots: !common.no_plots,
        })
    }

    fn write(&self, name: &str, text: &str) -> Result<(), Error> {
        report::write_file(&self.dir, name, text).map_err(io)?;
        Ok(())
    }

    fn statics(&mut self, section_md: Option<f64>) -> Result<(), Error> {
        let length = self.run.model.mesh.string_length();
        let section_md = match section_md {
            Some(md) if md >= 0.0 && md <= length => md,
            Some(md) => {
                return Err(Error::Input(format!(
                    "--section-md: MD {md} m is not on the string (MD 0 to {length:.3} m)"
                )))
            }
            None => PAPER_SECTION_MD.min(length),
        };
        self.run.statics()?;
        report::create_dir(&self.dir).map_err(io)?;
        let (m, st) = (&self.run.model, done(&self.run.statics, "statics")?);
        self.write("mesh_nodes.csv", &report::csv::mesh_nodes(m))?;
        self.write("static_nodes.csv", &report::csv::static_nodes(m, st))?;
        self.write("static_elements.csv", &report::csv::static_elements(m, st))?;
        self.write(
            "buckling.csv",
            &report::csv::buckling(done(&self.run.buckling, "buckling")?),
        )?;
        if self.plots {
            self.run.friction_comparison()?;
            let (m, d) = (&self.run.model, &self.dir);
            let (Some(st), Some((with, without))) =
                (&self.run.statics, self.run.with_and_without_friction())
            else {
                return Err(Error::Stage("statics"));
            };
            plot::well_trajectory(m, &d.join("well_trajectory.svg")).map_err(plot_err)?;
            plot::static_displacements(m, st, &d.join("static_displacements.svg"))
                .map_err(plot_err)?;
            plot::contact_forces(m, st, &d.join("contact_forces.svg")).map_err(plot_err)?;
            plot::cross_section(m, with, without, section_md, &d.join("cross_section.svg"))
                .map_err(plot_err)?;
            let b = self.run.buckling.as_ref();
            plot::axial_force_and_torque(m, with, without, b, &d.join("axial_force_torque.svg"))
                .map_err(plot_err)?;
            self.run.lap("static_plots");
        }
        Ok(())
    }

    fn modal(&mut self) -> Result<(), Error> {
        self.run.modal()?;
        let basis = done(&self.run.basis, "modal basis")?;
        self.write("modes.csv", &report::csv::modes(basis))
    }

    fn campbell(
        &mut self,
        threads: Option<usize>,
        mode_shapes: &[usize],
        speed: f64,
    ) -> Result<(), Error> {
        let show =
            std::io::stderr().is_terminal() && self.run.model.case.campbell.speeds_rpm.len() > 20;
        let progress = move |done: usize, total: usize| {
            if show && (done.is_multiple_of(5) || done == total) {
                let width = 40;
                let filled = width * done / total.max(1);
                eprint!(
                    "\rCampbell [{}{}] {done}/{total} speeds",
                    "#".repeat(filled),
                    " ".repeat(width - filled)
                );
                if done == total {
                    eprintln!();
                }
            }
        };
        self.run.campbell(threads, &progress)?;
        let c = done(&self.run.campbell, "Campbell diagram")?;
        self.write("campbell.csv", &report::csv::campbell(c))?;
        self.write("critical_speeds.csv", &report::csv::critical_speeds(c))?;
        self.write("instability.csv", &report::csv::instability(c))?;
        if self.plots {
            let (m, d) = (&self.run.model, &self.dir);
            plot::campbell_diagram(m, c, &d.join("campbell.svg")).map_err(plot_err)?;
            plot::growth_rates(m, c, &d.join("growth_rate.svg")).map_err(plot_err)?;
            if !mode_shapes.is_empty() {
                let mut shapes = Vec::new();
                for &track in mode_shapes {
                    let (mode, shape) = self.run.mode_shape(track, speed).map_err(|e| {
                        Error::Input(format!("--mode-shapes {track} --speed {speed}: {e}"))
                    })?;
                    shapes.push(plot::ModeShape {
                        track,
                        speed_rpm: speed,
                        frequency_hz: mode.frequency_hz,
                        kind: mode.kind.kind,
                        shape,
                    });
                }
                plot::mode_shapes(m, &shapes, &d.join("mode_shapes.svg")).map_err(plot_err)?;
                plot::orbits(m, &shapes, &d.join("orbits.svg")).map_err(plot_err)?;
            }
            self.run.lap("campbell_plots");
        }
        Ok(())
    }

    /// The forced response, when the case has excitations (after the Campbell diagram).
    fn response(&mut self, threads: Option<usize>) -> Result<(), Error> {
        if self.run.response(threads)?.is_none() {
            return Ok(());
        }
        let (m, r) = (
            &self.run.model,
            done(&self.run.response, "forced response")?,
        );
        self.write("response.csv", &report::csv::response(m, r))?;
        self.write("response_probes.csv", &report::csv::response_probes(m, r))?;
        self.write("response_profile.csv", &report::csv::response_profile(m, r))?;
        self.write("safe_windows.csv", &report::csv::safe_windows(r))?;
        if self.plots {
            let (d, c) = (&self.dir, self.run.campbell.as_ref());
            plot::response_vs_speed(m, r, c, &d.join("response.svg")).map_err(plot_err)?;
            plot::stress_profile(m, r, &d.join("stress_profile.svg")).map_err(plot_err)?;
            if let Some(c) = c {
                plot::campbell_with_safe_windows(
                    m,
                    c,
                    &r.safe_windows,
                    &d.join("safe_windows.svg"),
                )
                .map_err(plot_err)?;
            }
            self.run.lap("response_plots");
        }
        Ok(())
    }

    fn finish(mut self) -> Result<(), Error> {
        self.run.lap("outputs");
        let r = &self.run;
        let mut s = Summary::new(
            &r.model,
            r.statics.as_ref(),
            r.basis.as_ref(),
            r.campbell.as_ref(),
        );
        s.buckling = r.buckling.as_ref().map(report::json::BucklingSummary::new);
        s.response = r.response.as_ref().map(report::json::ResponseSummary::new);
        s.timings_s = r.timings.iter().map(|&(k, v)| (k.to_string(), v)).collect();
        s.warnings = r.warnings.clone();
        self.write("summary.json", &s.to_json())?;
        print!("{}", summary::run(&self.run, &self.dir));
        Ok(())
    }
}

//! What each command runs and writes: the stages of the pipeline, then their files
//! (CSV, JSON, figures). The CLI and the Python package both call [`Outputs::execute`],
//! so a run from either gives the same files.
//!
//! With an output directory every file is written as soon as its stage has run (a
//! failure later leaves the earlier files in place); without one the text files are
//! only kept in [`Outputs::files`], to be written later by [`Outputs::save`].

use super::{plot, Summary};
use crate::{Error, Run};
use std::path::{Path, PathBuf};

/// MD (m) of the paper's cross-section figure (Fig. 8), the default of `--section-md`.
pub const PAPER_SECTION_MD: f64 = 113.0;

/// The result of a stage that has run.
fn done<'a, T>(result: &'a Option<T>, stage: &'static str) -> Result<&'a T, Error> {
    result.as_ref().ok_or(Error::Stage(stage))
}

/// The commands that run the pipeline and write `summary.json`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Command {
    /// The static equilibrium (and its buckling checks).
    Static,
    /// Statics, then the prestressed modal basis.
    Modal,
    /// Statics, modal basis, Campbell diagram, critical speeds, instability.
    Campbell,
    /// Statics, torque and drag of every operation, the broomstick plot.
    Td,
    /// Statics, then the time-domain run of `[simulate]`: timeseries.csv, probes.csv,
    /// simulate_envelope.csv and their figures.
    Simulate,
}

impl Command {
    /// The command of its CLI name (`static`, `modal`, `campbell`).
    pub fn from_name(name: &str) -> Option<Command> {
        match name {
            "static" => Some(Command::Static),
            "modal" => Some(Command::Modal),
            "campbell" => Some(Command::Campbell),
            "td" => Some(Command::Td),
            "simulate" => Some(Command::Simulate),
            _ => None,
        }
    }
}

/// The options of a command (the CLI's flags).
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// MD (m) of the cross-section figure (default: [`PAPER_SECTION_MD`], or the bit).
    pub section_md: Option<f64>,
    /// Worker threads of the speed sweep (default: every core).
    pub threads: Option<usize>,
    /// Tracks whose mode shapes and orbits are drawn.
    pub mode_shapes: Vec<usize>,
    /// Speed (rpm) of the mode shapes.
    pub speed: f64,
    /// Draw the SVG figures (only where files are written).
    pub plots: bool,
    /// Write the CSV files and summary.json in the case's units, the unit in every column
    /// name (`--output-units case`); SI otherwise (the contract).
    pub case_units: bool,
}

/// A run of the pipeline and the files made from it.
pub struct Outputs {
    pub run: Run,
    /// Where files are written as they are made (`None`: kept in memory only).
    pub dir: Option<PathBuf>,
    /// Every text file made, in the order written: (file name, contents).
    pub files: Vec<(String, String)>,
    options: Options,
    section_md: f64,
    /// The SVG files drawn by this run (the report inlines these, never a figure left in
    /// the directory by an earlier run).
    drawn: Vec<&'static str>,
    /// The broomstick plot, when the command draws it.
    pub broomstick: Option<crate::torque_drag::broomstick::Broomstick>,
}

impl Outputs {
    /// Runs `command` on `run`, writing into `dir` when given; `progress(done, total)` is
    /// called as Campbell speeds are solved. The last file is `summary.json`.
    pub fn execute(
        run: Run,
        command: Command,
        options: Options,
        dir: Option<PathBuf>,
        progress: &(dyn Fn(usize, usize) + Sync),
    ) -> Result<Outputs, Error> {
        let mut out = Outputs::start(run, options, dir);
        if let Err(e) = out.stages(command, progress) {
            // Lock-up is an answer: summary.json says where the load stopped.
            if out.run.lock_up.is_some() {
                if let Some(dir) = &out.dir {
                    super::create_dir(dir)?;
                }
                out.finish()?;
            }
            return Err(e);
        }
        out.finish()?;
        Ok(out)
    }

    /// Outputs of `run` not computed yet: [`Outputs::stages`] then [`Outputs::finish`]
    /// make them (what [`Outputs::execute`] does), with a report in between if wanted.
    pub fn start(run: Run, options: Options, dir: Option<PathBuf>) -> Outputs {
        Outputs {
            run,
            dir,
            files: Vec::new(),
            options,
            section_md: 0.0,
            drawn: Vec::new(),
            broomstick: None,
        }
    }

    /// The stages of `command` and their files, up to the first that fails; each
    /// warning of the run is kept once (a stage may meet the same thing twice: two
    /// friction factors of the broomstick, two operations).
    pub fn stages(
        &mut self,
        command: Command,
        progress: &(dyn Fn(usize, usize) + Sync),
    ) -> Result<(), Error> {
        let done = self.each_stage(command, progress);
        let mut seen = Vec::new();
        self.run.warnings.retain(|w| {
            let first = !seen.contains(w);
            if first {
                seen.push(w.clone());
            }
            first
        });
        done
    }

    fn each_stage(
        &mut self,
        command: Command,
        progress: &(dyn Fn(usize, usize) + Sync),
    ) -> Result<(), Error> {
        if command == Command::Td {
            crate::torque_drag::broomstick::check(&self.run.model).map_err(Error::Input)?;
        }
        // With a modal basis to make, the buckling stage runs beside it (`Run::modal`);
        // the static files are still written when the basis fails.
        let modal = if matches!(command, Command::Modal | Command::Campbell) {
            let made = self.run.modal().map(|_| ());
            if self.run.statics.is_none() {
                return made;
            }
            Some(made)
        } else {
            None
        };
        self.statics()?;
        if command == Command::Td {
            self.torque_drag(true)?;
            self.broomstick(progress)?;
        }
        if let Some(made) = modal {
            made?;
            self.modal()?;
        }
        if command == Command::Campbell {
            self.campbell(progress)?;
            self.response()?;
        }
        if self.run.model.case.fatigue.is_some() {
            self.fatigue()?;
        }
        if command == Command::Simulate {
            self.simulate(progress)?;
        }
        Ok(())
    }

    /// `dogleg_limit.csv`, `fatigue.csv` and their figures, when the case has `[fatigue]`.
    fn fatigue(&mut self) -> Result<(), Error> {
        self.run.fatigue(self.options.threads)?;
        let (m, f) = (&self.run.model, done(&self.run.fatigue, "fatigue")?);
        let tables = [
            ("dogleg_limit.csv", super::csv::dogleg_limit(f)),
            ("fatigue.csv", super::csv::fatigue(f)),
        ];
        if let Some(d) = self.plot_dir() {
            plot::dogleg_limit(m, f, &d.join("dogleg_limit.svg"))?;
            plot::fatigue_damage(m, f, &d.join("fatigue_damage.svg"))?;
            self.drawn
                .extend(["dogleg_limit.svg", "fatigue_damage.svg"]);
        }
        for (name, text) in tables {
            self.add(name, text)?;
        }
        self.run.lap("fatigue_outputs");
        Ok(())
    }

    /// The time-domain run: its tables and figures; `progress(done, total)` in
    /// milliseconds of simulated time.
    fn simulate(&mut self, progress: &(dyn Fn(usize, usize) + Sync)) -> Result<(), Error> {
        self.run
            .simulate(&|t, duration, _| progress((1e3 * t) as usize, (1e3 * duration) as usize))?;
        let (m, s) = (&self.run.model, done(&self.run.simulation, "simulate")?);
        let tables = [
            ("timeseries.csv", super::csv::timeseries(s)),
            ("probes.csv", super::csv::probes(s)),
            ("simulate_envelope.csv", super::csv::simulate_envelope(s)),
        ];
        if let Some(d) = self.plot_dir() {
            plot::dynamics::time_series(m, s, &d.join("simulate_time.svg"))?;
            plot::dynamics::orbits(m, s, &d.join("simulate_orbits.svg"))?;
            plot::dynamics::envelopes(m, s, &d.join("simulate_envelope.svg"))?;
            self.drawn.extend([
                "simulate_time.svg",
                "simulate_orbits.svg",
                "simulate_envelope.svg",
            ]);
        }
        for (name, text) in tables {
            self.add(name, text)?;
        }
        self.run.lap("simulate_outputs");
        Ok(())
    }

    /// `report.html` of the stages run so far (`failure`: the error that stopped the
    /// run), with the figures this run drew inlined; `None` without an output directory.
    pub fn report_html(
        &self,
        failure: Option<String>,
        reproduce: super::html::Reproduce,
    ) -> Result<Option<PathBuf>, Error> {
        use super::html::{self, Figure, Place};
        const FIGURES: [(Place, &str, &str); 14] = [
            (Place::Well, "well_trajectory.svg", "Well trajectory: plan view, vertical section and 3D view, with the section bottoms (paper Fig. 5)."),
            (Place::Statics, "static_displacements.svg", "Static displacements against MD: lateral u, v with the clearance, radial against the clearance, axial w (paper Fig. 6)."),
            (Place::Statics, "contact_forces.svg", "Normal contact force, friction force and friction torque at the nodes (paper Fig. 7)."),
            (Place::Statics, "cross_section.svg", "Cross-section of the string in its hole with and without friction (paper Fig. 8)."),
            (Place::Statics, "axial_force_torque.svg", "Axial force and torque along the string, with friction (solid) and without (dashed) (paper Fig. 9)."),
            (Place::Campbell, "campbell.svg", "Campbell diagram: frequency of every track against speed, the excitation lines and the critical speeds (paper Fig. 10)."),
            (Place::Campbell, "growth_rate.svg", "Growth rate of every track against speed; positive is unstable."),
            (Place::TorqueDrag, "torque_drag.svg", "Tension and torque along the string for each operation, stiff string solid, soft string dashed, with the buckling and yield limits."),
            (Place::TorqueDrag, "broomstick.svg", "Broomstick plot: hook load against bit depth for pick-up, slack-off and rotating off bottom, one curve a friction factor, the rig readings and the fitted curve."),
            (Place::Response, "response.svg", "Forced response against speed: the largest alternating bending stress of each excitation and their sum (log scale), the stress limit dashed, the critical speeds in grey."),
            (Place::Response, "stress_profile.svg", "Bending stress and orbit semi-axis along the string, per excitation and summed, at the speed of the worst summed stress."),
            (Place::Response, "safe_windows.svg", "Campbell diagram with the verdict of the forced response shaded: the safe windows green, the speeds excluded by stress, growth or resonance each in its third of the height."),
            (Place::Fatigue, "dogleg_limit.svg", "Dogleg severity along the drill pipe: the well's and the permissible one at the tension of the static solution (Lubinski, API RP 7G)."),
            (Place::Fatigue, "fatigue_damage.svg", "Miner's damage of every drill-pipe joint over the drilling schedule, against the joint's top MD at TD."),
        ];
        let Some(dir) = &self.dir else {
            return Ok(None);
        };
        super::create_dir(dir)?;
        let mut figures = Vec::new();
        // A figure of a stage that did not run (or failed) was not drawn: left out.
        for (place, file, caption) in FIGURES {
            if self.drawn.contains(&file) {
                let path = dir.join(file);
                let svg = std::fs::read_to_string(&path).map_err(|e| {
                    Error::Output(format!("{}: cannot read it back: {e}", path.display()))
                })?;
                figures.push(Figure {
                    place,
                    caption: caption.to_string(),
                    svg,
                });
            }
        }
        let r = &self.run;
        let page = html::Report {
            model: &r.model,
            statics: r.statics.as_ref(),
            buckling: r.buckling.as_ref(),
            basis: r.basis.as_ref(),
            campbell: r.campbell.as_ref(),
            response: r.response.as_ref(),
            torque_drag: r.torque_drag.as_deref(),
            fatigue: r.fatigue.as_ref(),
            warnings: &r.warnings,
            failure,
            figures,
            plots: self.options.plots,
            reproduce,
        };
        Ok(Some(super::write_file(dir, "report.html", &page.html())?))
    }

    /// The text of a file made (`summary.json`, `static_nodes.csv`, ...).
    pub fn file(&self, name: &str) -> Option<&str> {
        self.files
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, text)| text.as_str())
    }

    /// Writes every text file made into `dir`, and the figures when `plots` is set.
    pub fn save(&mut self, dir: &Path, plots: bool) -> Result<Vec<PathBuf>, Error> {
        super::create_dir(dir)?;
        let mut written = Vec::new();
        for (name, text) in &self.files {
            written.push(super::write_file(dir, name, text)?);
        }
        if plots {
            if self.run.statics.is_some() {
                self.static_plots(dir)?;
            }
            if self.run.campbell.is_some() {
                self.campbell_plots(dir)?;
            }
        }
        Ok(written)
    }

    fn add(&mut self, name: &str, text: String) -> Result<(), Error> {
        let units = &self.run.model.case.units;
        let text = match self.options.case_units {
            true if name.ends_with(".csv") => super::units::csv_in_units(&text, units),
            true if name.ends_with(".json") => super::units::json_in_units(&text, units),
            _ => text,
        };
        if let Some(dir) = &self.dir {
            super::write_file(dir, name, &text)?;
        }
        self.files.push((name.to_string(), text));
        Ok(())
    }

    fn plot_dir(&self) -> Option<PathBuf> {
        self.dir.clone().filter(|_| self.options.plots)
    }

    fn statics(&mut self) -> Result<(), Error> {
        let length = self.run.model.mesh.string_length();
        self.section_md = match self.options.section_md {
            Some(md) if md >= 0.0 && md <= length => md,
            Some(md) => {
                return Err(Error::Input(format!(
                    "--section-md: MD {md} m is not on the string (MD 0 to {length:.3} m)"
                )))
            }
            None => PAPER_SECTION_MD.min(length),
        };
        self.run.statics()?;
        if let Some(dir) = &self.dir {
            super::create_dir(dir)?;
        }
        let (m, st) = (&self.run.model, done(&self.run.statics, "statics")?);
        let tables = [
            ("mesh_nodes.csv", super::csv::mesh_nodes(m)),
            ("static_nodes.csv", super::csv::static_nodes(m, st)),
            ("static_elements.csv", super::csv::static_elements(m, st)),
            (
                "buckling.csv",
                super::csv::buckling(done(&self.run.buckling, "buckling")?),
            ),
        ];
        for (name, text) in tables {
            self.add(name, text)?;
        }
        if self.run.model.case.speed_loads.is_some() {
            let text = super::csv::loads(self.run.load_knots()?);
            self.add("loads.csv", text)?;
        }
        if self.run.model.case.statics.operations.len() > 1 {
            self.torque_drag(false)?;
        }
        if let Some(dir) = self.plot_dir() {
            self.static_plots(&dir)?;
            self.run.lap("static_plots");
        }
        Ok(())
    }

    /// The figures of the statics (the comparison solve with friction switched the other
    /// way is run first).
    fn static_plots(&mut self, d: &Path) -> Result<(), Error> {
        self.run.friction_comparison()?;
        let m = &self.run.model;
        let (Some(st), Some((with, without))) =
            (&self.run.statics, self.run.with_and_without_friction())
        else {
            return Err(Error::Stage("statics"));
        };
        plot::well_trajectory(m, &d.join("well_trajectory.svg"))?;
        plot::static_displacements(m, st, &d.join("static_displacements.svg"))?;
        plot::contact_forces(m, st, &d.join("contact_forces.svg"))?;
        plot::cross_section(
            m,
            with,
            without,
            self.section_md,
            &d.join("cross_section.svg"),
        )?;
        let b = self.run.buckling.as_ref();
        plot::axial_force_and_torque(m, with, without, b, &d.join("axial_force_torque.svg"))?;
        self.drawn.extend([
            "well_trajectory.svg",
            "static_displacements.svg",
            "contact_forces.svg",
            "cross_section.svg",
            "axial_force_torque.svg",
        ]);
        Ok(())
    }

    /// td.csv, its figure and the summary keys of the operations: `all` = every
    /// operation the case allows when `[static] operations` lists only one.
    fn torque_drag(&mut self, all: bool) -> Result<(), Error> {
        use crate::case::Operation;
        let statics = &self.run.model.case.statics;
        let operations = (all && statics.operations.len() == 1).then(|| {
            let mut ops = vec![statics.operation];
            for op in Operation::ALL {
                let usable = op != Operation::RotatingWhileTripping || statics.rpm.is_some();
                if usable && !ops.contains(&op) {
                    ops.push(op);
                }
            }
            ops
        });
        self.run.torque_drag(operations)?;
        let (m, ops) = (
            &self.run.model,
            done(&self.run.torque_drag, "torque and drag")?,
        );
        let text = super::csv::torque_drag(m, ops);
        if let Some(dir) = self.plot_dir() {
            let b = self.run.buckling.as_ref();
            plot::torque_drag_profiles(m, ops, b, &dir.join("torque_drag.svg"))?;
            self.drawn.push("torque_drag.svg");
        }
        self.add("td.csv", text)?;
        self.run.lap("td_outputs");
        Ok(())
    }

    /// The broomstick plot: broomstick.csv and broomstick.svg.
    fn broomstick(&mut self, progress: &(dyn Fn(usize, usize) + Sync)) -> Result<(), Error> {
        let b = crate::torque_drag::broomstick::compute(&self.run.model, progress)
            .map_err(Error::Input)?;
        self.run.lap("broomstick");
        self.add("broomstick.csv", super::csv::broomstick(&b))?;
        if let Some(dir) = self.plot_dir() {
            plot::broomstick(&self.run.model, &b, &dir.join("broomstick.svg"))?;
            self.drawn.push("broomstick.svg");
        }
        self.run.warnings.extend(b.warnings.iter().cloned());
        self.run.warnings.extend(b.failures.iter().cloned());
        self.broomstick = Some(b);
        Ok(())
    }

    fn modal(&mut self) -> Result<(), Error> {
        self.run.modal()?;
        let text = super::csv::modes(done(&self.run.basis, "modal basis")?);
        self.add("modes.csv", text)
    }

    fn campbell(&mut self, progress: &(dyn Fn(usize, usize) + Sync)) -> Result<(), Error> {
        self.run.campbell(self.options.threads, progress)?;
        let c = done(&self.run.campbell, "Campbell diagram")?;
        let tables = [
            ("campbell.csv", super::csv::campbell(c)),
            ("critical_speeds.csv", super::csv::critical_speeds(c)),
            ("instability.csv", super::csv::instability(c)),
        ];
        for (name, text) in tables {
            self.add(name, text)?;
        }
        if let Some(dir) = self.plot_dir() {
            self.campbell_plots(&dir)?;
            self.run.lap("campbell_plots");
        }
        Ok(())
    }

    /// The Campbell and growth-rate figures, and the mode shapes and orbits asked for.
    fn campbell_plots(&mut self, d: &Path) -> Result<(), Error> {
        let (m, c) = (
            &self.run.model,
            done(&self.run.campbell, "Campbell diagram")?,
        );
        plot::campbell_diagram(m, c, &d.join("campbell.svg"))?;
        plot::growth_rates(m, c, &d.join("growth_rate.svg"))?;
        self.drawn.extend(["campbell.svg", "growth_rate.svg"]);
        if !self.options.mode_shapes.is_empty() {
            let speed = self.options.speed;
            let mut shapes = Vec::new();
            for &track in &self.options.mode_shapes {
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
            plot::mode_shapes(m, &shapes, &d.join("mode_shapes.svg"))?;
            plot::orbits(m, &shapes, &d.join("orbits.svg"))?;
        }
        Ok(())
    }

    /// The forced response, when the case has excitations (after the Campbell diagram).
    fn response(&mut self) -> Result<(), Error> {
        if self.run.response(self.options.threads)?.is_none() {
            return Ok(());
        }
        let (m, r) = (
            &self.run.model,
            done(&self.run.response, "forced response")?,
        );
        let tables = [
            ("response.csv", super::csv::response(m, r)),
            ("response_probes.csv", super::csv::response_probes(m, r)),
            ("response_profile.csv", super::csv::response_profile(m, r)),
            ("safe_windows.csv", super::csv::safe_windows(r)),
            ("response_peaks.csv", super::csv::response_peaks(r)),
        ];
        if let Some(d) = self.plot_dir() {
            let c = self.run.campbell.as_ref();
            plot::response_vs_speed(m, r, c, &d.join("response.svg"))?;
            plot::stress_profile(m, r, &d.join("stress_profile.svg"))?;
            self.drawn.push("response.svg");
            // The stress profile is drawn at the worst speed: none without one.
            if r.worst.is_some() {
                self.drawn.push("stress_profile.svg");
            }
            // Without a Campbell diagram there is no safe-windows figure to inline.
            if let Some(c) = c {
                plot::campbell_with_safe_windows(m, c, r, &d.join("safe_windows.svg"))?;
                self.drawn.push("safe_windows.svg");
            }
        }
        for (name, text) in tables {
            self.add(name, text)?;
        }
        self.run.lap("response_plots");
        Ok(())
    }

    /// `summary.json`, the last file.
    pub fn finish(&mut self) -> Result<(), Error> {
        self.run.lap("outputs");
        let r = &self.run;
        let mut s = Summary::new(
            &r.model,
            r.statics.as_ref(),
            r.basis.as_ref(),
            r.campbell.as_ref(),
        );
        s.buckling = r.buckling.as_ref().map(super::json::BucklingSummary::new);
        s.response = r.response.as_ref().map(super::json::ResponseSummary::new);
        s.load_knots = super::json::LoadKnotsSummary::new(&r.load_knots);
        s.fatigue = r.fatigue.as_ref().map(super::json::FatigueSummary::new);
        s.simulate = r.simulation.as_ref().map(super::json::SimulateSummary::new);
        s.lock_up = match (&r.statics, &r.lock_up) {
            (_, Some(l)) => Some(Some(super::json::LockUpSummary::new(l))),
            (Some(_), None) => Some(None),
            (None, None) => None,
        };
        s.td_operations = r
            .torque_drag
            .as_deref()
            .map(super::json::TdOperationSummary::table);
        s.broomstick = self
            .broomstick
            .as_ref()
            .map(|b| super::json::BroomstickSummary::new(b, &r.model));
        s.timings_s = r.timings.iter().map(|&(k, v)| (k.to_string(), v)).collect();
        // SI (the contract) unless the case's units were asked for.
        let units = &r.model.case.units;
        s.warnings = r
            .warnings
            .iter()
            .map(|w| match self.options.case_units {
                true => w.show(units),
                false => w.si(),
            })
            .collect();
        let text = s.to_json();
        self.add("summary.json", text)
    }
}

impl Outputs {
    /// `drillstring report`: every stage the case asks for (statics, buckling, modal
    /// basis, Campbell, forced response) with their files, then `report.html` in `dir`,
    /// then `summary.json`. A stage that fails still leaves the report of the stages
    /// before it; the error is returned after the page is written.
    pub fn report(
        run: Run,
        options: Options,
        dir: PathBuf,
        reproduce: super::html::Reproduce,
    ) -> Result<Outputs, Error> {
        let mut out = Outputs::start(run, options, Some(dir));
        let stages = out.stages(Command::Campbell, &|_, _| {});
        let failure = stages.as_ref().err().map(|e| e.to_string());
        out.report_html(failure, reproduce)?;
        stages?;
        out.finish()?;
        Ok(out)
    }
}

/// The files of `drillstring map`: `map.csv` (and `map.svg` when drawn).
pub struct MapOutputs {
    pub case: crate::case::Case,
    pub map: crate::map::OperatingMap,
    /// The text files, (name, contents).
    pub files: Vec<(String, String)>,
}

/// `drillstring map`: the operating map over `[map] wob` on `threads` workers, its
/// `map.csv` (in the case's units with `case_units`) written into `dir` when given, with
/// `map.svg` when `plots`. A solver failure of every WOB keeps its kind
/// ([`crate::map::MapError::NoPoint`]).
pub fn map(
    case: crate::case::Case,
    threads: Option<usize>,
    dir: Option<PathBuf>,
    plots: bool,
    case_units: bool,
) -> Result<MapOutputs, Error> {
    if threads == Some(0) {
        return Err(Error::Input("--threads must be at least 1".into()));
    }
    let threads =
        threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let map = crate::map::operating_map(&case, threads)?;
    let mut text = super::csv::map(&map.rows);
    if case_units {
        text = super::units::csv_in_units(&text, &case.units);
    }
    let out = MapOutputs {
        case,
        map,
        files: vec![("map.csv".to_string(), text)],
    };
    if let Some(dir) = dir {
        out.save(&dir, plots)?;
    }
    Ok(out)
}

impl MapOutputs {
    /// Writes `map.csv` into `dir` (created if needed), and `map.svg` when `plots`.
    pub fn save(&self, dir: &Path, plots: bool) -> Result<Vec<PathBuf>, Error> {
        super::create_dir(dir)?;
        let mut written = Vec::new();
        for (name, text) in &self.files {
            written.push(super::write_file(dir, name, text)?);
        }
        if plots {
            let path = dir.join("map.svg");
            plot::operating_map(&self.case, &self.map, &path)?;
            written.push(path);
        }
        Ok(written)
    }

    /// One line a WOB whose run failed.
    pub fn warnings(&self) -> Vec<String> {
        self.map
            .failures()
            .map(|(wob, message)| {
                format!(
                    "map: WOB {} failed (a row with status = failed): {message}",
                    self.case
                        .units
                        .written(crate::case::units::Quantity::Force, wob)
                )
            })
            .collect()
    }
}

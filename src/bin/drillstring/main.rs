//! The `drillstring` command line.

use clap::{Parser, Subcommand};
use drillstring::campbell::{self, Campbell, ReducedSystem};
use drillstring::modal::{basis::ModalBasis, system::SystemMatrices};
use drillstring::report::plot;
use drillstring::report::{self, Summary};
use drillstring::statics::{self, StaticSolution};
use drillstring::{Error, Model};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

#[derive(Parser)]
#[command(
    name = "drillstring",
    version,
    about = "Static equilibrium and Campbell diagram of a drill string in a 3D well"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(clap::Args)]
struct Common {
    /// The case file (TOML).
    case: PathBuf,
    /// Output directory (default: out/<case name>).
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Skip the SVG plots.
    #[arg(long)]
    no_plots: bool,
    /// Size of the modal basis (overrides `[campbell] modes`).
    #[arg(long)]
    modes: Option<usize>,
}

#[derive(Subcommand)]
enum Command {
    /// Validate a case; print the mesh and well summary.
    Check {
        /// The case file (TOML).
        case: PathBuf,
    },
    /// Draw the well trajectory (plan view, vertical section, 3D view).
    Well {
        #[command(flatten)]
        common: Common,
    },
    /// Static equilibrium with contacts and friction.
    Static {
        #[command(flatten)]
        common: Common,
        /// MD (m) of the cross-section drawn with and without friction (Fig. 8).
        #[arg(long, default_value_t = 113.0)]
        section_md: f64,
    },
    /// Static equilibrium, then the prestressed modal basis.
    Modal {
        #[command(flatten)]
        common: Common,
        /// MD (m) of the cross-section drawn with and without friction (Fig. 8).
        #[arg(long, default_value_t = 113.0)]
        section_md: f64,
    },
    /// Static, modal basis, Campbell diagram, critical speeds, instability.
    Campbell {
        #[command(flatten)]
        common: Common,
        /// MD (m) of the cross-section drawn with and without friction (Fig. 8).
        #[arg(long, default_value_t = 113.0)]
        section_md: f64,
        /// Tracks whose mode shapes and orbits to draw (comma separated ids).
        #[arg(long, value_delimiter = ',')]
        mode_shapes: Vec<usize>,
        /// Speed (rpm) of the mode shapes.
        #[arg(long, default_value_t = 0.0)]
        speed: f64,
        /// Worker threads for the speed sweep (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
    },
}

fn main() -> ExitCode {
    drillstring::keep_freed_memory();
    let cli = Cli::parse();
    match run(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}

fn output_dir(common: &Common, model: &Model) -> PathBuf {
    common
        .output
        .clone()
        .unwrap_or_else(|| Path::new("out").join(&model.case.name))
}

fn io(e: report::OutputError) -> Error {
    Error::Output(e.to_string())
}

fn plot_err(e: plot::PlotError) -> Error {
    Error::Output(e.to_string())
}

fn run(command: Command) -> Result<(), Error> {
    match command {
        Command::Check { case } => {
            let model = Model::from_file(&case)?;
            print!("{}", check_summary(&model));
            Ok(())
        }
        Command::Well { common } => {
            let model = Model::from_file(&common.case)?;
            let dir = output_dir(&common, &model);
            report::create_dir(&dir).map_err(io)?;
            report::write_file(&dir, "mesh_nodes.csv", &report::mesh_nodes_csv(&model))
                .map_err(io)?;
            plot::well_trajectory(&model, &dir.join("well_trajectory.svg")).map_err(plot_err)?;
            println!("well drawn: {}", dir.join("well_trajectory.svg").display());
            Ok(())
        }
        Command::Static { common, section_md } => {
            let mut run = Run::start(&common)?;
            run.statics(section_md)?;
            run.finish()
        }
        Command::Modal { common, section_md } => {
            let mut run = Run::start(&common)?;
            run.statics(section_md)?;
            run.modal()?;
            run.finish()
        }
        Command::Campbell {
            common,
            section_md,
            mode_shapes,
            speed,
            threads,
        } => {
            let mut run = Run::start(&common)?;
            run.statics(section_md)?;
            run.modal()?;
            run.campbell(threads, &mode_shapes, speed)?;
            run.finish()
        }
    }
}

/// One command's pipeline, its results and its outputs.
struct Run {
    model: Model,
    dir: PathBuf,
    plots: bool,
    clock: Instant,
    timings: Vec<(&'static str, f64)>,
    statics: Option<StaticSolution>,
    system: Option<SystemMatrices>,
    basis: Option<ModalBasis>,
    reduced: Option<ReducedSystem>,
    campbell: Option<Campbell>,
    warnings: Vec<String>,
    written: Vec<PathBuf>,
}

impl Run {
    fn start(common: &Common) -> Result<Run, Error> {
        let clock = Instant::now();
        let mut case = drillstring::case::Case::from_file(&common.case)?;
        if let Some(modes) = common.modes {
            if modes == 0 {
                return Err(Error::Output("--modes must be at least 1".into()));
            }
            case.campbell.modes = modes;
        }
        let model = Model::new(case)?;
        let dir = output_dir(common, &model);
        let mut run = Run {
            model,
            dir,
            plots: !common.no_plots,
            clock,
            timings: Vec::new(),
            statics: None,
            system: None,
            basis: None,
            reduced: None,
            campbell: None,
            warnings: Vec::new(),
            written: Vec::new(),
        };
        run.lap("model");
        Ok(run)
    }

    fn lap(&mut self, name: &'static str) {
        let total: f64 = self.timings.iter().map(|t| t.1).sum();
        self.timings
            .push((name, self.clock.elapsed().as_secs_f64() - total));
    }

    fn write(&mut self, name: &str, text: &str) -> Result<(), Error> {
        let p = report::write_file(&self.dir, name, text).map_err(io)?;
        self.written.push(p);
        Ok(())
    }

    fn statics(&mut self, section_md: f64) -> Result<(), Error> {
        let st = statics::solve(&self.model.case, &self.model.mesh, &self.model.dofs)?;
        self.lap("static");
        report::create_dir(&self.dir).map_err(io)?;
        self.write("mesh_nodes.csv", &report::mesh_nodes_csv(&self.model))?;
        self.write(
            "static_nodes.csv",
            &report::static_nodes_csv(&self.model, &st),
        )?;
        self.write(
            "static_elements.csv",
            &report::static_elements_csv(&self.model, &st),
        )?;
        if self.plots {
            // The comparison run with friction switched the other way (Fig. 8 and 9).
            let mut other_case = self.model.case.clone();
            other_case.statics.friction = !other_case.statics.friction;
            let other = statics::solve(&other_case, &self.model.mesh, &self.model.dofs);
            let (with, without) = match (&other, st.friction) {
                (Ok(o), true) => (&st, Some(o)),
                (Ok(o), false) => (o, Some(&st)),
                (Err(_), true) => (&st, None),
                (Err(_), false) => (&st, None),
            };
            if let Err(e) = &other {
                self.warnings.push(format!(
                    "the comparison static solve with friction {} failed: {e}",
                    if st.friction { "off" } else { "on" }
                ));
            }
            let d = self.dir.clone();
            let m = &self.model;
            plot::well_trajectory(m, &d.join("well_trajectory.svg")).map_err(plot_err)?;
            plot::static_displacements(m, &st, &d.join("static_displacements.svg"))
                .map_err(plot_err)?;
            plot::contact_forces(m, &st, &d.join("contact_forces.svg")).map_err(plot_err)?;
            plot::cross_section(m, with, without, section_md, &d.join("cross_section.svg"))
                .map_err(plot_err)?;
            plot::axial_force_and_torque(m, with, without, &d.join("axial_force_torque.svg"))
                .map_err(plot_err)?;
            for name in [
                "well_trajectory.svg",
                "static_displacements.svg",
                "contact_forces.svg",
                "cross_section.svg",
                "axial_force_torque.svg",
            ] {
                self.written.push(d.join(name));
            }
            self.lap("static_plots");
        }
        self.statics = Some(st);
        Ok(())
    }

    fn modal(&mut self) -> Result<(), Error> {
        let st = self
            .statics
            .as_ref()
            .ok_or_else(|| Error::Output("no statics".into()))?;
        let system = SystemMatrices::new(&self.model, st);
        let basis = ModalBasis::new(&self.model, &system)?;
        let reduced = ReducedSystem::new(&self.model, &system, &basis);
        self.lap("modal_basis");
        let elastic = basis.elastic_count();
        if elastic > basis.requested {
            self.warnings.push(format!(
                "basis widened from {} to {} modes to keep both copies of a double eigenvalue",
                basis.requested, elastic
            ));
        }
        if basis.eigenvalues.iter().any(|&l| l < 0.0) {
            self.warnings.push(
                "the symmetric part of K1 has a negative eigenvalue (a warning only: buckling \
                 is judged on the full non-symmetric system at rest)"
                    .into(),
            );
        }
        if campbell::buckled_at_rest(&reduced)? {
            self.warnings.push(
                "BUCKLED: the prestressed string has a real non-negative root at rest".into(),
            );
        }
        self.write("modes.csv", &report::modes_csv(&basis))?;
        self.system = Some(system);
        self.basis = Some(basis);
        self.reduced = Some(reduced);
        Ok(())
    }

    fn campbell(
        &mut self,
        threads: Option<usize>,
        mode_shapes: &[usize],
        speed: f64,
    ) -> Result<(), Error> {
        let (Some(basis), Some(reduced)) = (self.basis.take(), self.reduced.take()) else {
            return Err(Error::Output("no modal basis".into()));
        };
        let result = self.campbell_with(&basis, &reduced, threads, mode_shapes, speed);
        self.basis = Some(basis);
        self.reduced = Some(reduced);
        result
    }

    fn campbell_with(
        &mut self,
        basis: &ModalBasis,
        reduced: &ReducedSystem,
        threads: Option<usize>,
        mode_shapes: &[usize],
        speed: f64,
    ) -> Result<(), Error> {
        let threads =
            threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
        let show =
            std::io::stderr().is_terminal() && self.model.case.campbell.speeds_rpm.len() > 20;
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
        let c = campbell::campbell(&self.model, reduced, basis, threads, &progress)?;
        self.lap("campbell");
        let csv = report::campbell_csv(&c);
        self.write("campbell.csv", &csv)?;
        self.write("critical_speeds.csv", &report::critical_speeds_csv(&c))?;
        self.write("instability.csv", &report::instability_csv(&c))?;
        if c.buckled_at_rest {
            self.warnings
                .push("BUCKLED: a real non-negative root at rest (Omega = 0)".into());
        }
        if self.plots {
            let d = self.dir.clone();
            let m = &self.model;
            plot::campbell_diagram(m, &c, &d.join("campbell.svg")).map_err(plot_err)?;
            plot::growth_rates(m, &c, &d.join("growth_rate.svg")).map_err(plot_err)?;
            self.written.push(d.join("campbell.svg"));
            self.written.push(d.join("growth_rate.svg"));
            if !mode_shapes.is_empty() {
                let tracks = c.track_count();
                let mut shapes = Vec::new();
                for &t in mode_shapes {
                    if t >= tracks {
                        return Err(Error::Output(format!(
                            "--mode-shapes: track {t} does not exist (tracks 0..{})",
                            tracks.saturating_sub(1)
                        )));
                    }
                    let mode = campbell::mode_at(reduced, &basis.energy, &c, t, speed)?;
                    let shape = campbell::physical_shape(m, basis, &mode);
                    shapes.push(plot::ModeShape {
                        track: t,
                        speed_rpm: speed,
                        frequency_hz: mode.frequency_hz,
                        kind: mode.kind.kind,
                        shape,
                    });
                }
                plot::mode_shapes(m, &shapes, &d.join("mode_shapes.svg")).map_err(plot_err)?;
                plot::orbits(m, &shapes, &d.join("orbits.svg")).map_err(plot_err)?;
                self.written.push(d.join("mode_shapes.svg"));
                self.written.push(d.join("orbits.svg"));
            }
            self.lap("campbell_plots");
        }
        self.campbell = Some(c);
        Ok(())
    }

    fn finish(mut self) -> Result<(), Error> {
        self.lap("outputs");
        let summary = Summary {
            model: Some(&self.model),
            statics: self.statics.as_ref(),
            basis: self.basis.as_ref(),
            campbell: self.campbell.as_ref(),
            timings: self.timings.clone(),
            warnings: self.warnings.clone(),
        };
        let json = report::summary_json(&summary);
        let p = report::write_file(&self.dir, "summary.json", &json).map_err(io)?;
        self.written.push(p);
        print!("{}", human_summary(&self));
        Ok(())
    }
}

fn check_summary(model: &Model) -> String {
    use std::fmt::Write as _;
    let mesh = &model.mesh;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "case       {}  ({})",
        model.case.name,
        model.case.file.display()
    );
    let _ = writeln!(
        s,
        "mesh       {} nodes, {} elements, {} dofs ({} free), half bandwidth {}",
        mesh.nodes.len(),
        mesh.elements.len(),
        mesh.dof_count(),
        model.dofs.free_count(),
        model.dofs.half_bandwidth
    );
    let _ = writeln!(
        s,
        "string     {:.3} m, BHA {:.3} m, bit at MD {:.3} m, TVD {:.3} m",
        mesh.string_length(),
        model.case.bha_length(),
        mesh.nodes[mesh.bit_node].md,
        mesh.nodes[mesh.bit_node].position[2]
    );
    let _ = writeln!(s, "components (from the bit upward):");
    for c in &model.case.components {
        let count = mesh
            .elements
            .iter()
            .filter(|e| std::ptr::eq(&model.case.components[e.component], c))
            .count();
        let _ = writeln!(
            s,
            "  {:<11} {:<20} {} x {:.3} m, OD {:.4} m, ID {:.4} m, {} elements",
            c.kind.label(),
            c.name,
            c.count,
            c.length,
            c.od,
            c.id,
            count
        );
    }
    let _ = writeln!(s, "well sections (top down):");
    for (i, sec) in model.well.sections.iter().enumerate() {
        let clear: Vec<f64> = mesh
            .nodes
            .iter()
            .filter(|n| n.section == i)
            .map(|n| n.clearance)
            .collect();
        let (lo, hi) = clear
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &c| {
                (a.min(c), b.max(c))
            });
        let _ = writeln!(
            s,
            "  {:<12} to MD {:>8.1} m, diameter {:.4} m, friction {:.2}, clearance {}",
            sec.name,
            sec.bottom_md,
            sec.diameter,
            sec.friction,
            if clear.is_empty() {
                "(no node)".to_string()
            } else {
                format!("{lo:.4} .. {hi:.4} m")
            }
        );
    }
    let (lo, hi) = mesh
        .nodes
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), n| {
            (a.min(n.clearance), b.max(n.clearance))
        });
    let _ = writeln!(s, "clearance  min {lo:.4} m, max {hi:.4} m");
    let max_dls = mesh
        .nodes
        .iter()
        .map(|n| model.well.dogleg_severity_at(n.md))
        .fold(0.0, f64::max);
    let _ = writeln!(
        s,
        "well       max dogleg severity {max_dls:.2} deg/30 m, survey to MD {:.1} m",
        model.well.survey_end_md()
    );
    let gauges: Vec<String> = mesh
        .gauge_nodes
        .iter()
        .map(|&g| format!("node {g} (MD {:.2} m)", mesh.nodes[g].md))
        .collect();
    let _ = writeln!(
        s,
        "gauges     {}",
        if gauges.is_empty() {
            "none".to_string()
        } else {
            gauges.join(", ")
        }
    );
    let fixed: Vec<String> = (0..mesh.nodes.len())
        .filter_map(|k| {
            let names = model.dofs.constrained_names(k);
            (!names.is_empty()).then(|| format!("node {k}: {}", names.join(" ")))
        })
        .collect();
    let _ = writeln!(
        s,
        "constraints {}",
        if fixed.is_empty() {
            "none (held by supports only, or free)".to_string()
        } else {
            fixed.join("; ")
        }
    );
    for d in &model.case.disks {
        let node = mesh.node_at(d.at);
        let _ = writeln!(
            s,
            "disk       '{}' at node {node} (MD {:.3} m): m {:.4} kg, Ip {:.4e} kg m2, Id {:.4e} kg m2",
            d.name, mesh.nodes[node].md, d.mass, d.polar_inertia, d.diametral_inertia
        );
    }
    for p in &model.case.supports {
        let node = mesh.node_at(p.at);
        let k = p.lateral_stiffness;
        let c = p.lateral_damping;
        let _ = writeln!(
            s,
            "support    '{}' at node {node} (MD {:.3} m): k [{:e} {:e}; {:e} {:e}] N/m, kzz {:e} N/m, ktorsion {:e} N.m/rad, c [{:e} {:e}; {:e} {:e}] N.s/m, czz {:e}, ctorsion {:e}",
            p.name, mesh.nodes[node].md, k[0][0], k[0][1], k[1][0], k[1][1], p.axial_stiffness,
            p.torsional_stiffness, c[0][0], c[0][1], c[1][0], c[1][1], p.axial_damping,
            p.torsional_damping
        );
    }
    s
}

fn human_summary(run: &Run) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let m = &run.model;
    let _ = writeln!(
        s,
        "{}: {} nodes, {} elements, {} free dofs",
        m.case.name,
        m.mesh.nodes.len(),
        m.mesh.elements.len(),
        m.dofs.free_count()
    );
    if let Some(st) = &run.statics {
        let _ = writeln!(
            s,
            "static ({}): converged in {} iterations (residual {:.1e}); hook load {:.1} kN, surface torque {:.2} kN.m, {} nodes in contact, max penetration {:.2e} m",
            if !run.model.case.contact.enabled {
                "no contact"
            } else if st.friction {
                "with friction"
            } else {
                "no friction"
            },
            st.iterations,
            st.residual,
            // + 0.0 turns a -0.0 of a weightless case into 0.0.
            st.hook_load / 1e3 + 0.0,
            st.surface_torque / 1e3 + 0.0,
            st.contact_count(),
            st.max_penetration
        );
    }
    if let Some(b) = &run.basis {
        let f = b.frequencies_hz();
        let _ = writeln!(
            s,
            "modal basis: {} modes, {:.4} .. {:.4} Hz at rest (Sturm check: {} eigenvalues below {:.4e})",
            b.len(),
            f.first().copied().unwrap_or(0.0),
            f.last().copied().unwrap_or(0.0),
            b.sturm.1,
            b.sturm.0
        );
        let rigid: Vec<&str> = b.rigid_kinds().iter().map(|k| k.letter()).collect();
        if !rigid.is_empty() {
            let _ = writeln!(
                s,
                "rigid-body modes: {} at 0 Hz ({}), nothing holds them; kept out of the critical speeds and instability ranges",
                rigid.len(),
                rigid.join(", ")
            );
        }
    }
    if let Some(c) = &run.campbell {
        let lowest = first_of(
            c.critical_speeds.iter().map(|x| {
                format!(
                    "{:.1} rpm ({} track {}, order {})",
                    x.speed_rpm,
                    x.kind.letter(),
                    x.track,
                    x.order
                )
            }),
            5,
            "in all",
        );
        let _ = writeln!(
            s,
            "critical speeds: {}",
            if lowest.is_empty() {
                "none in the range".into()
            } else {
                lowest
            }
        );
        if c.instabilities.is_empty() {
            let _ = writeln!(s, "stability: stable over the whole speed range");
        } else {
            let ranges = first_of(
                c.instabilities.iter().map(|r| {
                    format!(
                        "track {} ({}) {:.1}-{:.1} rpm",
                        r.track,
                        r.kind.letter(),
                        r.from_rpm,
                        r.to_rpm
                    )
                }),
                6,
                "ranges",
            );
            let _ = writeln!(
                s,
                "UNSTABLE from {:.1} rpm: {ranges}",
                c.instability_onset_rpm().unwrap_or(f64::NAN)
            );
        }
    }
    for w in &run.warnings {
        let _ = writeln!(s, "warning: {w}");
    }
    let total: f64 = run.timings.iter().map(|t| t.1).sum();
    let _ = writeln!(s, "time {:.3} s; files in {}", total, run.dir.display());
    s
}

/// The first `limit` items joined by commas, then " ... (N <what>)" when there are more.
fn first_of(items: impl ExactSizeIterator<Item = String>, limit: usize, what: &str) -> String {
    let total = items.len();
    let head: Vec<String> = items.take(limit).collect();
    if total > limit {
        format!("{} ... ({total} {what})", head.join(", "))
    } else {
        head.join(", ")
    }
}

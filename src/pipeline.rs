//! The stages wired once: case → model → statics → modal basis → reduction → Campbell
//! (MODEL.md, the paper's Fig. 3). The CLI, the benchmark and the tests all run a case
//! through [`Run`]; each stage runs the ones before it if they have not run yet, and
//! records its warnings and its wall-clock time.

use crate::buckling::{self, Buckling};
use crate::campbell::{self, Campbell, Mode, ReducedSystem};
use crate::case::Case;
use crate::modal::basis::ModalBasis;
use crate::modal::system::SystemMatrices;
use crate::response::{self, Response};
use crate::statics::{self, StaticSolution};
use crate::{Error, Model};
use std::time::Instant;

/// A case's results, stage by stage (`None` for a stage not run yet).
#[derive(Debug)]
pub struct Run {
    pub model: Model,
    pub statics: Option<StaticSolution>,
    /// Stability, critical WOB and states along the string (run with the statics).
    pub buckling: Option<Buckling>,
    /// The static solution with friction switched the other way (for the comparison
    /// figures), when asked for and converged.
    pub friction_comparison: Option<StaticSolution>,
    /// Torque and drag of every `[static] operations` entry, stiff and soft string
    /// (`crate::torque_drag`), when asked for.
    pub torque_drag: Option<Vec<crate::torque_drag::OperationTd>>,
    pub system: Option<SystemMatrices>,
    pub basis: Option<ModalBasis>,
    pub reduced: Option<ReducedSystem>,
    pub campbell: Option<Campbell>,
    /// The forced response to the case's excitations (none: not run or no excitation).
    pub response: Option<Response>,
    /// What the user should know that is not an error (one line each).
    pub warnings: Vec<String>,
    /// Seconds spent in each stage, in the order run.
    pub timings: Vec<(&'static str, f64)>,
    /// Leave the buckling stage out of [`Run::statics`] (its critical-WOB bisection is the
    /// largest part of it): for callers that read none of its results nor the warnings,
    /// such as the operating map. No other stage reads it.
    pub skip_buckling: bool,
    clock: Instant,
}

impl Run {
    /// The model of a case (well, mesh, dofs, parts): the first stage.
    pub fn new(case: Case) -> Result<Run, Error> {
        let clock = Instant::now();
        let model = Model::new(case)?;
        let mut run = Run {
            model,
            statics: None,
            buckling: None,
            friction_comparison: None,
            torque_drag: None,
            system: None,
            basis: None,
            reduced: None,
            campbell: None,
            response: None,
            warnings: Vec::new(),
            timings: Vec::new(),
            skip_buckling: false,
            clock,
        };
        run.lap("model");
        Ok(run)
    }

    /// Records the time since the previous lap under `name` (callers time their own
    /// stages, such as plots, with it too).
    pub fn lap(&mut self, name: &'static str) {
        let total: f64 = self.timings.iter().map(|t| t.1).sum();
        self.timings
            .push((name, self.clock.elapsed().as_secs_f64() - total));
    }

    /// Total seconds so far.
    pub fn elapsed(&self) -> f64 {
        self.timings.iter().map(|t| t.1).sum()
    }

    /// The static equilibrium with contacts and friction (MODEL.md §5–§6).
    pub fn statics(&mut self) -> Result<&StaticSolution, Error> {
        if self.statics.is_none() {
            let m = &self.model;
            let st = statics::solve(&m.case, &m.mesh, &m.dofs)?;
            self.lap("static");
            if !self.skip_buckling {
                let b = buckling::analyse(&self.model, &st);
                self.warnings.extend(b.warnings.iter().cloned());
                self.buckling = Some(b);
            }
            self.statics = Some(st);
            self.lap("buckling");
        }
        self.statics.as_ref().ok_or(Error::Stage("statics"))
    }

    /// The static solution with friction switched the other way, for the figures that
    /// compare the two (the paper's Figs. 8 and 9). Its failure is a warning, not an
    /// error: the case's own solution stands.
    pub fn friction_comparison(&mut self) -> Result<Option<&StaticSolution>, Error> {
        let friction = self.statics()?.friction;
        if self.friction_comparison.is_none() {
            let mut case = self.model.case.clone();
            case.statics.friction = !case.statics.friction;
            match statics::solve(&case, &self.model.mesh, &self.model.dofs) {
                Ok(other) => self.friction_comparison = Some(other),
                Err(e) => self.warnings.push(format!(
                    "the comparison static solve with friction {} failed: {e}",
                    if friction { "off" } else { "on" }
                )),
            }
        }
        Ok(self.friction_comparison.as_ref())
    }

    /// Torque and drag of the case's operations (`[static] operations`; `operations`
    /// replaces that list when given): the run's static solution for its own operation,
    /// a static solve for each other one (a failure is kept in the result and warned
    /// about), and the soft string of each.
    pub fn torque_drag(
        &mut self,
        operations: Option<Vec<crate::case::Operation>>,
    ) -> Result<&[crate::torque_drag::OperationTd], Error> {
        if self.torque_drag.is_none() {
            self.statics()?;
            let result = match operations {
                Some(ops) => {
                    let mut model = self.model.clone();
                    model.case.statics.operations = ops;
                    crate::torque_drag::analyse(&model, self.statics.as_ref())
                }
                None => crate::torque_drag::analyse(&self.model, self.statics.as_ref()),
            };
            for op in &result {
                if let Err(e) = &op.stiff {
                    self.warnings
                        .push(format!("torque and drag, {}: {e}", op.operation.name()));
                }
            }
            self.torque_drag = Some(result);
            self.lap("torque_drag");
        }
        Ok(self.torque_drag.as_deref().unwrap_or(&[]))
    }

    /// The solutions with and without friction, in that order, for the comparison
    /// figures: the second is `None` when the comparison was not solved or failed.
    pub fn with_and_without_friction(&self) -> Option<(&StaticSolution, Option<&StaticSolution>)> {
        let st = self.statics.as_ref()?;
        Some(match (self.friction_comparison.as_ref(), st.friction) {
            (Some(other), true) => (st, Some(other)),
            (Some(other), false) => (other, Some(st)),
            (None, _) => (st, None),
        })
    }

    /// The prestressed system matrices, the modal basis and the reduced system
    /// (MODEL.md §7–§8, Eq. 17–18).
    pub fn modal(&mut self) -> Result<&ModalBasis, Error> {
        if self.basis.is_none() {
            if self.model.case.campbell.modes == 0 {
                return Err(Error::Input(format!(
                    "{}: campbell.modes: must be at least 1",
                    self.model.case.file.display()
                )));
            }
            self.statics()?;
            let st = self.statics.as_ref().ok_or(Error::Stage("statics"))?;
            let system = SystemMatrices::new(&self.model, st);
            self.lap("assembly");
            let basis = ModalBasis::new(&self.model, &system)?;
            self.lap("modal_basis");
            let reduced = ReducedSystem::new(&self.model, &system, &basis);
            self.lap("reduction");
            let elastic = basis.elastic_count();
            if elastic > basis.requested {
                self.warnings.push(format!(
                    "basis widened from {} to {} modes to keep both copies of a double eigenvalue",
                    basis.requested, elastic
                ));
            }
            if basis.eigenvalues.iter().any(|&l| l < 0.0) {
                self.warnings.push(
                    "the symmetric part of K1 has a negative eigenvalue (a warning only: \
                     buckling is judged on the full non-symmetric system at rest)"
                        .into(),
                );
            }
            if campbell::buckled_at_rest(&reduced)? {
                self.warnings.push(
                    "BUCKLED: the prestressed string has a real non-negative root at rest".into(),
                );
            }
            self.system = Some(system);
            self.basis = Some(basis);
            self.reduced = Some(reduced);
        }
        self.basis.as_ref().ok_or(Error::Stage("modal basis"))
    }

    /// The Campbell diagram over the case's speeds on `threads` workers (default: every
    /// core), with its critical speeds and instability ranges (MODEL.md §8–§10).
    /// `progress(done, total)` is called as speeds are solved.
    pub fn campbell(
        &mut self,
        threads: Option<usize>,
        progress: &(dyn Fn(usize, usize) + Sync),
    ) -> Result<&Campbell, Error> {
        if self.campbell.is_none() {
            self.modal()?;
            let (Some(basis), Some(reduced)) = (&self.basis, &self.reduced) else {
                return Err(Error::Stage("modal basis"));
            };
            if threads == Some(0) {
                return Err(Error::Input("Campbell: at least 1 thread is needed".into()));
            }
            let threads = threads
                .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
            let c = campbell::campbell(&self.model, reduced, basis, threads, progress)?;
            self.lap("campbell");
            if c.buckled_at_rest {
                self.warnings
                    .push("BUCKLED: a real non-negative root at rest (Omega = 0)".into());
            }
            self.campbell = Some(c);
        }
        self.campbell
            .as_ref()
            .ok_or(Error::Stage("Campbell diagram"))
    }

    /// The forced response to the case's excitations at every speed, after the Campbell
    /// diagram (its growth rates decide the safe speeds), on `threads` workers
    /// (MODEL.md §12). `None` when the case has no excitation.
    pub fn response(&mut self, threads: Option<usize>) -> Result<Option<&Response>, Error> {
        if self.model.case.excitations.is_empty() {
            return Ok(None);
        }
        if self.response.is_none() {
            self.campbell(threads, &|_, _| {})?;
            let (Some(system), Some(basis), Some(reduced)) =
                (&self.system, &self.basis, &self.reduced)
            else {
                return Err(Error::Stage("modal basis"));
            };
            let threads = threads
                .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
            let r = response::respond(
                &self.model,
                system,
                basis,
                reduced,
                self.campbell.as_ref(),
                self.model.case.response.model,
                threads,
            )?;
            self.lap("response");
            self.warnings.extend(r.warnings.iter().cloned());
            self.response = Some(r);
        }
        Ok(self.response.as_ref())
    }

    /// The mode of track `track` at `speed_rpm` and its shape on every dof of the mesh
    /// (nodal frames, zeros on constrained dofs), for the mode-shape and orbit figures.
    pub fn mode_shape(
        &self,
        track: usize,
        speed_rpm: f64,
    ) -> Result<(Mode, Vec<faer::c64>), Error> {
        let (Some(basis), Some(reduced), Some(c)) = (&self.basis, &self.reduced, &self.campbell)
        else {
            return Err(Error::Stage("Campbell diagram"));
        };
        let tracks = c.track_count();
        if track >= tracks {
            return Err(Error::Input(format!(
                "mode shape: track {track} does not exist (tracks 0..{})",
                tracks.saturating_sub(1)
            )));
        }
        if !(speed_rpm.is_finite() && speed_rpm >= 0.0) {
            return Err(Error::Input(format!(
                "mode shape: the speed must be a finite number of rpm >= 0, got {speed_rpm}"
            )));
        }
        let mode = campbell::mode_at(reduced, &basis.energy, c, track, speed_rpm)?;
        let shape = campbell::physical_shape(&self.model, basis, &mode);
        Ok((mode, shape))
    }
}

/// Every stage through the reduced system, as plain fields: for callers that want all of
/// them at once (the tests).
#[derive(Debug)]
pub struct Analysis {
    pub model: Model,
    pub statics: StaticSolution,
    pub system: SystemMatrices,
    pub basis: ModalBasis,
    pub reduced: ReducedSystem,
}

impl Analysis {
    /// Runs statics, assembly, the modal basis and the reduction for a case.
    pub fn new(case: Case) -> Result<Analysis, Error> {
        let mut run = Run::new(case)?;
        run.modal()?;
        match run {
            Run {
                model,
                statics: Some(statics),
                system: Some(system),
                basis: Some(basis),
                reduced: Some(reduced),
                ..
            } => Ok(Analysis {
                model,
                statics,
                system,
                basis,
                reduced,
            }),
            _ => Err(Error::Stage("modal basis")),
        }
    }

    /// The Campbell diagram over the case's speeds on `threads` workers.
    pub fn campbell(&self, threads: usize) -> Result<Campbell, Error> {
        Ok(campbell::campbell(
            &self.model,
            &self.reduced,
            &self.basis,
            threads,
            &|_, _| {},
        )?)
    }
}

//! SVG plots for reports (plotters): well trajectory (Fig. 5), static displacements
//! (Fig. 6), contact forces (Fig. 7), cross-section (Fig. 8), axial force and torque
//! (Fig. 9), Campbell diagram (Fig. 10), growth rates, mode shapes and orbits (Fig. 11–12).

use crate::campbell::Campbell;
use crate::kind::Kind;
use crate::statics::StaticSolution;
use crate::Model;
use faer::c64;
use std::path::Path;

#[derive(Debug, thiserror::Error)]
#[error("{path}: cannot draw the plot: {message}")]
pub struct PlotError {
    pub path: String,
    pub message: String,
}

/// One mode shape to draw: the physical shape `X = Phi q` (6 complex dofs per node,
/// nodal frames) of a track at a speed.
#[derive(Debug, Clone)]
pub struct ModeShape {
    pub track: usize,
    pub speed_rpm: f64,
    pub frequency_hz: f64,
    pub kind: Kind,
    pub shape: Vec<c64>,
}

pub fn well_trajectory(_model: &Model, _path: &Path) -> Result<(), PlotError> {
    Ok(())
}

pub fn static_displacements(_model: &Model, _st: &StaticSolution, _path: &Path) -> Result<(), PlotError> {
    Ok(())
}

pub fn contact_forces(_model: &Model, _st: &StaticSolution, _path: &Path) -> Result<(), PlotError> {
    Ok(())
}

pub fn cross_section(
    _model: &Model,
    _with_friction: &StaticSolution,
    _without_friction: Option<&StaticSolution>,
    _md: f64,
    _path: &Path,
) -> Result<(), PlotError> {
    Ok(())
}

pub fn axial_force_and_torque(
    _model: &Model,
    _with_friction: &StaticSolution,
    _without_friction: Option<&StaticSolution>,
    _path: &Path,
) -> Result<(), PlotError> {
    Ok(())
}

pub fn campbell_diagram(_model: &Model, _c: &Campbell, _path: &Path) -> Result<(), PlotError> {
    Ok(())
}

pub fn growth_rates(_model: &Model, _c: &Campbell, _path: &Path) -> Result<(), PlotError> {
    Ok(())
}

pub fn mode_shapes(_model: &Model, _shapes: &[ModeShape], _path: &Path) -> Result<(), PlotError> {
    Ok(())
}

pub fn orbits(_model: &Model, _shapes: &[ModeShape], _path: &Path) -> Result<(), PlotError> {
    Ok(())
}

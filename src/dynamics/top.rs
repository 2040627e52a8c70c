//! The top drive in the time domain (docs/stick-slip.md).
//!
//! `mode = "speed"`: the top's rotation is held to the set-point (issue 28's imposed
//! speed). `mode = "pi"`: the top's torsional dof is freed and carries the top drive's
//! inertia `J` and its speed controller. The rotation is measured from the set-point's
//! own rigid rotation `theta_sp(t)` (the reference every torsional dof is taken from), so
//! with `x` the top's twist from it the PI law
//! `tau = kp (Omega_sp − Omega) + ki ∫ (Omega_sp − Omega) dt + kd (Omega_sp' − Omega')`
//! is, exactly, `tau = tau_0 − kp x' − ki x − kd x''`: a torsional damper `kp`, a spring
//! `ki` and an added inertia `kd` between the top drive and the set-point's rotation, and
//! `tau_0` the integral's initial state, the static surface torque. The dynamics are
//! written about the static equilibrium, where the clamp's reaction `tau_0` balances the
//! string: freed, the dof keeps it as a constant load, whose increment is 0, so only the
//! controller's terms enter. The spin inertia `−M r Omega_sp'` of the reference
//! (`loads::TimeLoads`) loads `J` too.
//!
//! `bit.mode = "wob"` frees the top's axial dof the same way: the static hook load held
//! constant (the WOB then follows from the axial balance at the bit).

use super::DynamicsError;
use crate::case::{BitMode, SimulateSettings, TopDrive};
use crate::model::dofs::DofMap;
use crate::Model;

/// The model the dynamics run on: the case's, with the top's rotation freed for a PI
/// top drive and its axial dof for a constant hook load. `None`: the case's own dofs.
pub fn dynamic_model(model: &Model, settings: &SimulateSettings) -> Option<Model> {
    let free_rz = matches!(settings.top, TopDrive::Pi { .. });
    let free_w = settings.bit.is_some_and(|b| b.mode == BitMode::Wob);
    if !free_rz && !free_w {
        return None;
    }
    let mut fixed: Vec<bool> = model.dofs.free_index.iter().map(|i| i.is_none()).collect();
    if free_rz {
        fixed[5] = false;
    }
    if free_w {
        fixed[2] = false;
    }
    let mut m = model.clone();
    m.dofs = DofMap::from_fixed(&fixed);
    Some(m)
}

/// The top drive's terms on the free dofs of the dynamic model.
pub struct Top {
    /// Free index of the top's rz when the controller drives it.
    pub rotation: Option<usize>,
    /// `(J + kd, kp, ki)` on that dof.
    pub diagonal: (f64, f64, f64),
}

impl Top {
    pub fn new(model: &Model, settings: &SimulateSettings) -> Result<Top, DynamicsError> {
        let dofs = &model.dofs;
        let (rotation, diagonal) = match settings.top {
            TopDrive::Speed => (None, (0.0, 0.0, 0.0)),
            TopDrive::Pi {
                inertia,
                kp,
                ki,
                kd,
            } => {
                let i = dofs.free_index[5].ok_or_else(|| {
                    DynamicsError::Input("simulate.top: the top's rotation is not free".into())
                })?;
                (Some(i), (inertia + kd, kp, ki))
            }
        };
        Ok(Top { rotation, diagonal })
    }
}

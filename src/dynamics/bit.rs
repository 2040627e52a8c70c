//! The bit–rock law of Richard, Germay and Detournay (MODEL.md §13, docs/stick-slip.md).
//!
//! Richard, Germay & Detournay (2007), "A simplified model to explore the root cause of
//! stick–slip vibrations in drilling systems with drag bits", J. Sound Vib. 305, 432–456;
//! Germay, Denoël & Detournay (2009), "Multiple mode analysis of the self-excited
//! vibrations of rotary drilling systems", J. Sound Vib. 325, 362–381.
//!
//! Bit radius `a`, `N` blades, axial position `U` (downward) and angle `Phi`:
//! - depth of cut (per revolution) `d = N (U(t) − U(t − t_N))`, the delay `t_N` from
//!   `Phi(t) − Phi(t − t_N) = 2 pi / N` (state-dependent: found in the history of the
//!   accepted steps, `U` interpolated linearly in `Phi`);
//! - cutting `W_c = zeta a eps d`, `T_c = ½ a² eps d`; wear-flat contact
//!   `W_f = a l sigma`, `T_f = ½ mu gamma a W_f`;
//! - `W = W_c + W_f`, `T = T_c psi⁺ + T_f psi` with `psi = tanh(Phi' / omega_r)` the
//!   regularized sign of the bit's rotation (`psi⁺ = max(psi, 0)`: no cutting torque
//!   while the bit stands or turns back; the contact's torque opposes either sense) and
//!   `omega_r = v_e / a` (`friction.regularization` at the bit's radius);
//! - the bit off bottom (`d ≤ 0`): no force; the contact switched on over a depth `d_r`
//!   (a smooth step `h(d)`, `d_r` a hundredth of the initial depth of cut) so that
//!   Newton sees no jump.
//!
//! The set-valued contact of the papers (any value between 0 and `a l sigma` while the
//! bit does not move down) is taken at its upper value whenever the bit touches; while
//! the bit stands still its cutting face carries `W_c` of the depth of cut it stopped
//! with plus what it is pressed further (a stiff support `zeta a eps N` per metre).
//! The dynamics take the increment of the law's forces from the case's static WOB and
//! TOB, which are in the static equilibrium.

use super::wall::JacobianTerms;
use super::DynamicsError;
use crate::case::{BitMode, BitSettings, SimulateSettings};
use crate::Model;
use std::f64::consts::PI;

/// The steady drilling of the law at a WOB (RGD: `W = zeta a eps d + a l sigma`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Steady {
    /// m per revolution.
    pub depth_of_cut: f64,
    /// N·m.
    pub torque: f64,
    /// m/s at the speed asked.
    pub rop: f64,
}

/// The law's closed-form steady state at `wob` (N) and `omega` (rad/s); `None` below the
/// contact threshold `a l sigma` (the bit does not cut).
pub fn steady(law: &BitSettings, wob: f64, omega: f64) -> Option<Steady> {
    let a = law.radius;
    let wf = a * law.wear_length * law.sigma;
    if wob <= wf {
        return None;
    }
    let d = (wob - wf) / (law.zeta * a * law.epsilon);
    Some(Steady {
        depth_of_cut: d,
        torque: 0.5 * a * a * law.epsilon * d + 0.5 * law.mu * law.gamma * a * wf,
        rop: d * omega / (2.0 * PI),
    })
}

/// What the bit does at one evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BitState {
    /// N, the law's WOB (0 off bottom).
    pub wob: f64,
    /// N·m, the law's torque on bit.
    pub tob: f64,
    /// m per revolution.
    pub depth_of_cut: f64,
    /// U (m): the bit's axial position from its start, downward.
    pub position: f64,
    pub on_bottom: bool,
}

/// The bit of a run: its law, dofs, the static loads and the history of its motion.
pub struct Bit {
    law: BitSettings,
    /// Free indices of the bit's `w` and `rz`.
    w: Option<usize>,
    rz: Option<usize>,
    /// The case's static WOB and TOB (in the static equilibrium).
    static_loads: (f64, f64),
    /// m/s: the descent of the reference (the hook in mode `rop`), 0 otherwise.
    descent: f64,
    /// No law: the bit off bottom (the static bit loads removed).
    off_bottom: bool,
    /// Before t = 0: steady drilling at `omega0` and the ROP `rop0`.
    omega0: f64,
    rop0: f64,
    /// The contact's switch-on depth d_r (m).
    switch: f64,
    /// rad/s: the regularization of the sign of the rotation.
    omega_r: f64,
    /// History of the accepted steps: angle, axial position.
    phi: Vec<f64>,
    u: Vec<f64>,
}

/// `h(d)`, `h'(d)`: 0 below 0, 1 above `dr`, the smooth cubic between.
fn switch_on(d: f64, dr: f64) -> (f64, f64) {
    if d <= 0.0 {
        (0.0, 0.0)
    } else if d >= dr {
        (1.0, 0.0)
    } else {
        let s = d / dr;
        (s * s * (3.0 - 2.0 * s), 6.0 * s * (1.0 - s) / dr)
    }
}

impl Bit {
    /// The bit of `[simulate] bit` on the dynamic model; `None` without the table.
    pub fn new(model: &Model, settings: &SimulateSettings) -> Result<Option<Bit>, DynamicsError> {
        let Some(law) = settings.bit else {
            return Ok(None);
        };
        let case = &model.case;
        let node = model.mesh.bit_node;
        let static_loads = case.statics.bit_loads(&case.loads);
        let on_bottom_statics = case.statics.bit_on_bottom(&case.loads);
        let omega0 = settings.speed.rpm_at(0.0) * PI / 30.0;
        let mut bit = Bit {
            law,
            w: model.dofs.free_index[6 * node + 2],
            rz: model.dofs.free_index[6 * node + 5],
            static_loads,
            descent: 0.0,
            off_bottom: law.mode == BitMode::OffBottom,
            omega0,
            rop0: 0.0,
            switch: 0.0,
            omega_r: settings.friction.regularization / law.radius.max(1e-3),
            phi: Vec::new(),
            u: Vec::new(),
        };
        if bit.off_bottom {
            if on_bottom_statics {
                return Err(DynamicsError::Input(
                    "simulate.bit.mode = \"off_bottom\" needs the static equilibrium off bottom ([static] operation = \"rotating_off_bottom\" or a tripping one)".into(),
                ));
            }
            return Ok(Some(bit));
        }
        if !on_bottom_statics {
            return Err(DynamicsError::Input(format!(
                "simulate.bit.mode = \"{}\" needs the static equilibrium on bottom ([static] operation = \"rotating_on_bottom\")",
                if law.mode == BitMode::Wob { "wob" } else { "rop" }
            )));
        }
        if bit.w.is_none() || bit.rz.is_none() {
            return Err(DynamicsError::Input(
                "simulate.bit: the bit's axial and torsional dofs must be free (a [[constraints]] entry holds them)".into(),
            ));
        }
        if let Some(w) = law.wob {
            if (w - static_loads.0).abs() > 1e-9 * w.abs().max(1.0) {
                return Err(DynamicsError::Input(format!(
                    "simulate.bit.wob = {w} N differs from the static WOB of [loads] wob ({} N): the constant hook load is the static one; give the same value or leave bit.wob out",
                    static_loads.0
                )));
            }
        }
        if omega0 <= 0.0 {
            return Err(DynamicsError::Input(
                "simulate.speed_rpm: on bottom the run starts from steady drilling: the set-point at t = 0 must be above 0 rpm".into(),
            ));
        }
        let s = steady(&law, static_loads.0, omega0).ok_or_else(|| {
            DynamicsError::Input(format!(
                "simulate.bit: the static WOB ({:.1} N) is not above the wear flats' contact force a l sigma = {:.1} N: the bit does not cut",
                static_loads.0,
                law.radius * law.wear_length * law.sigma
            ))
        })?;
        bit.rop0 = s.rop;
        bit.switch = 0.01 * s.depth_of_cut;
        if let BitMode::Rop(v) = law.mode {
            bit.descent = v;
        }
        Ok(Some(bit))
    }

    /// The ROP (m/s) of the steady drilling the run starts from (0 off bottom).
    pub fn initial_rop(&self) -> f64 {
        self.rop0
    }

    pub fn is_free_axially(&self) -> bool {
        self.law.mode == BitMode::Wob
    }

    fn angle(&self, theta: f64, x: &[f64]) -> f64 {
        theta + self.rz.map_or(0.0, |i| x[i])
    }

    fn position(&self, t: f64, x: &[f64]) -> f64 {
        self.descent * t + self.w.map_or(0.0, |i| x[i])
    }

    /// `U(t − t_N)`: the axial position where the bit's angle was `target`, the latest
    /// time it was there (before the history, the steady drilling of t < 0).
    fn position_at_angle(&self, target: f64, now: (f64, f64)) -> f64 {
        let n = self.phi.len();
        if n == 0 || target >= self.phi[n - 1] {
            // Between the last accepted step and now.
            if let Some(&last) = self.phi.last() {
                let (phi1, u1) = now;
                let span = phi1 - last;
                if span > 0.0 {
                    let s = ((target - last) / span).clamp(0.0, 1.0);
                    return self.u[n - 1] + s * (u1 - self.u[n - 1]);
                }
                return self.u[n - 1];
            }
        }
        for k in (0..n.saturating_sub(1)).rev() {
            let (p0, p1) = (self.phi[k], self.phi[k + 1]);
            if (p0 - target) * (p1 - target) <= 0.0 && p0 != p1 {
                let s = (target - p0) / (p1 - p0);
                return self.u[k] + s * (self.u[k + 1] - self.u[k]);
            }
        }
        // Before the history: Phi = omega0 t, U = rop0 t for t < 0 (history starts at 0).
        let start = self.phi.first().copied().unwrap_or(0.0);
        let u0 = self.u.first().copied().unwrap_or(0.0);
        u0 + self.rop0 * (target - start) / self.omega0
    }

    /// Adds the increment of the bit's forces from the static WOB and TOB to `f` at time
    /// `t`, reference angle `theta` and state `(x, v)`; with `jacobian`, pushes
    /// `−(cx dF/dx + cv dF/dv)` (the delay's dependence on the angle left out: Newton's
    /// tangent only).
    pub fn add_forces(
        &self,
        t: f64,
        (theta, omega): (f64, f64),
        x: &[f64],
        v: &[f64],
        f: &mut [f64],
        jacobian: Option<JacobianTerms>,
    ) -> BitState {
        let (w0, t0) = self.static_loads;
        let (Some(iw), Some(irz)) = (self.w, self.rz) else {
            if self.off_bottom {
                if let Some(i) = self.w {
                    f[i] += w0;
                }
                if let Some(i) = self.rz {
                    f[i] += t0;
                }
            }
            return BitState::default();
        };
        let u_now = self.position(t, x);
        if self.off_bottom {
            f[iw] += w0;
            f[irz] += t0;
            return BitState {
                position: u_now,
                ..BitState::default()
            };
        }
        let law = &self.law;
        let a = law.radius;
        let n = law.blades;
        let phi = self.angle(theta, x);
        let u_back = self.position_at_angle(phi - 2.0 * PI / n, (phi, u_now));
        let d = n * (u_now - u_back);
        let (h, dh) = switch_on(d, self.switch);
        let rate = omega + v[irz];
        let psi = (rate / self.omega_r).tanh();
        let dpsi = (1.0 - psi * psi) / self.omega_r;
        let (psi_plus, dpsi_plus) = if psi > 0.0 { (psi, dpsi) } else { (0.0, 0.0) };
        let cut_w = law.zeta * a * law.epsilon;
        let cut_t = 0.5 * a * a * law.epsilon;
        let wf = a * law.wear_length * law.sigma;
        let tf = 0.5 * law.mu * law.gamma * a * wf;
        let dpos = d.max(0.0);
        let wob = cut_w * dpos * h + wf * h;
        let tob = cut_t * dpos * h * psi_plus + tf * h * psi;
        f[iw] -= wob - w0;
        f[irz] -= tob - t0;
        if let Some((cx, cv, terms)) = jacobian {
            // d/dU at the current time: dd/dU = N.
            let ddh = n * (h + dpos * dh);
            let dw_du = cut_w * ddh + wf * dh * n;
            let dt_du = cut_t * ddh * psi_plus + tf * dh * n * psi;
            let dt_drate = cut_t * dpos * h * dpsi_plus + tf * h * dpsi;
            terms.push((iw, iw, cx * dw_du));
            terms.push((irz, iw, cx * dt_du));
            terms.push((irz, irz, cv * dt_drate));
        }
        BitState {
            wob,
            tob,
            depth_of_cut: d,
            position: u_now,
            on_bottom: d > 0.0,
        }
    }

    /// Keeps the accepted state at `t` in the history.
    pub fn accept(&mut self, t: f64, theta: f64, x: &[f64]) {
        let phi = self.angle(theta, x);
        let u = self.position(t, x);
        self.phi.push(phi);
        self.u.push(u);
        // Older than two blade passages behind the oldest angle needed: not needed.
        let keep_from = phi - 4.0 * PI / self.law.blades.max(1.0);
        if self.phi.len() > 4096 {
            // Everything before the last time the angle was below that is never searched.
            let last_below = self.phi.iter().rposition(|&p| p < keep_from).unwrap_or(0);
            let cut = last_below.saturating_sub(1);
            if cut > 2048 {
                self.phi.drain(..cut);
                self.u.drain(..cut);
            }
        }
    }
}

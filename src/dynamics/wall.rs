//! The wall in the time domain: at every node that may touch, the regularized contact
//! law of MODEL.md §5 on the actual gap (`fe::contact`, never linearized) and the
//! friction of the contact point's sliding velocity (MODEL.md §13, [`super::friction`]).
//!
//! At a node at `(u, v)` (static plus dynamic displacement, nodal frame) with
//! `e_r = (u, v)/r`, `e_t = (−v, u)/r`, normal force `N` (the law's), the contact point
//! `Re e_r` of a string spinning at `Omega + rz'` slides at
//! `s = (s_t, s_z) = ((Omega + rz') Re + (u', v')·e_t, w')` on the wall; the friction is
//! `−mu(|s|) N s/|s|`: `F_t e_t` on `(u, v)`, `F_z` on `w` and the torque `Re F_t` on
//! `rz`. The dynamics use the increment of these forces from their static values
//! (the static contact forces stay in the static equilibrium).

use super::friction::Friction;
use crate::fe::contact::ContactLaw;

/// `(cx, cv, terms)`: the Jacobian entries `−(cx dF/dx + cv dF/dv)` go into `terms`.
pub type JacobianTerms<'a> = (f64, f64, &'a mut Vec<(usize, usize, f64)>);

/// One node that may touch the wall.
#[derive(Debug, Clone)]
pub struct WallNode {
    pub node: usize,
    /// Free indices of `u, v, w, rz` (`None` where constrained).
    pub index: [Option<usize>; 4],
    /// Static lateral displacement `(u, v)` (m).
    pub static_position: [f64; 2],
    /// The static contact's generalized force on `u, v, w, rz`.
    pub static_force: [f64; 4],
    pub clearance: f64,
    pub outer_radius: f64,
    pub friction: Friction,
    /// N·s/m: the normal dashpot of the contact (`[simulate] restitution`, 0: none).
    pub damping: f64,
    /// Inside this radius (m) the law's force is below [`QUIET_FORCE`] times
    /// `k_c j0` ([`quiet_radius`]): the node is off the wall and is not evaluated.
    pub quiet_radius: f64,
}

/// The force, as a fraction of `k_c j0` (the force of a penetration equal to the
/// clearance), below which a node off the wall is left out of an evaluation: the
/// regularized law's tail away from the wall decays as `1/G²` and is never exactly zero;
/// this bounds what is left out far below any residual tolerance (4e-7 N for the paper's
/// `k_c` and pipe clearance).
pub const QUIET_FORCE: f64 = 1e-12;

/// The dashpot's share of the contact, `(1 + tanh(pi lambda G)) / 2`, and its derivative
/// in G: the law's own smoothing of the step at `G = 0` over `1/lambda`, decaying
/// exponentially away from the wall (the atan of the law's stiffness decays as `1/G`,
/// which would leave a dashpot acting millimetres off the wall).
pub fn contact_activation(lambda: f64, gap: f64) -> (f64, f64) {
    let x = std::f64::consts::PI * lambda * gap;
    let t = x.tanh();
    (
        0.5 * (1.0 + t),
        0.5 * std::f64::consts::PI * lambda * (1.0 - t * t),
    )
}

/// The dashpot `c = 2 ζ sqrt(k m)` of a linear spring–dashpot contact of stiffness `k`
/// and mass `m` whose coefficient of restitution is `e`: `ζ = −ln e / sqrt(π² + ln² e)`
/// (the half-cycle of the damped oscillator, e.g. Stronge, *Impact Mechanics*, 2000, or
/// Goldsmith, *Impact*, 1960); 0 for `e = 1`.
pub fn restitution_damping(e: f64, k: f64, m: f64) -> f64 {
    if e >= 1.0 {
        return 0.0;
    }
    let l = e.ln();
    let zeta = -l / (std::f64::consts::PI.powi(2) + l * l).sqrt();
    2.0 * zeta * (k * m).sqrt()
}

/// The radius below which the contact force of `law` with clearance `j0` is below
/// `QUIET_FORCE k_c j0` (bisection on the gap: the force grows with it), and never less
/// than the taper's `j0 / 4`, inside which the law gives no force at all.
pub fn quiet_radius(law: &ContactLaw, j0: f64) -> f64 {
    let cut = QUIET_FORCE * law.stiffness * j0;
    let taper = 0.25 * j0;
    if law.force_magnitude(taper - j0).0 > cut {
        return taper;
    }
    // The force at gap `lo` is below the cut, at `hi` above it (or `hi` = 0).
    let (mut lo, mut hi) = (taper - j0, 0.0f64);
    if law.force_magnitude(hi).0 <= cut {
        return j0;
    }
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if law.force_magnitude(mid).0 <= cut {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    j0 + lo
}

/// The wall of the whole string.
#[derive(Debug, Clone)]
pub struct Wall {
    pub law: ContactLaw,
    pub nodes: Vec<WallNode>,
}

/// What one evaluation gives: the normal force of each wall node (N) and the worst gap.
#[derive(Debug, Clone, Default)]
pub struct WallState {
    pub normal: Vec<f64>,
    /// Nodes in contact (`G > 0`), for the reuse of the factorization.
    pub touching: Vec<bool>,
}

impl Wall {
    /// Adds the increment of the wall forces to `f` (free dofs) for the dynamic state
    /// `(x, v)` at top speed `omega` (rad/s); fills `state`; when `jacobian` is given as
    /// `(cx, cv, terms)`, pushes `−(cx dF/dx + cv dF/dv)` entries into `terms`.
    pub fn add_forces(
        &self,
        x: &[f64],
        v: &[f64],
        omega: f64,
        f: &mut [f64],
        state: &mut WallState,
        mut jacobian: Option<JacobianTerms>,
    ) {
        state.normal.resize(self.nodes.len(), 0.0);
        state.touching.resize(self.nodes.len(), false);
        let get = |y: &[f64], i: Option<usize>| i.map_or(0.0, |i| y[i]);
        for (k, n) in self.nodes.iter().enumerate() {
            let [iu, iv, iw, irz] = n.index;
            let u = n.static_position[0] + get(x, iu);
            let w = n.static_position[1] + get(x, iv);
            if u * u + w * w < n.quiet_radius * n.quiet_radius {
                // Off the wall: no force (to QUIET_FORCE), the static one taken away.
                state.normal[k] = 0.0;
                state.touching[k] = false;
                for (a, ia) in n.index.iter().enumerate() {
                    if let Some(i) = ia {
                        f[*i] -= n.static_force[a];
                    }
                }
                continue;
            }
            let c = self
                .law
                .evaluate_split(u, w, n.clearance, [0.0; 3], n.outer_radius);
            state.touching[k] = c.gap > 0.0;
            let mut q = [c.force[0], c.force[1], 0.0, 0.0];
            // dQ/d(u, v) (4×2) and dQ/d(u', v', w', rz') (4×4).
            let mut dq_dx = [[0.0; 2]; 4];
            let mut dq_dv = [[0.0; 4]; 4];
            for a in 0..2 {
                for b in 0..2 {
                    dq_dx[a][b] = c.force_jacobian[a][b];
                }
            }
            let r = u.hypot(w);
            // The normal force N with the contact dashpot, and dN/d(u, v), dN/d(u', v').
            let mut nf = c.normal_force;
            let mut dn_dx = if r > 0.0 {
                [
                    (u * c.normal_stiffness[0][0] + w * c.normal_stiffness[1][0]) / r,
                    (u * c.normal_stiffness[0][1] + w * c.normal_stiffness[1][1]) / r,
                ]
            } else {
                [0.0; 2]
            };
            let mut dn_dv = [0.0; 2];
            if n.damping > 0.0 && nf > 0.0 && r > 0.0 {
                let er = [u / r, w / r];
                let et = [-er[1], er[0]];
                let (vu, vv) = (get(v, iu), get(v, iv));
                let radial = vu * er[0] + vv * er[1];
                let tangential = vu * et[0] + vv * et[1];
                let (on, don) = contact_activation(self.law.regularization, c.gap);
                let fd = n.damping * on * radial;
                if nf + fd > 0.0 {
                    nf += fd;
                    q[0] -= fd * er[0];
                    q[1] -= fd * er[1];
                    // d radial / d(u, v) = tangential e_t / r; d e_r / d(u, v) = e_t e_t^T / r.
                    for b in 0..2 {
                        let dfd = n.damping * (don * radial * er[b] + on * tangential * et[b] / r);
                        dn_dx[b] += dfd;
                        dn_dv[b] = n.damping * on * er[b];
                        for a in 0..2 {
                            dq_dx[a][b] -= dfd * er[a] + fd * et[a] * et[b] / r;
                            dq_dv[a][b] -= dn_dv[b] * er[a];
                        }
                    }
                } else {
                    // The dashpot does not pull: no normal force while it would.
                    nf = 0.0;
                    q = [0.0; 4];
                    dq_dx = [[0.0; 2]; 4];
                    dn_dx = [0.0; 2];
                }
            }
            state.normal[k] = nf;
            let fric = &n.friction;
            if nf > 0.0 && r > 0.0 && fric.static_factor.max(fric.dynamic_factor) > 0.0 {
                let er = [u / r, w / r];
                let et = [-er[1], er[0]];
                let re = n.outer_radius;
                let st = (omega + get(v, irz)) * re + get(v, iu) * et[0] + get(v, iv) * et[1];
                let sz = get(v, iw);
                let speed = st.hypot(sz);
                let (g, dmu) = fric.ratio(speed);
                let (ft, fz) = (-nf * g * st, -nf * g * sz);
                q[0] += ft * et[0];
                q[1] += ft * et[1];
                q[2] += fz;
                q[3] += re * ft;
                // B maps (F_t, F_z) to the generalized forces and ds/dq' = B^T.
                let bm = [[et[0], 0.0], [et[1], 0.0], [0.0, 1.0], [re, 0.0]];
                // dF/ds = −N (g I + (mu' − g) ŝ ŝ^T).
                let sh = if speed > 0.0 {
                    [st / speed, sz / speed]
                } else {
                    [1.0, 0.0]
                };
                let mut dfds = [[0.0; 2]; 2];
                for a in 0..2 {
                    for b in 0..2 {
                        let id = if a == b { g } else { 0.0 };
                        dfds[a][b] = -nf * (id + (dmu - g) * sh[a] * sh[b]);
                    }
                }
                for i in 0..4 {
                    for j in 0..4 {
                        let mut s = 0.0;
                        for a in 0..2 {
                            for b in 0..2 {
                                s += bm[i][a] * dfds[a][b] * bm[j][b];
                            }
                        }
                        dq_dv[i][j] += s;
                    }
                }
                // Through N: dN/d(u, v) = e_r^T (−dFn/d(u, v)) plus the dashpot's, and
                // its dN/d(u', v').
                let dn = dn_dx;
                let per_n = [-g * st, -g * sz];
                for b in 0..2 {
                    let (dft, dfz) = (per_n[0] * dn_dv[b], per_n[1] * dn_dv[b]);
                    dq_dv[0][b] += et[0] * dft;
                    dq_dv[1][b] += et[1] * dft;
                    dq_dv[2][b] += dfz;
                    dq_dv[3][b] += re * dft;
                }
                // Through the direction: d e_t / d(u, v) = −e_r e_t^T / r, so
                // d s_t / d(u, v) = −((u', v')·e_r) e_t^T / r.
                let radial_rate = get(v, iu) * er[0] + get(v, iv) * er[1];
                let dst = [-radial_rate * et[0] / r, -radial_rate * et[1] / r];
                let det = [
                    [-er[0] * et[0] / r, -er[0] * et[1] / r],
                    [-er[1] * et[0] / r, -er[1] * et[1] / r],
                ];
                for b in 0..2 {
                    // (dF_t, dF_z) / d x_b through N and through s_t.
                    let dft = per_n[0] * dn[b] + dfds[0][0] * dst[b];
                    let dfz = per_n[1] * dn[b] + dfds[1][0] * dst[b];
                    dq_dx[0][b] += et[0] * dft + ft * det[0][b];
                    dq_dx[1][b] += et[1] * dft + ft * det[1][b];
                    dq_dx[2][b] += dfz;
                    dq_dx[3][b] += re * dft;
                }
            }
            for (a, ia) in n.index.iter().enumerate() {
                if let Some(i) = ia {
                    f[*i] += q[a] - n.static_force[a];
                }
            }
            if let Some((cx, cv, terms)) = jacobian.as_mut() {
                if nf == 0.0 {
                    continue;
                }
                for (a, ia) in n.index.iter().enumerate() {
                    let Some(i) = ia else { continue };
                    for (b, ib) in n.index.iter().enumerate() {
                        let Some(j) = ib else { continue };
                        let mut value = *cv * dq_dv[a][b];
                        if b < 2 {
                            value += *cx * dq_dx[a][b];
                        }
                        if value != 0.0 {
                            terms.push((*i, *j, -value));
                        }
                    }
                }
            }
        }
    }
}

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
            state.normal[k] = c.normal_force;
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
            let fric = &n.friction;
            if c.normal_force > 0.0 && r > 0.0 && fric.static_factor.max(fric.dynamic_factor) > 0.0
            {
                let er = [u / r, w / r];
                let et = [-er[1], er[0]];
                let re = n.outer_radius;
                let st = (omega + get(v, irz)) * re + get(v, iu) * et[0] + get(v, iv) * et[1];
                let sz = get(v, iw);
                let speed = st.hypot(sz);
                let (g, dmu) = fric.ratio(speed);
                let nf = c.normal_force;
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
                        dq_dv[i][j] = s;
                    }
                }
                // Through N: dN/d(u, v) = e_r^T (−dFn/d(u, v)).
                let dn = [
                    er[0] * c.normal_stiffness[0][0] + er[1] * c.normal_stiffness[1][0],
                    er[0] * c.normal_stiffness[0][1] + er[1] * c.normal_stiffness[1][1],
                ];
                let per_n = [-g * st, -g * sz];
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
                if c.normal_force == 0.0 {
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

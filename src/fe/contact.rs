//! The regularized contact of a node with the casing or the hole wall, with static
//! friction (MODEL.md §5; the paper's Eq. 8–11 and 15).
//!
//! In the node's frame, with `r = sqrt(u² + v²)`, gap `G = r - j0`,
//! `e_r = (u, v)/r` and `e_t = (-v, u)/r`:
//! - Eq. 9, regularized stiffness `Kc(G) = kc/2 [(2/pi) atan(pi lambda G) + 1]`;
//! - Eq. 8, normal force `Fn = -f e_r` with `f = Kc(G) G`;
//! - Eq. 15, static friction force `-mu f e_t` and torque `-mu f Re` about the node's axis.
//!
//! Two traps of the law as written are removed, as MODEL.md §5 asks:
//! - the atan tail leaves an outward force `kc/(pi² lambda)` far from the wall (and the
//!   same offset inside it). We add that constant back: `f = Kc(G) G + kc/(pi² lambda)`,
//!   which goes to zero far from the wall (as `1/G²`) and to `kc G` in deep contact;
//!   with the paper's values the change is 14 mN;
//! - at `r = 0` the direction is undefined: `f` is multiplied by a smooth step `s(r)`
//!   that is 0 below `r1 = j/4` and 1 above `r2 = j/2` (`j = max(j0, 0.1 µm)`), so a
//!   centred node feels no force and no `f/r` stiffness is ever evaluated near the axis.

use std::f64::consts::PI;

/// The regularized elastic stop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLaw {
    /// kc (N/m).
    pub stiffness: f64,
    /// lambda (1/m).
    pub regularization: f64,
}

/// Contact force, torque and their derivatives at one node (nodal frame).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct NodeContact {
    /// `G = r - j0` (m), positive = penetration.
    pub gap: f64,
    /// Magnitude of the normal force `f` (N), positive pushing the node back to the axis.
    pub normal_force: f64,
    /// Magnitude of the whole friction force (N): `sqrt(mu² + mu_axial²) f`, the
    /// circumferential and the axial parts together (`mu_0 f` for an operation's split,
    /// docs/torque-drag.md).
    pub friction_force: f64,
    /// Friction torque about the nodal z axis (N.m), `-mu f Re`.
    pub friction_torque: f64,
    /// Contact force on (u, v): normal plus friction.
    pub force: [f64; 2],
    /// `d force / d (u, v)`.
    pub force_jacobian: [[f64; 2]; 2],
    /// `d friction_torque / d (u, v)`.
    pub torque_gradient: [f64; 2],
    /// Tangent stiffness of the normal force alone, `-d Fn / d (u, v)` (the `K_b` of §7).
    pub normal_stiffness: [[f64; 2]; 2],
    /// Axial friction force along the nodal z axis (N, downhole positive): `mu_a f`,
    /// zero for a string that only rotates.
    pub axial_friction: f64,
    /// `d axial_friction / d (u, v)`.
    pub axial_gradient: [f64; 2],
}

impl ContactLaw {
    /// Eq. 9: `Kc(G)`.
    pub fn regularized_stiffness(&self, gap: f64) -> f64 {
        0.5 * self.stiffness * ((2.0 / PI) * (PI * self.regularization * gap).atan() + 1.0)
    }

    /// `d Kc / d G`.
    fn regularized_stiffness_slope(&self, gap: f64) -> f64 {
        let x = PI * self.regularization * gap;
        self.stiffness * self.regularization / (1.0 + x * x)
    }

    /// The constant offset `kc / (pi² lambda)` of the atan law.
    pub fn tail(&self) -> f64 {
        self.stiffness / (PI * PI * self.regularization)
    }

    /// Normal force magnitude `f(G) = Kc(G) G + kc/(pi² lambda)` and `df/dG`
    /// (before the taper near the axis).
    pub fn force_magnitude(&self, gap: f64) -> (f64, f64) {
        if gap < 0.0 {
            // Away from the wall, written without cancellation: with y = pi lambda |G|,
            // f = kc/(pi² lambda) (1 - y atan(1/y)) ~ kc/(pi² lambda) / (3 y²).
            let y = -PI * self.regularization * gap;
            let (g, dg) = if y > 4.0 {
                let mut g = 0.0;
                let mut dg = 0.0;
                let inv2 = 1.0 / (y * y);
                let mut p = inv2;
                for k in 1..=14 {
                    let sign = if k % 2 == 1 { 1.0 } else { -1.0 };
                    let kk = k as f64;
                    g += sign * p / (2.0 * kk + 1.0);
                    dg -= sign * 2.0 * kk * p / ((2.0 * kk + 1.0) * y);
                    p *= inv2;
                }
                (g, dg)
            } else {
                let a = (1.0 / y).atan();
                (1.0 - y * a, -a + y / (1.0 + y * y))
            };
            return (
                self.tail() * g,
                -self.tail() * dg * PI * self.regularization,
            );
        }
        let kc = self.regularized_stiffness(gap);
        (
            kc * gap + self.tail(),
            kc + self.regularized_stiffness_slope(gap) * gap,
        )
    }

    /// Contact at a node displaced by `(u, v)` from the well axis, with clearance `j0`,
    /// friction coefficient `mu` (0 for no friction) and outer radius `re`; the string
    /// rotating, not moving axially (friction circumferential, Eq. 15).
    pub fn evaluate(&self, u: f64, v: f64, j0: f64, mu: f64, re: f64) -> NodeContact {
        self.evaluate_sliding(u, v, j0, mu, 0.0, re)
    }

    /// [`ContactLaw::evaluate`] with the Coulomb force split between the directions of the
    /// contact point's motion (docs/torque-drag.md): `mu` is the circumferential part,
    /// `mu_axial` the signed axial one (downhole positive: a string pulled up gets
    /// `mu_axial > 0`). With a total coefficient `mu_0` and the split `(c, a)` of
    /// [`crate::case::FrictionSplit`], `mu = c mu_0` and `mu_axial = a mu_0`, so the
    /// friction force has magnitude `mu_0 f` and opposes the velocity.
    pub fn evaluate_sliding(
        &self,
        u: f64,
        v: f64,
        j0: f64,
        mu: f64,
        mu_axial: f64,
        re: f64,
    ) -> NodeContact {
        self.evaluate_split(u, v, j0, [mu, mu, mu_axial], re)
    }

    /// [`ContactLaw::evaluate_sliding`] with the circumferential friction's two effects
    /// given apart, `mu = [push, torque, axial]`: the lateral push `-push f e_t` of the
    /// circumferential friction on the node, its torque `-torque f Re` about the node's
    /// axis, and the axial friction `axial f`. The static solution of a rotating helix in
    /// a vertical hole keeps the torque and leaves out the push, which nothing there holds
    /// (MODEL.md §13, docs/buckling.md).
    pub fn evaluate_split(&self, u: f64, v: f64, j0: f64, mu: [f64; 3], re: f64) -> NodeContact {
        let [push, mu, mu_axial] = mu;
        let r = (u * u + v * v).sqrt();
        let gap = r - j0;
        let j = j0.max(1e-7);
        let (r1, r2) = (0.25 * j, 0.5 * j);
        if r <= r1 {
            return NodeContact {
                gap,
                ..NodeContact::default()
            };
        }
        let t = ((r - r1) / (r2 - r1)).min(1.0);
        let (s, ds) = if t >= 1.0 {
            (1.0, 0.0)
        } else {
            (t * t * (3.0 - 2.0 * t), 6.0 * t * (1.0 - t) / (r2 - r1))
        };
        let (f0, df0) = self.force_magnitude(gap);
        let f = s * f0;
        let df = ds * f0 + s * df0;
        let er = [u / r, v / r];
        let et = [-er[1], er[0]];
        let outer = |a: [f64; 2], b: [f64; 2], c: f64| -> [[f64; 2]; 2] {
            [
                [c * a[0] * b[0], c * a[0] * b[1]],
                [c * a[1] * b[0], c * a[1] * b[1]],
            ]
        };
        let sum = |ms: &[[[f64; 2]; 2]]| -> [[f64; 2]; 2] {
            let mut out = [[0.0; 2]; 2];
            for m in ms {
                for i in 0..2 {
                    for k in 0..2 {
                        out[i][k] += m[i][k];
                    }
                }
            }
            out
        };
        // d e_r = (e_t e_t^T) / r ; d e_t = -(e_r e_t^T) / r.
        let normal_jacobian = sum(&[outer(er, er, -df), outer(et, et, -f / r)]);
        let friction_jacobian = sum(&[outer(et, er, -push * df), outer(er, et, push * f / r)]);
        let force = [-f * er[0] - push * f * et[0], -f * er[1] - push * f * et[1]];
        NodeContact {
            gap,
            normal_force: f,
            friction_force: mu.hypot(mu_axial) * f,
            friction_torque: -mu * f * re,
            force,
            force_jacobian: sum(&[normal_jacobian, friction_jacobian]),
            torque_gradient: [-mu * re * df * er[0], -mu * re * df * er[1]],
            normal_stiffness: [
                [-normal_jacobian[0][0], -normal_jacobian[0][1]],
                [-normal_jacobian[1][0], -normal_jacobian[1][1]],
            ],
            axial_friction: mu_axial * f,
            axial_gradient: [mu_axial * df * er[0], mu_axial * df * er[1]],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law(lambda: f64) -> ContactLaw {
        ContactLaw {
            stiffness: 1e7,
            regularization: lambda,
        }
    }

    /// Central differences of the force and the torque against the exact Jacobian.
    fn check_jacobian(law: ContactLaw, u: f64, v: f64, j0: f64, mu: f64) {
        let re = 0.0635;
        let c = law.evaluate(u, v, j0, mu, re);
        let scale = c
            .force_jacobian
            .iter()
            .flatten()
            .fold(0.0f64, |a, &b| a.max(b.abs()))
            .max(1e-300);
        for k in 0..2 {
            // Small against the distance to the kink and to the taper ends, large against rounding.
            let h = 1e-8;
            let (mut up, mut um) = ((u, v), (u, v));
            if k == 0 {
                up.0 += h;
                um.0 -= h;
            } else {
                up.1 += h;
                um.1 -= h;
            }
            let p = law.evaluate(up.0, up.1, j0, mu, re);
            let m = law.evaluate(um.0, um.1, j0, mu, re);
            for i in 0..2 {
                let fd = (p.force[i] - m.force[i]) / (2.0 * h);
                let err = (fd - c.force_jacobian[i][k]).abs() / scale;
                assert!(
                    err < 1e-6,
                    "dF{i}/dq{k}: fd {fd} exact {} (u {u}, v {v})",
                    c.force_jacobian[i][k]
                );
            }
            let fd_t = (p.friction_torque - m.friction_torque) / (2.0 * h);
            let t_scale = c
                .torque_gradient
                .iter()
                .fold(0.0f64, |a, &b| a.max(b.abs()))
                .max(1e-300);
            assert!(
                (fd_t - c.torque_gradient[k]).abs() / t_scale < 1e-6,
                "dT/dq{k}"
            );
        }
    }

    #[test]
    fn jacobian_matches_central_differences_away_from_the_kink() {
        let j0 = 0.045;
        for &lambda in &[1e3, 1e5, 7e7] {
            for &(u, v) in &[
                (0.0452, 0.0013),
                (-0.03, 0.0338),
                (0.04, -0.01),
                (0.02, 0.015),
            ] {
                for &mu in &[0.0, 0.3] {
                    check_jacobian(law(lambda), u, v, j0, mu);
                }
            }
        }
        // Inside the taper near the axis.
        check_jacobian(law(1e3), 0.015, 0.003, j0, 0.3);
    }

    /// The axial friction force and its gradient (tripping: `mu_axial = ±mu`).
    #[test]
    fn axial_friction_gradient_matches_central_differences() {
        let j0 = 0.045;
        let re = 0.0635;
        for &lambda in &[1e3, 1e5, 7e7] {
            for &(u, v) in &[(0.0452, 0.0013), (-0.03, 0.0338), (0.02, 0.015)] {
                for &(mu, mu_a) in &[(0.0, 0.3), (0.0, -0.3), (0.18, -0.24)] {
                    let l = law(lambda);
                    let c = l.evaluate_sliding(u, v, j0, mu, mu_a, re);
                    assert!((c.axial_friction - mu_a * c.normal_force).abs() < 1e-12);
                    let scale = c.axial_gradient[0].hypot(c.axial_gradient[1]).max(1e-300);
                    let h = 1e-8;
                    for k in 0..2 {
                        let (mut p, mut m) = ([u, v], [u, v]);
                        p[k] += h;
                        m[k] -= h;
                        let fp = l.evaluate_sliding(p[0], p[1], j0, mu, mu_a, re);
                        let fm = l.evaluate_sliding(m[0], m[1], j0, mu, mu_a, re);
                        let fd = (fp.axial_friction - fm.axial_friction) / (2.0 * h);
                        assert!(
                            (fd - c.axial_gradient[k]).abs() / scale < 1e-6,
                            "dFa/dq{k}: fd {fd} exact {}",
                            c.axial_gradient[k]
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn force_is_zero_far_from_the_wall_and_kc_g_in_contact() {
        let l = law(7e7);
        let free = l.evaluate(0.01, 0.0, 0.045, 0.3, 0.0635);
        assert!(free.normal_force.abs() < 1e-9);
        let centred = l.evaluate(0.0, 0.0, 0.045, 0.3, 0.0635);
        assert_eq!(centred.force, [0.0, 0.0]);
        let g = 1e-4;
        let touching = l.evaluate(0.045 + g, 0.0, 0.045, 0.0, 0.0635);
        assert!((touching.normal_force - 1e7 * g).abs() < 1e-3 * 1e7 * g);
        // The force pushes the node back towards the axis; friction opposes the rotation.
        let rubbing = l.evaluate(0.0, 0.045 + g, 0.045, 0.3, 0.0635);
        assert!(rubbing.force[1] < 0.0);
        assert!(rubbing.force[0] > 0.0); // -mu f e_t, e_t = (-1, 0) at (0, r)
        assert!(rubbing.friction_torque < 0.0);
    }
}

//! Closed-form sinusoidal and helical buckling criteria of a section in its local hole
//! (`docs/buckling.md`, "Criteria along the string"): pure functions of the section's
//! bending stiffness `EI` (N m²), buoyed weight per length `w` (N/m), radial clearance of
//! the pipe body `r = (hole diameter − body OD) / 2` (m), the hole's inclination (rad) and
//! curvature (1/m).
//!
//! Sign convention: the program's axial force is tension positive; buckling is driven by
//! a compression, `−axial_force`. Every critical force here is a compression, returned as
//! a positive number (N).
//!
//! Degenerate inputs: a clearance `r ≤ 0` (the body fills the hole) gives infinite
//! critical forces (it cannot buckle laterally) and so the state `None`; a NaN input, or a
//! negative `EI`, gives NaN critical forces and the state `None` (nothing is claimed).
//! `EI = 0` gives zero critical forces: any compression buckles it.

use std::f64::consts::SQRT_2;

/// Wu's coefficient of the sinusoidal buckling load in a vertical hole,
/// `F_s = 2.55 (EI w²)^(1/3)`.
pub const VERTICAL_SINUSOIDAL: f64 = 2.55;
/// Wu and Juvkam-Wold's coefficient of the helical buckling load in a vertical hole,
/// `F_h = 5.55 (EI w²)^(1/3)`.
pub const VERTICAL_HELICAL: f64 = 5.55;
/// Dawson–Paslay's coefficient, `F_s = 2 sqrt(EI q / r)`.
pub const INCLINED_SINUSOIDAL: f64 = 2.0;
/// Chen, Lin and Cheatham's coefficient, `F_h = 2√2 sqrt(EI q / r)`.
pub const INCLINED_HELICAL: f64 = 2.0 * SQRT_2;

/// The state of a section under its axial force.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    /// Tension, or a compression at most the sinusoidal critical force.
    None,
    /// A compression above the sinusoidal critical force, at most the helical one.
    Sinusoidal,
    /// A compression above the helical critical force.
    Helical,
}

/// The two critical compressions (N, positive) of a section in its local hole.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    pub sinusoidal: f64,
    pub helical: f64,
}

/// The curvature of the hole where the section lies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bend {
    /// `κ` (1/m): the dogleg severity in radians a metre (see
    /// [`curvature_from_dogleg_severity`]). A negative value bends the other way.
    pub curvature: f64,
    /// The direction the hole bends toward (its centre of curvature), from the high side
    /// of the hole, like a gravity toolface (rad): 0 a build, π a drop, ±π/2 a turn. Only
    /// its cosine enters. Unused where the hole is vertical.
    pub toolface: f64,
}

impl Bend {
    /// A straight hole.
    pub const STRAIGHT: Bend = Bend {
        curvature: 0.0,
        toolface: 0.0,
    };
}

/// A section of the string in its local hole.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionInHole {
    /// `EI` (N m²).
    pub bending_stiffness: f64,
    /// `w` (N/m), the weight per length in the mud.
    pub buoyed_weight: f64,
    /// `r` (m) of the pipe body.
    pub radial_clearance: f64,
    /// rad, 0 vertical.
    pub inclination: f64,
    pub bend: Bend,
}

impl SectionInHole {
    /// The critical compressions: for each state the larger of the vertical criterion
    /// (Lubinski–Wu, the axial weight) and the inclined one (Dawson–Paslay or Chen, the
    /// lateral weight and the hole's curvature). Each neglects a stabilising effect that
    /// the other keeps, so each is a lower bound of the true load and the larger is the
    /// better one; they cross where `sin(inc) = (2.55/2)² r / m` for the sinusoidal
    /// state, `m = (EI/w)^(1/3)` (a fraction of a degree for drill pipe and collars).
    pub fn limits(&self) -> Limits {
        let (ei, w, r, inc) = (
            self.bending_stiffness,
            self.buoyed_weight,
            self.radial_clearance,
            self.inclination,
        );
        let (kappa, toolface) = (self.bend.curvature, self.bend.toolface);
        if [ei, w, r, inc, kappa, toolface].iter().any(|v| v.is_nan()) || ei < 0.0 {
            return Limits {
                sinusoidal: f64::NAN,
                helical: f64::NAN,
            };
        }
        if r <= 0.0 {
            return Limits {
                sinusoidal: f64::INFINITY,
                helical: f64::INFINITY,
            };
        }
        let inclined = |c| curved_hole(c, ei, w, r, inc, self.bend);
        Limits {
            sinusoidal: vertical_sinusoidal(ei, w).max(inclined(INCLINED_SINUSOIDAL)),
            helical: vertical_helical(ei, w).max(inclined(INCLINED_HELICAL)),
        }
    }

    /// The state under `axial_force` (N, tension positive).
    pub fn state(&self, axial_force: f64) -> State {
        state(axial_force, &self.limits())
    }
}

/// The state of a section under `axial_force` (N, tension positive; compression is
/// negative) against its critical compressions: a compression strictly above a limit is
/// past it. A NaN force or NaN limits give `None`.
pub fn state(axial_force: f64, limits: &Limits) -> State {
    let compression = -axial_force;
    if compression > limits.helical {
        State::Helical
    } else if compression > limits.sinusoidal {
        State::Sinusoidal
    } else {
        State::None
    }
}

/// Dawson & Paslay (1984): the sinusoidal critical compression of a pipe lying on the low
/// side of a straight inclined hole, `F_s = 2 sqrt(EI w sin(inc) / r)`.
pub fn dawson_paslay(ei: f64, w: f64, clearance: f64, inclination: f64) -> f64 {
    straight_hole(INCLINED_SINUSOIDAL, ei, w, clearance, inclination)
}

/// Chen, Lin & Cheatham (1990): the helical critical compression in a straight inclined
/// hole, `F_h = 2√2 sqrt(EI w sin(inc) / r)`.
pub fn helical_inclined(ei: f64, w: f64, clearance: f64, inclination: f64) -> f64 {
    straight_hole(INCLINED_HELICAL, ei, w, clearance, inclination)
}

/// Lubinski (1950) and Wu et al. (1993): the sinusoidal critical compression at the
/// bottom of a string in a vertical hole, `F_s = 2.55 (EI w²)^(1/3)`.
pub fn vertical_sinusoidal(ei: f64, w: f64) -> f64 {
    VERTICAL_SINUSOIDAL * (ei * w * w).cbrt()
}

/// Wu & Juvkam-Wold (1993): the helical critical compression in a vertical hole,
/// `F_h = 5.55 (EI w²)^(1/3)`.
pub fn vertical_helical(ei: f64, w: f64) -> f64 {
    VERTICAL_HELICAL * (ei * w * w).cbrt()
}

/// `c sqrt(EI q / r)` with the lateral weight `q = |w| |sin(inc)|` (a pipe lighter than
/// the mud lies on the high side, held there the same way); infinite for `r ≤ 0`.
fn straight_hole(c: f64, ei: f64, w: f64, clearance: f64, inclination: f64) -> f64 {
    if clearance <= 0.0 {
        return f64::INFINITY;
    }
    c * (ei * w.abs() * inclination.sin().abs() / clearance).sqrt()
}

/// The critical compression `F` of coefficient `c` (2: sinusoidal, 2√2: helical) in a
/// curved hole: the straight-hole criterion `F = c sqrt(EI q / r)` with the lateral load
/// that holds the pipe on the wall, `q⃗ = w sin(inc) e_low + κ F e_out`: its weight toward
/// the low side plus the wall reaction of a compression `F` along a curve of curvature
/// `κ`, toward the outside of the bend (the mechanism of Wu & Juvkam-Wold 1995 and
/// He & Kyllingstad 1995, whose published coefficients differ; `docs/buckling.md`
/// derives this one and compares). `|q⃗|² = (w s)² + (κF)² + 2 (w s)(κF) cos(toolface)`:
/// in a build (toolface 0) they add and, with `a = c² EI / r`,
/// `F = (a κ / 2) (1 + sqrt(1 + 4 w s / (a κ²)))`, i.e. for the sinusoidal state
/// `F_s = (2 EI κ / r) (1 + sqrt(1 + r w sin(inc) / (EI κ²)))`; κ → 0 gives the
/// straight-hole value. In general `F` is the smallest positive root of
/// `h(F) = F² − a |q⃗(F)|`. NaN in, NaN out; `r ≤ 0` gives an infinite force.
pub fn curved_hole(c: f64, ei: f64, w: f64, clearance: f64, inclination: f64, bend: Bend) -> f64 {
    let lateral_weight = w.abs() * inclination.sin().abs();
    let kappa = bend.curvature.abs();
    let toolface = if bend.curvature < 0.0 {
        bend.toolface + std::f64::consts::PI
    } else {
        bend.toolface
    };
    let inputs = [
        c,
        ei,
        w,
        clearance,
        inclination,
        bend.curvature,
        bend.toolface,
    ];
    if inputs.iter().any(|v| v.is_nan()) {
        return f64::NAN;
    }
    if clearance <= 0.0 {
        return f64::INFINITY;
    }
    if kappa == 0.0 || ei == 0.0 {
        return straight_hole(c, ei, w, clearance, inclination);
    }
    if kappa.is_infinite() {
        return f64::INFINITY;
    }
    let a = c * c * ei / clearance;
    let cos = toolface.cos();
    if cos == 1.0 || lateral_weight == 0.0 {
        // Build (or no lateral weight): F² = a (w s + κ F).
        return 0.5 * a * kappa * (1.0 + (1.0 + 4.0 * lateral_weight / (a * kappa * kappa)).sqrt());
    }
    let q = |f: f64| {
        let (g, k) = (lateral_weight, kappa * f);
        (g * g + k * k + 2.0 * g * k * cos).max(0.0).sqrt()
    };
    let h = |f: f64| f * f - a * q(f);
    // h(0) < 0; h ≥ 0 at `high` (q ≤ w s + κ F). For cos ≥ 0 the quartic F⁴ = a² q² has one
    // positive root (Descartes); in a drop it may have three: the first sign change of a
    // fine scan is taken, then bisection.
    let high = a * kappa + (a * lateral_weight).sqrt();
    let scan = 256;
    let mut low = 0.0;
    let mut up = high;
    for i in 1..=scan {
        let f = high * i as f64 / scan as f64;
        if h(f) >= 0.0 {
            up = f;
            break;
        }
        low = f;
    }
    for _ in 0..100 {
        let mid = 0.5 * (low + up);
        if mid <= low || mid >= up {
            break;
        }
        if h(mid) >= 0.0 {
            up = mid;
        } else {
            low = mid;
        }
    }
    0.5 * (low + up)
}

/// `κ` (1/m) of a dogleg severity in degrees per 30 m.
pub fn curvature_from_dogleg_severity(degrees_per_30m: f64) -> f64 {
    degrees_per_30m.to_radians() / 30.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    // A pipe of round numbers: EI = 1e6 N m², w = 250 N/m, r = 0.04 m.
    // EI w / r = 6.25e9 N², sqrt = 79 056.94 N; (EI w²)^(1/3) = (6.25e10)^(1/3) = 3968.503 N.
    const EI: f64 = 1.0e6;
    const W: f64 = 250.0;
    const R: f64 = 0.04;

    fn section(inclination: f64, bend: Bend) -> SectionInHole {
        SectionInHole {
            bending_stiffness: EI,
            buoyed_weight: W,
            radial_clearance: R,
            inclination,
            bend,
        }
    }

    fn close(a: f64, b: f64, relative: f64) -> bool {
        (a - b).abs() <= relative * b.abs()
    }

    #[test]
    fn straight_holes_by_hand() {
        // Horizontal: 2 × 79 056.94 = 158 113.88 N; 2√2 × 79 056.94 = sqrt(5e10) = 223 606.80 N.
        assert!(close(dawson_paslay(EI, W, R, FRAC_PI_2), 158_113.883, 1e-8));
        assert!(close(
            helical_inclined(EI, W, R, FRAC_PI_2),
            223_606.798,
            1e-8
        ));
        // 30°: sin = 0.5, 2 sqrt(3.125e9) = 111 803.40 N.
        assert!(close(dawson_paslay(EI, W, R, PI / 6.0), 111_803.399, 1e-8));
        // Vertical: 2.55 × 3968.503 = 10 119.68 N; 5.55 × 3968.503 = 22 025.19 N.
        assert!(close(vertical_sinusoidal(EI, W), 10_119.682, 1e-7));
        assert!(close(vertical_helical(EI, W), 22_025.190, 1e-7));
        // The section takes the larger: inclined at 30°, vertical at 0.
        let l = section(PI / 6.0, Bend::STRAIGHT).limits();
        assert!(close(l.sinusoidal, 111_803.399, 1e-8));
        assert!(close(l.helical, 2.0 * SQRT_2 * 55_901.699, 1e-8));
        let l = section(0.0, Bend::STRAIGHT).limits();
        assert_eq!(
            (l.sinusoidal, l.helical),
            (vertical_sinusoidal(EI, W), vertical_helical(EI, W))
        );
    }

    #[test]
    fn vertical_and_inclined_meet_at_a_fraction_of_a_degree() {
        // sin(inc*) = (2.55/2)² r (w/EI)^(1/3) = 1.625625 × 0.04 × 0.0629961 = 0.0040963,
        // inc* = 0.2347°.
        let crossing = 0.004_096_318_f64.asin();
        assert!(close(crossing.to_degrees(), 0.2347, 1e-3));
        assert!(close(
            dawson_paslay(EI, W, R, crossing),
            vertical_sinusoidal(EI, W),
            1e-6
        ));
        // Below it the vertical criterion holds, above it Dawson–Paslay; continuous across.
        let below = section(0.5 * crossing, Bend::STRAIGHT).limits().sinusoidal;
        let above = section(2.0 * crossing, Bend::STRAIGHT).limits().sinusoidal;
        assert_eq!(below, vertical_sinusoidal(EI, W));
        assert!(close(
            above,
            2.0_f64.sqrt() * vertical_sinusoidal(EI, W),
            1e-3
        ));
        // inc → 0: the limit is the vertical formula, not Dawson–Paslay's 0.
        let tiny = section(1e-9, Bend::STRAIGHT).limits();
        assert_eq!(tiny.sinusoidal, vertical_sinusoidal(EI, W));
        assert_eq!(tiny.helical, vertical_helical(EI, W));
    }

    #[test]
    fn curved_holes_by_hand() {
        // 3°/30 m: κ = 0.0017453293 /m. Sinusoidal, a = 4 EI/r = 1e8 N/m, a κ = 174 532.9 N,
        // 4 w/(a κ²) = 1000 / 304.617 = 3.282806.
        let kappa = curvature_from_dogleg_severity(3.0);
        assert!(close(kappa, 0.001_745_329_3, 1e-7));
        let at = |toolface| {
            curved_hole(
                INCLINED_SINUSOIDAL,
                EI,
                W,
                R,
                FRAC_PI_2,
                Bend {
                    curvature: kappa,
                    toolface,
                },
            )
        };
        // Build: F = (a κ/2)(1 + sqrt(4.282806)) = 87 266.46 × 3.069495 = 267 863.90 N,
        // the same as (2 EI κ / r)(1 + sqrt(1 + r w / (EI κ²))).
        assert!(close(at(0.0), 267_863.903, 1e-8));
        // Turn: F⁴ = a² ((w)² + (κ F)²), F² = (a²κ² + sqrt(a⁴κ⁴ + 4 a² w²)) / 2 = 210 962.28² N².
        assert!(close(at(FRAC_PI_2), 210_962.276, 1e-8));
        // Drop: F² = a (w − κ F), F = (a κ/2)(sqrt(4.282806) − 1) = 93 330.98 N, below
        // Dawson–Paslay's 158 113.88 (the compression lifts the pipe off the low side).
        assert!(close(at(PI), 93_330.978, 1e-8));
        // A negative curvature bends the other way.
        let flipped = curved_hole(
            INCLINED_SINUSOIDAL,
            EI,
            W,
            R,
            FRAC_PI_2,
            Bend {
                curvature: -kappa,
                toolface: PI,
            },
        );
        assert!(close(flipped, at(0.0), 1e-12));
        // Helical in the build: a = 8 EI/r = 2e8, F = 458 190.72 N.
        let helical = section(
            FRAC_PI_2,
            Bend {
                curvature: kappa,
                toolface: 0.0,
            },
        )
        .limits()
        .helical;
        assert!(close(helical, 458_190.715, 1e-8));
    }

    #[test]
    fn no_curvature_is_dawson_paslay() {
        for toolface in [0.0, 1.0, FRAC_PI_2, 2.5, PI] {
            for inc in [0.3, FRAC_PI_2, 2.0] {
                let bend = Bend {
                    curvature: 1e-12,
                    toolface,
                };
                let dp = dawson_paslay(EI, W, R, inc);
                let got = curved_hole(INCLINED_SINUSOIDAL, EI, W, R, inc, bend);
                assert!(
                    close(got, dp, 1e-6),
                    "toolface {toolface}, inc {inc}: {got} against {dp}"
                );
                let exact = curved_hole(INCLINED_SINUSOIDAL, EI, W, R, inc, Bend::STRAIGHT);
                assert_eq!(exact, dp);
            }
        }
        // Curvature raises the load in a build, lowers it in a drop.
        let bend = |toolface| Bend {
            curvature: 1e-3,
            toolface,
        };
        let build = section(FRAC_PI_2, bend(0.0)).limits().sinusoidal;
        let drop = section(FRAC_PI_2, bend(PI)).limits().sinusoidal;
        let straight = dawson_paslay(EI, W, R, FRAC_PI_2);
        assert!(drop < straight && straight < build);
    }

    #[test]
    fn states_from_the_axial_force() {
        let limits = Limits {
            sinusoidal: 100.0,
            helical: 200.0,
        };
        // Tension positive: +50 N is tension, −150 N a compression of 150 N.
        assert_eq!(state(50.0, &limits), State::None);
        assert_eq!(state(-50.0, &limits), State::None);
        assert_eq!(state(-100.0, &limits), State::None); // at the limit, not past it
        assert_eq!(state(-150.0, &limits), State::Sinusoidal);
        assert_eq!(state(-200.0, &limits), State::Sinusoidal);
        assert_eq!(state(-250.0, &limits), State::Helical);
        assert_eq!(state(f64::NAN, &limits), State::None);
        // Horizontal pipe: F_s = 158 113.88 N, F_h = 223 606.80 N.
        let s = section(FRAC_PI_2, Bend::STRAIGHT);
        assert_eq!(s.state(-150_000.0), State::None);
        assert_eq!(s.state(-200_000.0), State::Sinusoidal);
        assert_eq!(s.state(-300_000.0), State::Helical);
        assert_eq!(s.state(300_000.0), State::None);
    }

    #[test]
    fn degenerate_inputs() {
        // No clearance: cannot buckle laterally.
        for r in [0.0, -0.01] {
            let s = SectionInHole {
                radial_clearance: r,
                ..section(FRAC_PI_2, Bend::STRAIGHT)
            };
            let l = s.limits();
            assert_eq!((l.sinusoidal, l.helical), (f64::INFINITY, f64::INFINITY));
            assert_eq!(s.state(-1e12), State::None);
            assert_eq!(dawson_paslay(EI, W, r, 1.0), f64::INFINITY);
        }
        // NaN anywhere, or a negative EI: NaN limits, state None.
        let nan_sections = [
            SectionInHole {
                bending_stiffness: f64::NAN,
                ..section(1.0, Bend::STRAIGHT)
            },
            SectionInHole {
                bending_stiffness: -1.0,
                ..section(1.0, Bend::STRAIGHT)
            },
            SectionInHole {
                buoyed_weight: f64::NAN,
                ..section(1.0, Bend::STRAIGHT)
            },
            SectionInHole {
                radial_clearance: f64::NAN,
                ..section(1.0, Bend::STRAIGHT)
            },
            section(f64::NAN, Bend::STRAIGHT),
            section(
                1.0,
                Bend {
                    curvature: f64::NAN,
                    toolface: 0.0,
                },
            ),
            section(
                1.0,
                Bend {
                    curvature: 1e-3,
                    toolface: f64::NAN,
                },
            ),
        ];
        for s in nan_sections {
            let l = s.limits();
            assert!(l.sinusoidal.is_nan() && l.helical.is_nan(), "{s:?}");
            assert_eq!(s.state(-1e12), State::None);
        }
        // EI = 0: zero limits, any compression is helical.
        let soft = SectionInHole {
            bending_stiffness: 0.0,
            ..section(
                1.0,
                Bend {
                    curvature: 1e-3,
                    toolface: 0.0,
                },
            )
        };
        assert_eq!(
            soft.limits(),
            Limits {
                sinusoidal: 0.0,
                helical: 0.0
            }
        );
        assert_eq!(soft.state(-1.0), State::Helical);
        // A pipe lighter than the mud is held on the high side the same way.
        assert_eq!(
            dawson_paslay(EI, -W, R, FRAC_PI_2),
            dawson_paslay(EI, W, R, FRAC_PI_2)
        );
        // A vertical curved hole: only the curvature holds it, F = a κ = 4 EI κ / r.
        let v = curved_hole(
            INCLINED_SINUSOIDAL,
            EI,
            W,
            R,
            0.0,
            Bend {
                curvature: 1e-3,
                toolface: 2.0,
            },
        );
        assert!(close(v, 4.0 * EI * 1e-3 / R, 1e-12));
        let bend = Bend {
            curvature: 1e-3,
            toolface: f64::NAN,
        };
        assert!(curved_hole(INCLINED_SINUSOIDAL, EI, W, R, 1.0, bend).is_nan());
        let inf = curved_hole(
            INCLINED_SINUSOIDAL,
            EI,
            W,
            R,
            1.0,
            Bend {
                curvature: f64::INFINITY,
                toolface: 0.0,
            },
        );
        assert_eq!(inf, f64::INFINITY);
    }
}

//! Well trajectory by the minimum-curvature method (MODEL.md §1) and the well sections.
//!
//! Global frame: X = North, Y = East, Z = true vertical depth (down). Between two survey
//! stations the well is a circular arc; any MD is placed exactly on that arc.

use crate::case::{Section, Station};
use crate::linalg::vec3::{self, Vec3};

/// A survey station with its position on the trajectory.
#[derive(Debug, Clone, Copy)]
pub struct StationPoint {
    pub md: f64,
    /// Unit tangent (downhole) at the station.
    pub tangent: Vec3,
    /// (north, east, tvd) in m.
    pub position: Vec3,
}

/// The well: its trajectory and its sections.
#[derive(Debug, Clone)]
pub struct Well {
    pub stations: Vec<StationPoint>,
    pub sections: Vec<Section>,
}

/// Unit tangent of inclination `inc` and azimuth `azi` (radians): (N, E, down).
pub fn tangent_from_angles(inc: f64, azi: f64) -> Vec3 {
    [inc.sin() * azi.cos(), inc.sin() * azi.sin(), inc.cos()]
}

/// Dogleg angle between two unit tangents (radians), robust for small angles.
pub fn dogleg(t1: Vec3, t2: Vec3) -> f64 {
    let cross = vec3::norm(vec3::cross(t1, t2));
    let dot = vec3::dot(t1, t2);
    cross.atan2(dot)
}

/// Offset and tangent after `s` metres along an arc of length `length` from tangent
/// `t1` to tangent `t2` (the minimum-curvature arc).
fn arc_point(t1: Vec3, t2: Vec3, length: f64, s: f64) -> (Vec3, Vec3) {
    let beta = dogleg(t1, t2);
    let x = if length > 0.0 { s / length } else { 0.0 };
    if beta < 1e-9 {
        // Straight (or nearly): the tangent varies linearly to first order in beta.
        let t = vec3::add(vec3::scale(t1, 1.0 - x), vec3::scale(t2, x));
        let offset = vec3::add(
            vec3::scale(t1, s),
            vec3::scale(vec3::sub(t2, t1), s * x / 2.0),
        );
        return (offset, vec3::normalized(t));
    }
    let sb = beta.sin();
    // Slerp tangent and its integral.
    let t = vec3::add(
        vec3::scale(t1, ((1.0 - x) * beta).sin() / sb),
        vec3::scale(t2, (x * beta).sin() / sb),
    );
    let k = length / (beta * sb);
    let offset = vec3::add(
        vec3::scale(t1, k * (((1.0 - x) * beta).cos() - beta.cos())),
        vec3::scale(t2, k * (1.0 - (x * beta).cos())),
    );
    (offset, vec3::normalized(t))
}

impl Well {
    /// Builds the trajectory from validated stations (first at MD 0, MD increasing).
    pub fn new(stations: &[Station], sections: &[Section]) -> Well {
        let mut points: Vec<StationPoint> = Vec::with_capacity(stations.len());
        for s in stations {
            let tangent = tangent_from_angles(s.inc_deg.to_radians(), s.azi_deg.to_radians());
            let position = match points.last() {
                None => [0.0, 0.0, 0.0],
                Some(prev) => {
                    let (offset, _) =
                        arc_point(prev.tangent, tangent, s.md - prev.md, s.md - prev.md);
                    vec3::add(prev.position, offset)
                }
            };
            points.push(StationPoint {
                md: s.md,
                tangent,
                position,
            });
        }
        Well {
            stations: points,
            sections: sections.to_vec(),
        }
    }

    /// MD of the last survey station.
    pub fn survey_end_md(&self) -> f64 {
        self.stations.last().map(|s| s.md).unwrap_or(0.0)
    }

    /// MD of the bottom of the hole (the last section).
    pub fn bottom_md(&self) -> f64 {
        self.sections.last().map(|s| s.bottom_md).unwrap_or(0.0)
    }

    /// Index of the survey interval that holds `md` (clamped to the survey).
    fn interval(&self, md: f64) -> usize {
        let n = self.stations.len();
        if n < 2 {
            return 0;
        }
        let k = self.stations.partition_point(|s| s.md <= md);
        k.clamp(1, n - 1) - 1
    }

    /// Position (north, east, tvd) and unit tangent at `md`, exactly on the arc.
    /// Beyond the last station the well continues straight.
    pub fn point_at(&self, md: f64) -> (Vec3, Vec3) {
        if self.stations.len() < 2 {
            let s = self.stations[0];
            return (
                vec3::add(s.position, vec3::scale(s.tangent, md - s.md)),
                s.tangent,
            );
        }
        let i = self.interval(md);
        let a = self.stations[i];
        let b = self.stations[i + 1];
        if md > b.md {
            return (
                vec3::add(b.position, vec3::scale(b.tangent, md - b.md)),
                b.tangent,
            );
        }
        let (offset, t) = arc_point(a.tangent, b.tangent, b.md - a.md, md - a.md);
        (vec3::add(a.position, offset), t)
    }

    /// `dt/ds` at `md` (1/m): the curvature vector of the arc holding `md` (zero on a
    /// straight interval and beyond the survey). At a station it is the lower interval's.
    pub fn curvature_at(&self, md: f64) -> Vec3 {
        if self.stations.len() < 2 {
            return [0.0; 3];
        }
        let i = self.interval(md);
        let (a, b) = (self.stations[i], self.stations[i + 1]);
        let length = b.md - a.md;
        let beta = dogleg(a.tangent, b.tangent);
        if md > b.md || length <= 0.0 || beta < 1e-9 {
            return [0.0; 3];
        }
        // Derivative of the slerp tangent of `arc_point` (unit length, so no
        // normalization term).
        let x = (md - a.md) / length;
        let sb = beta.sin();
        let k = beta / (length * sb);
        vec3::add(
            vec3::scale(a.tangent, -k * ((1.0 - x) * beta).cos()),
            vec3::scale(b.tangent, k * (x * beta).cos()),
        )
    }

    /// MDs of the survey stations strictly between `from` and `to` (where the curvature
    /// jumps).
    pub fn stations_between(&self, from: f64, to: f64) -> impl Iterator<Item = f64> + '_ {
        self.stations
            .iter()
            .map(|s| s.md)
            .filter(move |&md| md > from && md < to)
    }

    /// MDs of the section boundaries (the bottoms of every section but the last: casing
    /// shoes, hole-size changes) strictly between `from` and `to`.
    pub fn boundaries_between(&self, from: f64, to: f64) -> impl Iterator<Item = f64> + '_ {
        let inner = self.sections.len().saturating_sub(1);
        self.sections[..inner]
            .iter()
            .map(|s| s.bottom_md)
            .filter(move |&md| md > from && md < to)
    }

    /// Position (north, east, tvd) at `md`.
    pub fn position_at(&self, md: f64) -> Vec3 {
        self.point_at(md).0
    }

    /// Unit tangent at `md`.
    pub fn tangent_at(&self, md: f64) -> Vec3 {
        self.point_at(md).1
    }

    /// Inclination and azimuth (degrees, azimuth in [0, 360)) at `md`.
    pub fn angles_at(&self, md: f64) -> (f64, f64) {
        let t = self.tangent_at(md);
        let inc = t[2].clamp(-1.0, 1.0).acos().to_degrees();
        let mut azi = t[1].atan2(t[0]).to_degrees();
        if azi < 0.0 {
            azi += 360.0;
        }
        (inc, azi)
    }

    /// Dogleg severity (deg/30 m) of the survey interval holding `md`.
    pub fn dogleg_severity_at(&self, md: f64) -> f64 {
        if self.stations.len() < 2 {
            return 0.0;
        }
        let i = self.interval(md);
        let (a, b) = (self.stations[i], self.stations[i + 1]);
        if md > b.md {
            return 0.0;
        }
        dogleg(a.tangent, b.tangent).to_degrees() * 30.0 / (b.md - a.md)
    }

    /// The well section at `md` (a node on a boundary belongs to the upper section).
    pub fn section_at(&self, md: f64) -> &Section {
        let k = self
            .sections
            .iter()
            .position(|s| md <= s.bottom_md + 1e-9)
            .unwrap_or(self.sections.len() - 1);
        &self.sections[k]
    }

    /// Index of the section at `md`.
    pub fn section_index_at(&self, md: f64) -> usize {
        self.sections
            .iter()
            .position(|s| md <= s.bottom_md + 1e-9)
            .unwrap_or(self.sections.len() - 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn station(md: f64, inc: f64, azi: f64) -> Station {
        Station {
            md,
            inc_deg: inc,
            azi_deg: azi,
        }
    }

    #[test]
    fn points_inside_an_arc_lie_on_the_circle() {
        // Build 0 -> 30 deg over 300 m: radius R = 300 / (pi/6).
        let well = Well::new(&[station(0.0, 0.0, 0.0), station(300.0, 30.0, 0.0)], &[]);
        let r = 300.0 / (std::f64::consts::PI / 6.0);
        for k in 0..=10 {
            let md = 30.0 * k as f64;
            let p = well.position_at(md);
            // Centre of the circle at north = R, tvd = 0.
            let d = ((p[0] - r).powi(2) + p[2].powi(2)).sqrt();
            assert!((d - r).abs() < 1e-9 * r, "md {md}: {d} vs {r}");
            let theta = md / r;
            assert!((p[2] - r * theta.sin()).abs() < 1e-9 * r);
        }
    }

    #[test]
    fn curvature_is_the_derivative_of_the_tangent() {
        let well = Well::new(
            &[
                station(0.0, 0.0, 0.0),
                station(200.0, 20.0, 30.0),
                station(500.0, 50.0, 80.0),
            ],
            &[],
        );
        for &md in &[10.0, 150.0, 250.0, 499.0] {
            let h = 1e-4;
            let fd = vec3::scale(
                vec3::sub(well.tangent_at(md + h), well.tangent_at(md - h)),
                0.5 / h,
            );
            let k = well.curvature_at(md);
            for c in 0..3 {
                assert!((fd[c] - k[c]).abs() < 1e-8, "md {md}: {fd:?} vs {k:?}");
            }
        }
        assert_eq!(well.curvature_at(600.0), [0.0; 3]);
    }

    #[test]
    fn straight_interval_is_a_line() {
        let well = Well::new(&[station(0.0, 10.0, 45.0), station(100.0, 10.0, 45.0)], &[]);
        let p = well.position_at(50.0);
        let t = tangent_from_angles(10f64.to_radians(), 45f64.to_radians());
        for c in 0..3 {
            assert!((p[c] - 50.0 * t[c]).abs() < 1e-12);
        }
    }
}

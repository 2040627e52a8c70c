//! Cross-section properties of a uniform tube (MODEL.md §3).

use crate::case::Material;

/// Cross-section and material of a uniform tube element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamSection {
    pub outer_radius: f64,
    pub inner_radius: f64,
    /// `S = pi (Re^2 - Ri^2)`.
    pub area: f64,
    /// Diametral second moment `I = pi (Re^4 - Ri^4) / 4`.
    pub inertia: f64,
    /// Polar moment `Ip = 2 I`.
    pub polar_inertia: f64,
    pub density: f64,
    pub young_modulus: f64,
    pub shear_modulus: f64,
    /// beta of the reduced shear section.
    pub shear_factor: f64,
}

impl BeamSection {
    pub fn new(od: f64, id: f64, material: &Material) -> BeamSection {
        let (re, ri) = (0.5 * od, 0.5 * id);
        let area = std::f64::consts::PI * (re * re - ri * ri);
        let inertia = std::f64::consts::PI * (re.powi(4) - ri.powi(4)) / 4.0;
        BeamSection {
            outer_radius: re,
            inner_radius: ri,
            area,
            inertia,
            polar_inertia: 2.0 * inertia,
            density: material.density,
            young_modulus: material.young_modulus,
            shear_modulus: material.shear_modulus(),
            shear_factor: material.shear_factor,
        }
    }

    /// Shear coefficient `a = 12 E I / (G beta S l^2)` of an element of length `l`.
    pub fn shear_coefficient(&self, l: f64) -> f64 {
        12.0 * self.young_modulus * self.inertia
            / (self.shear_modulus * self.shear_factor * self.area * l * l)
    }
}

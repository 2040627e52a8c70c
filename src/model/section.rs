//! Cross-section properties of a uniform tube (MODEL.md §3).

use crate::case::Material;

/// Cowper's shear factor of a hollow circle (G. R. Cowper, "The shear coefficient in
/// Timoshenko's beam theory", J. Appl. Mech. 33, 1966, Table 1), as ROSS uses:
/// `k = 6 (1 + nu) (1 + m²)² / ((7 + 6 nu) (1 + m²)² + (20 + 12 nu) m²)`, `m = ID / OD`
/// (MODEL.md §12). A solid circle (`m = 0`) gives `6 (1 + nu) / (7 + 6 nu)`.
pub fn cowper_shear_factor(poisson_ratio: f64, id_over_od: f64) -> f64 {
    let (nu, m2) = (poisson_ratio, id_over_od * id_over_od);
    let a = (1.0 + m2).powi(2);
    6.0 * (1.0 + nu) * a / ((7.0 + 6.0 * nu) * a + (20.0 + 12.0 * nu) * m2)
}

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
            shear_factor: material
                .shear_factor
                .unwrap_or_else(|| cowper_shear_factor(material.poisson_ratio, id / od)),
        }
    }

    /// Shear coefficient `a = 12 E I / (G beta S l^2)` of an element of length `l`.
    pub fn shear_coefficient(&self, l: f64) -> f64 {
        12.0 * self.young_modulus * self.inertia
            / (self.shear_modulus * self.shear_factor * self.area * l * l)
    }
}

#[cfg(test)]
mod tests {
    use super::cowper_shear_factor;

    /// Cowper (1966), Table 1: solid circle `6 (1 + nu) / (7 + 6 nu)` = 0.886 at nu = 0.3;
    /// the thin-walled limit `m -> 1`: `2 (1 + nu) / (4 + 3 nu)` = 0.530.
    #[test]
    fn cowper_limits() {
        let nu = 0.3;
        let solid = 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu);
        assert!((cowper_shear_factor(nu, 0.0) - solid).abs() < 1e-15);
        assert!((solid - 0.886_363_636).abs() < 1e-9);
        let thin = 2.0 * (1.0 + nu) / (4.0 + 3.0 * nu);
        assert!((cowper_shear_factor(nu, 1.0) - thin).abs() < 1e-15);
        // 5 in drill pipe (ID/OD = 0.855): between the two, near the thin wall.
        let k = cowper_shear_factor(nu, 0.1086 / 0.127);
        assert!(k > thin && k < 0.56, "{k}");
    }
}

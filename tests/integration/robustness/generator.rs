//! The seeded generator of valid cases of the robustness suite (`tests/integration/robustness.rs`).
//!
//! A seed gives one case, written as TOML text (so that it goes through the parser as a
//! user's file does) with a one-line description. Two families:
//!
//! - **drilling strings** in a well: vertical, J (build and hold), S (build, hold, drop),
//!   3D (build and turn), horizontal, and slant (inclined at the surface, then built),
//!   200 m to 8 km MD, 1 to 3 hole sections in one of three hole sizes; with a BHA (bit,
//!   stabilizers, some with a blade stiffness, collars, heavy-weight pipe, an MWD mass)
//!   and drill pipe with or without tool joints, or without a BHA (drill pipe only, or a
//!   string of plain pipe hanging off bottom);
//! - **rotors**: a shaft with rigid `[[disks]]` on `[[supports]]` in a "well" much wider
//!   than it, with no contact (as `cases/friswell_5_9_1.toml`), vertical or horizontal.
//!
//! Across both: gravity on or off, WOB from 0 to 90 % of a closed-form critical load
//! ([`critical_wob`]), TOB, fluid or none, friction on or off with various coefficients,
//! contact laws (the paper's, others, disabled), Rayleigh damping, mesh densities,
//! constraints (default, explicit, none where supports hold the string), static
//! tolerances, `campbell.modes` 2 to 100 (at most a third of the free dofs) and speed
//! grids. Each case is capped at [`MAX_ELEMENTS`] elements and `modes² × speeds` at
//! [`MAX_SWEEP_WORK`], so that it runs in well under 10 s in release mode.
//!
//! The random numbers are splitmix64 ([`Rng`]): a few lines, no dependency, the same
//! stream on every machine, so a seed names a case for good.

use std::f64::consts::PI;
use std::fmt::Write as _;

/// Elements of a generated case at most.
pub const MAX_ELEMENTS: usize = 2000;

/// `modes³ × speeds` of a generated case at most (the halved-grid rerun doubles the
/// speeds): the dense quadratic eigenproblem of `2 modes` at each speed costs about
/// `modes³` (0.3 to 1 s a speed at 65 to 96 modes here), so this keeps a sweep to a few
/// seconds; 100 modes come with 2 speeds.
pub const MAX_SWEEP_WORK: f64 = 2.0e6;

/// `modes × elements` at most: the cost of the modal basis (about 1 s at 2000 elements
/// and 30 modes).
pub const MAX_BASIS_WORK: usize = 60_000;

/// splitmix64 (Steele, Lea and Flood 2014): a 64-bit state stepped by the golden gamma
/// and mixed; passes BigCrush, which is far more than a case generator needs.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [a, b).
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }

    /// Log-uniform in [a, b) (a, b > 0).
    pub fn log_range(&mut self, a: f64, b: f64) -> f64 {
        (a.ln() + (b.ln() - a.ln()) * self.unit()).exp()
    }

    /// Uniform integer in a..=b.
    pub fn int(&mut self, a: usize, b: usize) -> usize {
        a + (self.next_u64() % (b - a + 1) as u64) as usize
    }

    pub fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }

    pub fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[self.int(0, items.len() - 1)]
    }
}

/// `x` rounded to `digits` significant digits (readable case files; the case is what the
/// file says, so every derived number is computed from the rounded values).
pub fn round(x: f64, digits: i32) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let scale = 10f64.powi(digits - 1 - x.abs().log10().floor() as i32);
    (x * scale).round() / scale
}

/// A TOML float.
fn num(x: f64) -> String {
    format!("{x:?}")
}

/// A generated case.
pub struct Generated {
    pub seed: u64,
    /// One line: family, geometry, string, loads, settings.
    pub description: String,
    pub toml: String,
}

/// The case of `seed`.
pub fn generate(seed: u64) -> Generated {
    // The seed goes through one splitmix step first, so that neighbouring seeds give
    // unrelated streams.
    let mut rng = Rng::new(Rng::new(seed).next_u64());
    if rng.chance(0.18) {
        rotor(seed, &mut rng)
    } else {
        drilling(seed, &mut rng)
    }
}

/// Steel and a second material for some drill pipe.
#[derive(Clone, Copy)]
struct Material {
    name: &'static str,
    density: f64,
    young_modulus: f64,
    poisson_ratio: f64,
}

const STEEL: Material = Material {
    name: "steel",
    density: 7860.0,
    young_modulus: 2.1e11,
    poisson_ratio: 0.3,
};
const ALUMINIUM: Material = Material {
    name: "aluminium",
    density: 2780.0,
    young_modulus: 7.3e10,
    poisson_ratio: 0.33,
};
const TITANIUM: Material = Material {
    name: "titanium",
    density: 4500.0,
    young_modulus: 1.1e11,
    poisson_ratio: 0.34,
};

/// A hole size and the tubulars that go with it (m): (od, id) pairs.
#[derive(Clone, Copy)]
struct HoleSize {
    label: &'static str,
    hole: f64,
    drill_pipe: (f64, f64),
    tool_joint: (f64, f64),
    collar: (f64, f64),
    heavy_weight: (f64, f64),
}

const HOLE_SIZES: [HoleSize; 3] = [
    HoleSize {
        label: "6 1/8 in",
        hole: 0.1556,
        drill_pipe: (0.0889, 0.0705),
        tool_joint: (0.1207, 0.0619),
        collar: (0.1207, 0.0572),
        heavy_weight: (0.0889, 0.0572),
    },
    HoleSize {
        label: "8 1/2 in",
        hole: 0.2159,
        drill_pipe: (0.127, 0.1086),
        tool_joint: (0.162, 0.095),
        collar: (0.1588, 0.0714),
        heavy_weight: (0.127, 0.0762),
    },
    HoleSize {
        label: "12 1/4 in",
        hole: 0.3112,
        drill_pipe: (0.1397, 0.1186),
        tool_joint: (0.1778, 0.1016),
        collar: (0.2032, 0.0714),
        heavy_weight: (0.1397, 0.0826),
    },
];

/// One `[[string]]` table.
#[derive(Clone)]
struct Component {
    kind: &'static str,
    name: String,
    count: usize,
    length: f64,
    od: f64,
    id: f64,
    elements: usize,
    material: Material,
    tool_joint: Option<(f64, f64, f64)>,
    blade_stiffness: Option<f64>,
}

impl Component {
    fn tube(kind: &'static str, name: &str, count: usize, length: f64, od_id: (f64, f64)) -> Self {
        Component {
            kind,
            name: name.to_string(),
            count,
            length,
            od: od_id.0,
            id: od_id.1,
            elements: 1,
            material: STEEL,
            tool_joint: None,
            blade_stiffness: None,
        }
    }

    fn toml(&self, out: &mut String, several_materials: bool) {
        let _ = writeln!(out, "\n[[string]]\ntype = \"{}\"", self.kind);
        let _ = writeln!(out, "name = \"{}\"", self.name);
        if self.kind != "drill_pipe" && (self.count > 1 || self.name.len().is_multiple_of(2)) {
            // `count = 1` written out on some components, left to its default on others.
            let _ = writeln!(out, "count = {}", self.count);
        }
        let _ = writeln!(
            out,
            "length = {}\nod = {}\nid = {}\nelements = {}",
            num(self.length),
            num(self.od),
            num(self.id),
            self.elements
        );
        if several_materials {
            let _ = writeln!(out, "material = \"{}\"", self.material.name);
        }
        if let Some((l, od, id)) = self.tool_joint {
            let _ = writeln!(
                out,
                "tool_joint = {{ length = {}, od = {}, id = {} }}",
                num(l),
                num(od),
                num(id)
            );
        }
        if let Some(k) = self.blade_stiffness {
            let _ = writeln!(out, "stiffness = {}", num(k));
        }
    }

    /// Length of all its pieces (a drill pipe: one joint).
    fn total_length(&self) -> f64 {
        self.count as f64 * self.length
    }
}

/// Cross-section area and second moment of area of a tube.
fn area_inertia(od: f64, id: f64) -> (f64, f64) {
    (
        PI / 4.0 * (od * od - id * id),
        PI / 64.0 * (od.powi(4) - id.powi(4)),
    )
}

/// Buoyed weight per metre `g (rho S + rho_f pi Ri² - rho_f pi Re²)` (N/m).
fn buoyed_weight(c: &Component, gravity: f64, fluid_density: f64) -> f64 {
    let (s, _) = area_inertia(c.od, c.id);
    gravity * (c.material.density * s + fluid_density * PI / 4.0 * (c.id * c.id - c.od * c.od))
}

/// A WOB below the critical load of a vertical string, the closed form of this suite:
///
/// - with gravity, the first buckling of a heavy vertical column loaded at its lower end
///   (Lubinski 1950): `W_cr = 1.94 (EI q²)^(1/3)` with the bit held laterally (0.5 in
///   place of 1.94 when nothing holds the bit, a lower bound), `EI` and `q` of the
///   component at the bit; the neutral point must stay inside that component's run
///   (`W <= q L`), else the lighter pipe above carries compression too and its own
///   `W_cr` applies;
/// - without gravity, Euler's clamped-free column over the whole string,
///   `pi² EI_min / (4 L²)`: a lower bound for any of the constraint sets generated.
///
/// Stabilizers and an inclined hole only raise the critical load, so the vertical value
/// is a safe ceiling; the generator stays below 90 % of it.
pub fn critical_wob(
    bottom: (f64, f64, f64),
    pipe: (f64, f64),
    gravity: f64,
    string_length: f64,
    ei_min: f64,
    bit_held: bool,
) -> f64 {
    let (ei, q, run) = bottom;
    let factor = if bit_held { 1.94 } else { 0.5 };
    if gravity > 0.0 && q > 0.0 {
        let lubinski = factor * (ei * q * q).cbrt();
        let (ei_pipe, q_pipe) = pipe;
        if lubinski <= q * run {
            lubinski
        } else if q_pipe > 0.0 {
            (factor * (ei_pipe * q_pipe * q_pipe).cbrt()).min(lubinski)
        } else {
            0.0
        }
    } else {
        PI * PI * ei_min / (4.0 * string_length * string_length)
    }
}

/// Well shapes of the drilling family.
#[derive(Clone, Copy, Debug)]
enum Shape {
    Vertical,
    J,
    S,
    ThreeD,
    Horizontal,
    Slant,
}

/// Stations `[md, inc, azi]` of a well of `md` metres.
fn trajectory(rng: &mut Rng, shape: Shape, md: f64) -> (Vec<[f64; 3]>, String) {
    let azi = round(rng.range(0.0, 360.0), 3);
    let kop = round(rng.range(0.05, 0.5) * md, 3);
    // Build rate in deg / 30 m.
    let mut st = vec![[0.0, 0.0, 0.0]];
    let label;
    match shape {
        Shape::Vertical => {
            st.push([md, 0.0, 0.0]);
            label = "vertical".to_string();
        }
        Shape::J => {
            let target = round(rng.range(10.0, 65.0), 3);
            let rate = round(rng.range(1.0, 5.0), 2);
            let end = kop + target / rate * 30.0;
            st.push([kop, 0.0, azi]);
            if end < md {
                st.push([round(end, 6), target, azi]);
                st.push([md, target, azi]);
            } else {
                st.push([md, round((md - kop) * rate / 30.0, 6), azi]);
            }
            label = format!("J (KOP {kop} m, {rate} deg/30 m to {target} deg)");
        }
        Shape::S => {
            let hold = round(rng.range(10.0, 45.0), 3);
            let rate = round(rng.range(1.5, 5.0), 2);
            let drop = round(rng.range(1.0, 3.0), 2);
            let final_inc = round(rng.range(0.0, 5.0), 2);
            let kop = round(0.1 * md, 3);
            let end_build = kop + hold / rate * 30.0;
            let drop_len = (hold - final_inc) / drop * 30.0;
            let start_drop = end_build + 0.1 * md;
            if start_drop + drop_len < md {
                st.push([kop, 0.0, azi]);
                st.push([round(end_build, 6), hold, azi]);
                st.push([round(start_drop, 6), hold, azi]);
                st.push([round(start_drop + drop_len, 6), final_inc, azi]);
                st.push([md, final_inc, azi]);
                label = format!("S (build {rate} to {hold} deg, drop {drop} to {final_inc})");
            } else {
                // Too short for a whole S: a gentle one scaled to fit.
                let hold = round(0.3 * md / 30.0 * 1.0, 3).min(20.0);
                st.push([kop, 0.0, azi]);
                st.push([round(0.35 * md, 6), hold, azi]);
                st.push([round(0.55 * md, 6), hold, azi]);
                st.push([round(0.85 * md, 6), 0.0, azi]);
                st.push([md, 0.0, azi]);
                label = format!("S (short: to {hold} deg and back)");
            }
        }
        Shape::ThreeD => {
            let rate = round(rng.range(1.0, 4.0), 2);
            let turn = round(rng.range(-6.0, 6.0), 2);
            let target = round(rng.range(20.0, 70.0), 3);
            st.push([kop, 0.0, azi]);
            let interval = round(rng.range(30.0, 100.0), 3);
            let (mut m, mut inc, mut az) = (kop, 0.0f64, azi);
            while m + interval < md {
                m += interval;
                inc = (inc + rate * interval / 30.0).min(target);
                az += turn * interval / 30.0;
                st.push([round(m, 9), round(inc, 9), round(az, 9)]);
                if st.len() > 60 {
                    break;
                }
            }
            st.push([md, round(inc, 9), round(az, 9)]);
            label = format!("3D (build {rate}, turn {turn} deg/30 m to {target} deg)");
        }
        Shape::Horizontal => {
            let rate = round(rng.range(4.0, 10.0), 2);
            let build = 90.0 / rate * 30.0;
            let kop = round(rng.range(0.1, 0.9) * (md - build).max(0.0), 3).max(30.0);
            st.push([kop, 0.0, azi]);
            let end = kop + build;
            if end < md {
                st.push([round(end, 6), 90.0, azi]);
                st.push([md, 90.0, azi]);
            } else {
                st.push([md, round((md - kop) * rate / 30.0, 6).min(90.0), azi]);
            }
            label = format!("horizontal (KOP {kop} m, {rate} deg/30 m)");
        }
        Shape::Slant => {
            let top = round(rng.range(5.0, 30.0), 3);
            let target = round(rng.range(top, 60.0), 3);
            st[0] = [0.0, top, azi];
            st.push([kop, top, azi]);
            st.push([md, target, azi]);
            label = format!("slant ({top} deg at surface, {target} deg at TD)");
        }
    }
    (st, label)
}

fn drilling(seed: u64, rng: &mut Rng) -> Generated {
    let md = round(rng.log_range(200.0, 8000.0), 3);
    let mut shape = rng.pick(&[
        Shape::Vertical,
        Shape::Vertical,
        Shape::J,
        Shape::J,
        Shape::S,
        Shape::ThreeD,
        Shape::Horizontal,
        Shape::Slant,
    ]);
    if matches!(shape, Shape::Horizontal) && md < 900.0 {
        shape = Shape::J;
    }
    let (stations, well_label) = trajectory(rng, shape, md);
    let size = rng.pick(&HOLE_SIZES);

    // Sections: up to two casings above the open hole.
    let casings = rng.int(0, 2);
    let mut sections: Vec<(String, f64, f64, f64)> = Vec::new();
    let static_friction = rng.chance(0.75);
    let friction_coefficients = rng.chance(0.85);
    let mut shoe = 0.0;
    for c in 0..casings {
        shoe = round(
            rng.range(shoe + 0.05 * md, shoe + 0.5 * md).min(0.9 * md),
            4,
        );
        let widen = if c + 1 == casings {
            rng.range(0.006, 0.04)
        } else {
            rng.range(0.05, 0.25)
        };
        let mu = if friction_coefficients {
            round(rng.range(0.1, 0.3), 2)
        } else {
            0.0
        };
        sections.push((
            format!("casing {}", c + 1),
            shoe,
            round(size.hole + widen, 4),
            mu,
        ));
    }
    let mu_open = if friction_coefficients {
        round(rng.range(0.15, 0.45), 2)
    } else {
        0.0
    };
    sections.push(("open hole".into(), md, size.hole, mu_open));
    // Casings top down: the widest on top.
    let n = sections.len();
    if n == 3 && sections[0].2 < sections[1].2 {
        let (a, b) = (sections[0].2, sections[1].2);
        sections[0].2 = b;
        sections[1].2 = a;
    }

    // Materials.
    let pipe_material = if rng.chance(0.12) {
        rng.pick(&[ALUMINIUM, TITANIUM])
    } else {
        STEEL
    };
    let several_materials = pipe_material.name != "steel";
    let write_shear = rng.chance(0.5);

    // Fluid.
    let fluid = if rng.chance(0.75) {
        Some((
            round(rng.range(1000.0, 2000.0), 3),
            if rng.chance(0.7) {
                round(rng.range(0.0, 0.03), 2)
            } else {
                0.0
            },
            if rng.chance(0.7) {
                round(rng.log_range(1e-7, 1e-4), 2)
            } else {
                0.0
            },
        ))
    } else {
        None
    };
    let fluid_density = fluid.map_or(0.0, |f| f.0);
    let gravity = if rng.chance(0.85) { 9.81 } else { 0.0 };

    // The string from the bit upward.
    let mut string: Vec<Component> = Vec::new();
    let with_bha = rng.chance(0.7);
    let mut bha_label = String::new();
    if with_bha {
        let bit_od = round(size.hole - rng.pick(&[0.0, 0.0, 0.001, 0.003]), 4);
        string.push(Component::tube(
            "bit",
            "bit",
            1,
            round(rng.range(0.2, 0.5), 2),
            (bit_od, size.collar.1),
        ));
        let near_bit = rng.chance(0.6);
        if near_bit {
            let mut s = Component::tube("stabilizer", "near-bit stab", 1, 1.5, size.collar);
            if rng.chance(0.25) {
                s.blade_stiffness = Some(round(rng.log_range(1e6, 1e9), 3));
            }
            string.push(s);
        }
        let collar_length = rng.pick(&[4.835, 9.14]);
        let lower = rng.int(1, 4);
        string.push(Component::tube(
            "collar",
            "collars below stab",
            lower,
            collar_length,
            size.collar,
        ));
        let string_stab = rng.chance(0.4);
        if string_stab {
            let mut s = Component::tube("stabilizer", "string stab", 1, 1.5, size.collar);
            if rng.chance(0.25) {
                s.blade_stiffness = Some(round(rng.log_range(1e6, 1e9), 3));
            }
            string.push(s);
            let upper = rng.int(1, 16);
            string.push(Component::tube(
                "collar",
                "collars",
                upper,
                collar_length,
                size.collar,
            ));
        }
        let hw = if rng.chance(0.5) { rng.int(1, 15) } else { 0 };
        if hw > 0 {
            string.push(Component::tube(
                "collar",
                "heavy-weight",
                hw,
                9.14,
                size.heavy_weight,
            ));
        }
        let stabs = near_bit as usize + string_stab as usize;
        bha_label = format!(
            "BHA (bit, {stabs} stab, {} collars, {hw} HWDP)",
            string
                .iter()
                .filter(|c| c.name.contains("collars"))
                .map(|c| c.count)
                .sum::<usize>()
        );
    }
    let bha_length: f64 = string.iter().map(Component::total_length).sum();
    // Keep the BHA within half the well: drop collars from the top until it fits.
    let bha_length = {
        let mut l = bha_length;
        while l > 0.5 * md && string.len() > 1 {
            let last = string.len() - 1;
            if string[last].count > 1 {
                string[last].count -= 1;
            } else {
                string.pop();
            }
            l = string.iter().map(Component::total_length).sum();
        }
        l
    };
    let plain_pipe = !with_bha && rng.chance(0.35);
    let mut pipe_label;
    if plain_pipe {
        // A string of plain pipe hanging from the surface, off bottom.
        let piece = rng.pick(&[9.5, 13.7, 28.5]);
        let count = (((md - 1.0) / piece).floor() as usize).max(1);
        let mut p = Component::tube("pipe", "pipe", count, piece, size.drill_pipe);
        p.material = pipe_material;
        string.push(p);
        pipe_label = format!("plain pipe {count} x {piece} m, off bottom");
    } else {
        let joint = rng.pick(&[9.5, 9.5, 13.7, 28.5]);
        let mut dp = Component::tube("drill_pipe", "drill pipe", 1, joint, size.drill_pipe);
        dp.material = pipe_material;
        if rng.chance(0.7) {
            dp.tool_joint = Some((0.3, size.tool_joint.0, size.tool_joint.1));
        }
        string.push(dp);
        pipe_label = format!(
            "drill pipe {joint} m{}",
            if string.last().is_some_and(|c| c.tool_joint.is_some()) {
                " + TJ"
            } else {
                ""
            }
        );
    }

    // Mesh density: a target element length, coarsened until the mesh fits the cap.
    let mut h = round(rng.log_range(0.4, 25.0), 2);
    let mut elements;
    loop {
        elements = 0usize;
        for c in string.iter_mut() {
            let body = match c.tool_joint {
                Some((l, _, _)) => c.length - 2.0 * l,
                None => c.length,
            };
            let cap = if c.kind == "drill_pipe" || c.kind == "pipe" {
                10
            } else {
                40
            };
            c.elements = ((body / h).ceil() as usize).clamp(1, cap);
            if c.kind == "bit" {
                c.elements = 1;
            }
            if c.kind == "drill_pipe" {
                let joints = ((md - bha_length) / c.length).ceil() as usize;
                elements += joints * (c.elements + if c.tool_joint.is_some() { 2 } else { 0 });
            } else {
                elements += c.count * c.elements;
            }
        }
        if elements <= MAX_ELEMENTS - 50 {
            break;
        }
        if h > 200.0 {
            // Even one element a body is too many: longer joints, no tool joints.
            let last = string.len() - 1;
            string[last].tool_joint = None;
            string[last].length = 28.5;
            pipe_label = format!("{pipe_label} (coarsened to 28.5 m, no TJ)");
        }
        h *= 1.5;
    }

    // Constraints.
    let constraint_choice = rng.pick(&[0, 0, 0, 0, 1, 2, 3, 4]);
    let (constraints_top_level, constraints_tables, bit_held, constraint_label) =
        match constraint_choice {
            0 => (false, String::new(), true, "default constraints"),
            1 => (
                false,
                "\n[[constraints]]\nat = \"top\"\ndofs = [\"u\", \"v\", \"w\", \"rx\", \"ry\", \"rz\"]\n\n[[constraints]]\nat = \"bit\"\ndofs = [\"u\", \"v\"]\n".to_string(),
                true,
                "explicit clamped top + bit u,v",
            ),
            2 => (
                false,
                "\n[[constraints]]\nat = \"top\"\ndofs = [\"u\", \"v\", \"w\", \"rz\"]\n\n[[constraints]]\nat = \"bit\"\ndofs = [\"u\", \"v\"]\n".to_string(),
                true,
                "pinned top + bit u,v",
            ),
            3 => (
                false,
                "\n[[constraints]]\nat = \"top\"\ndofs = [\"u\", \"v\", \"w\", \"rx\", \"ry\", \"rz\"]\n".to_string(),
                false,
                "clamped top only",
            ),
            _ => (
                true,
                String::new(),
                true,
                "no constraint: top and bit supports",
            ),
        };

    // Loads.
    let bottom = &string[0];
    let (_, ei_bottom) = area_inertia(bottom.od, bottom.id);
    let q_bottom = buoyed_weight(bottom, gravity, fluid_density);
    let bottom_run = if with_bha {
        // The collars and everything stiff below the heavy-weight (the bit's EI is
        // not the one that buckles).
        string
            .iter()
            .filter(|c| c.kind != "drill_pipe" && c.name != "heavy-weight")
            .map(Component::total_length)
            .sum()
    } else {
        md
    };
    let bottom_ei = if with_bha {
        area_inertia(size.collar.0, size.collar.1).1 * STEEL.young_modulus
    } else {
        ei_bottom * bottom.material.young_modulus
    };
    let q_collar = if with_bha {
        buoyed_weight(
            &Component::tube("collar", "", 1, 1.0, size.collar),
            gravity,
            fluid_density,
        )
    } else {
        q_bottom
    };
    let pipe = string.last().expect("a pipe");
    let ei_pipe = area_inertia(pipe.od, pipe.id).1 * pipe.material.young_modulus;
    let q_pipe = buoyed_weight(pipe, gravity, fluid_density);
    let string_length = if plain_pipe { pipe.total_length() } else { md };
    let wob_cr = critical_wob(
        (bottom_ei, q_collar, bottom_run),
        (ei_pipe, q_pipe),
        gravity,
        string_length,
        ei_pipe.min(bottom_ei),
        bit_held,
    );
    let wob = if rng.chance(0.3) {
        0.0
    } else {
        round(rng.range(0.0, 0.9) * wob_cr, 3)
    };
    let tob = if gravity > 0.0 {
        if rng.chance(0.3) {
            0.0
        } else {
            // A PDC bit: TOB = mu_b WOB D / 3 with a bit friction mu_b up to 1, or a
            // torque with no WOB (reaming).
            let base = if wob > 0.0 {
                wob * size.hole / 3.0
            } else {
                2000.0
            };
            round(rng.range(0.0, 1.0) * base, 3)
        }
    } else {
        // Weightless: below a third of Greenhill's pinned torque 2 pi EI / L.
        round(
            rng.range(0.0, 0.33) * 2.0 * PI * ei_pipe.min(bottom_ei) / string_length,
            3,
        )
    };

    // Contact law.
    let contact = rng.pick(&[0, 0, 0, 1, 2, 3]);
    let contact_toml = match contact {
        0 => String::new(),
        1 => "\n[contact]\nstiffness = 1.0e7\nregularization = 7.0e7\nenabled = true\n".into(),
        2 => format!(
            "\n[contact]\nstiffness = {}\nregularization = {}\n",
            num(round(rng.log_range(1e6, 1e8), 2)),
            num(round(rng.log_range(1e7, 3e8), 2))
        ),
        _ => "\n[contact]\nenabled = false\n".into(),
    };
    let contact_label = [
        "paper contact",
        "paper contact (explicit)",
        "other contact law",
        "contact disabled",
    ][contact];

    let damping = if rng.chance(0.6) {
        Some((
            round(rng.range(0.0, 0.1), 2),
            if rng.chance(0.3) {
                round(rng.log_range(1e-6, 1e-3), 2)
            } else {
                0.0
            },
        ))
    } else {
        None
    };

    // Static settings.
    let tolerance = if rng.chance(0.5) {
        Some(round(rng.log_range(1e-10, 1e-6), 1))
    } else {
        None
    };
    let tension_stiffening = !rng.chance(0.15);
    let max_iterations = if rng.chance(0.3) {
        Some(rng.int(50, 400))
    } else {
        None
    };

    // Free dofs, about: 6 a node less the constrained ones.
    let free = 6 * (elements + 1) - 12;
    let (campbell_toml, campbell_label) = campbell_settings(
        rng,
        free.min(3 * MAX_BASIS_WORK / elements.max(1)),
        0.0,
        600.0,
    );

    // The file.
    let mut t = String::new();
    let _ = writeln!(t, "# Generated by tests/robustness (seed {seed}).");
    let _ = writeln!(t, "name = \"robust_seed_{seed}\"");
    if constraints_top_level {
        let _ = writeln!(t, "constraints = []");
    }
    write_well(&mut t, &stations, &sections);
    let mut materials = vec![STEEL];
    if several_materials {
        materials.push(pipe_material);
    }
    for m in &materials {
        let _ = writeln!(
            t,
            "\n[materials.{}]\ndensity = {}\nyoung_modulus = {}\npoisson_ratio = {}",
            m.name,
            num(m.density),
            num(m.young_modulus),
            num(m.poisson_ratio)
        );
        if write_shear {
            let _ = writeln!(t, "shear_factor = 0.9");
        }
    }
    if let Some((density, ff, eta)) = fluid {
        let _ = writeln!(t, "\n[fluid]\ndensity = {}", num(density));
        if ff > 0.0 {
            let _ = writeln!(t, "friction_factor = {}", num(ff));
        }
        if eta > 0.0 {
            let _ = writeln!(t, "kinematic_viscosity = {}", num(eta));
        }
    }
    t.push_str(&contact_toml);
    if let Some((cm, ck)) = damping {
        let _ = writeln!(
            t,
            "\n[damping]\nmass = {}\nstiffness = {}",
            num(cm),
            num(ck)
        );
    }
    let _ = writeln!(
        t,
        "\n[loads]\ngravity = {}\nwob = {}\ntob = {}",
        num(gravity),
        num(wob),
        num(tob)
    );
    for c in &string {
        c.toml(&mut t, several_materials);
    }
    t.push_str(&constraints_tables);
    let mwd = with_bha && rng.chance(0.15);
    if mwd {
        let _ = writeln!(
            t,
            "\n[[disks]]\nname = \"MWD mass\"\nat = {}\nmass = {}",
            num(round(md - 0.5 * bha_length, 6)),
            num(round(rng.range(50.0, 400.0), 3))
        );
    }
    if constraints_top_level {
        let _ = writeln!(
            t,
            "\n[[supports]]\nname = \"hook\"\nat = \"top\"\nkxx = 1.0e9\nkyy = 1.0e9\nkzz = {}\nktorsion = {}",
            num(round(rng.log_range(1e7, 1e10), 2)),
            num(round(rng.log_range(1e5, 1e9), 2))
        );
        let _ = writeln!(
            t,
            "\n[[supports]]\nname = \"bit on bottom\"\nat = \"bit\"\nkxx = {k}\nkyy = {k}",
            k = num(round(rng.log_range(1e6, 1e9), 2))
        );
    }
    let _ = writeln!(
        t,
        "\n[static]\nfriction = {static_friction}\ntension_stiffening = {tension_stiffening}"
    );
    if let Some(tol) = tolerance {
        let _ = writeln!(t, "tolerance = {}", num(tol));
    }
    if let Some(it) = max_iterations {
        let _ = writeln!(t, "max_iterations = {it}");
    }
    t.push_str(&campbell_toml);

    let description =
        format!(
        "drilling: {well_label} well {md} m, {} hole, {} section(s); {}{}{}; {elements} elements \
         (h {h:.2} m); {constraint_label}; g {gravity}, WOB {:.1} kN (cr {:.1}), TOB {:.2} kN.m; \
         {}; {contact_label}; friction {}{}; {}{}; {campbell_label}",
        size.label,
        sections.len(),
        if bha_label.is_empty() { "no BHA".to_string() } else { bha_label },
        format_args!(", {pipe_label}"),
        if mwd { ", MWD mass" } else { "" },
        wob / 1e3,
        wob_cr / 1e3,
        tob / 1e3,
        match fluid {
            Some((d, ff, eta)) => format!("mud {d} kg/m3 ff {ff} eta {eta:e}"),
            None => "no fluid".into(),
        },
        if static_friction { "on" } else { "off" },
        if friction_coefficients {
            format!(" (open hole {mu_open})")
        } else {
            " (coefficients 0)".into()
        },
        match damping {
            Some((cm, ck)) => format!("damping {cm}/{ck:e}"),
            None => "no damping".into(),
        },
        format_args!(
            "; tol {}{}{}",
            tolerance.map_or("default".into(), |t| format!("{t:e}")),
            if tension_stiffening { "" } else { ", no tension stiffening" },
            max_iterations.map_or(String::new(), |i| format!(", {i} iterations"))
        ),
    );
    Generated {
        seed,
        description,
        toml: t,
    }
}

/// The `[campbell]` table: `modes` from 2 to 100 (at most a third of `free`, the free
/// dofs or less), a speed grid of 1 to 60 steps of a round step (so that halving it is
/// exact), as a range or as a list, and `modes³ × speeds` within [`MAX_SWEEP_WORK`].
fn campbell_settings(rng: &mut Rng, free: usize, from_max: f64, to_max: f64) -> (String, String) {
    let cap = (free / 3).clamp(2, 100);
    let mut modes = (rng.log_range(2.0, 101.0).floor() as usize).clamp(2, cap);
    let steps_wanted = rng.int(3, 60);
    let span_target = rng.range(0.1, 1.0) * to_max;
    let step = *[
        0.5, 1.0, 2.0, 2.5, 5.0, 10.0, 20.0, 25.0, 50.0, 100.0, 200.0, 250.0, 500.0,
    ]
    .iter()
    .min_by(|a, b| {
        let ea = (span_target / *a - steps_wanted as f64).abs();
        let eb = (span_target / *b - steps_wanted as f64).abs();
        ea.total_cmp(&eb)
    })
    .expect("steps");
    let mut steps = ((span_target / step).round() as usize).clamp(1, 60);
    let from = step * (rng.range(0.0, from_max / step + 1.0).floor());
    while (modes * modes * modes) as f64 * (steps + 1) as f64 > MAX_SWEEP_WORK {
        if steps > 1 {
            steps -= 1;
        } else {
            modes -= 1;
        }
    }
    let to = from + step * steps as f64;
    let mut t = String::from("\n[campbell]\n");
    let as_list = rng.chance(0.2);
    if as_list {
        let list: Vec<String> = (0..=steps).map(|k| num(from + step * k as f64)).collect();
        let _ = writeln!(t, "speeds_rpm = [{}]", list.join(", "));
    } else {
        let _ = writeln!(
            t,
            "speeds_rpm = {{ from = {}, to = {}, step = {} }}",
            num(from),
            num(to),
            num(step)
        );
    }
    let _ = writeln!(t, "modes = {modes}");
    if rng.chance(0.3) {
        let _ = writeln!(t, "excitation_orders = [1, {}]", rng.int(2, 6));
    }
    (
        t,
        format!(
            "modes {modes}, speeds {from}..{to} step {step}{}",
            if as_list { " (list)" } else { "" }
        ),
    )
}

fn rotor(seed: u64, rng: &mut Rng) -> Generated {
    let length = round(rng.range(0.5, 3.0), 3);
    let od = round(rng.range(0.02, 0.1), 3);
    let id = if rng.chance(0.4) {
        round(od * rng.range(0.3, 0.8), 3)
    } else {
        0.0
    };
    let elements = rng.int(4, 60);
    let horizontal = rng.chance(0.3);
    let inc = if horizontal { 90.0 } else { 0.0 };
    let hole = round(rng.range(1.0, 3.0), 2);
    let gravity = if rng.chance(0.3) { 9.81 } else { 0.0 };
    let contact_off = rng.chance(0.7);
    let free_supports = rng.chance(0.6);
    // Disks at distinct MDs inside the shaft.
    let disks = rng.int(1, 3);
    let mut disk_toml = String::new();
    for d in 0..disks {
        let at = round(length * (d as f64 + rng.range(0.3, 0.7)) / disks as f64, 4);
        if rng.chance(0.5) {
            let outer = round(rng.range(2.0, 8.0) * od, 3);
            let _ = writeln!(
                disk_toml,
                "\n[[disks]]\nname = \"disk {}\"\nat = {}\nouter_diameter = {}\nbore = {}\nwidth = {}",
                d + 1,
                num(at),
                num(outer),
                num(od),
                num(round(rng.range(0.02, 0.1), 3))
            );
        } else {
            let mass = round(rng.range(2.0, 80.0), 3);
            let r = rng.range(0.05, 0.2);
            let ip = round(0.5 * mass * r * r, 3);
            let _ = writeln!(
                disk_toml,
                "\n[[disks]]\nname = \"disk {}\"\nat = {}\nmass = {}\npolar_inertia = {}\ndiametral_inertia = {}",
                d + 1,
                num(at),
                num(mass),
                num(ip),
                num(round(0.5 * ip, 3))
            );
        }
    }
    // Supports: two bearings (at the ends or inboard), with optional damping, cross
    // coupling and, when nothing else holds the axial and torsional motions under a load,
    // a thrust stiffness.
    let k = round(rng.log_range(1e5, 1e8), 3);
    let c = if rng.chance(0.5) {
        round(rng.log_range(10.0, 1e4), 3)
    } else {
        0.0
    };
    let cross = if rng.chance(0.25) {
        round(rng.range(-0.3, 0.3) * k, 3)
    } else {
        0.0
    };
    let inboard = rng.chance(0.3);
    let at = if inboard {
        [num(round(0.1 * length, 4)), num(round(0.9 * length, 4))]
    } else {
        ["\"top\"".to_string(), "\"bit\"".to_string()]
    };
    let thrust = free_supports && (gravity > 0.0 && !horizontal || rng.chance(0.3));
    let mut supports_toml = String::new();
    for (b, at) in at.iter().enumerate() {
        let _ = writeln!(
            supports_toml,
            "\n[[supports]]\nname = \"bearing {}\"\nat = {at}\nkxx = {}\nkyy = {}",
            b + 1,
            num(k),
            num(round(k * rng.range(0.5, 1.5), 3))
        );
        if cross != 0.0 {
            let _ = writeln!(supports_toml, "kxy = {}\nkyx = {}", num(cross), num(-cross));
        }
        if c > 0.0 {
            let _ = writeln!(supports_toml, "cxx = {}\ncyy = {}", num(c), num(c));
        }
        if thrust && b == 0 {
            let _ = writeln!(
                supports_toml,
                "kzz = {}\nktorsion = {}",
                num(k),
                num(round(k * 1e-2, 3))
            );
        }
    }
    let (wob, tob) = if !free_supports || thrust {
        let (_, i) = area_inertia(od, id);
        let ei = STEEL.young_modulus * i;
        (
            round(
                rng.range(0.0, 0.2) * PI * PI * ei / (4.0 * length * length),
                3,
            ),
            round(rng.range(0.0, 0.2) * 2.0 * PI * ei / length, 3),
        )
    } else {
        (0.0, 0.0)
    };
    let (wob, tob) = if rng.chance(0.5) {
        (wob, tob)
    } else {
        (0.0, 0.0)
    };
    let damping = if rng.chance(0.4) {
        Some(round(rng.range(0.0, 2.0), 2))
    } else {
        None
    };
    let fluid = if rng.chance(0.15) {
        Some(round(rng.range(500.0, 1000.0), 3))
    } else {
        None
    };
    let free = 6 * (elements + 1) - if free_supports { 0 } else { 4 };
    let (campbell_toml, campbell_label) = campbell_settings(rng, free, 500.0, 20000.0);

    let mut t = String::new();
    let _ = writeln!(t, "# Generated by tests/robustness (seed {seed}): a rotor.");
    let _ = writeln!(t, "name = \"robust_seed_{seed}\"");
    if free_supports {
        let _ = writeln!(t, "constraints = []");
    }
    let well_md = round(length * 1.2, 4);
    let _ = writeln!(
        t,
        "\n[well]\nstations = [[0.0, {i}, 0.0], [{}, {i}, 0.0]]",
        num(well_md),
        i = num(inc)
    );
    let _ = writeln!(
        t,
        "\n[[well.sections]]\nname = \"space around the rotor\"\nbottom_md = {}\ndiameter = {}\nfriction = 0.0",
        num(well_md),
        num(hole)
    );
    let _ = writeln!(
        t,
        "\n[materials.steel]\ndensity = {}\nyoung_modulus = {}\npoisson_ratio = {}",
        num(STEEL.density),
        num(STEEL.young_modulus),
        num(STEEL.poisson_ratio)
    );
    if let Some(density) = fluid {
        let _ = writeln!(t, "\n[fluid]\ndensity = {}", num(density));
    }
    if contact_off {
        let _ = writeln!(t, "\n[contact]\nenabled = false");
    }
    if let Some(cm) = damping {
        let _ = writeln!(t, "\n[damping]\nmass = {}", num(cm));
    }
    let _ = writeln!(
        t,
        "\n[loads]\ngravity = {}\nwob = {}\ntob = {}",
        num(gravity),
        num(wob),
        num(tob)
    );
    let _ = writeln!(
        t,
        "\n[[string]]\ntype = \"pipe\"\nname = \"shaft\"\nlength = {}\nod = {}\nid = {}\nelements = {elements}",
        num(length),
        num(od),
        num(id)
    );
    if !free_supports {
        let _ = writeln!(t, "\n[[constraints]]\nat = \"top\"\ndofs = [\"w\", \"rz\"]");
    }
    t.push_str(&disk_toml);
    t.push_str(&supports_toml);
    t.push_str(&campbell_toml);
    let description = format!(
        "rotor: {} shaft {length} m, od {od} id {id}, {elements} elements, {disks} disk(s), \
         bearings {k:e} N/m{}{}{}{}; {}; g {gravity}, WOB {wob} N, TOB {tob} N.m; {}{}{}; {campbell_label}",
        if horizontal { "horizontal" } else { "vertical" },
        if inboard { " inboard" } else { "" },
        if c > 0.0 { format!(", c {c}") } else { String::new() },
        if cross != 0.0 { format!(", kxy {cross:e}") } else { String::new() },
        if thrust { ", thrust" } else { "" },
        if free_supports { "no constraint" } else { "top w, rz held" },
        if contact_off { "contact disabled" } else { "contact on (wide hole)" },
        damping.map_or(String::new(), |cm| format!(", damping {cm}")),
        fluid.map_or(String::new(), |d| format!(", fluid {d}")),
    );
    Generated {
        seed,
        description,
        toml: t,
    }
}

/// Well shapes of the compression family.
#[derive(Clone, Copy, Debug)]
enum CompressionShape {
    Horizontal,
    ExtendedReach,
    S,
}

/// Dawson & Paslay (1984): the sinusoidal critical compression of a pipe on the low side
/// of a straight inclined hole, `2 sqrt(EI w sin I / r)` (N; `r` the radial clearance).
pub fn dawson_paslay(ei: f64, w: f64, clearance: f64, inclination_deg: f64) -> f64 {
    2.0 * (ei * w * inclination_deg.to_radians().sin() / clearance).sqrt()
}

/// Elements of a compression case at most: one element a pipe body keeps a 12 km string
/// to a few seconds a static solve.
pub const MAX_COMPRESSION_ELEMENTS: usize = 900;

/// The case of `seed` of the compression family (`robustness_compression_*`): strings in
/// compression against the wall of horizontal, extended-reach and S wells (issue 25 item
/// 8). Its own seed stream (the seed mixed with a constant before the splitmix step), so
/// seed `n` here is unrelated to seed `n` of [`generate`], whose cases are unchanged.
///
/// - horizontal: vertical to a KOP of 300–2000 m, built at 3–10 deg/30 m to 90 deg, a
///   lateral of 300–2000 m;
/// - extended reach: 6–12 km MD, KOP 300–1500 m, built at 1.5–4 deg/30 m to a tangent
///   of 60–85 deg held to TD;
/// - S: built to 20–50 deg, held, dropped back to 0–5 deg, 2–6 km;
/// - the paper's BHA-like string (bit, near-bit stabilizer, 2 collars, string stabilizer,
///   4–18 collars of 4.835 m, 5 in drill pipe; scaled to the hole size) or drill pipe
///   only; drill pipe joints of 9.5 m (with or without tool joints) or 28.5 m, one element
///   a pipe body (at most [`MAX_COMPRESSION_ELEMENTS`]);
/// - WOB from 0 to 3 times the closed-form critical load at the bit: Dawson–Paslay in a
///   tangent or lateral (inclination >= 10 deg at TD), the smaller of the collars' and the
///   pipe's; Lubinski's `1.94 (EI q²)^(1/3)` ([`critical_wob`]) where TD is near
///   vertical (the S wells);
/// - friction 0.1–0.3 in a casing (if any) and 0.1–0.4 in the open hole, static friction
///   on; mud of 1000–1800 kg/m³ or none; TOB 0–10 kN·m, an off-bottom torque 0–5 kN·m;
/// - `[static] operations`: all six (60 %) or a random non-empty subset, in random order
///   (the first is the run's `operation`); `rotating_while_tripping` with 40–180 rpm and a
///   trip speed of ±0.05–0.5 m/s.
pub fn compression(seed: u64) -> Generated {
    let mut rng = Rng::new(Rng::new(seed ^ 0xC0_4D_E5_51_0A_u64).next_u64());
    let rng = &mut rng;
    let shape = rng.pick(&[
        CompressionShape::Horizontal,
        CompressionShape::ExtendedReach,
        CompressionShape::S,
    ]);
    let azi = round(rng.range(0.0, 360.0), 3);
    let mut stations = vec![[0.0, 0.0, 0.0]];
    let (md, bottom_inc, well_label);
    // Where the build ends (a casing shoe candidate).
    let end_build;
    match shape {
        CompressionShape::Horizontal => {
            let kop = round(rng.range(300.0, 2000.0), 3);
            let rate = round(rng.range(3.0, 10.0), 2);
            let lateral = round(rng.range(300.0, 2000.0), 3);
            end_build = round(kop + 90.0 / rate * 30.0, 6);
            md = round(end_build + lateral, 6);
            stations.push([kop, 0.0, azi]);
            stations.push([end_build, 90.0, azi]);
            stations.push([md, 90.0, azi]);
            bottom_inc = 90.0;
            well_label = format!("horizontal (KOP {kop} m, {rate} deg/30 m, lateral {lateral} m)");
        }
        CompressionShape::ExtendedReach => {
            let kop = round(rng.range(300.0, 1500.0), 3);
            let rate = round(rng.range(1.5, 4.0), 2);
            let tangent = round(rng.range(60.0, 85.0), 3);
            end_build = round(kop + tangent / rate * 30.0, 6);
            md = round(rng.range(6000.0, 12000.0), 4).max(end_build + 1000.0);
            stations.push([kop, 0.0, azi]);
            stations.push([end_build, tangent, azi]);
            stations.push([md, tangent, azi]);
            bottom_inc = tangent;
            well_label = format!("extended reach (KOP {kop} m, {rate} deg/30 m to {tangent} deg)");
        }
        CompressionShape::S => {
            let kop = round(rng.range(200.0, 800.0), 3);
            let rate = round(rng.range(2.0, 4.0), 2);
            let hold = round(rng.range(20.0, 50.0), 3);
            let drop = round(rng.range(1.5, 3.0), 2);
            let final_inc = round(rng.range(0.0, 5.0), 2);
            let hold_length = round(rng.range(500.0, 2000.0), 3);
            end_build = round(kop + hold / rate * 30.0, 6);
            let start_drop = round(end_build + hold_length, 6);
            let end_drop = round(start_drop + (hold - final_inc) / drop * 30.0, 6);
            md = round(rng.range(2000.0, 6000.0), 4).max(end_drop + 200.0);
            stations.push([kop, 0.0, azi]);
            stations.push([end_build, hold, azi]);
            stations.push([start_drop, hold, azi]);
            stations.push([end_drop, final_inc, azi]);
            stations.push([md, final_inc, azi]);
            bottom_inc = final_inc;
            well_label = format!(
                "S (KOP {kop} m, {rate} deg/30 m to {hold} deg, drop {drop} to {final_inc} deg)"
            );
        }
    }
    let size = if rng.chance(0.6) {
        HOLE_SIZES[1]
    } else {
        rng.pick(&HOLE_SIZES)
    };
    let mut sections: Vec<(String, f64, f64, f64)> = Vec::new();
    if rng.chance(0.7) {
        let shoe = if rng.chance(0.6) {
            end_build
        } else {
            round(rng.range(0.2, 0.9) * md, 4)
        };
        sections.push((
            "casing".into(),
            shoe,
            round(size.hole + rng.range(0.006, 0.03), 4),
            round(rng.range(0.1, 0.3), 2),
        ));
    }
    let mu_open = round(rng.range(0.1, 0.4), 2);
    sections.push(("open hole".into(), md, size.hole, mu_open));
    let fluid_density = if rng.chance(0.75) {
        round(rng.range(1000.0, 1800.0), 3)
    } else {
        0.0
    };
    let gravity = 9.81;

    // The string from the bit up.
    let mut string: Vec<Component> = Vec::new();
    let with_bha = rng.chance(0.6);
    let mut collars = 0;
    if with_bha {
        let bit_od = round(size.hole - rng.pick(&[0.0, 0.0, 0.001, 0.003]), 4);
        string.push(Component::tube(
            "bit",
            "bit",
            1,
            0.3,
            (bit_od, size.collar.1),
        ));
        string.push(Component::tube(
            "stabilizer",
            "near-bit stab",
            1,
            1.5,
            size.collar,
        ));
        let mut lower = Component::tube("collar", "collars below stab", 2, 4.835, size.collar);
        lower.elements = 2;
        string.push(lower);
        string.push(Component::tube(
            "stabilizer",
            "string stab",
            1,
            1.5,
            size.collar,
        ));
        collars = rng.int(4, 18);
        let mut upper = Component::tube("collar", "collars", collars, 4.835, size.collar);
        upper.elements = 2;
        string.push(upper);
        collars += 2;
    }
    let bha_length: f64 = string.iter().map(Component::total_length).sum();
    let bha_elements: usize = string.iter().map(|c| c.count * c.elements).sum();
    // Drill pipe: 9.5 m joints with tool joints (the paper's), 9.5 m or 28.5 m plain; the
    // next coarser where the string would pass the element cap.
    let mut choice = rng.int(0, 2);
    let pipe_elements = |choice: usize| {
        let (joint, per) = [(9.5, 3.0), (9.5, 1.0), (28.5, 1.0)][choice];
        ((md - bha_length) / joint * per).ceil() as usize
    };
    while choice < 2 && bha_elements + pipe_elements(choice) > MAX_COMPRESSION_ELEMENTS {
        choice += 1;
    }
    let joint = [9.5, 9.5, 28.5][choice];
    let mut dp = Component::tube("drill_pipe", "drill pipe", 1, joint, size.drill_pipe);
    if choice == 0 {
        dp.tool_joint = Some((0.3, size.tool_joint.0, size.tool_joint.1));
    }
    let elements = bha_elements + pipe_elements(choice);
    let pipe_label = format!(
        "drill pipe {joint} m{}",
        if choice == 0 { " + TJ" } else { "" }
    );
    string.push(dp);

    // The closed-form critical WOB at the bit (module header).
    let section = |c: &Component| {
        let (_, i) = area_inertia(c.od, c.id);
        let ei = c.material.young_modulus * i;
        let w = buoyed_weight(c, gravity, fluid_density);
        let clearance = 0.5 * (size.hole - c.od);
        (ei, w, clearance)
    };
    let pipe = section(string.last().expect("drill pipe"));
    let collar = with_bha.then(|| section(&string[2]));
    let (wob_cr, criterion) = if bottom_inc >= 10.0 {
        let mut cr = dawson_paslay(pipe.0, pipe.1, pipe.2, bottom_inc);
        if let Some(c) = collar {
            cr = cr.min(dawson_paslay(c.0, c.1, c.2, bottom_inc));
        }
        (cr, "Dawson-Paslay")
    } else {
        let bottom = match collar {
            Some(c) => (c.0, c.1, collars as f64 * 4.835),
            None => (pipe.0, pipe.1, md),
        };
        (
            critical_wob(bottom, (pipe.0, pipe.1), gravity, md, pipe.0, true),
            "Lubinski",
        )
    };
    let wob = round(rng.range(0.0, 3.0) * wob_cr, 3);
    let tob = round(rng.range(0.0, 10.0e3), 3);
    let off_bottom_torque = round(rng.range(0.0, 5.0e3), 3);
    let rpm = round(rng.range(40.0, 180.0), 3);
    let trip_speed = round(
        rng.range(0.05, 0.5) * if rng.chance(0.5) { 1.0 } else { -1.0 },
        3,
    );

    // Operations: all six or a subset, shuffled (Fisher–Yates).
    let mut ops = vec![
        "rotating_on_bottom",
        "rotating_off_bottom",
        "tripping_out",
        "tripping_in",
        "sliding",
        "rotating_while_tripping",
    ];
    for i in (1..ops.len()).rev() {
        let j = rng.int(0, i);
        ops.swap(i, j);
    }
    if !rng.chance(0.6) {
        let keep = rng.int(1, ops.len() - 1);
        ops.truncate(keep);
    }

    let mut t = String::new();
    let _ = writeln!(
        t,
        "# Generated by tests/robustness, compression family (seed {seed})."
    );
    let _ = writeln!(t, "name = \"robust_compression_{seed}\"");
    write_well(&mut t, &stations, &sections);
    let _ = writeln!(
        t,
        "\n[materials.steel]\ndensity = {}\nyoung_modulus = {}\npoisson_ratio = {}",
        num(STEEL.density),
        num(STEEL.young_modulus),
        num(STEEL.poisson_ratio)
    );
    if fluid_density > 0.0 {
        let _ = writeln!(t, "\n[fluid]\ndensity = {}", num(fluid_density));
    }
    let _ = writeln!(
        t,
        "\n[loads]\ngravity = {}\nwob = {}\ntob = {}",
        num(gravity),
        num(wob),
        num(tob)
    );
    for c in &string {
        c.toml(&mut t, false);
    }
    let ops_text: Vec<String> = ops.iter().map(|o| format!("\"{o}\"")).collect();
    let _ = writeln!(
        t,
        "\n[static]\nfriction = true\noperations = [{}]\noff_bottom_torque = {}",
        ops_text.join(", "),
        num(off_bottom_torque)
    );
    if ops.contains(&"rotating_while_tripping") {
        let _ = writeln!(t, "rpm = {}\ntrip_speed = {}", num(rpm), num(trip_speed));
    }
    let description = format!(
        "compression: {well_label} well {md} m, {} hole, {}; {}{pipe_label}; {elements} elements; \
         WOB {:.1} kN ({:.2} x {criterion} {:.1} kN), TOB {:.2} kN.m, off-bottom {:.2} kN.m; {}; \
         friction {}; operations {}",
        size.label,
        match sections.len() {
            2 => format!("casing to {} m", sections[0].1),
            _ => "no casing".into(),
        },
        if with_bha {
            format!("BHA (bit, 2 stab, {collars} collars), ")
        } else {
            String::new()
        },
        wob / 1e3,
        if wob_cr > 0.0 { wob / wob_cr } else { 0.0 },
        wob_cr / 1e3,
        tob / 1e3,
        off_bottom_torque / 1e3,
        if fluid_density > 0.0 {
            format!("mud {fluid_density} kg/m3")
        } else {
            "no fluid".into()
        },
        sections
            .iter()
            .map(|s| s.3.to_string())
            .collect::<Vec<_>>()
            .join("/"),
        ops.join(", ")
    );
    Generated {
        seed,
        description,
        toml: t,
    }
}

/// The `[well]` table: the stations and each section (name, bottom MD, diameter, friction).
fn write_well(t: &mut String, stations: &[[f64; 3]], sections: &[(String, f64, f64, f64)]) {
    let _ = writeln!(t, "\n[well]");
    let stations_text: Vec<String> = stations
        .iter()
        .map(|s| format!("[{}, {}, {}]", num(s[0]), num(s[1]), num(s[2])))
        .collect();
    let _ = writeln!(t, "stations = [{}]", stations_text.join(", "));
    for (name, bottom_md, diameter, mu) in sections {
        let _ = writeln!(
            t,
            "\n[[well.sections]]\nname = \"{name}\"\nbottom_md = {}\ndiameter = {}\nfriction = {}",
            num(*bottom_md),
            num(*diameter),
            num(*mu)
        );
    }
}

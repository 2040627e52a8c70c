//! Validation: the `file` structs turned into the validated ones of [`super`], every
//! number checked and every default filled in; each message names the key.

use super::file::{
    AtFile, BitFile, CampbellFile, CaseFile, ComponentFile, ConstraintFile, ContactFile,
    DampingFile, DiskFile, ExcitationFile, FatigueFile, FluidFile, LoadsFile, MaterialFatigueFile,
    MaterialFile, ResponseFile, SectionFile, SimulateFile, SpeedFile, SpeedRangeFile, SpeedsFile,
    StaticFile, SupportFile, TdFile, ToolJointFile, TopFile,
};
use super::survey::read_stations;
use super::units::{header_unit, Quantity, UnitSystem};
use super::{
    disk_inertias, invalid, BitMode, BitSettings, CampbellSettings, Case, CaseError, Component,
    ComponentKind, Constraint, ConstraintAt, ContactSettings, Damping, Disk, Excitation,
    ExcitationKind, FatigueDynamic, FatigueSettings, Fluid, Grade, InstabilityJudgement, Kick,
    LoadKnot, LoadTable, Loads, Material, MaterialFatigue, MeanStress, Operation, ResponseModel,
    ResponseSettings, ScheduleInterval, Section, SimulateFriction, SimulateSettings, SnCurve,
    SpeedLoads, SpeedSchedule, StaticSettings, Support, Swirl, TdSettings, ToolJoint, TopDrive,
    DOF_NAMES,
};
use std::collections::BTreeMap;
use std::path::Path;

fn positive(file: &Path, key: &str, value: f64) -> Result<f64, CaseError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(invalid(
            file,
            key,
            format!("must be a positive number, got {value}"),
        ))
    }
}

/// A Coulomb friction factor: 0 to 1 (steel on rock or casing is 0.1 to 0.5; above 1 is a
/// percentage or a typo, never a friction factor).
fn friction_factor(file: &Path, key: &str, value: f64) -> Result<f64, CaseError> {
    if value.is_finite() && (0.0..=1.0).contains(&value) {
        Ok(value)
    } else {
        Err(invalid(
            file,
            key,
            format!("a friction factor is between 0 and 1 (steel on rock or casing: 0.1 to 0.5), got {value}"),
        ))
    }
}

fn non_negative(file: &Path, key: &str, value: f64) -> Result<f64, CaseError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(invalid(
            file,
            key,
            format!("must be zero or positive, got {value}"),
        ))
    }
}

fn count(file: &Path, key: &str, value: i64) -> Result<usize, CaseError> {
    if value >= 1 {
        Ok(value as usize)
    } else {
        Err(invalid(
            file,
            key,
            format!("must be a whole number >= 1, got {value}"),
        ))
    }
}

/// The contact stiffness when the case gives none (N/m per m of string).
const DEFAULT_CONTACT_STIFFNESS: f64 = 1.0e7;
/// The contact law's regularization when the case gives none (1/m, Eq. 9).
const DEFAULT_CONTACT_REGULARIZATION: f64 = 7.0e7;
/// Standard gravity (m/s²) when the case gives none.
const DEFAULT_GRAVITY: f64 = 9.81;

pub(super) fn validate(
    raw: CaseFile,
    file: &Path,
    dir: &Path,
    units: UnitSystem,
) -> Result<Case, CaseError> {
    if raw.name.trim().is_empty() {
        return Err(invalid(file, "name", "must not be empty"));
    }
    let stations = read_stations(&raw.well, file, dir, &units)?;
    let sections = validate_sections(&raw.well.sections, file)?;
    let last_station = stations.last().map(|s| s.md).unwrap_or(0.0);
    let bottom = sections.last().map(|s| s.bottom_md).unwrap_or(0.0);
    check_survey_reaches_sections(file, last_station, bottom)?;
    let materials = validate_materials(&raw.materials, file)?;
    let fluid = raw.fluid.map(|f| validate_fluid(f, file)).transpose()?;
    if fluid.is_none() {
        if let Some(i) = sections.iter().position(|s| s.swirl.is_some()) {
            return Err(invalid(
                file,
                format!("well.sections[{}].swirl_ratio", i + 1),
                "is the swirl of the annulus's fluid, but the case has no [fluid]",
            ));
        }
    }
    let contact = validate_contact(raw.contact.unwrap_or_default(), file)?;
    let damping = validate_damping(raw.damping.unwrap_or_default(), file)?;
    let (mut loads, wob_table, tob_table) = validate_loads(raw.loads.unwrap_or_default(), file)?;
    let components = validate_components(&raw.string, &materials, file)?;
    check_string_fits(&components, file, last_station, bottom)?;
    let constraints = raw
        .constraints
        .map(|list| validate_constraints(&list, file))
        .transpose()?;
    let statics = validate_statics(raw.statics, file)?;
    let campbell = validate_campbell(raw.campbell.unwrap_or_default(), file)?;
    let speed_loads = speed_loads(
        file,
        [
            ("loads.wob", wob_table, loads.wob),
            ("loads.tob", tob_table, loads.tob),
        ],
        &campbell.speeds_rpm,
    )?;
    if let Some(s) = &speed_loads {
        check_common_basis_size(s, campbell.modes, file)?;
        if let Some(first) = s.knots.first() {
            loads.wob = first.wob;
            loads.tob = first.tob;
        }
    }
    let disks = validate_disks(raw.disks.as_deref().unwrap_or(&[]), &materials, file)?;
    let supports = validate_supports(raw.supports.as_deref().unwrap_or(&[]), file)?;
    let excitations = validate_excitations(raw.excitations.as_deref().unwrap_or(&[]), file)?;
    let response = validate_response(raw.response, !excitations.is_empty(), file)?;
    let map_wob = match raw.map {
        None => Vec::new(),
        Some(m) => validate_map_wob(m.wob, file)?,
    };
    if speed_loads.as_ref().is_some_and(|s| s.wob.is_some()) && !map_wob.is_empty() {
        return Err(invalid(
            file,
            "map.wob",
            "sets the WOB of each map point: it cannot be combined with a loads.wob table \
             against rpm (a loads.tob table is fine)",
        ));
    }
    let fatigue = raw
        .fatigue
        .map(|f| validate_fatigue(f, file, bottom))
        .transpose()?;
    if fatigue
        .as_ref()
        .is_some_and(|f| f.dynamic == FatigueDynamic::Response)
        && excitations.is_empty()
    {
        return Err(invalid(
            file,
            "fatigue.dynamic",
            "\"response\" adds the forced response's stress, but the case has no [[excitations]]",
        ));
    }

    Ok(Case {
        name: raw.name,
        file: file.to_path_buf(),
        stations,
        sections,
        fluid,
        contact,
        damping,
        loads,
        speed_loads,
        components,
        constraints,
        disks,
        supports,
        statics,
        campbell,
        td: validate_td(raw.td, file, dir, &units)?,
        units,
        excitations,
        response,
        map_wob,
        fatigue,
        simulate: raw
            .simulate
            .map(|s| validate_simulate(s, file))
            .transpose()?,
    })
}

/// `grade` and `fatigue = { ... }` of a material (docs/fatigue.md): a grade gives the yield
/// strength (unless `yield_strength` is given) and, for E and S, a default Shigley curve
/// with RP 7G's endurance limit.
fn material_fatigue(
    mut material: Material,
    m: &MaterialFile,
    key: &str,
    file: &Path,
) -> Result<Material, CaseError> {
    if let Some(name) = &m.grade {
        let grade = Grade::from_name(name).ok_or_else(|| {
            let names: Vec<&str> = Grade::ALL.iter().map(|g| g.name()).collect();
            invalid(
                file,
                format!("{key}.grade"),
                format!("unknown grade \"{name}\" (one of {})", names.join(", ")),
            )
        })?;
        material.grade = Some(grade);
        material.yield_strength = material.yield_strength.or(Some(grade.yield_strength()));
    }
    let grade = material.grade;
    let psi = super::units::PSI;
    let grade_endurance = grade.and_then(Grade::rp7g_endurance_psi).map(|e| e * psi);
    let Some(f) = &m.fatigue else {
        if let (Some(g), Some(se)) = (grade, grade_endurance) {
            material.fatigue = Some(MaterialFatigue {
                curve: SnCurve::Shigley {
                    tensile_strength: g.tensile_strength(),
                    endurance_limit: se,
                },
                mean_stress: MeanStress::Goodman,
                tensile_strength: Some(g.tensile_strength()),
                scf_body: 1.0,
                scf_connection: 1.0,
                endurance_limit: Some(se),
            });
        }
        return Ok(material);
    };
    material.fatigue = Some(validate_material_fatigue(
        f,
        grade,
        grade_endurance.or(material.endurance_limit),
        &format!("{key}.fatigue"),
        file,
    )?);
    Ok(material)
}

fn validate_material_fatigue(
    f: &MaterialFatigueFile,
    grade: Option<Grade>,
    default_endurance: Option<f64>,
    key: &str,
    file: &Path,
) -> Result<MaterialFatigue, CaseError> {
    let k = |name: &str| format!("{key}.{name}");
    let tensile_strength = f
        .tensile_strength
        .map(|v| positive(file, &k("tensile_strength"), v))
        .transpose()?
        .or(grade.map(|g| g.tensile_strength()));
    let given_endurance = f
        .endurance_limit
        .map(|v| positive(file, &k("endurance_limit"), v))
        .transpose()?;
    let unused = |name: &str, v: Option<f64>| match v {
        Some(_) => Err(invalid(
            file,
            k(name),
            format!("is not a parameter of the curve \"{}\"", f.curve),
        )),
        None => Ok(()),
    };
    let curve = match f.curve.as_str() {
        "basquin" => {
            let coefficient = positive(
                file,
                &k("coefficient"),
                f.coefficient
                    .ok_or_else(|| invalid(file, k("coefficient"), "is required by \"basquin\""))?,
            )?;
            let exponent = f
                .exponent
                .ok_or_else(|| invalid(file, k("exponent"), "is required by \"basquin\""))?;
            if !(exponent.is_finite() && exponent < 0.0 && exponent > -1.0) {
                return Err(invalid(
                    file,
                    k("exponent"),
                    format!("must lie in (-1, 0), got {exponent}"),
                ));
            }
            if let Some(se) = given_endurance {
                if se >= coefficient {
                    return Err(invalid(
                        file,
                        k("endurance_limit"),
                        format!("must be below the coefficient {coefficient} Pa, got {se}"),
                    ));
                }
            }
            SnCurve::Basquin {
                coefficient,
                exponent,
                endurance_limit: given_endurance,
            }
        }
        "shigley" => {
            unused("coefficient", f.coefficient)?;
            unused("exponent", f.exponent)?;
            let su = tensile_strength.ok_or_else(|| {
                invalid(
                    file,
                    k("tensile_strength"),
                    "is required by \"shigley\" (or a grade)",
                )
            })?;
            let se = given_endurance.or(default_endurance).ok_or_else(|| {
                invalid(
                    file,
                    k("endurance_limit"),
                    "is required by \"shigley\" (grades E-75 and S-135 have a default)",
                )
            })?;
            if se >= super::SHIGLEY_FRACTION * su {
                return Err(invalid(
                    file,
                    k("endurance_limit"),
                    format!(
                        "must be below 0.9 times the tensile strength ({} Pa), got {se}",
                        super::SHIGLEY_FRACTION * su
                    ),
                ));
            }
            SnCurve::Shigley {
                tensile_strength: su,
                endurance_limit: se,
            }
        }
        other => {
            return Err(invalid(
                file,
                k("curve"),
                format!("unknown S-N curve \"{other}\" (one of basquin, shigley)"),
            ))
        }
    };
    let mean_stress = match f.mean_stress.as_deref().unwrap_or("goodman") {
        "goodman" => MeanStress::Goodman,
        "gerber" => MeanStress::Gerber,
        "none" => MeanStress::None,
        other => {
            return Err(invalid(
                file,
                k("mean_stress"),
                format!("unknown correction \"{other}\" (one of goodman, gerber, none)"),
            ))
        }
    };
    if mean_stress != MeanStress::None && tensile_strength.is_none() {
        return Err(invalid(
            file,
            k("tensile_strength"),
            "is required by the mean-stress correction (or a grade, or mean_stress = \"none\")",
        ));
    }
    let scf = |name: &str, v: Option<f64>| -> Result<f64, CaseError> {
        let v = v.unwrap_or(1.0);
        if v.is_finite() && v >= 1.0 {
            Ok(v)
        } else {
            Err(invalid(
                file,
                k(name),
                format!("must be a number >= 1, got {v}"),
            ))
        }
    };
    let endurance_limit = match curve {
        SnCurve::Basquin {
            endurance_limit, ..
        } => endurance_limit,
        SnCurve::Shigley {
            endurance_limit, ..
        } => Some(endurance_limit),
    };
    Ok(MaterialFatigue {
        curve,
        mean_stress,
        tensile_strength,
        scf_body: scf("scf_body", f.scf_body)?,
        scf_connection: scf("scf_connection", f.scf_connection)?,
        endurance_limit,
    })
}

/// `[fatigue]` and its drilling schedule; `bottom` is the well's deepest MD.
fn validate_fatigue(
    f: FatigueFile,
    file: &Path,
    bottom: f64,
) -> Result<FatigueSettings, CaseError> {
    let dynamic = match f.dynamic.as_deref().unwrap_or("none") {
        "none" => FatigueDynamic::None,
        "response" => FatigueDynamic::Response,
        other => {
            return Err(invalid(
                file,
                "fatigue.dynamic",
                format!("unknown value \"{other}\" (one of none, response)"),
            ))
        }
    };
    let step = positive(file, "fatigue.step", f.step.unwrap_or(10.0))?;
    let raw = f.schedule.unwrap_or_default();
    if raw.is_empty() {
        return Err(invalid(
            file,
            "fatigue.schedule",
            "needs at least one [[fatigue.schedule]] interval (from_md, to_md, rop, rpm)",
        ));
    }
    let mut schedule: Vec<ScheduleInterval> = Vec::new();
    for (i, s) in raw.iter().enumerate() {
        let key = |name: &str| format!("fatigue.schedule[{}].{name}", i + 1);
        let from_md = non_negative(file, &key("from_md"), s.from_md)?;
        let to_md = positive(file, &key("to_md"), s.to_md)?;
        if to_md <= from_md {
            return Err(invalid(
                file,
                key("to_md"),
                format!("must be deeper than from_md ({from_md} m), got {to_md}"),
            ));
        }
        if to_md > bottom + 1e-9 {
            return Err(invalid(
                file,
                key("to_md"),
                format!("lies below the bottom of the well ({bottom} m): {to_md}"),
            ));
        }
        if let Some(previous) = schedule.last() {
            if from_md < previous.to_md - 1e-9 {
                return Err(invalid(
                    file,
                    key("from_md"),
                    format!(
                        "must not lie above the previous interval's to_md ({} m): the bit \
                         drills each depth once, in order; got {from_md}",
                        previous.to_md
                    ),
                ));
            }
        }
        let operation = match s.operation.as_deref() {
            None => Operation::RotatingOnBottom,
            Some(name) => Operation::from_name(name).ok_or_else(|| {
                let names: Vec<&str> = Operation::ALL.iter().map(|op| op.name()).collect();
                invalid(
                    file,
                    key("operation"),
                    format!("unknown operation \"{name}\" (one of {})", names.join(", ")),
                )
            })?,
        };
        let wob = match s.wob {
            Some(w) if !w.is_finite() => {
                return Err(invalid(
                    file,
                    key("wob"),
                    format!("must be a finite number, got {w}"),
                ))
            }
            w => w,
        };
        schedule.push(ScheduleInterval {
            from_md,
            to_md,
            rop: positive(file, &key("rop"), s.rop)?,
            rpm: non_negative(file, &key("rpm"), s.rpm)?,
            wob,
            operation,
        });
    }
    Ok(FatigueSettings {
        dynamic,
        schedule,
        step,
    })
}

/// `[simulate]` defaults (docs/case-format.md).
const DEFAULT_SIMULATE_STEP: f64 = 1e-3;
const DEFAULT_SIMULATE_OUTPUT: f64 = 1e-2;
const DEFAULT_SPECTRAL_RADIUS: f64 = 0.9;
const DEFAULT_STRIBECK_VELOCITY: f64 = 0.05;
const DEFAULT_FRICTION_REGULARIZATION: f64 = 1e-3;

fn validate_simulate(s: SimulateFile, file: &Path) -> Result<SimulateSettings, CaseError> {
    let duration = positive(file, "simulate.duration", s.duration)?;
    let output_interval = positive(
        file,
        "simulate.output_interval",
        s.output_interval.unwrap_or(DEFAULT_SIMULATE_OUTPUT),
    )?;
    if output_interval > duration {
        return Err(invalid(
            file,
            "simulate.output_interval",
            format!("{output_interval} s is longer than the duration ({duration} s)"),
        ));
    }
    let tolerance = s
        .tolerance
        .map(|t| positive(file, "simulate.tolerance", t))
        .transpose()?;
    let time_step = match (s.time_step, tolerance) {
        (Some(h), _) => positive(file, "simulate.time_step", h)?,
        // The adaptive step starts from a tenth of the output interval.
        (None, Some(_)) => (0.1 * output_interval).min(DEFAULT_SIMULATE_STEP),
        (None, None) => DEFAULT_SIMULATE_STEP.min(output_interval),
    };
    if time_step > output_interval {
        return Err(invalid(
            file,
            "simulate.time_step",
            format!("{time_step} s is longer than output_interval ({output_interval} s)"),
        ));
    }
    if tolerance.is_none() {
        let ratio = output_interval / time_step;
        if (ratio - ratio.round()).abs() > 1e-6 * ratio {
            return Err(invalid(
                file,
                "simulate.output_interval",
                format!(
                    "must be a whole multiple of time_step ({time_step} s), got {output_interval} s"
                ),
            ));
        }
    }
    let (top, top_speed) = validate_top(s.top, file)?;
    let speed = match (s.speed_rpm, top_speed) {
        (Some(_), Some(_)) => {
            return Err(invalid(
                file,
                "simulate.top.speed_rpm",
                "and simulate.speed_rpm are both given: give the set-point once",
            ))
        }
        (None, None) => {
            return Err(invalid(
                file,
                "simulate.speed_rpm",
                "is missing: give the top's speed (rpm), or { time = [...], rpm = [...] }",
            ))
        }
        (Some(sp), None) => validate_speed(sp, "simulate.speed_rpm", file)?,
        (None, Some(sp)) => validate_speed(sp, "simulate.top.speed_rpm", file)?,
    };
    let bit = s.bit.map(|b| validate_bit(b, file)).transpose()?;
    let mut probes = Vec::new();
    for (i, md) in s.probes.unwrap_or_default().into_iter().enumerate() {
        probes.push(non_negative(
            file,
            &format!("simulate.probes[{}]", i + 1),
            md,
        )?);
    }
    match s.initial.as_deref() {
        None | Some("static") => {}
        Some(other) => {
            return Err(invalid(
                file,
                "simulate.initial",
                format!("must be \"static\", got \"{other}\""),
            ))
        }
    }
    let kick = s
        .kick
        .map(|k| {
            let at = non_negative(file, "simulate.kick.at", k.at)?;
            if !k.velocity.is_finite() {
                return Err(invalid(file, "simulate.kick.velocity", "must be a number"));
            }
            Ok(Kick {
                at,
                velocity: k.velocity,
            })
        })
        .transpose()?;
    let f = s.friction;
    let factor = |key: &str, v: Option<f64>| v.map(|v| non_negative(file, key, v)).transpose();
    let static_factor = factor(
        "simulate.friction.static",
        f.as_ref().and_then(|f| f.static_factor),
    )?;
    let dynamic_factor = factor(
        "simulate.friction.dynamic",
        f.as_ref().and_then(|f| f.dynamic),
    )?;
    let ratio = f
        .as_ref()
        .and_then(|f| f.ratio)
        .map(|r| {
            if dynamic_factor.is_some() {
                return Err(invalid(
                    file,
                    "simulate.friction.ratio",
                    "and simulate.friction.dynamic are both given: give one",
                ));
            }
            if (0.0..=1.0).contains(&r) {
                Ok(r)
            } else {
                Err(invalid(
                    file,
                    "simulate.friction.ratio",
                    format!("must be between 0 and 1, got {r}"),
                ))
            }
        })
        .transpose()?;
    let friction = SimulateFriction {
        static_factor,
        dynamic_factor,
        ratio,
        velocity: positive(
            file,
            "simulate.friction.velocity",
            f.as_ref()
                .and_then(|f| f.velocity)
                .unwrap_or(DEFAULT_STRIBECK_VELOCITY),
        )?,
        regularization: positive(
            file,
            "simulate.friction.regularization",
            f.as_ref()
                .and_then(|f| f.regularization)
                .unwrap_or(DEFAULT_FRICTION_REGULARIZATION),
        )?,
    };
    let spectral_radius = s.spectral_radius.unwrap_or(DEFAULT_SPECTRAL_RADIUS);
    if !(0.0..=1.0).contains(&spectral_radius) {
        return Err(invalid(
            file,
            "simulate.spectral_radius",
            format!("must be between 0 and 1, got {spectral_radius}"),
        ));
    }
    let restitution = s.restitution.unwrap_or(1.0);
    if !(restitution > 0.0 && restitution <= 1.0) {
        return Err(invalid(
            file,
            "simulate.restitution",
            format!(
                "a coefficient of restitution is above 0 and at most 1 (1: no contact damping), got {restitution}"
            ),
        ));
    }
    Ok(SimulateSettings {
        duration,
        output_interval,
        time_step,
        tolerance,
        speed,
        probes,
        kick,
        friction,
        spectral_radius,
        restitution,
        top,
        bit,
    })
}

/// `simulate.speed_rpm` or `simulate.top.speed_rpm`: a number or a table in time.
fn validate_speed(sp: SpeedFile, key: &str, file: &Path) -> Result<SpeedSchedule, CaseError> {
    Ok(match sp {
        SpeedFile::Constant(rpm) => SpeedSchedule::Constant(non_negative(file, key, rpm)?),
        SpeedFile::Table { time, rpm } => {
            if time.is_empty() || time.len() != rpm.len() {
                return Err(invalid(
                    file,
                    key,
                    format!(
                        "time and rpm must be non-empty and of the same length, got {} and {}",
                        time.len(),
                        rpm.len()
                    ),
                ));
            }
            for (i, (&t, &r)) in time.iter().zip(&rpm).enumerate() {
                non_negative(file, &format!("{key}.time[{}]", i + 1), t)?;
                non_negative(file, &format!("{key}.rpm[{}]", i + 1), r)?;
                if i > 0 && t <= time[i - 1] {
                    return Err(invalid(
                        file,
                        format!("{key}.time[{}]", i + 1),
                        "times must be strictly increasing",
                    ));
                }
            }
            SpeedSchedule::Table { time, rpm }
        }
    })
}

/// `[simulate] top` (default: the speed imposed).
fn validate_top(
    t: Option<TopFile>,
    file: &Path,
) -> Result<(TopDrive, Option<SpeedFile>), CaseError> {
    let Some(t) = t else {
        return Ok((TopDrive::Speed, None));
    };
    match t.mode.as_str() {
        "speed" => {
            for (key, given) in [
                ("inertia", t.inertia.is_some()),
                ("kp", t.kp.is_some()),
                ("ki", t.ki.is_some()),
                ("kd", t.kd.is_some()),
            ] {
                if given {
                    return Err(invalid(
                        file,
                        format!("simulate.top.{key}"),
                        "belongs to mode = \"pi\" (the speed is imposed in mode = \"speed\")",
                    ));
                }
            }
            Ok((TopDrive::Speed, t.speed_rpm))
        }
        "pi" => {
            let need = |key: &str, v: Option<f64>| {
                v.ok_or_else(|| {
                    invalid(
                        file,
                        format!("simulate.top.{key}"),
                        "is required with mode = \"pi\"",
                    )
                })
            };
            let inertia = positive(file, "simulate.top.inertia", need("inertia", t.inertia)?)?;
            let kp = non_negative(file, "simulate.top.kp", need("kp", t.kp)?)?;
            let ki = non_negative(file, "simulate.top.ki", need("ki", t.ki)?)?;
            let kd = non_negative(file, "simulate.top.kd", t.kd.unwrap_or(0.0))?;
            Ok((
                TopDrive::Pi {
                    inertia,
                    kp,
                    ki,
                    kd,
                },
                t.speed_rpm,
            ))
        }
        other => Err(invalid(
            file,
            "simulate.top.mode",
            format!("must be \"speed\" or \"pi\", got \"{other}\""),
        )),
    }
}

/// `[simulate] bit`: the mode and, on bottom, the Richard–Germay–Detournay parameters.
fn validate_bit(b: BitFile, file: &Path) -> Result<BitSettings, CaseError> {
    let mode = match b.mode.as_str() {
        "off_bottom" => BitMode::OffBottom,
        "rop" => {
            let rop = b.rop.ok_or_else(|| {
                invalid(file, "simulate.bit.rop", "is required with mode = \"rop\"")
            })?;
            BitMode::Rop(non_negative(file, "simulate.bit.rop", rop)?)
        }
        "wob" => BitMode::Wob,
        other => {
            return Err(invalid(
                file,
                "simulate.bit.mode",
                format!("must be \"off_bottom\", \"rop\" or \"wob\", got \"{other}\""),
            ))
        }
    };
    if b.rop.is_some() && !matches!(mode, BitMode::Rop(_)) {
        return Err(invalid(
            file,
            "simulate.bit.rop",
            "belongs to mode = \"rop\"",
        ));
    }
    if b.wob.is_some() && mode != BitMode::Wob {
        return Err(invalid(
            file,
            "simulate.bit.wob",
            "belongs to mode = \"wob\"",
        ));
    }
    if let Some(w) = b.wob {
        positive(file, "simulate.bit.wob", w)?;
    }
    let on_bottom = mode != BitMode::OffBottom;
    let value = |key: &str, v: Option<f64>, default: f64, must_be_positive: bool| {
        let name = format!("simulate.bit.{key}");
        match v {
            Some(v) if must_be_positive => positive(file, &name, v),
            Some(v) => non_negative(file, &name, v),
            None if !on_bottom => Ok(default),
            None => Err(invalid(
                file,
                name,
                "is required on bottom (the Richard–Germay–Detournay law, docs/stick-slip.md)",
            )),
        }
    };
    let blades = value("blades", b.blades, 1.0, true)?;
    if blades.fract() != 0.0 {
        return Err(invalid(
            file,
            "simulate.bit.blades",
            format!("must be a whole number, got {blades}"),
        ));
    }
    Ok(BitSettings {
        mode,
        radius: value("radius", b.radius, 0.0, true)?,
        blades,
        epsilon: value("epsilon", b.epsilon, 0.0, true)?,
        zeta: value("zeta", b.zeta, 0.0, false)?,
        sigma: value("sigma", b.sigma, 0.0, false)?,
        wear_length: value("wear_length", b.wear_length, 0.0, false)?,
        mu: value("mu", b.mu, 0.0, false)?,
        gamma: value("gamma", b.gamma, 0.0, false)?,
        wob: b.wob,
    })
}

/// The survey must reach the bottom of the last hole section.
fn check_survey_reaches_sections(
    file: &Path,
    last_station: f64,
    bottom: f64,
) -> Result<(), CaseError> {
    if last_station + 1e-9 < bottom {
        return Err(invalid(
            file,
            "well.survey",
            format!(
                "the survey ends at MD {last_station} m, above the bottom of the last section \
                 ({bottom} m): add a station at or below it"
            ),
        ));
    }
    Ok(())
}

/// `swirl_ratio = s` (0 ≤ s ≤ 1: the fluid turns between at rest and with the pipe) or
/// `"couette"`.
fn swirl_of(file: &Path, key: &str, value: &toml::Value) -> Result<Swirl, CaseError> {
    let number = match value {
        toml::Value::String(s) if s == "couette" => return Ok(Swirl::Couette),
        toml::Value::Float(x) => *x,
        toml::Value::Integer(i) => *i as f64,
        other => {
            return Err(invalid(
                file,
                key,
                format!("must be a number between 0 and 1 or \"couette\", got {other}"),
            ))
        }
    };
    if !(0.0..=1.0).contains(&number) {
        return Err(invalid(
            file,
            key,
            format!(
                "is the fluid's mean angular speed over the pipe's, between 0 and 1, got {number}"
            ),
        ));
    }
    Ok(Swirl::Ratio(number))
}

fn validate_fluid(f: FluidFile, file: &Path) -> Result<Fluid, CaseError> {
    Ok(Fluid {
        swirl: match &f.swirl_ratio {
            None => Swirl::Ratio(0.5),
            Some(v) => swirl_of(file, "fluid.swirl_ratio", v)?,
        },
        density: non_negative(file, "fluid.density", f.density)?,
        friction_factor: non_negative(
            file,
            "fluid.friction_factor",
            f.friction_factor.unwrap_or(0.0),
        )?,
        kinematic_viscosity: non_negative(
            file,
            "fluid.kinematic_viscosity",
            f.kinematic_viscosity.unwrap_or(0.0),
        )?,
    })
}

fn validate_contact(c: ContactFile, file: &Path) -> Result<ContactSettings, CaseError> {
    Ok(ContactSettings {
        stiffness: positive(
            file,
            "contact.stiffness",
            c.stiffness.unwrap_or(DEFAULT_CONTACT_STIFFNESS),
        )?,
        regularization: positive(
            file,
            "contact.regularization",
            c.regularization.unwrap_or(DEFAULT_CONTACT_REGULARIZATION),
        )?,
        enabled: c.enabled.unwrap_or(true),
    })
}

fn validate_damping(d: DampingFile, file: &Path) -> Result<Damping, CaseError> {
    Ok(Damping {
        mass: non_negative(file, "damping.mass", d.mass.unwrap_or(0.0))?,
        stiffness: non_negative(file, "damping.stiffness", d.stiffness.unwrap_or(0.0))?,
    })
}

/// `[loads]`: gravity, and the WOB and TOB, each a constant or a table against rpm
/// (returned beside the constants, for [`speed_loads`]).
fn validate_loads(
    l: LoadsFile,
    file: &Path,
) -> Result<(Loads, Option<LoadTable>, Option<LoadTable>), CaseError> {
    let gravity = l.gravity.unwrap_or(DEFAULT_GRAVITY);
    if !gravity.is_finite() {
        return Err(invalid(file, "loads.gravity", "must be a finite number"));
    }
    if gravity < 0.0 {
        return Err(invalid(
            file,
            "loads.gravity",
            format!("must be zero or positive (it acts downhole), got {gravity}"),
        ));
    }
    let (wob, wob_table) = load_of(file, "loads.wob", l.wob)?;
    let (tob, tob_table) = load_of(file, "loads.tob", l.tob)?;
    Ok((Loads { gravity, wob, tob }, wob_table, tob_table))
}

/// The string (its BHA below any drill pipe, which is cut to fit) must fit in the well
/// and in its hole sections.
fn check_string_fits(
    components: &[Component],
    file: &Path,
    last_station: f64,
    bottom: f64,
) -> Result<(), CaseError> {
    let has_drill_pipe = components
        .iter()
        .any(|c| c.kind == ComponentKind::DrillPipe);
    let string_length: f64 = components
        .iter()
        .filter(|c| c.kind != ComponentKind::DrillPipe)
        .map(|c| c.length * c.count as f64)
        .sum();
    if string_length > last_station + 1e-9 {
        return Err(invalid(
            file,
            "string",
            format!(
                "the string ({string_length:.3} m{}) is longer than the well (the survey ends at \
                 MD {last_station} m)",
                if has_drill_pipe {
                    " of BHA below the drill pipe"
                } else {
                    ""
                }
            ),
        ));
    }
    if string_length > bottom + 1e-9 {
        return Err(invalid(
            file,
            "well.sections",
            format!(
                "missing section below MD {bottom} m: the string reaches MD {string_length:.3} m, \
                 the hole is undefined there"
            ),
        ));
    }
    Ok(())
}

fn validate_constraints(
    list: &[ConstraintFile],
    file: &Path,
) -> Result<Vec<Constraint>, CaseError> {
    let mut out = Vec::new();
    for (i, c) in list.iter().enumerate() {
        let key = format!("constraints[{}]", i + 1);
        let at = node_at(file, &key, &c.at)?;
        let mut dofs = Vec::new();
        for d in &c.dofs {
            match DOF_NAMES.iter().position(|n| n == d) {
                Some(k) => {
                    if !dofs.contains(&k) {
                        dofs.push(k)
                    }
                }
                None => {
                    return Err(invalid(
                        file,
                        format!("{key}.dofs"),
                        format!("unknown dof \"{d}\" (expected u, v, w, rx, ry, rz)"),
                    ))
                }
            }
        }
        if dofs.is_empty() {
            return Err(invalid(file, format!("{key}.dofs"), "lists no dof"));
        }
        out.push(Constraint { at, dofs });
    }
    Ok(out)
}

fn validate_campbell(c: CampbellFile, file: &Path) -> Result<CampbellSettings, CaseError> {
    let speeds_rpm = match c.speeds_rpm {
        None => (0..=60).map(|k| 10.0 * k as f64).collect(),
        Some(SpeedsFile::Range(SpeedRangeFile { from, to, step })) => {
            let key = "campbell.speeds_rpm";
            non_negative(file, &format!("{key}.from"), from)?;
            positive(file, &format!("{key}.step"), step)?;
            range_values(file, key, (from, to, step), MAX_SPEEDS, "speeds")?
        }
        Some(SpeedsFile::List(list)) => {
            if list.is_empty() {
                return Err(invalid(file, "campbell.speeds_rpm", "is an empty list"));
            }
            if list.len() > MAX_SPEEDS {
                return Err(invalid(
                    file,
                    "campbell.speeds_rpm",
                    format!("more than {MAX_SPEEDS} speeds"),
                ));
            }
            for (i, s) in list.iter().enumerate() {
                non_negative(file, &format!("campbell.speeds_rpm[{}]", i + 1), *s)?;
                if i > 0 && *s <= list[i - 1] {
                    return Err(invalid(
                        file,
                        "campbell.speeds_rpm",
                        format!("speeds must increase: {} after {}", s, list[i - 1]),
                    ));
                }
            }
            list
        }
    };
    let modes = count(file, "campbell.modes", c.modes.unwrap_or(10))?;
    if modes > 2000 {
        return Err(invalid(
            file,
            "campbell.modes",
            format!("{modes} modes is more than the 2000 this program reduces to"),
        ));
    }
    let excitation_orders = c.excitation_orders.unwrap_or_else(|| vec![1.0]);
    for (i, k) in excitation_orders.iter().enumerate() {
        positive(file, &format!("campbell.excitation_orders[{}]", i + 1), *k)?;
    }
    let k = c.kinds.unwrap_or_default();
    let mut kinds = [0; 3];
    for (slot, (name, value)) in
        kinds
            .iter_mut()
            .zip([("F", k.flexural), ("T", k.torsional), ("L", k.longitudinal)])
    {
        let key = format!("campbell.kinds.{name}");
        *slot = value
            .map(|v| count(file, &key, v))
            .transpose()?
            .unwrap_or(0);
        if *slot > 2000 {
            return Err(invalid(
                file,
                key,
                format!("{slot} modes is more than the 2000 this program reduces to"),
            ));
        }
    }
    Ok(CampbellSettings {
        speeds_rpm,
        modes,
        excitation_orders,
        kinds,
    })
}

/// The common basis of speed-dependent loads has up to (distinct loads) × modes
/// coordinates: at most the 2000 of the reduction.
fn check_common_basis_size(s: &SpeedLoads, modes: usize, file: &Path) -> Result<(), CaseError> {
    let size = s.distinct_loads().0.len() * modes;
    if size > 2000 {
        return Err(invalid(
            file,
            "loads",
            format!(
                "{} distinct knot loads × {} modes = {size} coordinates of the common \
                 basis, more than the 2000 this program reduces to: fewer knots or modes",
                s.distinct_loads().0.len(),
                modes
            ),
        ));
    }
    Ok(())
}

fn validate_map_wob(wob: Vec<f64>, file: &Path) -> Result<Vec<f64>, CaseError> {
    if wob.is_empty() {
        return Err(invalid(file, "map.wob", "is an empty list"));
    }
    for (i, w) in wob.iter().enumerate() {
        non_negative(file, &format!("map.wob[{}]", i + 1), *w)?;
    }
    Ok(wob)
}

/// `loads.wob` / `loads.tob`: a number (>= 0), or a table against rpm
/// `{ rpm = [...], value = [...] }` (at least two points, rpm strictly increasing and
/// >= 0, values >= 0, all finite). Returns the constant (0 for a table) and the table.
fn load_of(
    file: &Path,
    key: &str,
    value: Option<toml::Value>,
) -> Result<(f64, Option<LoadTable>), CaseError> {
    let number = |v: &toml::Value, at: &str| match v {
        toml::Value::Float(x) => Ok(*x),
        toml::Value::Integer(i) => Ok(*i as f64),
        other => Err(invalid(file, at, format!("{other} is not a number"))),
    };
    let table = match value {
        None => return Ok((0.0, None)),
        Some(toml::Value::Table(t)) => t,
        Some(v @ (toml::Value::Float(_) | toml::Value::Integer(_))) => {
            return Ok((non_negative(file, key, number(&v, key)?)?, None))
        }
        Some(other) => {
            return Err(invalid(
                file,
                key,
                format!(
                    "must be a number or a table {{ rpm = [...], value = [...] }}, got {other}"
                ),
            ))
        }
    };
    if let Some(k) = table.keys().find(|k| *k != "rpm" && *k != "value") {
        return Err(invalid(
            file,
            format!("{key}.{k}"),
            "unknown key in a load table (expected rpm and value)",
        ));
    }
    let list = |name: &str| -> Result<Vec<f64>, CaseError> {
        let at = format!("{key}.{name}");
        match table.get(name) {
            None => Err(invalid(
                file,
                &at,
                "is missing (a load table has rpm and value)",
            )),
            Some(toml::Value::Array(items)) => items
                .iter()
                .enumerate()
                .map(|(i, x)| {
                    let at = format!("{at}[{}]", i + 1);
                    non_negative(file, &at, number(x, &at)?)
                })
                .collect(),
            Some(other) => Err(invalid(
                file,
                &at,
                format!("must be a list of numbers, got {other}"),
            )),
        }
    };
    let (rpm, value) = (list("rpm")?, list("value")?);
    if rpm.len() != value.len() {
        return Err(invalid(
            file,
            format!("{key}.value"),
            format!(
                "has {} values for {} rpm: give one value per rpm",
                value.len(),
                rpm.len()
            ),
        ));
    }
    if rpm.len() < 2 {
        return Err(invalid(
            file,
            format!("{key}.rpm"),
            "a load table needs at least two points (a constant load is a bare number)",
        ));
    }
    for w in rpm.windows(2) {
        if w[1] <= w[0] {
            return Err(invalid(
                file,
                format!("{key}.rpm"),
                format!("must increase strictly: {} after {}", w[1], w[0]),
            ));
        }
    }
    Ok((0.0, Some(LoadTable { rpm, value })))
}

/// The knots of the speed-dependent loads (`None` when both are constants): the union of
/// the tables' rpm where both are defined, every speed of the sweep inside each table.
fn speed_loads(
    file: &Path,
    loads: [(&str, Option<LoadTable>, f64); 2],
    speeds_rpm: &[f64],
) -> Result<Option<SpeedLoads>, CaseError> {
    if loads.iter().all(|l| l.1.is_none()) {
        return Ok(None);
    }
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    let mut rpm: Vec<f64> = Vec::new();
    for (key, table, _) in &loads {
        let Some(t) = table else { continue };
        let (first, last) = t.range();
        if let Some(s) = speeds_rpm.iter().find(|&&s| s < first || s > last) {
            return Err(invalid(
                file,
                format!("{key}.rpm"),
                format!(
                    "the sweep's speed {s} rpm lies outside the table's {first} to {last} rpm \
                     (a load is not extrapolated): extend the table or [campbell] speeds_rpm"
                ),
            ));
        }
        lo = lo.max(first);
        hi = hi.min(last);
        rpm.extend_from_slice(&t.rpm);
    }
    rpm.retain(|&r| r >= lo && r <= hi);
    rpm.sort_by(f64::total_cmp);
    rpm.dedup();
    let value = |(_, table, constant): &(&str, Option<LoadTable>, f64), r: f64| match table {
        Some(t) => t.at(r).unwrap_or(*constant),
        None => *constant,
    };
    let knots = rpm
        .iter()
        .map(|&r| LoadKnot {
            rpm: r,
            wob: value(&loads[0], r),
            tob: value(&loads[1], r),
        })
        .collect();
    let [(_, wob, _), (_, tob, _)] = loads;
    Ok(Some(SpeedLoads { wob, tob, knots }))
}

/// `[[excitations]]`: kind, amplitude (or `m e`), order, phase and position.
fn validate_excitations(
    list: &[ExcitationFile],
    file: &Path,
) -> Result<Vec<Excitation>, CaseError> {
    let mut out: Vec<Excitation> = Vec::new();
    for (i, x) in list.iter().enumerate() {
        let key = format!("excitations[{}]", i + 1);
        let kind = match x.kind.as_str() {
            "unbalance" => ExcitationKind::Unbalance,
            "bit_lateral" => ExcitationKind::Lateral,
            "bit_axial" => ExcitationKind::Axial,
            "bit_torsional" => ExcitationKind::Torsional,
            other => {
                return Err(invalid(
                    file,
                    format!("{key}.kind"),
                    format!(
                        "unknown kind \"{other}\" (expected unbalance, bit_lateral, bit_axial \
                         or bit_torsional)"
                    ),
                ))
            }
        };
        let amplitude = excitation_amplitude(x, kind, &key, file)?;
        let order = excitation_order(x, kind, &key, file)?;
        let phase_deg = finite(
            file,
            &format!("{key}.phase_deg"),
            x.phase_deg.unwrap_or(0.0),
        )?;
        let at = match &x.at {
            Some(at) => node_at(file, &key, at)?,
            None => ConstraintAt::Bit,
        };
        let name = match &x.name {
            Some(n) if n.trim().is_empty() => {
                return Err(invalid(file, format!("{key}.name"), "must not be empty"))
            }
            Some(n) => n.clone(),
            None if list.iter().filter(|y| y.kind == x.kind).count() == 1 => {
                kind.label().to_string()
            }
            None => format!("{} {}", kind.label(), i + 1),
        };
        if out.iter().any(|e| e.name == name) {
            return Err(invalid(
                file,
                format!("{key}.name"),
                format!("\"{name}\" names two excitations: give each its own name"),
            ));
        }
        out.push(Excitation {
            name,
            kind,
            at,
            order,
            amplitude,
            phase_deg,
        });
    }
    Ok(out)
}

/// An excitation's force: `mass_eccentricity` (kg·m) for an unbalance, `amplitude`
/// (N, N·m for a torsional one) for the others; each given, and only its own.
fn excitation_amplitude(
    x: &ExcitationFile,
    kind: ExcitationKind,
    key: &str,
    file: &Path,
) -> Result<f64, CaseError> {
    if kind == ExcitationKind::Unbalance {
        if x.amplitude.is_some() {
            return Err(invalid(
                file,
                format!("{key}.amplitude"),
                "an unbalance's force is m e ω²: give mass_eccentricity (kg·m), not amplitude",
            ));
        }
        let Some(me) = x.mass_eccentricity else {
            return Err(invalid(
                file,
                format!("{key}.mass_eccentricity"),
                "is missing (kg·m, the unbalance m e)",
            ));
        };
        positive(file, &format!("{key}.mass_eccentricity"), me)
    } else {
        if x.mass_eccentricity.is_some() {
            return Err(invalid(
                file,
                format!("{key}.mass_eccentricity"),
                format!("is a key of an unbalance only, not of {}", kind.label()),
            ));
        }
        let unit = if kind == ExcitationKind::Torsional {
            "N·m"
        } else {
            "N"
        };
        let Some(a) = x.amplitude else {
            return Err(invalid(
                file,
                format!("{key}.amplitude"),
                format!("is missing ({unit}, 0-peak)"),
            ));
        };
        positive(file, &format!("{key}.amplitude"), a)
    }
}

/// An excitation's order: a finite non-zero multiple of the speed, negative only for a
/// rotating (lateral) force.
fn excitation_order(
    x: &ExcitationFile,
    kind: ExcitationKind,
    key: &str,
    file: &Path,
) -> Result<f64, CaseError> {
    let order = x.order.unwrap_or(1.0);
    if !order.is_finite() || order == 0.0 {
        return Err(invalid(
            file,
            format!("{key}.order"),
            format!("must be a finite non-zero multiple of the speed, got {order}"),
        ));
    }
    // A force of the turning string repeats once a turn: its frequency is a whole
    // multiple of the speed (an unbalance once, a bit of b blades b times).
    if order.fract() != 0.0 {
        return Err(invalid(
            file,
            format!("{key}.order"),
            format!(
                "must be a whole multiple of the speed (a force of the turning string repeats                  each turn: 1 for an unbalance, the blade count of a bit), got {order}"
            ),
        ));
    }
    let rotating = matches!(kind, ExcitationKind::Unbalance | ExcitationKind::Lateral);
    if order < 0.0 && !rotating {
        return Err(invalid(
            file,
            format!("{key}.order"),
            format!(
                "must be positive for {} (a negative order is a backward-rotating lateral \
                 force), got {order}",
                kind.label()
            ),
        ));
    }
    Ok(order)
}

/// `[response]`: probes, limits and the model solved.
fn validate_response(
    raw: Option<ResponseFile>,
    has_excitations: bool,
    file: &Path,
) -> Result<ResponseSettings, CaseError> {
    let defaults = ResponseSettings {
        probes: Vec::new(),
        stress_limit: 1.0e8,
        stress_limit_given: false,
        growth_rate_limit: 0.0,
        model: ResponseModel::Full,
        separation_margin: 0.10,
        amplification_factor_limit: 2.5,
        instability: InstabilityJudgement::Linear,
    };
    let Some(r) = raw else {
        return Ok(defaults);
    };
    if !has_excitations {
        return Err(invalid(
            file,
            "response",
            "is given but there is no [[excitations]] to respond to",
        ));
    }
    let mut probes = Vec::new();
    for (i, md) in r.probes.unwrap_or_default().into_iter().enumerate() {
        probes.push(non_negative(
            file,
            &format!("response.probes[{}]", i + 1),
            md,
        )?);
    }
    let model = match r.model.as_deref() {
        None | Some("full") => ResponseModel::Full,
        Some("reduced") => ResponseModel::Reduced,
        Some(other) => {
            return Err(invalid(
                file,
                "response.model",
                format!("must be \"full\" or \"reduced\", got \"{other}\""),
            ))
        }
    };
    let separation_margin = non_negative(
        file,
        "response.separation_margin",
        r.separation_margin.unwrap_or(defaults.separation_margin),
    )?;
    if separation_margin >= 1.0 {
        return Err(invalid(
            file,
            "response.separation_margin",
            format!(
                "is a fraction of the mode's frequency (0.10 for 10 %), below 1, got \
                 {separation_margin}"
            ),
        ));
    }
    let instability = match r.instability.as_deref() {
        None | Some("linear") => InstabilityJudgement::Linear,
        Some("simulate") => {
            return Err(invalid(
                file,
                "response.instability",
                "\"simulate\" needs the time-domain solver, which this build does not have: \
                 use \"linear\" (the growth rates of the Campbell diagram)",
            ))
        }
        Some(other) => {
            return Err(invalid(
                file,
                "response.instability",
                format!("must be \"linear\" or \"simulate\", got \"{other}\""),
            ))
        }
    };
    Ok(ResponseSettings {
        separation_margin,
        amplification_factor_limit: positive(
            file,
            "response.amplification_factor_limit",
            r.amplification_factor_limit
                .unwrap_or(defaults.amplification_factor_limit),
        )?,
        instability,
        probes,
        stress_limit: positive(
            file,
            "response.stress_limit",
            r.stress_limit.unwrap_or(defaults.stress_limit),
        )?,
        stress_limit_given: r.stress_limit.is_some(),
        growth_rate_limit: non_negative(
            file,
            "response.growth_rate_limit",
            r.growth_rate_limit.unwrap_or(0.0),
        )?,
        model,
    })
}

/// `at = "top" | "bit" | MD` of a constraint, disk or support.
fn node_at(file: &Path, key: &str, at: &AtFile) -> Result<ConstraintAt, CaseError> {
    match at {
        AtFile::Name(s) if s == "top" => Ok(ConstraintAt::Top),
        AtFile::Name(s) if s == "bit" => Ok(ConstraintAt::Bit),
        AtFile::Name(s) => Err(invalid(
            file,
            format!("{key}.at"),
            format!("must be \"top\", \"bit\" or an MD in metres, got \"{s}\""),
        )),
        AtFile::Md(md) => Ok(ConstraintAt::Md(non_negative(
            file,
            &format!("{key}.at"),
            *md,
        )?)),
    }
}

/// A finite number of either sign (cross-coupled support coefficients).
fn finite(file: &Path, key: &str, value: f64) -> Result<f64, CaseError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(invalid(
            file,
            key,
            format!("must be a finite number, got {value}"),
        ))
    }
}

/// The material a part names, or the only one defined.
fn material_named(
    name: Option<&str>,
    materials: &BTreeMap<String, Material>,
    file: &Path,
    key: &str,
) -> Result<Material, CaseError> {
    match name {
        Some(name) => materials.get(name).cloned().ok_or_else(|| {
            invalid(
                file,
                format!("{key}.material"),
                format!(
                    "no material named \"{name}\" (defined: {})",
                    materials.keys().cloned().collect::<Vec<_>>().join(", ")
                ),
            )
        }),
        None if materials.len() == 1 => materials
            .values()
            .next()
            .cloned()
            .ok_or_else(|| invalid(file, "materials", "no material is defined")),
        None => Err(invalid(
            file,
            format!("{key}.material"),
            "several materials are defined: name one",
        )),
    }
}

fn validate_disks(
    list: &[DiskFile],
    materials: &BTreeMap<String, Material>,
    file: &Path,
) -> Result<Vec<Disk>, CaseError> {
    let mut out = Vec::new();
    for (i, d) in list.iter().enumerate() {
        let name = d.name.clone().unwrap_or_else(|| format!("disk {}", i + 1));
        let key = format!("disks[{}] '{}'", i + 1, name);
        let at = node_at(file, &key, &d.at)?;
        let direct = d.mass.is_some() || d.polar_inertia.is_some() || d.diametral_inertia.is_some();
        let geometric = d.outer_diameter.is_some()
            || d.bore.is_some()
            || d.width.is_some()
            || d.material.is_some();
        let (mass, polar_inertia, diametral_inertia) = match (direct, geometric) {
            (true, true) => {
                return Err(invalid(
                    file,
                    key,
                    "give either mass, polar_inertia and diametral_inertia, or \
                     outer_diameter, bore, width and material, not both",
                ))
            }
            (false, false) => {
                return Err(invalid(
                    file,
                    key,
                    "needs a mass (with polar_inertia and diametral_inertia) or an \
                     outer_diameter and width",
                ))
            }
            (true, false) => {
                let mass = positive(file, &format!("{key}.mass"), d.mass.unwrap_or(0.0))?;
                let ip = non_negative(
                    file,
                    &format!("{key}.polar_inertia"),
                    d.polar_inertia.unwrap_or(0.0),
                )?;
                let id = non_negative(
                    file,
                    &format!("{key}.diametral_inertia"),
                    d.diametral_inertia.unwrap_or(0.0),
                )?;
                (mass, ip, id)
            }
            (false, true) => {
                let Some(od) = d.outer_diameter else {
                    return Err(invalid(
                        file,
                        format!("{key}.outer_diameter"),
                        "is required with bore, width or material",
                    ));
                };
                let Some(width) = d.width else {
                    return Err(invalid(
                        file,
                        format!("{key}.width"),
                        "is required with outer_diameter",
                    ));
                };
                let od = positive(file, &format!("{key}.outer_diameter"), od)?;
                let width = positive(file, &format!("{key}.width"), width)?;
                let bore = non_negative(file, &format!("{key}.bore"), d.bore.unwrap_or(0.0))?;
                if bore >= od {
                    return Err(invalid(
                        file,
                        format!("{key}.bore"),
                        format!("bore {bore} m is not smaller than outer diameter {od} m"),
                    ));
                }
                let material = material_named(d.material.as_deref(), materials, file, &key)?;
                disk_inertias(material.density, od, bore, width)
            }
        };
        out.push(Disk {
            name,
            at,
            mass,
            polar_inertia,
            diametral_inertia,
        });
    }
    Ok(out)
}

fn validate_supports(list: &[SupportFile], file: &Path) -> Result<Vec<Support>, CaseError> {
    let mut out = Vec::new();
    for (i, s) in list.iter().enumerate() {
        let name = s
            .name
            .clone()
            .unwrap_or_else(|| format!("support {}", i + 1));
        let key = format!("supports[{}] '{}'", i + 1, name);
        let at = node_at(file, &key, &s.at)?;
        let direct = |field: &str, v: Option<f64>| {
            non_negative(file, &format!("{key}.{field}"), v.unwrap_or(0.0))
        };
        let cross =
            |field: &str, v: Option<f64>| finite(file, &format!("{key}.{field}"), v.unwrap_or(0.0));
        let support = Support {
            name,
            at,
            lateral_stiffness: [
                [direct("kxx", s.kxx)?, cross("kxy", s.kxy)?],
                [cross("kyx", s.kyx)?, direct("kyy", s.kyy)?],
            ],
            axial_stiffness: direct("kzz", s.kzz)?,
            torsional_stiffness: direct("ktorsion", s.ktorsion)?,
            lateral_damping: [
                [direct("cxx", s.cxx)?, cross("cxy", s.cxy)?],
                [cross("cyx", s.cyx)?, direct("cyy", s.cyy)?],
            ],
            axial_damping: direct("czz", s.czz)?,
            torsional_damping: direct("ctorsion", s.ctorsion)?,
        };
        let all = support
            .lateral_stiffness
            .iter()
            .chain(&support.lateral_damping)
            .flatten()
            .chain([
                &support.axial_stiffness,
                &support.torsional_stiffness,
                &support.axial_damping,
                &support.torsional_damping,
            ]);
        if all.into_iter().all(|&v| v == 0.0) {
            return Err(invalid(
                file,
                key,
                "has no stiffness and no damping (give kxx, kyy, kzz, ktorsion, cxx, ...)",
            ));
        }
        out.push(support);
    }
    Ok(out)
}

fn validate_sections(list: &[SectionFile], file: &Path) -> Result<Vec<Section>, CaseError> {
    if list.is_empty() {
        return Err(invalid(
            file,
            "well.sections",
            "no section: the hole is undefined",
        ));
    }
    let mut out: Vec<Section> = Vec::new();
    for (i, s) in list.iter().enumerate() {
        let key = format!("well.sections[{}]", i + 1);
        let name = s
            .name
            .clone()
            .unwrap_or_else(|| format!("section {}", i + 1));
        positive(file, &format!("{key}.bottom_md"), s.bottom_md)?;
        positive(file, &format!("{key}.diameter"), s.diameter)?;
        friction_factor(file, &format!("{key}.friction"), s.friction)?;
        if let Some(prev) = out.last() {
            if s.bottom_md <= prev.bottom_md {
                return Err(invalid(
                    file,
                    format!("{key}.bottom_md"),
                    format!(
                        "section '{name}' ends at {} m, not below the section above it ({} m): \
                         sections are listed top down",
                        s.bottom_md, prev.bottom_md
                    ),
                ));
            }
        }
        let swirl = match &s.swirl_ratio {
            None => None,
            Some(v) => Some(swirl_of(file, &format!("{key}.swirl_ratio"), v)?),
        };
        out.push(Section {
            name,
            bottom_md: s.bottom_md,
            diameter: s.diameter,
            friction: s.friction,
            swirl,
        });
    }
    Ok(out)
}

fn validate_materials(
    map: &BTreeMap<String, MaterialFile>,
    file: &Path,
) -> Result<BTreeMap<String, Material>, CaseError> {
    if map.is_empty() {
        return Err(invalid(file, "materials", "no material is defined"));
    }
    let mut out = BTreeMap::new();
    for (name, m) in map {
        let key = format!("materials.{name}");
        let material = Material {
            name: name.clone(),
            density: positive(file, &format!("{key}.density"), m.density)?,
            young_modulus: positive(file, &format!("{key}.young_modulus"), m.young_modulus)?,
            poisson_ratio: m.poisson_ratio,
            shear_factor: m
                .shear_factor
                .map(|beta| positive(file, &format!("{key}.shear_factor"), beta))
                .transpose()?,
            yield_strength: m
                .yield_strength
                .map(|y| positive(file, &format!("{key}.yield_strength"), y))
                .transpose()?,
            endurance_limit: m
                .endurance_limit
                .map(|y| positive(file, &format!("{key}.endurance_limit"), y))
                .transpose()?,
            grade: None,
            fatigue: None,
        };
        let material = material_fatigue(material, m, &key, file)?;
        if !(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5) {
            return Err(invalid(
                file,
                format!("{key}.poisson_ratio"),
                format!("must lie in (-1, 0.5), got {}", m.poisson_ratio),
            ));
        }
        out.insert(name.clone(), material);
    }
    Ok(out)
}

fn validate_components(
    list: &[ComponentFile],
    materials: &BTreeMap<String, Material>,
    file: &Path,
) -> Result<Vec<Component>, CaseError> {
    if list.is_empty() {
        return Err(invalid(file, "string", "the string has no component"));
    }
    let mut out = Vec::new();
    for (i, c) in list.iter().enumerate() {
        let label = c.name.clone().unwrap_or_else(|| c.kind.clone());
        let key = format!("string[{}] '{}'", i + 1, label);
        let kind = match c.kind.as_str() {
            "bit" => ComponentKind::Bit,
            "stabilizer" => ComponentKind::Stabilizer,
            "collar" => ComponentKind::Collar,
            "pipe" => ComponentKind::Pipe,
            "drill_pipe" => ComponentKind::DrillPipe,
            other => {
                return Err(invalid(
                    file,
                    format!("{key}.type"),
                    format!(
                        "unknown component type \"{other}\" (expected bit, stabilizer, collar, \
                         pipe or drill_pipe)"
                    ),
                ))
            }
        };
        let length = positive(file, &format!("{key}.length"), c.length)?;
        let od = positive(file, &format!("{key}.od"), c.od)?;
        let id = non_negative(file, &format!("{key}.id"), c.id)?;
        if id >= od {
            return Err(invalid(
                file,
                format!("{key}.id"),
                format!("inner diameter {id} m is not smaller than outer diameter {od} m"),
            ));
        }
        let elements = count(file, &format!("{key}.elements"), c.elements.unwrap_or(1))?;
        let count_ = count(file, &format!("{key}.count"), c.count.unwrap_or(1))?;
        let material = material_named(c.material.as_deref(), materials, file, &key)?;
        let gauge_stiffness = match (c.stiffness, kind) {
            (Some(k), ComponentKind::Stabilizer) => {
                Some(positive(file, &format!("{key}.stiffness"), k)?)
            }
            (Some(_), _) => {
                return Err(invalid(
                    file,
                    format!("{key}.stiffness"),
                    "only a stabilizer takes a stiffness (other parts: [[supports]])",
                ))
            }
            (None, _) => None,
        };
        let tool_joint = match (&c.tool_joint, kind) {
            (Some(tj), ComponentKind::DrillPipe) => {
                Some(validate_tool_joint(tj, length, &key, file)?)
            }
            (Some(_), _) => {
                return Err(invalid(
                    file,
                    format!("{key}.tool_joint"),
                    "only a drill_pipe has tool joints",
                ))
            }
            (None, _) => None,
        };
        if kind == ComponentKind::DrillPipe {
            if i + 1 != list.len() {
                return Err(invalid(
                    file,
                    format!("{key}.type"),
                    "drill_pipe fills the string up to the surface: it must be the last \
                     (uppermost) component",
                ));
            }
            if c.count.is_some() {
                return Err(invalid(
                    file,
                    format!("{key}.count"),
                    "drill_pipe is repeated up to the surface: it takes no count",
                ));
            }
        }
        out.push(Component {
            kind,
            name: label,
            count: count_,
            length,
            od,
            id,
            elements,
            material,
            tool_joint,
            gauge_stiffness,
        });
    }
    Ok(out)
}

/// A drill pipe's tool joints: a sound tube, two of which fit in a joint of `length`.
fn validate_tool_joint(
    tj: &ToolJointFile,
    length: f64,
    key: &str,
    file: &Path,
) -> Result<ToolJoint, CaseError> {
    let tkey = format!("{key}.tool_joint");
    let tj = ToolJoint {
        length: positive(file, &format!("{tkey}.length"), tj.length)?,
        od: positive(file, &format!("{tkey}.od"), tj.od)?,
        id: non_negative(file, &format!("{tkey}.id"), tj.id)?,
    };
    if tj.id >= tj.od {
        return Err(invalid(
            file,
            format!("{tkey}.id"),
            format!(
                "inner diameter {} m is not smaller than outer diameter {} m",
                tj.id, tj.od
            ),
        ));
    }
    if 2.0 * tj.length >= length {
        return Err(invalid(
            file,
            format!("{tkey}.length"),
            format!(
                "two tool joints of {} m do not fit in a joint of {} m",
                tj.length, length
            ),
        ));
    }
    Ok(tj)
}

/// `[static]`: the Newton settings and the rig operation(s).
fn validate_statics(raw: Option<StaticFile>, file: &Path) -> Result<StaticSettings, CaseError> {
    let s = raw.unwrap_or(StaticFile {
        friction: None,
        tension_stiffening: None,
        tolerance: None,
        max_iterations: None,
        operation: None,
        operations: None,
        trip_speed: None,
        rpm: None,
        off_bottom_torque: None,
    });
    let operation_named = |key: &str, name: &str| {
        Operation::from_name(name).ok_or_else(|| {
            let names: Vec<&str> = Operation::ALL.iter().map(|op| op.name()).collect();
            invalid(
                file,
                key,
                format!("unknown operation \"{name}\" (one of {})", names.join(", ")),
            )
        })
    };
    let mut operations = Vec::new();
    if let Some(list) = &s.operations {
        if list.is_empty() {
            return Err(invalid(file, "static.operations", "is an empty list"));
        }
        for (i, name) in list.iter().enumerate() {
            let op = operation_named(&format!("static.operations[{}]", i + 1), name)?;
            if operations.contains(&op) {
                return Err(invalid(
                    file,
                    "static.operations",
                    format!("\"{name}\" is listed twice"),
                ));
            }
            operations.push(op);
        }
    }
    let operation = match &s.operation {
        Some(name) => operation_named("static.operation", name)?,
        None => operations
            .first()
            .copied()
            .unwrap_or(Operation::RotatingOnBottom),
    };
    if !operations.contains(&operation) {
        operations.insert(0, operation);
    } else if operations[0] != operation {
        operations.retain(|&op| op != operation);
        operations.insert(0, operation);
    }
    let trip_speed = finite(file, "static.trip_speed", s.trip_speed.unwrap_or(0.0))?;
    let rpm = s
        .rpm
        .map(|r| non_negative(file, "static.rpm", r))
        .transpose()?;
    if operations.contains(&Operation::RotatingWhileTripping) {
        let Some(r) = rpm else {
            return Err(invalid(
                file,
                "static.rpm",
                "is needed by the operation rotating_while_tripping (the rotary speed, rpm)",
            ));
        };
        if r == 0.0 && trip_speed == 0.0 {
            return Err(invalid(
                file,
                "static.trip_speed",
                "and static.rpm are both 0: rotating_while_tripping needs a motion",
            ));
        }
    }
    Ok(StaticSettings {
        friction: s.friction.unwrap_or(true),
        tension_stiffening: s.tension_stiffening.unwrap_or(true),
        tolerance: positive(file, "static.tolerance", s.tolerance.unwrap_or(1e-8))?,
        max_iterations: count(
            file,
            "static.max_iterations",
            s.max_iterations.unwrap_or(200),
        )?,
        operation,
        operations,
        trip_speed,
        rpm,
        off_bottom_torque: finite(
            file,
            "static.off_bottom_torque",
            s.off_bottom_torque.unwrap_or(0.0),
        )?,
        straight_pipe: false,
    })
}

/// Speeds of `campbell.speeds_rpm` at most, as a range or a list (docs/case-format.md).
const MAX_SPEEDS: usize = 100_000;

/// The values of a `{ from, to, step }` range (`from` and `step` already checked): `from`,
/// `from + step`, ... up to `to`, and `to` itself when the steps miss it; at most
/// `limit` + 1 of them (`what`: what they are, for the message).
fn range_values(
    file: &Path,
    key: &str,
    (from, to, step): (f64, f64, f64),
    limit: usize,
    what: &str,
) -> Result<Vec<f64>, CaseError> {
    if !(to.is_finite() && to >= from) {
        return Err(invalid(
            file,
            format!("{key}.to"),
            format!("must be >= from ({from}), got {to}"),
        ));
    }
    // `n` steps give `n + 1` values, and `to` one more when the steps stop short of it:
    // the limit counts values (a saturated `n` of a huge range is caught before any
    // allocation).
    let too_many = || invalid(file, key, format!("more than {limit} {what}"));
    let n = ((to - from) / step + 1e-9).floor() as usize;
    if n >= limit {
        return Err(too_many());
    }
    let mut v: Vec<f64> = (0..=n).map(|k| from + step * k as f64).collect();
    if let Some(&last) = v.last() {
        if to - last > 1e-9 * step.max(1.0) {
            v.push(to);
        }
    }
    if v.len() > limit {
        return Err(too_many());
    }
    Ok(v)
}

/// `[td]`: the broomstick plot's bit depths and friction factors, and the rig readings.
fn validate_td(
    raw: Option<TdFile>,
    file: &Path,
    dir: &Path,
    units: &UnitSystem,
) -> Result<TdSettings, CaseError> {
    let Some(t) = raw else {
        return Ok(TdSettings {
            bit_depths: None,
            friction_factors: vec![0.1, 0.2, 0.3, 0.4],
            hook_load_readings: Vec::new(),
            readings_rows: Vec::new(),
            readings_file: None,
            readings_operation: Operation::TrippingOut,
            stiff_step: None,
        });
    };
    let bit_depths = match t.bit_depths {
        None => None,
        Some(SpeedRangeFile { from, to, step }) => {
            let key = "td.bit_depths";
            positive(file, &format!("{key}.from"), from)?;
            positive(file, &format!("{key}.step"), step)?;
            Some(range_values(
                file,
                key,
                (from, to, step),
                10_000,
                "bit depths",
            )?)
        }
    };
    let friction_factors = t
        .friction_factors
        .unwrap_or_else(|| vec![0.1, 0.2, 0.3, 0.4]);
    if friction_factors.is_empty() {
        return Err(invalid(file, "td.friction_factors", "is an empty list"));
    }
    for (i, mu) in friction_factors.iter().enumerate() {
        friction_factor(file, &format!("td.friction_factors[{}]", i + 1), *mu)?;
    }
    let readings_operation = match &t.readings_operation {
        None => Operation::TrippingOut,
        Some(name) => Operation::from_name(name).ok_or_else(|| {
            invalid(
                file,
                "td.readings_operation",
                format!("unknown operation \"{name}\""),
            )
        })?,
    };
    let (readings, readings_file) = match &t.hook_load_readings {
        None => (Vec::new(), None),
        Some(path) => (
            read_readings(&dir.join(path), file, units)?,
            Some(dir.join(path)),
        ),
    };
    let (hook_load_readings, readings_rows) = readings.into_iter().unzip();
    let stiff_step = t
        .stiff_step
        .map(|s| positive(file, "td.stiff_step", s))
        .transpose()?;
    Ok(TdSettings {
        bit_depths,
        friction_factors,
        hook_load_readings,
        readings_rows,
        readings_file,
        readings_operation,
        stiff_step,
    })
}

/// A rig reading: (bit MD m, hook load N).
type Reading = (f64, f64);

/// The rig's hook-load readings, a CSV `md,hook_load`, each with its line in the file. A
/// header may carry its unit as the survey's do (`md_ft`, `hook_load [klbf]`); a bare
/// header reads in the case's units (a bare `hook_load` in a system where forces are
/// ambiguous, oilfield's lbf or klbf, is refused).
fn read_readings(
    path: &Path,
    case_file: &Path,
    units: &UnitSystem,
) -> Result<Vec<(Reading, u64)>, CaseError> {
    let key = format!("td.hook_load_readings ({})", path.display());
    let text = std::fs::read_to_string(path)
        .map_err(|e| invalid(case_file, &key, format!("cannot read the readings: {e}")))?;
    // Comments and blank lines left out here, so that each row keeps its line number.
    let (lines, kept): (Vec<u64>, Vec<&str>) = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !(l.trim().is_empty() || l.trim_start().starts_with('#')))
        .map(|(i, l)| (i as u64 + 1, l))
        .unzip();
    let kept = kept.join("\n");
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(kept.as_bytes());
    let headers = reader
        .headers()
        .map_err(|e| invalid(case_file, &key, format!("cannot read the header: {e}")))?
        .clone();
    // A column by name, with the factor from its unit to the internal one.
    let column = |name: &str, q: Quantity| -> Result<(usize, f64), CaseError> {
        for (i, h) in headers.iter().enumerate() {
            let unit = match header_unit(h, name) {
                None => continue,
                Some(Ok(unit)) => unit,
                Some(Err(e)) => return Err(invalid(case_file, &key, format!("header `{h}`: {e}"))),
            };
            let unit = match unit.or_else(|| units.input_unit(q)) {
                Some(u) => u,
                None => {
                    return Err(invalid(
                        case_file,
                        &key,
                        format!(
                            "header `{h}`: a bare {} is ambiguous in the {} system: write its \
                             unit in the header (`{name} [{}]` or `{name}_{}`)",
                            q.name(),
                            units.system.name(),
                            units.label(q),
                            units.label(q)
                        ),
                    ))
                }
            };
            if unit.dim != q.internal().dim {
                return Err(invalid(
                    case_file,
                    &key,
                    format!(
                        "header `{h}`: {} is not a unit of {} (e.g. {})",
                        unit.name,
                        q.name(),
                        units.label(q)
                    ),
                ));
            }
            return Ok((i, unit.factor / q.internal().factor));
        }
        Err(invalid(
            case_file,
            &key,
            format!("the header has no column `{name}` (expected md,hook_load)"),
        ))
    };
    let (c_md, c_load) = (
        column("md", Quantity::Depth)?,
        column("hook_load", Quantity::Force)?,
    );
    let mut out = Vec::new();
    for (i, record) in reader.records().enumerate() {
        let row = lines.get(i + 1).copied().unwrap_or(0);
        let record = record.map_err(|e| invalid(case_file, &key, format!("line {row}: {e}")))?;
        let field = |(c, factor): (usize, f64), name: &str| -> Result<f64, CaseError> {
            let text = record.get(c).unwrap_or("");
            match text.parse::<f64>() {
                // Factor 1 leaves SI readings untouched.
                Ok(x) if x.is_finite() => Ok(if factor == 1.0 { x } else { x * factor }),
                _ => Err(invalid(
                    case_file,
                    &key,
                    format!("line {row}: {name} \"{text}\" is not a number"),
                )),
            }
        };
        let md = field(c_md, "md")?;
        if md <= 0.0 {
            return Err(invalid(
                case_file,
                &key,
                format!(
                    "line {row}: md must be positive, got {}",
                    record.get(c_md.0).unwrap_or("")
                ),
            ));
        }
        out.push(((md, field(c_load, "hook_load")?), row));
    }
    if out.is_empty() {
        return Err(invalid(case_file, &key, "has no readings"));
    }
    Ok(out)
}

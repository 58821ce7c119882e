//! The case's optional `units`: a consistent unit system of the kind LS-DYNA users pick (LS-DYNA itself
//! has none, and decks carry none). With it, each material's density, moduli and wave speed and each
//! initial speed are checked against the range real materials span, so that steel given as `ro: 7.85` in
//! SI (its g/cm³ value) stops before the run instead of running at a 164 km/s sound speed; and the
//! reports print values with their units.

use serde::{Deserialize, Serialize};

use super::schema::{Case, EosSpec, MaterialSpec, PartSpec};

/// A consistent unit system: mass, length and time units, from which the others follow.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
pub enum Units {
    /// kg, m, s (N, Pa, J).
    #[serde(rename = "si", alias = "kg-m-s")]
    Si,
    /// kg, mm, ms (kN, GPa, J).
    #[serde(rename = "kg-mm-ms")]
    KgMmMs,
    /// tonne, mm, s (N, MPa, mJ).
    #[serde(rename = "t-mm-s")]
    TMmS,
    /// g, mm, ms (N, MPa, mJ).
    #[serde(rename = "g-mm-ms")]
    GMmMs,
    /// g, cm, µs (10⁷ N, Mbar, 10⁵ J).
    #[serde(rename = "g-cm-us")]
    GCmUs,
    /// g, cm, s (dyn, Ba, erg).
    #[serde(rename = "g-cm-s")]
    GCmS,
}

/// Every unit system, in the order the messages list them.
pub const ALL_UNITS: [Units; 6] = [
    Units::Si,
    Units::KgMmMs,
    Units::TMmS,
    Units::GMmMs,
    Units::GCmUs,
    Units::GCmS,
];

/// The dimension of a quantity as powers of mass, length and time.
#[derive(Debug, Clone, Copy)]
pub struct Dimension {
    m: i32,
    l: i32,
    t: i32,
    /// Its unit's name in each system, in the order of [`ALL_UNITS`].
    names: [&'static str; 6],
}

/// kg/m³ and its kin.
pub const DENSITY: Dimension = Dimension {
    m: 1,
    l: -3,
    t: 0,
    names: ["kg/m³", "kg/mm³", "t/mm³", "g/mm³", "g/cm³", "g/cm³"],
};
/// m/s and its kin.
pub const SPEED: Dimension = Dimension {
    m: 0,
    l: 1,
    t: -1,
    names: ["m/s", "mm/ms", "mm/s", "mm/ms", "cm/µs", "cm/s"],
};
/// Pa and its kin.
pub const STRESS: Dimension = Dimension {
    m: 1,
    l: -1,
    t: -2,
    names: ["Pa", "GPa", "MPa", "MPa", "Mbar", "Ba"],
};
/// J and its kin.
pub const ENERGY: Dimension = Dimension {
    m: 1,
    l: 2,
    t: -2,
    names: ["J", "J", "mJ", "mJ", "10⁵ J", "erg"],
};
/// N and its kin.
pub const FORCE: Dimension = Dimension {
    m: 1,
    l: 1,
    t: -2,
    names: ["N", "kN", "N", "N", "10⁷ N", "dyn"],
};
/// N·s (momentum, impulse) and its kin.
pub const IMPULSE: Dimension = Dimension {
    m: 1,
    l: 1,
    t: -1,
    names: ["N·s", "N·s", "N·s", "mN·s", "10 N·s", "dyn·s"],
};
/// The mass unit.
pub const MASS: Dimension = Dimension {
    m: 1,
    l: 0,
    t: 0,
    names: ["kg", "kg", "t", "g", "g", "g"],
};
/// The length unit.
pub const LENGTH: Dimension = Dimension {
    m: 0,
    l: 1,
    t: 0,
    names: ["m", "mm", "mm", "mm", "cm", "cm"],
};
/// The time unit.
pub const TIME: Dimension = Dimension {
    m: 0,
    l: 0,
    t: 1,
    names: ["s", "ms", "s", "ms", "µs", "s"],
};

impl Units {
    /// The name the case file uses.
    pub fn name(self) -> &'static str {
        ["si", "kg-mm-ms", "t-mm-s", "g-mm-ms", "g-cm-us", "g-cm-s"][self.index()]
    }

    fn index(self) -> usize {
        ALL_UNITS.iter().position(|&u| u == self).unwrap_or(0)
    }

    /// The mass, length and time units in kg, m and s.
    fn base(self) -> (f64, f64, f64) {
        match self {
            Units::Si => (1.0, 1.0, 1.0),
            Units::KgMmMs => (1.0, 1e-3, 1e-3),
            Units::TMmS => (1e3, 1e-3, 1.0),
            Units::GMmMs => (1e-3, 1e-3, 1e-3),
            Units::GCmUs => (1e-3, 1e-2, 1e-6),
            Units::GCmS => (1e-3, 1e-2, 1.0),
        }
    }

    /// One unit of `d` in this system, in SI.
    pub fn in_si(self, d: Dimension) -> f64 {
        let (m, l, t) = self.base();
        m.powi(d.m) * l.powi(d.l) * t.powi(d.t)
    }

    /// The name of this system's unit of `d`.
    pub fn unit(self, d: Dimension) -> &'static str {
        d.names[self.index()]
    }

    /// The time unit's name (for `t = 1.5 s`).
    pub fn time_unit(self) -> &'static str {
        self.unit(TIME)
    }
}

/// The dimension of an output field of that name (`density`, `pressure`, `velocity`, ...), where it has
/// one of the named dimensions.
pub fn of_field(name: &str) -> Option<Dimension> {
    Some(match name {
        "density" => DENSITY,
        "pressure" | "stress" => STRESS,
        "velocity" => SPEED,
        "mass" => MASS,
        "smoothing_length" => LENGTH,
        _ => return None,
    })
}

/// A range real materials span, in SI, with what it is the range of.
struct Plausible {
    dimension: Dimension,
    low: f64,
    high: f64,
    what: &'static str,
}

const SOLID_DENSITY: Plausible = Plausible {
    dimension: DENSITY,
    low: 10.0,
    high: 3e4,
    what: "a solid's density (foams ~30, steel 7850, tungsten 19300 kg/m³)",
};
const FLUID_DENSITY: Plausible = Plausible {
    dimension: DENSITY,
    low: 1e-4,
    high: 3e4,
    what: "a fluid's density (air 1.2, water 1000, mercury 13500 kg/m³)",
};
const MODULUS: Plausible = Plausible {
    dimension: STRESS,
    low: 1e3,
    high: 2e12,
    what: "an elastic modulus (rubber ~1e6, steel 2.1e11, diamond 1.1e12 Pa)",
};
const STRENGTH: Plausible = Plausible {
    dimension: STRESS,
    low: 1.0,
    high: 1e11,
    what: "a strength (lead ~1e7, steel 2.5e8 to 2e9 Pa)",
};
const WAVE_SPEED: Plausible = Plausible {
    dimension: SPEED,
    low: 1.0,
    high: 3e4,
    what: "a material's wave speed (air 343, water 1480, steel 5900, diamond 18000 m/s)",
};
const IMPACT_SPEED: Plausible = Plausible {
    dimension: SPEED,
    low: 0.0,
    high: 1e5,
    what: "an initial speed (hypervelocity impacts reach ~1e4 m/s)",
};

/// A value outside its plausible range: the message, naming the value, its unit, the range and the unit
/// systems in which the same number would be plausible.
fn implausible(units: Units, value: f64, range: &Plausible) -> Option<String> {
    let si = value * units.in_si(range.dimension);
    let fits = |si: f64| si >= range.low && si <= range.high;
    if fits(si) {
        return None;
    }
    let unit = units.unit(range.dimension);
    let low = range.low / units.in_si(range.dimension);
    let high = range.high / units.in_si(range.dimension);
    let elsewhere: Vec<String> = ALL_UNITS
        .iter()
        .filter(|&&u| u != units && fits(value * u.in_si(range.dimension)))
        .map(|u| format!("\"{}\" ({})", u.name(), u.unit(range.dimension)))
        .collect();
    let hint = if elsewhere.is_empty() {
        String::new()
    } else {
        format!("; the number fits units {}", elsewhere.join(" or "))
    };
    Some(format!(
        "{value} {unit} in units \"{}\" is outside {}: expected {} to {} {unit}{hint}. \
         Check the value, or the case's `units`",
        units.name(),
        range.what,
        crate::human::number(low),
        crate::human::number(high),
    ))
}

/// The (pressure) wave speed of a part's material at its reference density: from the EOS when it sets
/// the pressure, else from the elastic moduli. `None` for an ideal gas, whose speed follows its energy.
pub fn reference_wave_speed(part: &PartSpec) -> Option<f64> {
    let ro = match &part.material {
        MaterialSpec::Null(n) => n.ro,
        MaterialSpec::Elastic(e) => e.ro,
        MaterialSpec::PlasticKinematic(p) => p.ro,
        MaterialSpec::JohnsonCook(j) => j.ro,
    };
    let from_eos = match &part.eos {
        Some(EosSpec::IdealGas(_)) => return None,
        Some(EosSpec::Murnaghan(m)) => m.c0.or(m.k0.map(|k| (m.gamma * k / ro).sqrt())),
        Some(EosSpec::Gruneisen(g)) => Some(g.c),
        Some(EosSpec::LinearPolynomial(l)) => (l.c1 > 0.0).then(|| (l.c1 / ro).sqrt()),
        None => None,
    };
    let p_wave = |e: f64, nu: f64| (e * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu)) / ro).sqrt();
    from_eos.or(match &part.material {
        MaterialSpec::Elastic(e) => Some(p_wave(e.e, e.pr)),
        MaterialSpec::PlasticKinematic(p) => Some(p_wave(p.e, p.pr)),
        _ => None,
    })
}

/// Checks every part of `case` against the ranges of real materials in `units`; the first value outside
/// them is returned as (JSON path, message).
pub fn check_plausible(case: &Case, units: Units) -> Result<(), (String, String)> {
    for (k, part) in case.parts.iter().enumerate() {
        let at = format!("parts[{k}].material");
        let mut checks: Vec<(String, f64, &Plausible)> = Vec::new();
        match &part.material {
            MaterialSpec::Null(n) => checks.push((format!("{at}.ro"), n.ro, &FLUID_DENSITY)),
            MaterialSpec::Elastic(e) => {
                checks.push((format!("{at}.ro"), e.ro, &SOLID_DENSITY));
                checks.push((format!("{at}.e"), e.e, &MODULUS));
            }
            MaterialSpec::PlasticKinematic(p) => {
                checks.push((format!("{at}.ro"), p.ro, &SOLID_DENSITY));
                checks.push((format!("{at}.e"), p.e, &MODULUS));
                checks.push((format!("{at}.sigy"), p.sigy, &STRENGTH));
            }
            MaterialSpec::JohnsonCook(j) => {
                checks.push((format!("{at}.ro"), j.ro, &SOLID_DENSITY));
                checks.push((format!("{at}.g"), j.g, &MODULUS));
                if j.a > 0.0 {
                    checks.push((format!("{at}.a"), j.a, &STRENGTH));
                }
            }
        }
        let speed: f64 = part
            .initial_velocity
            .iter()
            .map(|v| v * v)
            .sum::<f64>()
            .sqrt();
        checks.push((format!("parts[{k}].initial_velocity"), speed, &IMPACT_SPEED));
        for (path, value, range) in checks {
            if let Some(message) = implausible(units, value, range) {
                return Err((path, message));
            }
        }
        if let Some(c) = reference_wave_speed(part) {
            if let Some(message) = implausible(units, c, &WAVE_SPEED) {
                let what = if part.eos.is_some() {
                    "eos"
                } else {
                    "material"
                };
                return Err((
                    format!("parts[{k}].{what}"),
                    format!("the wave speed it gives, {message}"),
                ));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The derived units are those of the LS-DYNA unit tables (a GPa in kg-mm-ms, a MPa in t-mm-s).
    #[test]
    fn derived_units_are_consistent() {
        let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-12;
        assert!(close(Units::KgMmMs.in_si(STRESS), 1e9));
        assert!(close(Units::KgMmMs.in_si(ENERGY), 1.0));
        assert!(close(Units::KgMmMs.in_si(SPEED), 1.0));
        assert!(close(Units::TMmS.in_si(STRESS), 1e6));
        assert!(close(Units::TMmS.in_si(DENSITY), 1e12));
        assert!(close(Units::GMmMs.in_si(STRESS), 1e6));
        assert!(close(Units::GMmMs.in_si(ENERGY), 1e-3));
        assert!(close(Units::GCmUs.in_si(STRESS), 1e11));
        assert!(close(Units::GCmUs.in_si(SPEED), 1e4));
        assert!(close(Units::GCmS.in_si(STRESS), 0.1));
        assert!(close(Units::GCmS.in_si(DENSITY), 1e3));
        for u in ALL_UNITS {
            let parsed: Units = serde_json::from_str(&format!("\"{}\"", u.name())).unwrap();
            assert_eq!(parsed, u);
        }
    }

    /// Steel's density in g/cm³ is not plausible in SI, and the message says where it would be.
    #[test]
    fn a_density_in_the_wrong_units_is_named_with_the_units_it_fits() {
        let m = implausible(Units::Si, 7.85, &SOLID_DENSITY).expect("implausible");
        assert!(m.contains("7.85 kg/m³") && m.contains("\"g-cm-us\""), "{m}");
        assert!(implausible(Units::Si, 7850.0, &SOLID_DENSITY).is_none());
        assert!(implausible(Units::TMmS, 7.85e-9, &SOLID_DENSITY).is_none());
        assert!(implausible(Units::GCmUs, 7.85, &SOLID_DENSITY).is_none());
        // steel's modulus in GPa is right in kg-mm-ms and wrong in SI
        assert!(implausible(Units::KgMmMs, 210.0, &MODULUS).is_none());
        assert!(implausible(Units::Si, 210.0, &MODULUS).is_some());
        assert!(implausible(Units::Si, 2.1e11, &MODULUS).is_none());
    }
}

//! Physical dimensions and the unit table. Knows nothing of the AST: the elaborator asks it
//! what a unit name means and how to name a dimension in a message.
//!
//! Angle is a base dimension of its own (beside kg, m, s, A), so that a torsional stiffness
//! is N*m/rad and not a torque, and `50 Hz` (cycles per second) cannot silently stand for an
//! angular speed in rad/s: the 2*pi mistake is caught. `rpm` is rev/min, an angular speed.

use std::fmt;

/// Exponents of kg, m, s, A and rad.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct Dim(pub [i8; 5]);

const BASE: [&str; 5] = ["kg", "m", "s", "A", "rad"];

/// The largest exponent of a base unit in any dimension, and of a unit written in a source:
/// far beyond physics (a real model reaches 4), well inside what an `i8` holds.
pub const MAX_EXPONENT: i32 = 64;

fn exponent(e: i32) -> Option<i8> {
    if e.abs() <= MAX_EXPONENT {
        i8::try_from(e).ok()
    } else {
        None
    }
}

impl Dim {
    pub const NONE: Dim = Dim([0, 0, 0, 0, 0]);
    pub const MASS: Dim = Dim([1, 0, 0, 0, 0]);
    pub const LENGTH: Dim = Dim([0, 1, 0, 0, 0]);
    pub const TIME: Dim = Dim([0, 0, 1, 0, 0]);
    pub const CURRENT: Dim = Dim([0, 0, 0, 1, 0]);
    pub const ANGLE: Dim = Dim([0, 0, 0, 0, 1]);
    pub const FREQUENCY: Dim = Dim([0, 0, -1, 0, 0]);
    pub const ANGULAR_SPEED: Dim = Dim([0, 0, -1, 0, 1]);
    pub const FORCE: Dim = Dim([1, 1, -2, 0, 0]);
    pub const TORQUE: Dim = Dim([1, 2, -2, 0, 0]);
    pub const STIFFNESS: Dim = Dim([1, 0, -2, 0, 0]);
    pub const TORSIONAL_STIFFNESS: Dim = Dim([1, 2, -2, 0, -1]);
    pub const DAMPING: Dim = Dim([1, 0, -1, 0, 0]);
    pub const TORSIONAL_DAMPING: Dim = Dim([1, 2, -1, 0, -1]);
    pub const INERTIA: Dim = Dim([1, 2, 0, 0, 0]);
    pub const VOLTAGE: Dim = Dim([1, 2, -3, -1, 0]);
    pub const RESISTANCE: Dim = Dim([1, 2, -3, -2, 0]);
    pub const INDUCTANCE: Dim = Dim([1, 2, -2, -2, 0]);
    pub const PRESSURE: Dim = Dim([1, -1, -2, 0, 0]);
    pub const DENSITY: Dim = Dim([1, -3, 0, 0, 0]);
    pub const POWER: Dim = Dim([1, 2, -3, 0, 0]);

    /// The product, if every exponent stays within [`MAX_EXPONENT`].
    pub fn checked_times(self, o: Dim) -> Option<Dim> {
        let mut d = [0i8; 5];
        for (k, e) in d.iter_mut().enumerate() {
            *e = exponent(i32::from(self.0[k]) + i32::from(o.0[k]))?;
        }
        Some(Dim(d))
    }

    /// The quotient, if every exponent stays within [`MAX_EXPONENT`].
    pub fn checked_per(self, o: Dim) -> Option<Dim> {
        self.checked_times(o.checked_powi(-1)?)
    }

    /// The `n`-th power, if every exponent stays within [`MAX_EXPONENT`].
    pub fn checked_powi(self, n: i32) -> Option<Dim> {
        let mut d = [0i8; 5];
        for (k, e) in d.iter_mut().enumerate() {
            *e = exponent(i32::from(self.0[k]).checked_mul(n)?)?;
        }
        Some(Dim(d))
    }

    /// For the catalogue's own dimensions, whose exponents are small; a value's dimension is
    /// formed with the `checked_` operations.
    pub fn times(self, o: Dim) -> Dim {
        let mut d = self.0;
        for (a, b) in d.iter_mut().zip(o.0) {
            *a = a.saturating_add(b);
        }
        Dim(d)
    }

    pub fn per(self, o: Dim) -> Dim {
        self.times(o.powi(-1))
    }

    pub fn powi(self, n: i32) -> Dim {
        let n = n.clamp(-64, 64) as i8;
        Dim(self.0.map(|e| e.saturating_mul(n)))
    }

    /// The square root, if every exponent is even.
    pub fn sqrt(self) -> Option<Dim> {
        if self.0.iter().all(|e| e % 2 == 0) {
            Some(Dim(self.0.map(|e| e / 2)))
        } else {
            None
        }
    }

    pub fn is_none(self) -> bool {
        self == Dim::NONE
    }

    /// The SI unit of the dimension, written as a user would: `N*m/rad`, `kg*m^2`, `1/s`.
    pub fn unit_text(self) -> String {
        if let Some(k) = DIM_NAMES.iter().find(|k| k.dim == self) {
            return k.unit.to_string();
        }
        let mut num = Vec::new();
        let mut den = Vec::new();
        for (e, name) in self.0.iter().zip(BASE) {
            let part = |e: i8| {
                if e == 1 {
                    name.to_string()
                } else {
                    format!("{name}^{e}")
                }
            };
            match e.cmp(&0) {
                std::cmp::Ordering::Greater => num.push(part(*e)),
                std::cmp::Ordering::Less => den.push(part(-*e)),
                std::cmp::Ordering::Equal => {}
            }
        }
        let n = if num.is_empty() {
            "1".to_string()
        } else {
            num.join("*")
        };
        if den.is_empty() {
            n
        } else {
            format!("{n}/{}", den.join("/"))
        }
    }

    /// "a torsional stiffness (N*m/rad)", or the plain unit for an unnamed dimension.
    pub fn describe(self) -> String {
        match DIM_NAMES.iter().find(|k| k.dim == self) {
            Some(k) if self.is_none() => k.name.to_string(),
            Some(k) => format!("{} ({})", k.name, k.unit),
            None => format!("a quantity in {}", self.unit_text()),
        }
    }
}

impl fmt::Display for Dim {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.unit_text())
    }
}

struct DimName {
    dim: Dim,
    name: &'static str,
    unit: &'static str,
}

const DIM_NAMES: &[DimName] = &[
    DimName {
        dim: Dim::NONE,
        name: "a plain number",
        unit: "1",
    },
    DimName {
        dim: Dim::MASS,
        name: "a mass",
        unit: "kg",
    },
    DimName {
        dim: Dim::LENGTH,
        name: "a length",
        unit: "m",
    },
    DimName {
        dim: Dim::TIME,
        name: "a time",
        unit: "s",
    },
    DimName {
        dim: Dim::CURRENT,
        name: "a current",
        unit: "A",
    },
    DimName {
        dim: Dim::ANGLE,
        name: "an angle",
        unit: "rad",
    },
    DimName {
        dim: Dim::FREQUENCY,
        name: "a frequency",
        unit: "Hz",
    },
    DimName {
        dim: Dim::ANGULAR_SPEED,
        name: "an angular speed",
        unit: "rad/s",
    },
    DimName {
        dim: Dim::FORCE,
        name: "a force",
        unit: "N",
    },
    DimName {
        dim: Dim::TORQUE,
        name: "a torque",
        unit: "N*m",
    },
    DimName {
        dim: Dim::STIFFNESS,
        name: "a stiffness",
        unit: "N/m",
    },
    DimName {
        dim: Dim::TORSIONAL_STIFFNESS,
        name: "a torsional stiffness",
        unit: "N*m/rad",
    },
    DimName {
        dim: Dim::DAMPING,
        name: "a damping coefficient",
        unit: "N*s/m",
    },
    DimName {
        dim: Dim::TORSIONAL_DAMPING,
        name: "a torsional damping coefficient",
        unit: "N*m*s/rad",
    },
    DimName {
        dim: Dim::INERTIA,
        name: "a moment of inertia",
        unit: "kg*m^2",
    },
    DimName {
        dim: Dim::VOLTAGE,
        name: "a voltage",
        unit: "V",
    },
    DimName {
        dim: Dim::RESISTANCE,
        name: "a resistance",
        unit: "ohm",
    },
    DimName {
        dim: Dim::INDUCTANCE,
        name: "an inductance",
        unit: "H",
    },
    DimName {
        dim: Dim::PRESSURE,
        name: "a modulus or pressure",
        unit: "Pa",
    },
    DimName {
        dim: Dim::DENSITY,
        name: "a density",
        unit: "kg/m^3",
    },
    DimName {
        dim: Dim::POWER,
        name: "a power",
        unit: "W",
    },
];

/// A unit: its factor to SI and its dimension.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitDef {
    pub scale: f64,
    pub dim: Dim,
}

/// (name, scale to SI, dimension, takes SI prefixes)
const UNITS: &[(&str, f64, Dim, bool)] = &[
    ("m", 1.0, Dim::LENGTH, true),
    ("g", 1e-3, Dim::MASS, true),
    ("t", 1e3, Dim::MASS, false),
    ("s", 1.0, Dim::TIME, true),
    ("min", 60.0, Dim::TIME, false),
    ("h", 3600.0, Dim::TIME, false),
    ("A", 1.0, Dim::CURRENT, true),
    ("rad", 1.0, Dim::ANGLE, true),
    ("deg", std::f64::consts::PI / 180.0, Dim::ANGLE, false),
    ("°", std::f64::consts::PI / 180.0, Dim::ANGLE, false),
    ("rev", 2.0 * std::f64::consts::PI, Dim::ANGLE, false),
    (
        "rpm",
        2.0 * std::f64::consts::PI / 60.0,
        Dim::ANGULAR_SPEED,
        false,
    ),
    ("Hz", 1.0, Dim::FREQUENCY, true),
    ("N", 1.0, Dim::FORCE, true),
    ("J", 1.0, Dim::TORQUE, true),
    ("W", 1.0, Dim::POWER, true),
    ("VA", 1.0, Dim::POWER, true),
    ("Pa", 1.0, Dim::PRESSURE, true),
    ("V", 1.0, Dim::VOLTAGE, true),
    ("ohm", 1.0, Dim::RESISTANCE, true),
    ("Ohm", 1.0, Dim::RESISTANCE, true),
    ("Ω", 1.0, Dim::RESISTANCE, true),
    ("H", 1.0, Dim::INDUCTANCE, true),
    ("%", 0.01, Dim::NONE, false),
];

const PREFIXES: &[(&str, f64)] = &[
    ("G", 1e9),
    ("M", 1e6),
    ("k", 1e3),
    ("c", 1e-2),
    ("m", 1e-3),
    ("u", 1e-6),
    ("µ", 1e-6),
    ("n", 1e-9),
];

/// Looks a unit name up: `mH`, `kN`, `rpm`, `%`.
pub fn lookup(name: &str) -> Option<UnitDef> {
    if let Some(&(_, scale, dim, _)) = UNITS.iter().find(|u| u.0 == name) {
        return Some(UnitDef { scale, dim });
    }
    for (p, f) in PREFIXES {
        if let Some(base) = name.strip_prefix(p) {
            if let Some(&(_, scale, dim, true)) = UNITS.iter().find(|u| u.0 == base) {
                return Some(UnitDef {
                    scale: scale * f,
                    dim,
                });
            }
        }
    }
    None
}

/// Every unit name (without prefixes), for "did you mean" and the reference.
pub fn names() -> impl Iterator<Item = &'static str> {
    UNITS.iter().map(|u| u.0)
}

/// The common prefixed spellings, for "did you mean" (`mohm` for `mOhm` typed as `MOhm`...).
pub fn suggestion_names() -> Vec<String> {
    let mut v: Vec<String> = names().map(str::to_string).collect();
    for (base, _, _, prefixable) in UNITS {
        if *prefixable {
            for (p, _) in PREFIXES {
                v.push(format!("{p}{base}"));
            }
        }
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prefixed_units() {
        let mh = lookup("mH").unwrap();
        assert_eq!(mh.dim, Dim::INDUCTANCE);
        assert!((mh.scale - 1e-3).abs() < 1e-18);
        assert_eq!(lookup("kg").unwrap().scale, 1.0);
        assert_eq!(lookup("mohm").unwrap().dim, Dim::RESISTANCE);
        assert!(lookup("kgg").is_none());
        assert!(lookup("Kn").is_none());
    }

    #[test]
    fn rpm_is_an_angular_speed() {
        let rpm = lookup("rpm").unwrap();
        assert_eq!(rpm.dim, Dim::ANGULAR_SPEED);
        assert!((1500.0 * rpm.scale - 157.079_632_679_489_66).abs() < 1e-12);
        assert_ne!(lookup("Hz").unwrap().dim, rpm.dim);
    }

    #[test]
    fn derived_dimensions() {
        let n = lookup("N").unwrap().dim;
        let m = lookup("m").unwrap().dim;
        let rad = lookup("rad").unwrap().dim;
        assert_eq!(n.times(m).per(rad), Dim::TORSIONAL_STIFFNESS);
        assert_eq!(Dim::VOLTAGE.per(Dim::CURRENT), Dim::RESISTANCE);
        assert_eq!(Dim::RESISTANCE.times(Dim::TIME), Dim::INDUCTANCE);
        assert_eq!(Dim::INERTIA.sqrt(), None);
        assert_eq!(Dim::LENGTH.powi(2).sqrt(), Some(Dim::LENGTH));
    }

    #[test]
    fn exponents_out_of_range_are_refused_not_saturated() {
        let m64 = Dim::LENGTH.checked_powi(64).unwrap();
        assert_eq!(m64.0[1], 64);
        assert_eq!(Dim::LENGTH.checked_powi(65), None);
        assert_eq!(m64.checked_times(Dim::LENGTH), None);
        assert_eq!(m64.checked_per(Dim::LENGTH).map(|d| d.0[1]), Some(63));
        assert_eq!(Dim::TIME.checked_powi(i32::MAX), None);
        assert_eq!(Dim::NONE.checked_powi(i32::MAX), Some(Dim::NONE));
    }

    #[test]
    fn unit_text_of_unnamed_dimension() {
        assert_eq!(Dim::LENGTH.powi(3).unit_text(), "m^3");
        assert_eq!(Dim::TIME.powi(-2).unit_text(), "1/s^2");
        assert_eq!(
            Dim::TORSIONAL_STIFFNESS.describe(),
            "a torsional stiffness (N*m/rad)"
        );
    }
}

//! The units a variable may carry: SI units with their exponents of kg, m, s and rad, and
//! their display units. modelDescription.xml declares the ones a model's table uses.

/// A unit: its name, exponents of kg, m, s, rad (offset-free), and its display units
/// (name, factor).
pub type UnitRow = (&'static str, [i32; 4], &'static [(&'static str, f64)]);

/// Degrees per radian.
const DEG: f64 = 57.29577951308232;

/// The known units.
pub const UNITS: &[UnitRow] = &[
    ("1", [0, 0, 0, 0], &[]),
    ("m", [0, 1, 0, 0], &[]),
    ("m/s", [0, 1, -1, 0], &[]),
    ("m/s2", [0, 1, -2, 0], &[]),
    ("rad", [0, 0, 0, 1], &[("deg", DEG)]),
    ("rad/s", [0, 0, -1, 1], &[("deg/s", DEG)]),
    ("rad/s2", [0, 0, -2, 1], &[("deg/s2", DEG)]),
    ("Hz", [0, 0, -1, 0], &[]),
    ("s", [0, 0, 1, 0], &[]),
    ("N", [1, 1, -2, 0], &[]),
    ("N.m", [1, 2, -2, 0], &[]),
    ("W", [1, 2, -3, 0], &[]),
    ("J", [1, 2, -2, 0], &[]),
    ("kg", [1, 0, 0, 0], &[]),
    ("kg.m2", [1, 2, 0, 0], &[]),
    ("kg/m3", [1, -3, 0, 0], &[]),
    ("m2", [0, 2, 0, 0], &[]),
];

//! Model parameters: morphology, aerodynamic constants and numerics, with the
//! defaults of the paper's Table I (docs/model.md §2). SI units throughout.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::ModelError;

/// Every constant of the wing–body model. All fields in SI units (kg, m, rad, s).
///
/// Loaded from TOML with [`Params::from_toml_str`] or [`Params::from_toml_file`];
/// fields left out keep their Table I default, unknown keys are refused.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// Total mass m (body + both wings), kg. Used in the cost of transport (13).
    pub total_mass: f64,
    /// Mass of both wings together m_w, kg; carried by the armwing only.
    pub wing_mass: f64,
    /// Body pitch inertia I_b about the body centre of mass, kg m².
    pub body_pitch_inertia: f64,
    /// Wing span b, tip to tip, m. Semispan R = b/2.
    pub span: f64,
    /// Aspect ratio AR of the rectangular wing pair; chord c = b/AR.
    pub aspect_ratio: f64,
    /// Blade-element segments per wing N (even: half armwing, half handwing).
    pub segments: usize,
    /// Root flapping amplitude Φ_r, rad.
    pub flap_amplitude: f64,
    /// Root pitching amplitude Θ_r, rad.
    pub pitch_amplitude: f64,
    /// Shoulder (wing-root hinge) position in the body frame, x towards the head, m.
    pub shoulder_x: f64,
    /// Shoulder position in the body frame, z dorsal, m.
    pub shoulder_z: f64,
    /// Air density ρ, kg/m³.
    pub air_density: f64,
    /// Gravitational acceleration g, m/s² (acts along −Z).
    pub gravity: f64,
    /// Lift slope in C_l = k_l sin 2α (5).
    pub lift_coefficient: f64,
    /// Constant term in C_d = d0 − d2 cos 2α (6).
    pub drag_coefficient_0: f64,
    /// Cosine term in C_d = d0 − d2 cos 2α (6).
    pub drag_coefficient_2: f64,
    /// Body parasite drag area C_D·S, m²: drag ½ρ|v|²·C_D S against the body velocity.
    pub body_drag_area: f64,
    /// Integration steps per wingbeat used by the trim and the wingbeat simulations.
    pub steps_per_wingbeat: usize,
    /// Multiple-shooting intervals per wingbeat in the trim (M ≥ 2).
    pub shooting_intervals: usize,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            total_mass: 0.034,
            wing_mass: 0.006,
            body_pitch_inertia: 6e-6,
            span: 0.36,
            aspect_ratio: 6.0,
            segments: 10,
            flap_amplitude: 45f64.to_radians(),
            pitch_amplitude: 15f64.to_radians(),
            shoulder_x: 0.0,
            shoulder_z: 0.0,
            air_density: 1.225,
            gravity: 9.81,
            lift_coefficient: 1.6,
            drag_coefficient_0: 1.135,
            drag_coefficient_2: 1.05,
            body_drag_area: 0.0,
            steps_per_wingbeat: 120,
            shooting_intervals: 4,
        }
    }
}

impl Params {
    /// Body mass m_b = m − m_w, kg.
    pub fn body_mass(&self) -> f64 {
        self.total_mass - self.wing_mass
    }
    /// Semispan R = b/2, m.
    pub fn semispan(&self) -> f64 {
        0.5 * self.span
    }
    /// Chord c = b/AR, m.
    pub fn chord(&self) -> f64 {
        self.span / self.aspect_ratio
    }
    /// Width of one blade element Δr = R/N, m.
    pub fn segment_width(&self) -> f64 {
        self.semispan() / self.segments as f64
    }
    /// Spanwise station r_i = (i − ½)Δr of segment `i` (0-based here), m.
    pub fn station(&self, i: usize) -> f64 {
        (i as f64 + 0.5) * self.segment_width()
    }
    /// Number of armwing segments per wing (N/2); the rest are handwing.
    pub fn armwing_segments(&self) -> usize {
        self.segments / 2
    }
    /// Weight m g, N.
    pub fn weight(&self) -> f64 {
        self.total_mass * self.gravity
    }
    /// Mass of one armwing point mass, m_w/N, kg.
    pub fn point_mass(&self) -> f64 {
        self.wing_mass / self.segments as f64
    }

    /// Parses parameters from TOML text and validates them.
    pub fn from_toml_str(text: &str) -> Result<Self, ModelError> {
        let params: Params =
            toml::from_str(text).map_err(|e| ModelError::ParamsParse(e.to_string()))?;
        params.validate()?;
        Ok(params)
    }

    /// Reads, parses and validates a TOML parameter file.
    pub fn from_toml_file(path: &Path) -> Result<Self, ModelError> {
        let text = std::fs::read_to_string(path).map_err(|e| ModelError::ParamsRead {
            path: path.display().to_string(),
            reason: e.to_string(),
        })?;
        Self::from_toml_str(&text)
    }

    /// Checks every field for a finite, physically meaningful value and names the first bad one.
    pub fn validate(&self) -> Result<(), ModelError> {
        self.validate_values()?;
        self.validate_amplitudes()?;
        self.validate_discretisation()
    }

    /// The physical values: finite, and > 0, ≥ 0 or within the span where they must be.
    fn validate_values(&self) -> Result<(), ModelError> {
        let positive = [
            ("total_mass", self.total_mass),
            ("wing_mass", self.wing_mass),
            ("body_pitch_inertia", self.body_pitch_inertia),
            ("span", self.span),
            ("aspect_ratio", self.aspect_ratio),
            ("flap_amplitude", self.flap_amplitude),
            ("air_density", self.air_density),
            ("gravity", self.gravity),
        ];
        for (field, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(ModelError::invalid(field, value, "a finite number > 0"));
            }
        }
        let non_negative = [
            ("pitch_amplitude", self.pitch_amplitude),
            ("lift_coefficient", self.lift_coefficient),
            ("drag_coefficient_0", self.drag_coefficient_0),
            ("drag_coefficient_2", self.drag_coefficient_2),
            ("body_drag_area", self.body_drag_area),
        ];
        for (field, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ModelError::invalid(field, value, "a finite number ≥ 0"));
            }
        }
        for (field, value) in [
            ("shoulder_x", self.shoulder_x),
            ("shoulder_z", self.shoulder_z),
        ] {
            if !(value.is_finite() && value.abs() <= self.span) {
                return Err(ModelError::invalid(
                    field,
                    value,
                    "a finite offset no larger than the span",
                ));
            }
        }
        Ok(())
    }

    /// The wing lighter than the whole, the flap and pitch amplitudes below π/2.
    fn validate_amplitudes(&self) -> Result<(), ModelError> {
        if self.wing_mass >= self.total_mass {
            return Err(ModelError::invalid(
                "wing_mass",
                self.wing_mass,
                "less than total_mass",
            ));
        }
        if self.flap_amplitude >= std::f64::consts::FRAC_PI_2 {
            return Err(ModelError::invalid(
                "flap_amplitude",
                self.flap_amplitude,
                "below π/2 rad (90°)",
            ));
        }
        if self.pitch_amplitude >= std::f64::consts::FRAC_PI_2 {
            return Err(ModelError::invalid(
                "pitch_amplitude",
                self.pitch_amplitude,
                "below π/2 rad (90°)",
            ));
        }
        Ok(())
    }

    /// The blade elements, RK4 steps and shooting intervals.
    fn validate_discretisation(&self) -> Result<(), ModelError> {
        if self.segments < 2 || self.segments % 2 != 0 || self.segments > MAX_SEGMENTS {
            return Err(ModelError::invalid(
                "segments",
                self.segments as f64,
                "an even number from 2 to 64",
            ));
        }
        if self.steps_per_wingbeat < 8 || self.steps_per_wingbeat > 1_000_000 {
            return Err(ModelError::invalid(
                "steps_per_wingbeat",
                self.steps_per_wingbeat as f64,
                "from 8 to 1000000",
            ));
        }
        if self.shooting_intervals < 2
            || self.shooting_intervals > 64
            || self.steps_per_wingbeat % self.shooting_intervals != 0
        {
            return Err(ModelError::invalid(
                "shooting_intervals",
                self.shooting_intervals as f64,
                "from 2 to 64, dividing steps_per_wingbeat",
            ));
        }
        Ok(())
    }
}

/// Largest number of blade elements per wing the fixed-size buffers hold.
pub const MAX_SEGMENTS: usize = 64;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_table_one() {
        let p = Params::default();
        p.validate().unwrap();
        assert!((p.body_mass() - 0.028).abs() < 1e-15);
        assert!((p.chord() - 0.06).abs() < 1e-15);
        assert!((p.segment_width() - 0.018).abs() < 1e-15);
    }

    #[test]
    fn unknown_key_is_refused() {
        let err = Params::from_toml_str("spann = 0.4").unwrap_err();
        assert!(err.to_string().contains("spann"), "{err}");
    }

    #[test]
    fn bad_field_is_named() {
        let err = Params::from_toml_str("span = -1.0").unwrap_err();
        assert!(err.to_string().contains("span"), "{err}");
        let err = Params::from_toml_str("segments = 7").unwrap_err();
        assert!(err.to_string().contains("segments"), "{err}");
    }

    #[test]
    fn partial_file_keeps_defaults() {
        let p = Params::from_toml_str("shoulder_x = 0.01").unwrap();
        assert_eq!(p.shoulder_x, 0.01);
        assert_eq!(p.span, 0.36);
    }
}

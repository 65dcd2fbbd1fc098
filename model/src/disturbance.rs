//! What the surroundings do to the robot besides gravity and still air: a uniform gust and
//! an external force and pitch moment on the body (docs/model.md §5). A disturbance is
//! carried beside the [`crate::kinematics::WingCommand`]; the trim never sees one (it
//! solves still-air flight), and a zero disturbance changes no result, bit for bit.

use serde::{Deserialize, Serialize};

use crate::error::ModelError;

/// A disturbance held over an interval, in the global frame G (X forward, Z up).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Disturbance {
    /// Gust: the air's velocity along X, m/s. Every blade element and the body drag see the
    /// air velocity relative to this moving air.
    pub gust_vx: f64,
    /// Gust: the air's velocity along Z (up), m/s.
    pub gust_vz: f64,
    /// External force on the body centre of mass along X, N.
    pub external_force_x: f64,
    /// External force on the body centre of mass along Z (up), N.
    pub external_force_z: f64,
    /// External pitch moment on the body, N m, nose-up positive.
    pub external_pitch_moment: f64,
}

impl Disturbance {
    /// No disturbance: still air, no external load.
    pub const NONE: Self = Self {
        gust_vx: 0.0,
        gust_vz: 0.0,
        external_force_x: 0.0,
        external_force_z: 0.0,
        external_pitch_moment: 0.0,
    };

    /// Largest gust speed the model accepts along each axis, m/s.
    pub const MAX_GUST: f64 = 40.0;

    /// Largest external force along each axis, N (about 100 times the paper robot's
    /// weight).
    pub const MAX_FORCE: f64 = 100.0;

    /// Largest external pitch moment, N m.
    pub const MAX_MOMENT: f64 = 10.0;

    /// The gust velocity (X, Z) in G, m/s.
    pub fn gust(&self) -> (f64, f64) {
        (self.gust_vx, self.gust_vz)
    }

    /// True when the external force and moment are all zero (whatever the gust).
    pub fn has_no_load(&self) -> bool {
        self.external_force_x == 0.0
            && self.external_force_z == 0.0
            && self.external_pitch_moment == 0.0
    }

    /// Checks that every field is finite and within its bound (±[`Self::MAX_GUST`],
    /// ±[`Self::MAX_FORCE`], ±[`Self::MAX_MOMENT`]).
    pub fn validate(&self) -> Result<(), ModelError> {
        let fields = [
            (
                "gust_vx",
                self.gust_vx,
                Self::MAX_GUST,
                "a finite speed within ±40 m/s",
            ),
            (
                "gust_vz",
                self.gust_vz,
                Self::MAX_GUST,
                "a finite speed within ±40 m/s",
            ),
            (
                "external_force_x",
                self.external_force_x,
                Self::MAX_FORCE,
                "a finite force within ±100 N",
            ),
            (
                "external_force_z",
                self.external_force_z,
                Self::MAX_FORCE,
                "a finite force within ±100 N",
            ),
            (
                "external_pitch_moment",
                self.external_pitch_moment,
                Self::MAX_MOMENT,
                "a finite moment within ±10 N m",
            ),
        ];
        for (field, value, bound, allowed) in fields {
            if !(value.is_finite() && value.abs() <= bound) {
                return Err(ModelError::invalid(field, value, allowed));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validation_names_the_field() {
        assert!(Disturbance::NONE.validate().is_ok());
        let bad = Disturbance {
            external_pitch_moment: f64::NAN,
            ..Disturbance::NONE
        };
        let e = bad.validate().unwrap_err().to_string();
        assert!(e.contains("external_pitch_moment"), "{e}");
        let far = Disturbance {
            gust_vz: -41.0,
            ..Disturbance::NONE
        };
        assert!(far.validate().unwrap_err().to_string().contains("gust_vz"));
        assert!(Disturbance::NONE.has_no_load());
    }
}

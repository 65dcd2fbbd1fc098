//! Clamped-body mode: the body held fixed on a force balance in a wind tunnel at speed U,
//! the wings driven by the prescribed kinematics. Gives the balance loads, the joint
//! torque and the power over a wingbeat; the rig bridge compares the rig against it.

use std::f64::consts::TAU;

use serde::{Deserialize, Serialize};

use crate::dynamics::{BodyState, ClampedLoads, WingBody};
use crate::error::ModelError;
use crate::kinematics::{WingCommand, WingPose};

/// How the body is held in the tunnel.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Mount {
    /// Wind speed U, m/s (≥ 0): the body moves at Ẋ = U through still air.
    pub wind_speed: f64,
    /// Body pitch on the mount θ_b, rad.
    pub pitch: f64,
}

impl Mount {
    /// Checks the mount: finite wind speed from 0 to 40 m/s and pitch within ±π/2.
    pub fn validate(&self) -> Result<(), ModelError> {
        if !(self.wind_speed.is_finite() && (0.0..=40.0).contains(&self.wind_speed)) {
            return Err(ModelError::invalid(
                "wind_speed",
                self.wind_speed,
                "a finite speed from 0 to 40 m/s",
            ));
        }
        if !(self.pitch.is_finite() && self.pitch.abs() <= std::f64::consts::FRAC_PI_2) {
            return Err(ModelError::invalid(
                "mount_pitch",
                self.pitch,
                "a finite angle within ±π/2 rad",
            ));
        }
        Ok(())
    }

    /// The body state the mount imposes (at the origin, moving at the wind speed).
    pub fn body(&self) -> BodyState {
        BodyState {
            pitch: self.pitch,
            vx: self.wind_speed,
            ..BodyState::default()
        }
    }
}

/// Balance loads for an arbitrary wing pose (e.g. a rig's measured flap angle and servo).
pub fn loads_at_pose(model: &WingBody, mount: &Mount, pose: &WingPose) -> ClampedLoads {
    model.clamped(&mount.body(), pose)
}

/// Balance loads at wingbeat phase `phase` (rad) of command `cmd`.
pub fn loads_at_phase(
    model: &WingBody,
    mount: &Mount,
    cmd: &WingCommand,
    phase: f64,
) -> ClampedLoads {
    let pose = WingPose::at_phase(model.params(), cmd, phase, TAU * cmd.frequency_hz);
    loads_at_pose(model, mount, &pose)
}

/// Averages of the clamped-body loads over one wingbeat.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ClampedWingbeat {
    /// Mean aerodynamic lift (Z force on both wings), N.
    pub mean_lift: f64,
    /// Mean aerodynamic thrust (X force on both wings), N.
    pub mean_thrust: f64,
    /// Mean balance force along X (aerodynamic + wing inertia), N.
    pub mean_balance_x: f64,
    /// Mean balance force along Z (aerodynamic + wing inertia, weight tared), N.
    pub mean_balance_z: f64,
    /// Mean nose-up balance moment, N m.
    pub mean_pitch_moment: f64,
    /// Mean positive power P̄ = (1/T)∫max(P_tot, 0)dt, W.
    pub mean_positive_power: f64,
    /// Mean power without the clamp, (1/T)∫P_tot dt, W.
    pub mean_power: f64,
    /// Peak instantaneous power, W.
    pub peak_power: f64,
    /// Mean positive fold-hinge power, W.
    pub mean_fold_power: f64,
}

/// Averages the clamped-body loads over one wingbeat of `cmd` with `samples` equally spaced
/// phases (the trapezoidal rule, spectrally accurate for these periodic signals).
pub fn wingbeat_average(
    model: &WingBody,
    mount: &Mount,
    cmd: &WingCommand,
    samples: usize,
) -> Result<ClampedWingbeat, ModelError> {
    mount.validate()?;
    cmd.validate()?;
    let n = samples.max(8);
    let mut acc = ClampedWingbeat {
        mean_lift: 0.0,
        mean_thrust: 0.0,
        mean_balance_x: 0.0,
        mean_balance_z: 0.0,
        mean_pitch_moment: 0.0,
        mean_positive_power: 0.0,
        mean_power: 0.0,
        peak_power: f64::NEG_INFINITY,
        mean_fold_power: 0.0,
    };
    for k in 0..n {
        let l = loads_at_phase(model, mount, cmd, TAU * k as f64 / n as f64);
        acc.mean_lift += l.aero_force[1];
        acc.mean_thrust += l.aero_force[0];
        acc.mean_balance_x += l.balance_force[0];
        acc.mean_balance_z += l.balance_force[1];
        acc.mean_pitch_moment += l.balance_pitch_moment;
        acc.mean_positive_power += l.power.max(0.0);
        acc.mean_power += l.power;
        acc.peak_power = acc.peak_power.max(l.power);
        acc.mean_fold_power += l.fold_power.max(0.0);
    }
    let inv = 1.0 / n as f64;
    acc.mean_lift *= inv;
    acc.mean_thrust *= inv;
    acc.mean_balance_x *= inv;
    acc.mean_balance_z *= inv;
    acc.mean_pitch_moment *= inv;
    acc.mean_positive_power *= inv;
    acc.mean_power *= inv;
    acc.mean_fold_power *= inv;
    Ok(acc)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Params;

    #[test]
    fn inertia_averages_out_of_the_balance_force() {
        // In still air the mean balance force of a periodic flap is zero (momentum is
        // periodic); the instantaneous force is not.
        let model = WingBody::new(Params {
            air_density: 1e-12,
            ..Params::default()
        });
        let mount = Mount {
            wind_speed: 0.0,
            pitch: 0.0,
        };
        let cmd = WingCommand {
            frequency_hz: 8.0,
            pitch_phase: 0.0,
            pitch_offset: 0.0,
            twist_ratio: 1.0,
            fold_amplitude: 0.0,
        };
        let c = wingbeat_average(&model, &mount, &cmd, 256).unwrap();
        assert!(c.mean_balance_z.abs() < 1e-9, "{c:?}");
        assert!(c.mean_balance_x.abs() < 1e-9, "{c:?}");
        let l = loads_at_phase(&model, &mount, &cmd, 0.0);
        assert!(l.balance_force[1].abs() > 1e-3);
    }

    #[test]
    fn wind_gives_drag_on_still_wings() {
        let model = WingBody::new(Params::default());
        let mount = Mount {
            wind_speed: 5.0,
            pitch: 0.0,
        };
        let pose = WingPose {
            twist_ratio: 1.0,
            ..WingPose::default()
        };
        let l = loads_at_pose(&model, &mount, &pose);
        // Flat plate at zero incidence: drag only, C_d = d0 − d2.
        let p = model.params();
        let q = 0.5 * p.air_density * 25.0 * p.span * p.chord();
        assert!(
            (l.aero_force[0] + q * (p.drag_coefficient_0 - p.drag_coefficient_2)).abs() < 1e-12
        );
        assert!(l.aero_force[1].abs() < 1e-12);
    }
}

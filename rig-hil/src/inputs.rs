//! BatWingRig.fmu's inputs: BatWing.fmu's five kinematic inputs, with the same names, units
//! and meaning.

use serde::{Deserialize, Serialize};

/// The wing command, SI (Hz, rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// Flapping frequency f (the rig's crank frequency), Hz.
    pub frequency: f64,
    /// Pitch phase Θ_p of the root pitch against the flap, rad.
    pub pitch_phase: f64,
    /// Pitch offset Θ_o of the root pitch, rad.
    pub pitch_offset: f64,
    /// Twist ratio ξ = tip/root pitch.
    pub twist_ratio: f64,
    /// Fold amplitude Σ, rad. The rig's fold is passive, its amplitude fixed by the rig
    /// (`rig_fold_amplitude`): the input is taken and not sent.
    pub fold_amplitude: f64,
}

impl Default for Inputs {
    /// BatWing.fmu's start values of the same inputs (`batwing_fmu::config::default_command`;
    /// a test holds the two equal).
    fn default() -> Self {
        Self {
            frequency: 8.0,
            pitch_phase: 0.0,
            pitch_offset: 0.1,
            twist_ratio: 1.0,
            fold_amplitude: 0.0,
        }
    }
}

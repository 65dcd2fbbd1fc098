//! BatWing.fmu's inputs: the wing command a controller sets and the disturbance the
//! surroundings apply, both settable at any communication point.

use batwing_model::{Disturbance, WingCommand};
use serde::{Deserialize, Serialize};

use crate::error::SimError;

/// Everything a host sets as an input: the wing command and the disturbance (SI units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// Flapping frequency, pitch phase and offset, twist ratio, fold amplitude.
    pub command: WingCommand,
    /// Gust velocity and external force and pitch moment on the body (zero by default).
    pub disturbance: Disturbance,
}

impl Inputs {
    /// Checks what one row of the variable table cannot: the command's and the
    /// disturbance's own checks.
    pub fn validate(&self) -> Result<(), SimError> {
        self.command.validate()?;
        self.disturbance.validate()?;
        Ok(())
    }
}

impl From<WingCommand> for Inputs {
    /// The command with no disturbance.
    fn from(command: WingCommand) -> Self {
        Self {
            command,
            disturbance: Disturbance::NONE,
        }
    }
}

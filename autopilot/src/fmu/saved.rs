//! What a saved FMU state holds of a running autopilot, and its checks.

use batwing_fmi::fmu_state::{finite, refuse};
use batwing_fmi::FmuError;
use serde::{Deserialize, Serialize};

use crate::fmu::config::Config;
use crate::fmu::sim::{Plant, Sim};

/// The evolving part of a [`Sim`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Saved {
    /// Time, s.
    pub time: f64,
    /// End of the last successful communication step, s.
    pub last_successful_time: f64,
    /// The inputs in use.
    pub plant: Plant,
    /// The held command (f Hz, Θ_o rad, Θ_p rad).
    pub command: [f64; 3],
    /// The wrapped phase at the last sample, rad.
    pub last_phase: Option<f64>,
    /// Wingbeat starts acted on.
    pub updates: u64,
}

impl Saved {
    /// The saved part of `sim`.
    pub fn of(sim: &Sim) -> Self {
        Self {
            time: sim.time,
            last_successful_time: sim.last_successful_time,
            plant: sim.plant,
            command: sim.command,
            last_phase: sim.last_phase,
            updates: sim.updates,
        }
    }

    /// The autopilot this state describes, with the settings `config`.
    pub fn restore(&self, config: &Config) -> Sim {
        let mut sim = Sim::new(config, self.plant, self.time);
        sim.last_successful_time = self.last_successful_time;
        sim.command = self.command;
        sim.last_phase = self.last_phase;
        sim.updates = self.updates;
        sim
    }

    /// Checks the held command (finite, frequency ≥ 0) and the last phase (within
    /// [0, 2π)); the error names the field.
    pub fn check(&self) -> Result<(), FmuError> {
        for (name, v) in [
            "command.frequency",
            "command.pitch_offset",
            "command.pitch_phase",
        ]
        .iter()
        .zip(self.command)
        {
            finite(name, v)?;
        }
        if self.command[0] < 0.0 {
            return Err(refuse("command.frequency", "is negative"));
        }
        if let Some(p) = self.last_phase {
            if !(0.0..std::f64::consts::TAU).contains(&p) {
                return Err(refuse(
                    "last_phase",
                    format_args!("{p} rad is not within [0, 2π)"),
                ));
            }
        }
        Ok(())
    }
}

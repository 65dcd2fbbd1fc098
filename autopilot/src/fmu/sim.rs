//! The running autopilot, free of FMI types: it samples the plant's state at its
//! communication points (Co-Simulation) or completed integrator steps (Model Exchange),
//! and when the wingbeat phase has crossed an interval start ψ_k = 2πk/M since the last
//! sample (with M = 1: wrapped past 0) it sets the inputs of that interval from the law and
//! holds them.

use std::f64::consts::TAU;

use crate::law::Law;
use serde::{Deserialize, Serialize};

use crate::fmu::config::Config;

/// What the autopilot reads: the plant's outputs (SI units).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Plant {
    /// Body pitch θ_b, rad.
    pub pitch: f64,
    /// Forward velocity Ẋ, m/s.
    pub vx: f64,
    /// Vertical velocity Ż, m/s.
    pub vz: f64,
    /// Pitch rate θ̇_b, rad/s.
    pub pitch_rate: f64,
    /// Height Z, m.
    pub z: f64,
    /// Wingbeat phase ψ, rad (wrapped to [0, 2π) or not: only its wrap is used).
    pub wingbeat_phase: f64,
}

impl Plant {
    /// The reduced state (θ_b, Ẋ, Ż, θ̇_b, Z).
    pub fn reduced(&self) -> [f64; 5] {
        [self.pitch, self.vx, self.vz, self.pitch_rate, self.z]
    }
}

/// A running autopilot.
#[derive(Debug, Clone, PartialEq)]
pub struct Sim {
    /// The law.
    pub law: Law,
    /// Twist ratio passed on.
    pub twist_ratio: f64,
    /// Fold amplitude passed on, rad.
    pub fold_amplitude: f64,
    /// Time, s.
    pub time: f64,
    /// End of the last successful communication step, s.
    pub last_successful_time: f64,
    /// The inputs in use.
    pub plant: Plant,
    /// The held command (f Hz, Θ_o rad, Θ_p rad).
    pub command: [f64; 3],
    /// The wrapped phase at the last sample, rad (none before the first).
    pub last_phase: Option<f64>,
    /// Wingbeat starts (ψ wrapping past 0) the autopilot has acted on.
    pub updates: u64,
}

impl Sim {
    /// An autopilot at `time` holding the trim command.
    pub fn new(config: &Config, plant: Plant, time: f64) -> Self {
        Self {
            law: config.law,
            twist_ratio: config.twist_ratio,
            fold_amplitude: config.fold_amplitude,
            time,
            last_successful_time: time,
            plant,
            command: config.law.trim_input,
            last_phase: None,
            updates: 0,
        }
    }

    /// Samples the inputs in use: when the phase crossed an interval start ψ_k since the
    /// last sample (it wrapped, or it is in another interval), the state at the crossing
    /// (estimated from this sample) sets the command of interval k.
    pub fn sample(&mut self) {
        let phase = self.plant.wingbeat_phase.rem_euclid(TAU);
        let k = self.law.interval_of(phase);
        if let Some(last) = self.last_phase {
            let wrapped = phase < last;
            if wrapped || k != self.law.interval_of(last) {
                let f = self.command[0].max(f64::MIN_POSITIVE);
                let since = (phase - self.law.interval_start(k)) / (TAU * f);
                let s = self.law.at_crossing(k, &self.plant.reduced(), since);
                self.command = self.law.command(k, &s, &self.command);
                if wrapped {
                    self.updates += 1;
                }
            }
        }
        self.last_phase = Some(phase);
    }

    /// Co-Simulation: samples the inputs at the communication point, then advances `h` s.
    pub fn do_step(&mut self, h: f64) {
        self.sample();
        self.time += h;
        self.last_successful_time = self.time;
    }
}

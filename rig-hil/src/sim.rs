//! The running BatWingRig.fmu instance: its settings and inputs, the link to the armed rig
//! (shared by the framework's copies of the simulation), the map from FMU time to rig
//! time, and the communication step.

use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use batwing_fmi::FmuError;

use crate::config::Config;
use crate::error::RigFault;
use crate::inputs::Inputs;
use crate::link::Link;
use crate::sample::Sample;

/// The armed rig behind an instance, and when its FMU time began.
struct Clock {
    link: Mutex<Link>,
    /// Rig time at the FMU's start time, ns.
    rig_t0_ns: u64,
    /// Wall-clock instant of that rig time, as seen here.
    wall_t0: Instant,
}

/// One instance's simulation: before initialisation a preview without a rig; after it, the
/// armed rig and the latest measurement.
#[derive(Clone)]
pub struct Sim {
    /// The settings.
    pub config: Config,
    /// The inputs in use.
    pub inputs: Inputs,
    /// FMU time, s.
    pub time: f64,
    /// FMU start time, s.
    pub start_time: f64,
    /// End of the last successful communication step, s.
    pub last_successful_time: f64,
    /// The measurement at `time`.
    pub measured: Sample,
    /// How far the newest telemetry was ahead of the step's end when the step returned, s
    /// of rig time.
    pub lag: f64,
    /// The latched fault's code ([`RigFault::code`]), 0 while none.
    pub fault: i32,
    /// Telemetry sequence gaps seen since initialisation.
    pub gaps: u64,
    /// The rig's passive fold amplitude Σ, rad (0 before initialisation).
    pub rig_fold_amplitude: f64,
    /// The rig's tunnel wind speed, m/s (0 before initialisation).
    pub rig_wind_speed: f64,
    clock: Option<Arc<Clock>>,
}

impl std::fmt::Debug for Sim {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Sim")
            .field("time", &self.time)
            .field("inputs", &self.inputs)
            .field("armed", &self.clock.is_some())
            .finish()
    }
}

impl Sim {
    /// The simulation before initialisation: no rig, zero measurements.
    pub fn preview(config: &Config, inputs: Inputs, time: f64) -> Self {
        Self {
            config: config.clone(),
            inputs,
            time,
            start_time: time,
            last_successful_time: time,
            measured: Sample::default(),
            lag: 0.0,
            fault: 0,
            gaps: 0,
            rig_fold_amplitude: 0.0,
            rig_wind_speed: 0.0,
            clock: None,
        }
    }

    /// Opens the session, arms the rig, brings it to `inputs` and starts the FMU's clock
    /// at `time` on the newest sample.
    pub fn start(config: &Config, inputs: Inputs, time: f64) -> Result<(Self, String), FmuError> {
        let mut link = Link::open(config, &inputs)?;
        let rig_t0_ns = link.newest_rig_time_ns().unwrap_or(0);
        let measured = link.sample_at(rig_t0_ns, Instant::now())?;
        let mut sim = Self::preview(config, inputs, time);
        sim.measured = measured;
        sim.rig_fold_amplitude = link.info.fold_amplitude as f64;
        sim.rig_wind_speed = link.info.wind_speed as f64;
        let message = format!(
            "rig {} armed at rig time {:.3} s, crank at {} Hz; wind {} m/s, passive fold {:.4} rad",
            config.rig_id,
            measured.rig_time,
            inputs.frequency,
            link.info.wind_speed,
            link.info.fold_amplitude
        );
        sim.clock = Some(Arc::new(Clock {
            link: Mutex::new(link),
            rig_t0_ns,
            wall_t0: Instant::now(),
        }));
        Ok((sim, message))
    }

    /// The rig time of FMU time `t`, ns: the FMU's seconds are 1/`real_time_factor` rig
    /// seconds.
    fn rig_time_ns(&self, clock: &Clock, t: f64) -> u64 {
        let rig_s = (t - self.start_time).max(0.0) / self.config.real_time_factor;
        clock.rig_t0_ns + (rig_s * 1e9).round() as u64
    }

    /// One communication step of `h` s: sends what changed of the inputs, waits until the
    /// rig's telemetry covers the step's end (at most until that end is due on the wall
    /// clock plus the watchdog period), and takes the measurement there.
    pub fn do_step(&mut self, h: f64) -> Result<(), FmuError> {
        let Some(clock) = self.clock.clone() else {
            return Err(FmuError::Model("the rig is not armed".into()));
        };
        let mut link = clock.link.lock().unwrap_or_else(|p| p.into_inner());
        let end = self.time + h;
        let target = self.rig_time_ns(&clock, end);
        let due = clock.wall_t0 + Duration::from_nanos(target - clock.rig_t0_ns);
        let deadline =
            due.max(Instant::now()) + Duration::from_secs_f64(self.config.watchdog_period);
        let r = link
            .command(&self.config, &self.inputs)
            .and_then(|()| link.sample_at(target, deadline));
        self.gaps = link.gaps;
        match r {
            Ok(s) => {
                self.measured = s;
                let newest = link.newest_rig_time_ns().unwrap_or(target);
                self.lag = newest.saturating_sub(target) as f64 * 1e-9;
                self.time = end;
                self.last_successful_time = end;
                Ok(())
            }
            Err(f) => {
                self.fault = f.code();
                Err(fault_error(f))
            }
        }
    }
}

impl Sim {
    /// fmi2Terminate: stops the motor and disarms the rig, as fmi2FreeInstance would
    /// ([`Link::shut_down`]); the later FreeInstance does not repeat it.
    pub fn terminate(&mut self) {
        if let Some(clock) = &self.clock {
            clock
                .link
                .lock()
                .unwrap_or_else(|p| p.into_inner())
                .shut_down();
        }
    }
}

fn fault_error(f: RigFault) -> FmuError {
    f.into()
}

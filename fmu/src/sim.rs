//! The simulation an FMU instance runs, free of FMI types: its evolving state ([`Sim`]),
//! the co-simulation step and the model-exchange derivatives, the output evaluation. Its
//! settings are [`crate::config`]'s, its wingbeat averages [`crate::wingbeat`]'s.
//! Everything physical is `batwing-model`'s.

use batwing_model::clamped::Mount;
use batwing_model::dynamics::SegmentLoad;
use batwing_model::integrate::{substeps, PoseCache, Surroundings, STATE_LEN};
use batwing_model::trim::trim;
use batwing_model::{FlightState, WingBody};

use crate::config::{BodyMode, Config};
use crate::error::SimError;
use crate::inputs::Inputs;
use crate::wingbeat::Wingbeat;

/// The most RK4 sub-steps one fmi2DoStep may take (≈0.4 µs each: about 0.05 s of work in a
/// release build, a few seconds under a sanitizer): a longer step
/// is refused with fmi2Error before it starts, and the instance stays as it was.
pub const MAX_SUBSTEPS: usize = 100_000;

/// Names of the continuous states in state-vector order, [X, Z, θ_b, Ẋ, Ż, θ̇_b, ψ, ∫P⁺dt].
pub const STATE_NAMES: [&str; STATE_LEN] = [
    "x",
    "z",
    "pitch",
    "vx",
    "vz",
    "pitch_rate",
    "phase",
    "positive_work",
];

/// Names of the state derivatives in state order.
pub const DERIVATIVE_NAMES: [&str; STATE_LEN] = [
    "vx",
    "vz",
    "pitch_rate",
    "ax",
    "az",
    "pitch_accel",
    "phase_rate",
    "positive_power",
];

/// The instantaneous outputs derived from the state and the command.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Outputs {
    /// Total aerodynamic Z force of both wings / weight.
    pub lift: f64,
    /// Total aerodynamic X force of both wings / weight.
    pub thrust: f64,
    /// Z force of the segment at 1/4 semispan (one segment, one wing) / weight.
    pub lift_quarter: f64,
    /// X force of the segment at 1/4 semispan / weight.
    pub thrust_quarter: f64,
    /// eAoA of the segment at 1/4 semispan, rad.
    pub aoa_quarter: f64,
    /// Z force of the segment at 3/4 semispan / weight.
    pub lift_three_quarter: f64,
    /// X force of the segment at 3/4 semispan / weight.
    pub thrust_three_quarter: f64,
    /// eAoA of the segment at 3/4 semispan, rad.
    pub aoa_three_quarter: f64,
    /// Root flapping angle φ_r, rad.
    pub flap: f64,
    /// Root pitch angle θ_r, rad.
    pub pitch: f64,
    /// Fold angle σ, rad.
    pub fold: f64,
    /// Flapping joint torque of both wings τ_φ, N m.
    pub flap_torque: f64,
    /// Instantaneous wing power P_tot, W.
    pub power: f64,
    /// Fold-hinge power, W.
    pub fold_power: f64,
    /// Body accelerations [Ẍ, Z̈, θ̈] (zero when clamped), m/s², rad/s².
    pub body_accel: [f64; 3],
}

/// A running simulation: the model, the time, the integrated state, the inputs, the
/// wingbeat averages and a cache of the outputs.
#[derive(Debug, Clone)]
pub struct Sim {
    /// The model built from the configuration's parameters.
    pub model: WingBody,
    /// Body mode and mount, copied from the configuration.
    pub body_mode: BodyMode,
    /// Mount of the clamped mode.
    pub mount: Mount,
    /// Largest internal step, s.
    pub step_size: f64,
    /// Simulated time, s.
    pub time: f64,
    /// [X, Z, θ_b, Ẋ, Ż, θ̇_b, ψ, ∫P⁺dt].
    pub state: FlightState,
    /// The inputs: the wing command and the disturbance.
    pub inputs: Inputs,
    /// Wingbeat averages.
    pub wingbeat: Wingbeat,
    /// Time and state at the last completed step (model exchange's wingbeat tracking).
    pub last_step: (f64, FlightState),
    /// End time of the last successful communication step, s.
    pub last_successful_time: f64,
    /// Whether the host has called fmi2CompletedIntegratorStep on this simulation (from
    /// then on a read of an average takes in nothing itself; not part of a saved state).
    pub host_completes_steps: bool,
    cache: Option<Outputs>,
    /// The model's pose-only terms at the end of the last sub-step, for the next one.
    pose_cache: PoseCache,
    /// The left wing's blade-element loads of the last output evaluation.
    segments: Vec<SegmentLoad>,
}

/// Which segment sits at a fraction of the semispan: floor(fraction·N), 0-based.
pub fn segment_at(fraction: f64, segments: usize) -> usize {
    ((fraction * segments as f64).floor() as usize).min(segments - 1)
}

impl Sim {
    /// A simulation at time `time` from the configuration, with the inputs `command`; runs
    /// the trim when the configuration asks for it (then the trimmed command replaces the
    /// inputs' command and the body starts on the orbit at ψ = 0, X = Z = 0; the trim is
    /// of still air, whatever the disturbance).
    pub fn start(config: &Config, inputs: Inputs, time: f64) -> Result<Self, SimError> {
        config.check()?;
        let model = WingBody::new(config.params.clone());
        let mut inputs = inputs;
        let mut state = config.initial_state();
        if config.start_on_trim {
            let case = config.trim_case();
            let result = trim(&config.params, &case)?;
            let orbit = result.orbit.ok_or_else(|| {
                SimError::Trim(format!(
                    "no periodic orbit at {} m/s, ξ = {}, Σ = {} rad: {}",
                    case.speed,
                    case.twist_ratio,
                    case.fold_amplitude,
                    result.stop_reason.describe()
                ))
            })?;
            inputs.command = orbit.command;
            if config.body_mode == BodyMode::Free {
                state = orbit.initial_state();
            } else {
                state.wingbeat_phase = 0.0;
            }
        }
        inputs.validate()?;
        Ok(Self::from_parts(config, model, time, state, inputs))
    }

    /// A simulation from given parts, without validation or trim (the inputs and the state
    /// are taken as they are).
    pub fn from_parts(
        config: &Config,
        model: WingBody,
        time: f64,
        state: FlightState,
        inputs: Inputs,
    ) -> Self {
        let segments = model.params().segments;
        Self {
            model,
            body_mode: config.body_mode,
            mount: config.mount,
            step_size: config.step_size,
            time,
            wingbeat: Wingbeat::new(time, &state),
            last_step: (time, state),
            last_successful_time: time,
            host_completes_steps: false,
            state,
            inputs,
            cache: None,
            pose_cache: PoseCache::default(),
            segments: vec![SegmentLoad::default(); segments],
        }
    }

    /// Forgets the cached outputs (after any change of state, time or input).
    pub fn invalidate(&mut self) {
        self.cache = None;
    }

    /// The mount that holds the body in clamped mode (none in free flight).
    fn held(&self) -> Option<&Mount> {
        match self.body_mode {
            BodyMode::Free => None,
            BodyMode::Clamped => Some(&self.mount),
        }
    }

    /// Derivative of [X, Z, θ_b, Ẋ, Ż, θ̇_b, ψ, ∫P⁺dt] at `state`.
    pub fn derivative_at(&self, state: &FlightState) -> [f64; STATE_LEN] {
        let Inputs {
            command,
            disturbance,
        } = &self.inputs;
        match self.held() {
            None => self.model.derivative_disturbed(command, disturbance, state),
            Some(mount) => self
                .model
                .held_derivative_disturbed(command, disturbance, mount, state),
        }
    }

    /// One RK4 sub-step of length `h` (s): the model's own integrator, with the body free
    /// or held on the mount.
    fn substep(&mut self, state: &FlightState, h: f64) -> FlightState {
        let held = self.held().copied();
        let around = Surroundings {
            held: held.as_ref(),
            disturbance: &self.inputs.disturbance,
        };
        self.model.integrate_disturbed(
            &self.inputs.command,
            around,
            state,
            h,
            1,
            &mut self.pose_cache,
        )
    }

    /// Co-simulation step of length `h` (s): the fewest equal sub-steps no longer than the
    /// step size, landing exactly on t + h (the sub-steps of `WingBody::advance(h,
    /// step_size)`), with ψ wrapped by whole wingbeats after each. Refuses a step that would
    /// need more than [`MAX_SUBSTEPS`] (nothing changes). On a non-finite state keeps the
    /// last finite sub-step and returns [`SimError::Diverged`].
    pub fn do_step(&mut self, h: f64) -> Result<(), SimError> {
        let n = substeps(h, self.step_size);
        if n > MAX_SUBSTEPS {
            return Err(SimError::TooManySubsteps {
                step: h,
                step_size: self.step_size,
                needed: n,
                max: MAX_SUBSTEPS,
            });
        }
        let t0 = self.time;
        let weight = self.model.params().weight();
        if n > 0 {
            let hs = h / n as f64;
            let mut s = self.state;
            let mut t = t0;
            for i in 1..=n {
                let mut next = self.substep(&s, hs);
                let t_next = if i == n { t0 + h } else { t0 + hs * i as f64 };
                if !next.is_finite() {
                    self.state = s;
                    self.time = t;
                    self.last_step = (t, s);
                    self.last_successful_time = t;
                    self.invalidate();
                    return Err(SimError::Diverged { time: t });
                }
                self.wingbeat.observe(t, &s, t_next, &next, weight);
                self.wingbeat.wrap(&mut next.wingbeat_phase);
                s = next;
                t = t_next;
            }
            self.state = s;
        }
        self.time = t0 + h;
        self.last_step = (self.time, self.state);
        self.last_successful_time = self.time;
        self.invalidate();
        Ok(())
    }

    /// Model exchange: the host accepted the current (time, state) as a completed step;
    /// updates the wingbeat averages from the previous completed step.
    pub fn completed_integrator_step(&mut self) {
        self.host_completes_steps = true;
        self.take_in();
    }

    /// Updates the wingbeat averages with the move from the last step taken in to the
    /// current (time, state), which becomes the last step.
    fn take_in(&mut self) {
        let (t0, s0) = self.last_step;
        let weight = self.model.params().weight();
        self.wingbeat
            .observe(t0, &s0, self.time, &self.state, weight);
        self.last_step = (self.time, self.state);
    }

    /// The wingbeat averages at the current time and state (W, m/s, s): derived from the
    /// integrated ψ, X and ∫P⁺dt as the tracker last saw them and as they are now. For a
    /// Model Exchange host that has not called fmi2CompletedIntegratorStep, a move of the
    /// time or state since the last read is taken in first, as that call would; in
    /// Co-Simulation a step ends with nothing left to take in.
    pub fn averages(&mut self) -> &Wingbeat {
        if !self.host_completes_steps && self.last_step != (self.time, self.state) {
            self.take_in();
        }
        &self.wingbeat
    }

    /// The outputs at the current time (cached until the state, time or inputs change).
    pub fn outputs(&mut self) -> Outputs {
        if let Some(o) = self.cache {
            return o;
        }
        let o = self.evaluate();
        self.cache = Some(o);
        o
    }

    /// The left wing's blade-element loads at the current time, root to tip (one per
    /// segment; evaluated with the outputs and cached with them).
    pub fn segment_loads(&mut self) -> &[SegmentLoad] {
        self.outputs();
        &self.segments
    }

    /// Blade element `i` of the loads [`Sim::segment_loads`] last evaluated.
    pub fn segment_load(&self, i: usize) -> &SegmentLoad {
        &self.segments[i]
    }

    fn evaluate(&mut self) -> Outputs {
        let params = self.model.params();
        let n = params.segments;
        // In free flight these are the pose terms of the last sub-step's end.
        let Inputs {
            command,
            disturbance,
        } = self.inputs;
        let pose = self
            .pose_cache
            .terms(&self.model, &command, self.state.wingbeat_phase)
            .geometry
            .pose;
        let segs = &mut self.segments[..];
        let weight = params.weight();
        let (q, tq) = (segment_at(0.25, n), segment_at(0.75, n));
        let mut out = Outputs {
            flap: pose.flap,
            pitch: pose.pitch,
            fold: pose.fold,
            ..Outputs::default()
        };
        let (aero_force, flap_torque, power, fold_power, accel) = match self.body_mode {
            BodyMode::Free => {
                // The next DoStep takes this evaluation as its first RK4 stage.
                let ff = self.pose_cache.free_flight_disturbed(
                    &self.model,
                    &command,
                    &disturbance,
                    &self.state,
                    Some(segs),
                );
                (
                    ff.aero_force,
                    ff.flap_torque,
                    ff.power,
                    ff.fold_power,
                    [ff.body_accel[0], ff.body_accel[1], ff.body_accel[2]],
                )
            }
            BodyMode::Clamped => {
                let pose_terms =
                    self.pose_cache
                        .terms(&self.model, &command, self.state.wingbeat_phase);
                let terms = self.model.terms_disturbed(
                    &self.mount.body(),
                    pose_terms,
                    &disturbance,
                    Some(segs),
                );
                let cl = WingBody::solve_clamped(params, &terms, pose.flap_accel);
                (
                    cl.aero_force,
                    cl.flap_torque,
                    cl.power,
                    cl.fold_power,
                    [0.0; 3],
                )
            }
        };
        let segs = &self.segments;
        out.lift = aero_force[1] / weight;
        out.thrust = aero_force[0] / weight;
        out.lift_quarter = segs[q].force.z / weight;
        out.thrust_quarter = segs[q].force.x / weight;
        out.aoa_quarter = segs[q].alpha();
        out.lift_three_quarter = segs[tq].force.z / weight;
        out.thrust_three_quarter = segs[tq].force.x / weight;
        out.aoa_three_quarter = segs[tq].alpha();
        out.flap_torque = flap_torque;
        out.power = power;
        out.fold_power = fold_power;
        out.body_accel = accel;
        out
    }
}

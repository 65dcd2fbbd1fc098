//! The simulation an FMU instance runs, free of FMI types: its settings ([`Config`]), its
//! evolving state ([`Sim`]), the co-simulation step and the model-exchange derivatives, the
//! output evaluation and the wingbeat averages. Everything physical is `batwing-model`'s.

use std::f64::consts::TAU;

use batwing_model::clamped::Mount;
use batwing_model::dynamics::SegmentLoad;
use batwing_model::integrate::{substeps, PoseCache, STATE_LEN};
use batwing_model::{trim::trim, FlightCase};
use batwing_model::{BodyState, FlightState, Params, WingBody, WingCommand};
use serde::{Deserialize, Serialize};

use crate::error::FmuError;
use crate::variables::{variables, Access};

/// The most RK4 sub-steps one fmi2DoStep may take (≈0.4 µs each: about 0.05 s of work in a
/// release build, a few seconds under a sanitizer): a longer step
/// is refused with fmi2Error before it starts, and the instance stays as it was.
pub const MAX_SUBSTEPS: usize = 100_000;

/// How the body moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum BodyMode {
    /// Free longitudinal flight: X, Z, θ_b follow (9).
    Free = 0,
    /// Clamped on a balance in a wind tunnel: the body moves at the wind speed, level at the
    /// mount pitch, and never accelerates.
    Clamped = 1,
}

/// Everything a host may set before initialisation: the model parameters, the initial body
/// state, the numerics, the body mode and the trim request. SI units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Config {
    /// Morphology, aerodynamic constants and trim numerics.
    pub params: Params,
    /// Initial body state in free flight (m, rad, m/s, rad/s).
    pub initial_body: BodyState,
    /// Initial wingbeat phase ψ(0), rad.
    pub initial_phase: f64,
    /// Largest internal RK4 sub-step, s.
    pub step_size: f64,
    /// Free flight or clamped body.
    pub body_mode: BodyMode,
    /// Wind speed (m/s) and mount pitch (rad) of the clamped mode.
    pub mount: Mount,
    /// At initialisation, trim and start on the periodic orbit.
    pub start_on_trim: bool,
    /// Trim: forward speed, m/s.
    pub trim_speed: f64,
    /// Trim: twist ratio ξ.
    pub trim_twist: f64,
    /// Trim: fold amplitude Σ, rad.
    pub trim_fold: f64,
}

impl Default for Config {
    fn default() -> Self {
        Self {
            params: Params::default(),
            initial_body: BodyState {
                vx: 5.0,
                ..BodyState::default()
            },
            initial_phase: 0.0,
            step_size: 1e-3,
            body_mode: BodyMode::Free,
            mount: Mount {
                wind_speed: 5.0,
                pitch: 0.0,
            },
            start_on_trim: false,
            trim_speed: 5.0,
            trim_twist: 1.0,
            trim_fold: 45f64.to_radians(),
        }
    }
}

/// The inputs' start values (the wing command before any trim): f = 8 Hz, Θ_p = 0,
/// Θ_o = 0.1 rad, flat wing, no fold.
pub fn default_command() -> WingCommand {
    WingCommand {
        frequency_hz: 8.0,
        pitch_phase: 0.0,
        pitch_offset: 0.1,
        twist_ratio: 1.0,
        fold_amplitude: 0.0,
    }
}

impl Config {
    /// Checks every setting: each parameter against its row of the variable table (finite,
    /// min/max, whole numbers for Integers; the same check as fmi2SetReal), then what one
    /// row cannot say (the model's cross-checks, such as wing mass below total mass, and
    /// the trim case when `start_on_trim` is set). The error names the field.
    pub fn validate(&self) -> Result<(), FmuError> {
        for v in variables() {
            if let Access::Param { get, .. } = v.access {
                v.check_value(get(self))?;
            }
        }
        self.params.validate()?;
        self.mount.validate()?;
        if self.start_on_trim {
            FlightCase::level(self.trim_speed, self.trim_twist, self.trim_fold).validate()?;
        }
        Ok(())
    }

    /// The state the simulation starts from when no trim is asked for.
    pub fn initial_state(&self) -> FlightState {
        let body = match self.body_mode {
            BodyMode::Free => self.initial_body,
            BodyMode::Clamped => self.mount.body(),
        };
        FlightState {
            body,
            phase: self.initial_phase,
            positive_work: 0.0,
        }
    }
}

/// Mean positive power and cost of transport over the last complete wingbeat, found from the
/// crossings of ψ through multiples of 2π. The boundaries are counted in integers and each
/// observed move costs O(1), however many wingbeats it spans and however large ψ is.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Wingbeat {
    /// (time s, X m, ∫P⁺dt J) at the start of the current wingbeat, once one has started.
    pub start: Option<(f64, f64, f64)>,
    /// Completed wingbeats so far.
    pub completed: u64,
    /// P̄ = ΔW/ΔT over the last complete wingbeat, W (0 before the first).
    pub mean_positive_power: f64,
    /// COT = P̄/(m g U) with U = ΔX/ΔT over the last complete wingbeat (0 before the first,
    /// or when U ≤ 0).
    pub cost_of_transport: f64,
    /// Mean forward speed U over the last complete wingbeat, m/s.
    pub mean_speed: f64,
    /// Duration of the last complete wingbeat, s.
    pub period: f64,
    /// The index k of the boundary 2πk that ψ crosses next.
    pub next: i64,
}

/// Phase tolerance of a wingbeat boundary, rad: ψ integrated over a wingbeat lands within
/// rounding of 2πk, on either side.
pub const PHASE_TOLERANCE: f64 = 1e-9;

/// The index of the first boundary 2πk above `phase` (rad), with a phase within
/// [`PHASE_TOLERANCE`] of a boundary counted as on it (saturating for huge phases).
pub fn next_boundary(phase: f64) -> i64 {
    ((phase + PHASE_TOLERANCE) / TAU).floor() as i64 + 1
}

impl Wingbeat {
    /// A tracker that counts a wingbeat as started when ψ(0) is a multiple of 2π.
    pub fn new(time: f64, state: &FlightState) -> Self {
        let k = (state.phase / TAU).round();
        let on_boundary = (state.phase - TAU * k).abs() <= PHASE_TOLERANCE;
        Self {
            start: on_boundary.then_some((time, state.body.x, state.positive_work)),
            next: next_boundary(state.phase),
            ..Self::default()
        }
    }

    /// Records the move from (t0, s0) to (t1, s1): at every multiple of 2π that ψ reaches
    /// (within [`PHASE_TOLERANCE`]) in the move, interpolates t, X and ∫P⁺dt linearly (ψ is
    /// linear in t within a sub-step) and closes a wingbeat. Only the last two boundaries
    /// of a move can set the averages; the ones before are counted without being visited.
    pub fn observe(&mut self, t0: f64, s0: &FlightState, t1: f64, s1: &FlightState, weight: f64) {
        let (p0, p1) = (s0.phase, s1.phase);
        // Only forward steps count (a NaN phase counts as none).
        if p0.is_nan() || p1.is_nan() || p1 <= p0 {
            return;
        }
        let last = next_boundary(p1) - 1;
        if last < self.next {
            return;
        }
        let at = |k: i64| {
            let a = ((TAU * k as f64 - p0) / (p1 - p0)).clamp(0.0, 1.0);
            (
                t0 + a * (t1 - t0),
                s0.body.x + a * (s1.body.x - s0.body.x),
                s0.positive_work + a * (s1.positive_work - s0.positive_work),
            )
        };
        let first = self.next.max(last - 1);
        if first > self.next {
            // Boundaries next ..= first − 1 fall inside this move: each closes a wingbeat
            // (but the first, when none had started); the averages come from the last two.
            let skipped = first.abs_diff(self.next);
            self.completed = self
                .completed
                .saturating_add(skipped - u64::from(self.start.is_none()));
            self.start = Some(at(first - 1));
        }
        for k in first..=last {
            let (t, x, w) = at(k);
            if let Some((ts, xs, ws)) = self.start {
                let dt = t - ts;
                if dt > 0.0 {
                    self.completed = self.completed.saturating_add(1);
                    self.period = dt;
                    self.mean_positive_power = (w - ws) / dt;
                    self.mean_speed = (x - xs) / dt;
                    self.cost_of_transport = if self.mean_speed > 0.0 {
                        self.mean_positive_power / (weight * self.mean_speed)
                    } else {
                        0.0
                    };
                }
            }
            self.start = Some((t, x, w));
        }
        self.next = last.saturating_add(1);
    }

    /// Wraps `phase` by the whole wingbeats it has passed in this tracker's frame (ψ − 2πm,
    /// m = next − 1), so that the integrated phase stays within a turn of [0, 2π) and keeps
    /// its precision at any time; the tracker's next boundary becomes 2π.
    pub fn wrap(&mut self, phase: &mut f64) {
        let m = self.next - 1;
        if m != 0 {
            *phase -= TAU * m as f64;
            self.next = 1;
        }
    }
}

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
    /// The inputs.
    pub command: WingCommand,
    /// Wingbeat averages.
    pub wingbeat: Wingbeat,
    /// Time and state at the last completed step (model exchange's wingbeat tracking).
    pub last_step: (f64, FlightState),
    /// End time of the last successful communication step, s.
    pub last_successful_time: f64,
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
    /// inputs and the body starts on the orbit at ψ = 0, X = Z = 0).
    pub fn start(config: &Config, command: WingCommand, time: f64) -> Result<Self, FmuError> {
        config.validate()?;
        let model = WingBody::new(config.params.clone());
        let mut command = command;
        let mut state = config.initial_state();
        if config.start_on_trim {
            let case = FlightCase::level(config.trim_speed, config.trim_twist, config.trim_fold);
            let result = trim(&config.params, &case)?;
            let orbit = result.orbit.ok_or_else(|| {
                FmuError::Trim(format!(
                    "no periodic orbit at {} m/s, ξ = {}, Σ = {} rad: {}",
                    case.speed,
                    case.twist_ratio,
                    case.fold_amplitude,
                    result.stop_reason.describe()
                ))
            })?;
            command = orbit.command;
            if config.body_mode == BodyMode::Free {
                state = orbit.initial_state();
            } else {
                state.phase = 0.0;
            }
        }
        command.validate()?;
        Ok(Self::from_parts(config, model, time, state, command))
    }

    /// A simulation from given parts, without validation or trim (the inputs and the state
    /// are taken as they are).
    pub fn from_parts(
        config: &Config,
        model: WingBody,
        time: f64,
        state: FlightState,
        command: WingCommand,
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
            state,
            command,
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
        match self.held() {
            None => self.model.derivative(&self.command, state),
            Some(mount) => self.model.held_derivative(&self.command, mount, state),
        }
    }

    /// One RK4 sub-step of length `h` (s): the model's own integrator, with the body free
    /// or held on the mount.
    fn substep(&mut self, state: &FlightState, h: f64) -> FlightState {
        let held = self.held().copied();
        self.model.integrate_steps_held(
            &self.command,
            held.as_ref(),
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
    /// last finite sub-step and returns [`FmuError::Diverged`].
    pub fn do_step(&mut self, h: f64) -> Result<(), FmuError> {
        let n = substeps(h, self.step_size);
        if n > MAX_SUBSTEPS {
            return Err(FmuError::TooManySubsteps {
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
                    self.last_successful_time = t;
                    self.invalidate();
                    return Err(FmuError::Diverged { time: t });
                }
                self.wingbeat.observe(t, &s, t_next, &next, weight);
                self.wingbeat.wrap(&mut next.phase);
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
        let (t0, s0) = self.last_step;
        let weight = self.model.params().weight();
        self.wingbeat
            .observe(t0, &s0, self.time, &self.state, weight);
        self.last_step = (self.time, self.state);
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

    fn evaluate(&mut self) -> Outputs {
        let params = self.model.params();
        let n = params.segments;
        // In free flight these are the pose terms of the last sub-step's end.
        let pose = self
            .pose_cache
            .terms(&self.model, &self.command, self.state.phase)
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
                let ff = self.pose_cache.free_flight(
                    &self.model,
                    &self.command,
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
                        .terms(&self.model, &self.command, self.state.phase);
                let terms = self
                    .model
                    .terms_at(&self.mount.body(), pose_terms, Some(segs));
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

#[cfg(test)]
mod tests {
    use super::*;

    fn at(phase: f64, x: f64, w: f64) -> FlightState {
        FlightState {
            body: BodyState {
                x,
                ..BodyState::default()
            },
            phase,
            positive_work: w,
        }
    }

    #[test]
    fn a_wingbeat_ending_a_rounding_error_short_of_two_pi_counts() {
        let mut b = Wingbeat::new(0.0, &at(0.0, 0.0, 0.0));
        assert!(b.start.is_some());
        // The last sub-step ends at 2π − 1e-15: the wingbeat is complete there.
        b.observe(
            0.0,
            &at(0.0, 0.0, 0.0),
            0.1,
            &at(TAU - 1e-15, 0.5, 0.2),
            1.0,
        );
        assert_eq!(b.completed, 1);
        assert!((b.mean_positive_power - 2.0).abs() < 1e-9);
        assert!((b.mean_speed - 5.0).abs() < 1e-9);
        // The next sub-step does not count it again.
        b.observe(
            0.1,
            &at(TAU - 1e-15, 0.5, 0.2),
            0.11,
            &at(TAU + 0.5, 0.55, 0.22),
            1.0,
        );
        assert_eq!(b.completed, 1);
        b.observe(
            0.11,
            &at(TAU + 0.5, 0.55, 0.22),
            0.2,
            &at(2.0 * TAU + 1e-15, 1.0, 0.4),
            1.0,
        );
        assert_eq!(b.completed, 2);
        assert!((b.cost_of_transport - b.mean_positive_power / b.mean_speed).abs() < 1e-12);
    }

    #[test]
    fn a_start_off_the_boundary_waits_for_the_first_crossing() {
        let mut b = Wingbeat::new(0.0, &at(1.0, 0.0, 0.0));
        assert!(b.start.is_none());
        b.observe(0.0, &at(1.0, 0.0, 0.0), 0.1, &at(TAU + 0.1, 0.5, 0.2), 1.0);
        assert_eq!(b.completed, 0);
        assert!(b.start.is_some());
    }
}

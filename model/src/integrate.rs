//! Time integration of the free body: classical fixed-step fourth-order Runge–Kutta.
//!
//! Why RK4 with a fixed step: the right-hand side is smooth (the blade-element force is a
//! polynomial in the velocities divided by |w⊥|) and periodic, so a fixed step resolves it
//! uniformly; a fixed number of steps per wingbeat makes the discrete wingbeat map a smooth
//! function of the frequency, which the trim's Newton solves and finite-difference
//! Jacobians need (an adaptive step would switch step counts and make it non-smooth); and
//! the FMU must land exactly on every communication point with sub-steps no larger than
//! its step parameter. The error is O(h⁴): with the default 120 steps per wingbeat the
//! trimmed f_min moves by ≈2e-7 relative when the step is halved (see the trim tests).

use std::f64::consts::TAU;

use serde::{Deserialize, Serialize};

use crate::clamped::Mount;
use crate::disturbance::Disturbance;
use crate::dynamics::{BodyState, FreeFlight, PoseTerms, SegmentLoad, WingBody};
use crate::kinematics::{PhaseTrig, WingCommand, WingPose};

/// Integrated state of a free-flight simulation: the body, the wingbeat phase ψ and the
/// running integrals of P⁺ = max(P_tot, 0) and of the fold-hinge power.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct FlightState {
    /// Body state [X, Z, θ, Ẋ, Ż, θ̇].
    pub body: BodyState,
    /// Wingbeat phase ψ, rad (ψ̇ = 2πf).
    pub wingbeat_phase: f64,
    /// ∫ P⁺ dt since the start, J.
    pub positive_work: f64,
}

/// Number of integrated scalars in a [`FlightState`].
pub const STATE_LEN: usize = 8;

/// Index of the wingbeat phase ψ in [`FlightState::to_array`].
const PHASE_INDEX: usize = 6;

impl FlightState {
    /// The state as an array [X, Z, θ, Ẋ, Ż, θ̇, ψ, ∫P⁺dt].
    pub fn to_array(&self) -> [f64; STATE_LEN] {
        let b = self.body.to_array();
        [
            b[0],
            b[1],
            b[2],
            b[3],
            b[4],
            b[5],
            self.wingbeat_phase,
            self.positive_work,
        ]
    }
    /// The state from an array [X, Z, θ, Ẋ, Ż, θ̇, ψ, ∫P⁺dt].
    pub fn from_array(a: [f64; STATE_LEN]) -> Self {
        Self {
            body: BodyState::from_array([a[0], a[1], a[2], a[3], a[4], a[5]]),
            wingbeat_phase: a[6],
            positive_work: a[7],
        }
    }
    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.to_array().iter().all(|v| v.is_finite())
    }
    /// The wingbeat phase ψ wrapped to [0, 2π), rad (0 at the top of the stroke).
    pub fn wrapped_phase(&self) -> f64 {
        let p = self.wingbeat_phase.rem_euclid(TAU);
        // rem_euclid of a tiny negative phase rounds to 2π itself.
        if p < TAU {
            p
        } else {
            0.0
        }
    }
}

/// What the body flies in besides the command: the mount that holds it (none in free
/// flight) and the disturbance.
#[derive(Debug, Clone, Copy)]
pub struct Surroundings<'a> {
    /// The mount of the clamped mode, or none for free flight.
    pub held: Option<&'a Mount>,
    /// The gust and the external load.
    pub disturbance: &'a Disturbance,
}

impl Surroundings<'_> {
    /// Free flight in still air with no external load.
    pub const FREE: Surroundings<'static> = Surroundings {
        held: None,
        disturbance: &Disturbance::NONE,
    };
}

impl WingBody {
    /// Time derivative of the flight state under command `cmd` (its frequency sets ψ̇).
    pub fn derivative(&self, cmd: &WingCommand, state: &FlightState) -> [f64; STATE_LEN] {
        self.derivative_disturbed(cmd, &Disturbance::NONE, state)
    }

    /// [`WingBody::derivative`] under the disturbance `disturbance`.
    pub fn derivative_disturbed(
        &self,
        cmd: &WingCommand,
        disturbance: &Disturbance,
        state: &FlightState,
    ) -> [f64; STATE_LEN] {
        let pose_terms = self.pose_terms_at(cmd, state.wingbeat_phase);
        self.derivative_at(cmd, disturbance, state, &pose_terms)
    }

    /// The pose-only terms at phase ψ = `phase` (rad) under command `cmd`.
    pub fn pose_terms_at(&self, cmd: &WingCommand, phase: f64) -> PoseTerms {
        let trig = PhaseTrig::at(phase, libm::sincos(cmd.pitch_phase));
        let mut terms = PoseTerms::default();
        self.fill_pose_terms(cmd, &trig, &mut terms);
        terms
    }

    /// The pose-only terms at the phase whose sines and cosines are `trig`, written into
    /// `out`.
    #[inline]
    fn fill_pose_terms(&self, cmd: &WingCommand, trig: &PhaseTrig, out: &mut PoseTerms) {
        let pose = WingPose::from_trig(self.params(), cmd, trig, TAU * cmd.frequency_hz);
        self.pose_terms_into(&pose, out);
    }

    /// [`WingBody::derivative_disturbed`] with the pose-only terms at the state's phase
    /// precomputed.
    fn derivative_at(
        &self,
        cmd: &WingCommand,
        disturbance: &Disturbance,
        state: &FlightState,
        pose_terms: &PoseTerms,
    ) -> [f64; STATE_LEN] {
        let ff = self.free_flight_disturbed(&state.body, pose_terms, disturbance);
        derivative_from(cmd, state, &ff)
    }

    /// Time derivative of the flight state with the body held on `mount` (the clamped
    /// mode): Ẋ = U, the rest of the body fixed, ψ̇ = 2πf, and P⁺ of the clamped wing.
    pub fn held_derivative(
        &self,
        cmd: &WingCommand,
        mount: &Mount,
        state: &FlightState,
    ) -> [f64; STATE_LEN] {
        self.held_derivative_disturbed(cmd, &Disturbance::NONE, mount, state)
    }

    /// [`WingBody::held_derivative`] under the disturbance `disturbance` (the gust reaches
    /// the wings; the mount takes the external load).
    pub fn held_derivative_disturbed(
        &self,
        cmd: &WingCommand,
        disturbance: &Disturbance,
        mount: &Mount,
        state: &FlightState,
    ) -> [f64; STATE_LEN] {
        let pose_terms = self.pose_terms_at(cmd, state.wingbeat_phase);
        self.held_derivative_at(cmd, disturbance, mount, &pose_terms)
    }

    /// [`WingBody::held_derivative_disturbed`] with the pose-only terms at the state's
    /// phase given.
    fn held_derivative_at(
        &self,
        cmd: &WingCommand,
        disturbance: &Disturbance,
        mount: &Mount,
        pose_terms: &PoseTerms,
    ) -> [f64; STATE_LEN] {
        let terms = self.terms_disturbed(&mount.body(), pose_terms, disturbance, None);
        let loads = Self::solve_clamped(self.params(), &terms, pose_terms.geometry.pose.flap_accel);
        [
            mount.wind_speed,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            TAU * cmd.frequency_hz,
            loads.power.max(0.0),
        ]
    }

    /// One classical RK4 step of length `h` (s).
    pub fn rk4_step(&self, cmd: &WingCommand, state: &FlightState, h: f64) -> FlightState {
        self.integrate_steps(cmd, state, h, 1)
    }

    /// One RK4 step with the pose-only terms of its start, middle and end phases given
    /// (ψ, ψ + ½hψ̇ and ψ + hψ̇). The phase rate ψ̇ = 2πf is constant over the step, so
    /// the two middle stages share one phase and one pose, and the phase is advanced
    /// exactly as ψ + hψ̇, which is bit for bit the phase of the last stage: its pose terms
    /// are the next step's first. With `around.held` the body is held on that mount (the
    /// clamped mode's right-hand side), else it flies free.
    fn rk4_step_on(
        &self,
        cmd: &WingCommand,
        state: &FlightState,
        h: f64,
        [start, middle, end]: [&PoseTerms; 3],
        first_stage: Option<&[f64; STATE_LEN]>,
        around: Surroundings<'_>,
    ) -> FlightState {
        let d = around.disturbance;
        let held = around.held;
        let derivative = |s: &FlightState, pose: &PoseTerms| match held {
            None => self.derivative_at(cmd, d, s, pose),
            Some(mount) => self.held_derivative_at(cmd, d, mount, pose),
        };
        let y0 = state.to_array();
        let add = |k: &[f64; STATE_LEN], a: f64| {
            let mut y = y0;
            for (yi, ki) in y.iter_mut().zip(k) {
                *yi += a * ki;
            }
            FlightState::from_array(y)
        };
        let k1 = match (first_stage, held) {
            (Some(k1), None) => *k1,
            _ => derivative(state, start),
        };
        let s2 = add(&k1, 0.5 * h);
        let k2 = derivative(&s2, middle);
        let s3 = add(&k2, 0.5 * h);
        debug_assert_eq!(s3.wingbeat_phase, s2.wingbeat_phase);
        let k3 = derivative(&s3, middle);
        let s4 = add(&k3, h);
        let k4 = derivative(&s4, end);
        let mut y = y0;
        for i in 0..STATE_LEN {
            y[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
        y[PHASE_INDEX] = s4.wingbeat_phase;
        FlightState::from_array(y)
    }

    /// The pose-only terms along `steps` RK4 steps of length `h` (s) from phase `phase`
    /// (rad) under `cmd`. They depend on the phase only, which moves as ψ + hψ̇ whatever
    /// the body does, so integrations from different body states at the same start phase
    /// share them (the trim's finite differences in the node states).
    pub fn pose_track(&self, cmd: &WingCommand, phase: f64, h: f64, steps: usize) -> PoseTrack {
        let mut slots = PoseSlots::new(self, cmd, phase);
        let mut poses = Vec::with_capacity(2 * steps + 1);
        poses.push(slots.ends[0]);
        for _ in 0..steps {
            slots.advance_poses(self, h);
            poses.push(slots.middle);
            poses.push(slots.ends[slots.start]);
        }
        PoseTrack {
            command: *cmd,
            phase,
            h,
            poses,
        }
    }

    /// Integrates along `track` from `state` (whose phase must be the track's start):
    /// the same result as [`WingBody::integrate_steps`], bit for bit.
    pub fn integrate_on_track(&self, state: &FlightState, track: &PoseTrack) -> FlightState {
        assert_eq!(
            state.wingbeat_phase.to_bits(),
            track.phase.to_bits(),
            "the state starts at the track's phase"
        );
        let mut s = *state;
        for step in track.poses[..].windows(3).step_by(2) {
            let poses = [&step[0], &step[1], &step[2]];
            s = self.rk4_step_on(&track.command, &s, track.h, poses, None, Surroundings::FREE);
        }
        s
    }

    /// Integrates `steps` equal RK4 steps of length `h` (s).
    pub fn integrate_steps(
        &self,
        cmd: &WingCommand,
        state: &FlightState,
        h: f64,
        steps: usize,
    ) -> FlightState {
        self.integrate_steps_cached(cmd, state, h, steps, &mut PoseCache::default())
    }

    /// [`WingBody::integrate_steps`] that takes the first pose-only terms from `cache`
    /// when they were made for this command and phase, and leaves the last ones there:
    /// a caller that steps on (the FMU, one call per communication step) evaluates no
    /// pose twice. The result is the same, bit for bit.
    pub fn integrate_steps_cached(
        &self,
        cmd: &WingCommand,
        state: &FlightState,
        h: f64,
        steps: usize,
        cache: &mut PoseCache,
    ) -> FlightState {
        self.integrate_steps_held(cmd, None, state, h, steps, cache)
    }

    /// [`WingBody::integrate_steps_cached`] with the body held on `held` when given (the
    /// clamped mode: the same RK4 on the clamped right-hand side), free otherwise.
    pub fn integrate_steps_held(
        &self,
        cmd: &WingCommand,
        held: Option<&Mount>,
        state: &FlightState,
        h: f64,
        steps: usize,
        cache: &mut PoseCache,
    ) -> FlightState {
        let around = Surroundings {
            held,
            disturbance: &Disturbance::NONE,
        };
        self.integrate_disturbed(cmd, around, state, h, steps, cache)
    }

    /// [`WingBody::integrate_steps_held`] in the surroundings `around` (a mount or free
    /// flight, and a disturbance held over the steps): what the FMU's DoStep runs.
    pub fn integrate_disturbed(
        &self,
        cmd: &WingCommand,
        around: Surroundings<'_>,
        state: &FlightState,
        h: f64,
        steps: usize,
        cache: &mut PoseCache,
    ) -> FlightState {
        let slots = cache.slots_at(self, cmd, state.wingbeat_phase);
        let mut s = *state;
        for _ in 0..steps {
            s = slots.step(self, &s, h, around);
        }
        s
    }

    /// Advances by `duration` (s) in the fewest equal RK4 sub-steps no longer than
    /// `max_step` (s), landing exactly on the end time.
    pub fn advance(
        &self,
        cmd: &WingCommand,
        state: &FlightState,
        duration: f64,
        max_step: f64,
    ) -> FlightState {
        self.advance_cached(cmd, state, duration, max_step, &mut PoseCache::default())
    }

    /// [`WingBody::advance`] with a [`PoseCache`] carried from call to call: this is what
    /// the FMU's DoStep runs.
    pub fn advance_cached(
        &self,
        cmd: &WingCommand,
        state: &FlightState,
        duration: f64,
        max_step: f64,
        cache: &mut PoseCache,
    ) -> FlightState {
        let steps = substeps(duration, max_step);
        if steps == 0 {
            return *state;
        }
        self.integrate_steps_cached(cmd, state, duration / steps as f64, steps, cache)
    }
}

/// The time derivative of `state` under `cmd` from its free-flight solution `ff`.
#[inline]
fn derivative_from(cmd: &WingCommand, state: &FlightState, ff: &FreeFlight) -> [f64; STATE_LEN] {
    let b = &state.body;
    [
        b.vx,
        b.vz,
        b.pitch_rate,
        ff.body_accel[0],
        ff.body_accel[1],
        ff.body_accel[2],
        TAU * cmd.frequency_hz,
        ff.power.max(0.0),
    ]
}

/// The pose-only terms of a run of RK4 steps: start, middle and end of each step.
#[derive(Debug, Clone)]
pub struct PoseTrack {
    command: WingCommand,
    phase: f64,
    h: f64,
    poses: Vec<PoseTerms>,
}

/// The pose-only terms at the end of the last integration, with the command and phase
/// they were made for, and the buffers an RK4 step fills in place (no pose-only terms
/// are copied from step to step). They are a pure function of (parameters, command,
/// phase), so a hit (the same command and the same phase, bit for bit, on the same model)
/// changes no result.
#[derive(Debug, Clone, Default)]
pub struct PoseCache {
    slots: Option<Box<PoseSlots>>,
}

/// The pose-only terms of one RK4 step: its start and end (which become the next step's
/// start) and its middle.
#[derive(Debug, Clone)]
struct PoseSlots {
    /// The command all three were made for.
    command: WingCommand,
    /// (sin Θ_p, cos Θ_p) of the command.
    pitch_phase: (f64, f64),
    /// Phase ψ of `ends[start]`, rad.
    phase: f64,
    /// The start of the next step (`ends[start]`) and the buffer its end goes to.
    ends: [PoseTerms; 2],
    /// The sines and cosines of the phases of `ends`.
    trig: [PhaseTrig; 2],
    /// The middle phase's terms.
    middle: PoseTerms,
    /// Which of `ends` is the start.
    start: usize,
    /// The last half step ½hψ̇ (rad) and its (sin, cos).
    half_step: (f64, (f64, f64)),
    /// A state at the start phase, the disturbance and its time derivative, when the
    /// outputs were evaluated there: the next free-flight step from that state under that
    /// disturbance takes it as its first stage.
    first_stage: Option<(FlightState, Disturbance, [f64; STATE_LEN])>,
}

impl PoseSlots {
    /// Slots that start at `phase` (rad) under `cmd`.
    fn new(model: &WingBody, cmd: &WingCommand, phase: f64) -> Self {
        let pitch_phase = libm::sincos(cmd.pitch_phase);
        let trig = PhaseTrig::at(phase, pitch_phase);
        let mut terms = PoseTerms::default();
        model.fill_pose_terms(cmd, &trig, &mut terms);
        Self {
            command: *cmd,
            pitch_phase,
            phase,
            ends: [terms; 2],
            trig: [trig; 2],
            middle: terms,
            start: 0,
            half_step: (0.0, (0.0, 1.0)),
            first_stage: None,
        }
    }

    /// Fills the middle and end pose-only terms of an RK4 step of length `h` (s) from
    /// `self.phase` and makes the end the next start.
    ///
    /// The middle phase ψ + ½hψ̇ is reached by rotating the start's (sin, cos) by the
    /// half step's; the end phase ψ + hψ̇ (the phase the RK4 step lands on, bit for bit)
    /// is evaluated from itself, so the start of every step is a function of its phase
    /// alone.
    #[inline]
    fn advance_poses(&mut self, model: &WingBody, h: f64) {
        let cmd = self.command;
        let rate = TAU * cmd.frequency_hz;
        let half = 0.5 * h * rate;
        if half.to_bits() != self.half_step.0.to_bits() {
            self.half_step = (half, libm::sincos(half));
        }
        let end = 1 - self.start;
        let middle = self.trig[self.start].advanced(self.half_step.1);
        model.fill_pose_terms(&cmd, &middle, &mut self.middle);
        self.phase += h * rate;
        self.trig[end] = PhaseTrig::at(self.phase, self.pitch_phase);
        model.fill_pose_terms(&cmd, &self.trig[end], &mut self.ends[end]);
        self.start = end;
    }

    /// One RK4 step from `state`, whose phase is `self.phase`, under `self.command`.
    #[inline]
    fn step(
        &mut self,
        model: &WingBody,
        state: &FlightState,
        h: f64,
        around: Surroundings<'_>,
    ) -> FlightState {
        debug_assert_eq!(state.wingbeat_phase.to_bits(), self.phase.to_bits());
        let start = self.start;
        let first_stage = match self.first_stage.take() {
            Some((at, d, k1)) if same_bits(&at, state) && d == *around.disturbance => Some(k1),
            _ => None,
        };
        self.advance_poses(model, h);
        let next = model.rk4_step_on(
            &self.command,
            state,
            h,
            [&self.ends[start], &self.middle, &self.ends[self.start]],
            first_stage.as_ref(),
            around,
        );
        debug_assert_eq!(next.wingbeat_phase.to_bits(), self.phase.to_bits());
        next
    }
}

impl PoseCache {
    /// The pose-only terms of `model` at phase `phase` (rad) under `cmd`: the cached ones
    /// when they match, else freshly evaluated (and kept).
    pub fn terms(&mut self, model: &WingBody, cmd: &WingCommand, phase: f64) -> &PoseTerms {
        let slots = self.slots_at(model, cmd, phase);
        &slots.ends[slots.start]
    }

    /// Free flight at `state` under `cmd`, with the load on each blade element of the left
    /// wing written to `segments` if given (the FMU's outputs). The pose-only terms come
    /// from the cache, and the time derivative this gives is kept: the next step from
    /// `state` takes it as its first stage instead of evaluating it again (the same
    /// numbers, bit for bit).
    pub fn free_flight(
        &mut self,
        model: &WingBody,
        cmd: &WingCommand,
        state: &FlightState,
        segments: Option<&mut [SegmentLoad]>,
    ) -> FreeFlight {
        self.free_flight_disturbed(model, cmd, &Disturbance::NONE, state, segments)
    }

    /// [`PoseCache::free_flight`] under the disturbance `disturbance` (kept with the first
    /// stage: a step under another disturbance evaluates its own).
    pub fn free_flight_disturbed(
        &mut self,
        model: &WingBody,
        cmd: &WingCommand,
        disturbance: &Disturbance,
        state: &FlightState,
        segments: Option<&mut [SegmentLoad]>,
    ) -> FreeFlight {
        let slots = self.slots_at(model, cmd, state.wingbeat_phase);
        let pose_terms = &slots.ends[slots.start];
        let terms = model.terms_disturbed(&state.body, pose_terms, disturbance, segments);
        let ff = WingBody::solve_free(&terms, pose_terms.geometry.pose.flap_accel);
        let k1 = derivative_from(cmd, state, &ff);
        slots.first_stage = Some((*state, *disturbance, k1));
        ff
    }

    /// The slots whose start is the pose at `phase` under `cmd`, filled if they are not.
    fn slots_at(&mut self, model: &WingBody, cmd: &WingCommand, phase: f64) -> &mut PoseSlots {
        let slots = self
            .slots
            .get_or_insert_with(|| Box::new(PoseSlots::new(model, cmd, phase)));
        if slots.command != *cmd {
            slots.command = *cmd;
            slots.pitch_phase = libm::sincos(cmd.pitch_phase);
        } else if slots.phase.to_bits() == phase.to_bits() {
            return slots;
        }
        let start = slots.start;
        slots.first_stage = None;
        slots.trig[start] = PhaseTrig::at(phase, slots.pitch_phase);
        model.fill_pose_terms(cmd, &slots.trig[start], &mut slots.ends[start]);
        slots.phase = phase;
        slots
    }
}

/// True when two states are the same, bit for bit.
fn same_bits(a: &FlightState, b: &FlightState) -> bool {
    a.to_array()
        .iter()
        .zip(b.to_array())
        .all(|(x, y)| x.to_bits() == y.to_bits())
}

/// The fewest equal sub-steps no longer than `max_step` that cover `duration` (0 for none).
pub fn substeps(duration: f64, max_step: f64) -> usize {
    if duration <= 0.0 {
        return 0;
    }
    // A relative tolerance keeps 1e-3/1e-4 from becoming 11 steps through rounding.
    let ratio = duration / max_step;
    if ratio <= 1.0 {
        return 1;
    }
    let n = (ratio * (1.0 - 1e-12)).ceil();
    n.max(1.0) as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::params::Params;

    /// A twisted, folding wing at 9 Hz on a body at 5 m/s, starting mid-wingbeat.
    fn flapping_case() -> (WingBody, WingCommand, FlightState) {
        let cmd = WingCommand {
            frequency_hz: 9.0,
            pitch_phase: 0.4,
            pitch_offset: 0.2,
            twist_ratio: 2.0,
            fold_amplitude: 0.8,
        };
        let mut start = FlightState::default();
        start.body.vx = 5.0;
        start.wingbeat_phase = 1.3;
        (WingBody::new(Params::default()), cmd, start)
    }

    #[test]
    fn a_pose_track_and_a_pose_cache_change_no_result() {
        let (model, cmd, start) = flapping_case();
        let h = 1.0 / (9.0 * 120.0);
        let plain = model.integrate_steps(&cmd, &start, h, 30);
        let track = model.pose_track(&cmd, start.wingbeat_phase, h, 30);
        assert_eq!(model.integrate_on_track(&start, &track), plain);
        // One step at a time through a cache equals one call.
        let mut cache = PoseCache::default();
        let mut s = start;
        for _ in 0..30 {
            s = model.advance_cached(&cmd, &s, h, h, &mut cache);
        }
        assert_eq!(s, plain);
        // Another body state on the same track.
        let mut other = start;
        other.body.pitch_rate = 3.0;
        assert_eq!(
            model.integrate_on_track(&other, &track),
            model.integrate_steps(&cmd, &other, h, 30)
        );
    }

    #[test]
    fn a_first_stage_from_the_outputs_changes_no_result() {
        let (model, cmd, start) = flapping_case();
        let h = 1e-3;
        let plain = model.integrate_steps(&cmd, &start, h, 20);
        let mut cache = PoseCache::default();
        let mut segments = [SegmentLoad::default(); 10];
        let mut s = start;
        for k in 0..20 {
            // Outputs at every other step, with and without the segment loads.
            let segs = (k % 4 == 0).then_some(&mut segments[..]);
            if k % 2 == 0 {
                let ff = cache.free_flight(&model, &cmd, &s, segs);
                assert!(ff.power.is_finite());
            }
            s = model.advance_cached(&cmd, &s, h, h, &mut cache);
        }
        assert!(same_bits(&s, &plain));
        // A kept first stage is not used for another state at the same phase.
        let mut cache = PoseCache::default();
        cache.free_flight(&model, &cmd, &start, None);
        let mut other = start;
        other.body.pitch_rate = 2.0;
        assert!(same_bits(
            &model.advance_cached(&cmd, &other, h, h, &mut cache),
            &model.integrate_steps(&cmd, &other, h, 1)
        ));
    }

    #[test]
    fn substeps_land_on_the_end() {
        assert_eq!(substeps(1e-3, 1e-4), 10);
        assert_eq!(substeps(1e-3, 3e-4), 4);
        assert_eq!(substeps(0.0, 1e-4), 0);
        assert_eq!(substeps(1e-5, 1e-4), 1);
    }
}

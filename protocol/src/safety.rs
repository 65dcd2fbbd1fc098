//! The rig's safety logic as a pure state machine, separate from all I/O: the contract a
//! rig controller (this virtual rig, or the real one's firmware) must meet.
//!
//! - Disarmed → (arm) → Armed → (motor command above 0 Hz) → Running → (stop) → Armed.
//! - Motor and servo commands are refused while not armed.
//! - Out-of-range commands are refused with the reason, never clamped: frequency outside
//!   0…[`Limits::max_frequency_hz`], ramp outside (0, [`Limits::max_ramp_hz_per_s`]],
//!   servo waveform beyond the travel, twist ratio outside 0…[`Limits::max_twist_ratio`],
//!   any NaN or infinity.
//! - No valid heartbeat or command for [`Limits::watchdog_ns`] while armed: the motor
//!   ramps down at [`Limits::safe_ramp_hz_per_s`], the servo centres, the rig disarms and
//!   reports the trip (flag and counter), until the next arm.
//! - The watchdog measures the link, not the controller's scheduler: a controller that could
//!   not listen (its own loop stalled) excuses that time ([`Safety::excuse`]), at most
//!   [`MAX_EXCUSED_NS`] between two contacts, and hands every message it already received to
//!   [`Safety::handle`] before it calls [`Safety::tick`].
//! - E-stop: the drive brakes at once, the state latches in EStopped and every command but
//!   a reset is refused; a reset returns to Disarmed.
//! - One owner per flight: an arm of the free rig makes its sender ([`OwnerId`]) the owner
//!   until the rig is Disarmed again (disarm, watchdog trip, or a reset of the e-stop).
//!   Arming, motion, heartbeats and disarm from anyone else are refused with
//!   [`RejectReason::NotOwner`] naming the owner, and counted ([`Safety::foreign`]).
//!   An e-stop Stop is taken from every sender (who may send one is the network's access
//!   control); a Reset is taken from the owner or an operator, and recorded with its sender
//!   ([`Safety::last_release`]).
//! - The owner's sequence numbers must rise on every key: a number at or below the last one
//!   taken from the owner on that key is refused ([`RejectReason::StaleSeq`], counted in
//!   [`Safety::stale_seq`]) as a reordering. Every arming of the free rig starts fresh
//!   tracking (a restarted controller counts from 0 again); replays across flights and
//!   restarts are refused before they get here, by the signature's rising stamp
//!   ([`crate::auth`]). Resets from operators and Stops are not tracked (several operators
//!   share the e-stop key).
//! - Every input handed to [`Safety::handle`] has passed the signature check (an e-stop
//!   Stop may come unsigned): the sender it names is proven.
//!
//! Times are in ns of the rig's monotonic clock.

use crate::{
    ArmCommand, CommandKind, EStop, EStopAction, Field, Heartbeat, MotorCommand, OwnerId,
    RejectReason, Rejection, Release, RigState, ServoCommand,
};

/// Most stall time [`Safety::excuse`] forgives between two valid contacts, ns (1 s): a
/// controller whose loop keeps stalling still trips its watchdog.
pub const MAX_EXCUSED_NS: u64 = 1_000_000_000;

/// The rig's limits. Angles in rad, frequencies in Hz, ramps in Hz/s, times in ns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Largest accepted target frequency, Hz.
    pub max_frequency_hz: f32,
    /// Steepest accepted ramp, Hz/s.
    pub max_ramp_hz_per_s: f32,
    /// Servo travel: |Θ_o| + Θ_r must stay within ± this, rad.
    pub servo_travel: f32,
    /// Largest accepted twist ratio ξ.
    pub max_twist_ratio: f32,
    /// Watchdog time, ns.
    pub watchdog_ns: u64,
    /// Ramp of a watchdog or disarm stop, Hz/s.
    pub safe_ramp_hz_per_s: f32,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            max_frequency_hz: 20.0,
            max_ramp_hz_per_s: 50.0,
            servo_travel: 60f32.to_radians(),
            max_twist_ratio: 4.0,
            watchdog_ns: 100_000_000,
            safe_ramp_hz_per_s: 400.0,
        }
    }
}

/// The servo waveform θ_r(ψ) = −Θ_r sin(ψ + Θ_p) + Θ_o with twist ratio ξ (rad).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ServoWave {
    /// Θ_r, rad.
    pub pitch_amplitude: f32,
    /// Θ_p, rad.
    pub pitch_phase: f32,
    /// Θ_o, rad.
    pub pitch_offset: f32,
    /// ξ.
    pub twist_ratio: f32,
}

impl ServoWave {
    /// The centred servo: zero pitch, flat wing (ξ = 1).
    pub const CENTRED: ServoWave = ServoWave {
        pitch_amplitude: 0.0,
        pitch_phase: 0.0,
        pitch_offset: 0.0,
        twist_ratio: 1.0,
    };
}

/// What the drive and the servo are told to do.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setpoints {
    /// Motor frequency target, Hz.
    pub motor_frequency_hz: f32,
    /// Ramp of the motor set point towards the target, Hz/s.
    pub ramp_hz_per_s: f32,
    /// Servo waveform.
    pub servo: ServoWave,
    /// Brake at once (e-stop): the speed loop is overridden.
    pub brake: bool,
}

impl Setpoints {
    /// Everything stopped: target 0 Hz at `ramp`, servo centred.
    pub fn safe(ramp: f32) -> Self {
        Self {
            motor_frequency_hz: 0.0,
            ramp_hz_per_s: ramp,
            servo: ServoWave::CENTRED,
            brake: false,
        }
    }
}

/// An incoming message the state machine acts on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Input {
    /// Motor command.
    Motor(MotorCommand),
    /// Servo command.
    Servo(ServoCommand),
    /// Arm/disarm.
    Arm(ArmCommand),
    /// E-stop or reset.
    EStop(EStop),
    /// Heartbeat.
    Heartbeat(Heartbeat),
}

impl Input {
    /// Kind and sequence number.
    pub fn kind_seq(&self) -> (CommandKind, u32) {
        match self {
            Input::Motor(c) => (CommandKind::Motor, c.seq),
            Input::Servo(c) => (CommandKind::Servo, c.seq),
            Input::Arm(c) => (CommandKind::Arm, c.seq),
            Input::EStop(c) => (CommandKind::EStop, c.seq),
            Input::Heartbeat(c) => (CommandKind::Heartbeat, c.seq),
        }
    }

    /// The sender the message names.
    pub fn owner(&self) -> OwnerId {
        match self {
            Input::Motor(c) => c.owner,
            Input::Servo(c) => c.owner,
            Input::Arm(c) => c.owner,
            Input::EStop(c) => c.owner,
            Input::Heartbeat(c) => c.owner,
        }
    }
}

/// The owner's sequence numbers on one key: they must rise; skipped numbers are counted.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SeqTracker {
    last: Option<u32>,
}

impl SeqTracker {
    /// Takes `seq` when it is above the last one taken: `Ok(numbers skipped before it)`;
    /// `Err(last)` for a stale number, which is not taken.
    pub fn take(&mut self, seq: u32) -> Result<u32, u32> {
        match self.last {
            Some(l) if seq <= l => Err(l),
            Some(l) => {
                self.last = Some(seq);
                Ok(seq - l - 1)
            }
            None => {
                self.last = Some(seq);
                Ok(0)
            }
        }
    }
}

/// The safety state machine.
#[derive(Debug, Clone)]
pub struct Safety {
    limits: Limits,
    state: RigState,
    setpoints: Setpoints,
    last_contact_ns: u64,
    /// Stall time excused since the last contact, ns.
    excused_ns: u64,
    watchdog_tripped: bool,
    /// Watchdog trips since start.
    pub watchdog_trips: u32,
    /// Commands accepted since start.
    pub accepted: u32,
    /// Commands refused since start.
    pub rejected: u32,
    /// Last refusal.
    pub last_rejection: Option<Rejection>,
    /// Missing sequence numbers on the owner's command and heartbeat keys.
    pub sequence_gaps: u32,
    /// Commands refused because another controller owns the rig.
    pub foreign: u32,
    /// The owner's commands refused for a stale sequence number.
    pub stale_seq: u32,
    /// The last release of the e-stop.
    pub last_release: Option<Release>,
    owner: Option<OwnerId>,
    /// Whose sequence numbers `trackers` hold.
    tracked: Option<OwnerId>,
    trackers: [SeqTracker; 5],
    revision: u64,
}

impl Safety {
    /// A rig that starts Disarmed at time `now_ns`.
    pub fn new(limits: Limits, now_ns: u64) -> Self {
        Self {
            limits,
            state: RigState::Disarmed,
            setpoints: Setpoints::safe(limits.safe_ramp_hz_per_s),
            last_contact_ns: now_ns,
            excused_ns: 0,
            watchdog_tripped: false,
            watchdog_trips: 0,
            accepted: 0,
            rejected: 0,
            last_rejection: None,
            sequence_gaps: 0,
            foreign: 0,
            stale_seq: 0,
            last_release: None,
            owner: None,
            tracked: None,
            trackers: [SeqTracker::default(); 5],
            revision: 0,
        }
    }

    /// The limits.
    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    /// Current state.
    pub fn state(&self) -> RigState {
        self.state
    }

    /// Current set points for the drive and the servo.
    pub fn setpoints(&self) -> &Setpoints {
        &self.setpoints
    }

    /// The controller that owns the rig (None: free).
    pub fn owner(&self) -> Option<OwnerId> {
        self.owner
    }

    /// Rig time of the last valid heartbeat or command, ns.
    pub fn last_contact_ns(&self) -> u64 {
        self.last_contact_ns
    }

    /// True when the watchdog tripped since the last arm.
    pub fn watchdog_tripped(&self) -> bool {
        self.watchdog_tripped
    }

    /// Increases on every change a status should report (state, counters, rejection).
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// Acts on one decoded message received at `now_ns`. `Err` carries the reason of a
    /// refusal (also kept in [`Safety::last_rejection`]).
    pub fn handle(&mut self, now_ns: u64, input: Input) -> Result<(), RejectReason> {
        let (kind, seq) = input.kind_seq();
        self.revision += 1;
        let result = self
            .latch(input)
            .and_then(|()| self.admit(input))
            .and_then(|()| self.apply(now_ns, input));
        match result {
            Ok(()) => {
                self.accepted += 1;
                self.last_contact_ns = now_ns;
                self.excused_ns = 0;
            }
            Err(reason) => {
                self.rejected += 1;
                match reason {
                    RejectReason::NotOwner(_) => self.foreign += 1,
                    RejectReason::StaleSeq { .. } => self.stale_seq += 1,
                    _ => {}
                }
                self.last_rejection = Some(Rejection {
                    kind,
                    by: input.owner(),
                    seq,
                    reason,
                    rig_time_ns: now_ns,
                });
            }
        }
        result
    }

    /// While the e-stop is latched only e-stop messages and heartbeats get further.
    fn latch(&self, input: Input) -> Result<(), RejectReason> {
        match (self.state, input) {
            (RigState::EStopped, Input::EStop(_) | Input::Heartbeat(_)) => Ok(()),
            (RigState::EStopped, _) => Err(RejectReason::EStopLatched),
            _ => Ok(()),
        }
    }

    /// The ownership and sequence gate: the e-stop is everyone's (the owner's resets are
    /// sequence-checked); everything else of an owned rig must come from its owner. The
    /// last owner's numbers must rise on every key, while it flies and after.
    fn admit(&mut self, input: Input) -> Result<(), RejectReason> {
        let (kind, seq) = input.kind_seq();
        let sender = input.owner();
        if let Input::EStop(e) = input {
            if e.action == EStopAction::Reset && self.tracked == Some(sender) {
                self.take_seq(kind, seq)?;
            }
            return Ok(());
        }
        match self.owner {
            Some(owner) if owner != sender => Err(RejectReason::NotOwner(owner)),
            _ if self.tracked == Some(sender) => self.take_seq(kind, seq),
            _ => Ok(()),
        }
    }

    fn take_seq(&mut self, kind: CommandKind, seq: u32) -> Result<(), RejectReason> {
        let gaps = self.trackers[kind as usize]
            .take(seq)
            .map_err(|last| RejectReason::StaleSeq { last })?;
        self.sequence_gaps += gaps;
        Ok(())
    }

    fn apply(&mut self, now_ns: u64, input: Input) -> Result<(), RejectReason> {
        if self.state == RigState::EStopped {
            self.apply_latched(now_ns, input);
            return Ok(());
        }
        match input {
            Input::Heartbeat(_) => Ok(()),
            Input::EStop(e) => match e.action {
                EStopAction::Stop => {
                    self.state = RigState::EStopped;
                    self.setpoints = Setpoints {
                        brake: true,
                        ..Setpoints::safe(self.limits.safe_ramp_hz_per_s)
                    };
                    Ok(())
                }
                EStopAction::Reset => Err(RejectReason::NotLatched),
            },
            Input::Arm(a) => self.apply_arm(a),
            Input::Motor(m) => self.apply_motor(m),
            Input::Servo(s) => self.apply_servo(s),
        }
    }

    /// While latched only a reset acts: it records who released the e-stop and disarms.
    /// A second stop, and heartbeats, act on nothing.
    fn apply_latched(&mut self, now_ns: u64, input: Input) {
        if let Input::EStop(EStop {
            action: EStopAction::Reset,
            owner: by,
            ..
        }) = input
        {
            self.last_release = Some(Release {
                by,
                by_owner: self.owner == Some(by),
                rig_time_ns: now_ns,
            });
            self.disarm();
        }
    }

    fn apply_arm(&mut self, a: ArmCommand) -> Result<(), RejectReason> {
        if !a.arm {
            self.disarm();
            return Ok(());
        }
        if self.owner.is_none() {
            // Every flight tracks its owner's sequence numbers afresh (a restarted
            // controller starts at 0 again); replays across flights and restarts are the
            // signature stamps' to refuse (`auth`).
            self.tracked = Some(a.owner);
            self.trackers = [SeqTracker::default(); 5];
            self.take_seq(CommandKind::Arm, a.seq)?;
            self.owner = Some(a.owner);
            self.state = RigState::Armed;
            self.watchdog_tripped = false;
        }
        Ok(())
    }

    fn apply_motor(&mut self, m: MotorCommand) -> Result<(), RejectReason> {
        let l = self.limits;
        self.require_armed()?;
        let target = if m.stop { 0.0 } else { m.frequency_hz };
        check(Field::FrequencyHz, target, 0.0, l.max_frequency_hz)?;
        if !m.ramp_hz_per_s.is_finite() {
            return Err(RejectReason::NotFinite(Field::RampHzPerS));
        }
        if !(m.ramp_hz_per_s > 0.0 && m.ramp_hz_per_s <= l.max_ramp_hz_per_s) {
            return Err(RejectReason::OutOfRange {
                field: Field::RampHzPerS,
                value: m.ramp_hz_per_s,
                min: 0.0,
                max: l.max_ramp_hz_per_s,
            });
        }
        self.setpoints.motor_frequency_hz = target;
        self.setpoints.ramp_hz_per_s = m.ramp_hz_per_s;
        self.state = if target > 0.0 {
            RigState::Running
        } else {
            RigState::Armed
        };
        Ok(())
    }

    fn apply_servo(&mut self, s: ServoCommand) -> Result<(), RejectReason> {
        let l = self.limits;
        self.require_armed()?;
        check(
            Field::PitchAmplitude,
            s.pitch_amplitude,
            0.0,
            l.servo_travel,
        )?;
        if !s.pitch_phase.is_finite() {
            return Err(RejectReason::NotFinite(Field::PitchPhase));
        }
        check(
            Field::PitchOffset,
            s.pitch_offset,
            -l.servo_travel,
            l.servo_travel,
        )?;
        // The extreme root pitch of the waveform must stay within the travel.
        check(
            Field::PitchOffset,
            s.pitch_offset.abs() + s.pitch_amplitude,
            0.0,
            l.servo_travel,
        )?;
        check(Field::TwistRatio, s.twist_ratio, 0.0, l.max_twist_ratio)?;
        self.setpoints.servo = ServoWave {
            pitch_amplitude: s.pitch_amplitude,
            pitch_phase: s.pitch_phase,
            pitch_offset: s.pitch_offset,
            twist_ratio: s.twist_ratio,
        };
        Ok(())
    }

    fn require_armed(&self) -> Result<(), RejectReason> {
        match self.state {
            RigState::Armed | RigState::Running => Ok(()),
            _ => Err(RejectReason::NotArmed),
        }
    }

    /// Disarmed and free: the flight's owner lets go.
    fn disarm(&mut self) {
        self.state = RigState::Disarmed;
        self.owner = None;
        self.tracked = None;
        self.setpoints = Setpoints::safe(self.limits.safe_ramp_hz_per_s);
    }

    /// The controller could not listen for `stalled_ns` (its own loop or process stalled):
    /// that time does not count as silence of the link. At most [`MAX_EXCUSED_NS`] in all
    /// between two contacts; returns the time excused.
    pub fn excuse(&mut self, stalled_ns: u64) -> u64 {
        let excused = stalled_ns.min(MAX_EXCUSED_NS - self.excused_ns);
        self.excused_ns += excused;
        self.last_contact_ns += excused;
        excused
    }

    /// Runs the watchdog at `now_ns`; returns true when it tripped now.
    pub fn tick(&mut self, now_ns: u64) -> bool {
        let armed = matches!(self.state, RigState::Armed | RigState::Running);
        if armed && now_ns.saturating_sub(self.last_contact_ns) > self.limits.watchdog_ns {
            self.disarm();
            self.watchdog_tripped = true;
            self.watchdog_trips += 1;
            self.revision += 1;
            return true;
        }
        false
    }
}

fn check(field: Field, value: f32, min: f32, max: f32) -> Result<(), RejectReason> {
    if !value.is_finite() {
        return Err(RejectReason::NotFinite(field));
    }
    if value < min || value > max {
        return Err(RejectReason::OutOfRange {
            field,
            value,
            min,
            max,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use std::string::ToString;

    const MS: u64 = 1_000_000;
    /// The controller of these tests' flights.
    const A: OwnerId = OwnerId([0xA1; 16]);

    fn arm(seq: u32, arm: bool) -> Input {
        Input::Arm(ArmCommand { seq, owner: A, arm })
    }
    fn motor(seq: u32, hz: f32, ramp: f32) -> Input {
        Input::Motor(MotorCommand {
            seq,
            owner: A,
            frequency_hz: hz,
            ramp_hz_per_s: ramp,
            stop: false,
        })
    }
    fn servo(seq: u32, amp: f32, off: f32, xi: f32) -> Input {
        Input::Servo(ServoCommand {
            seq,
            owner: A,
            pitch_amplitude: amp,
            pitch_phase: 0.3,
            pitch_offset: off,
            twist_ratio: xi,
        })
    }
    fn estop(seq: u32, action: EStopAction) -> Input {
        Input::EStop(EStop {
            seq,
            owner: A,
            action,
        })
    }
    fn heartbeat(seq: u32) -> Input {
        Input::Heartbeat(Heartbeat {
            seq,
            owner: A,
            sender_time_ns: 0,
        })
    }

    #[test]
    fn disarmed_refuses_motion_and_arming_enables_it() {
        let mut s = Safety::new(Limits::default(), 0);
        assert_eq!(
            s.handle(1, motor(0, 5.0, 10.0)),
            Err(RejectReason::NotArmed)
        );
        assert_eq!(
            s.handle(1, servo(0, 0.2, 0.0, 2.0)),
            Err(RejectReason::NotArmed)
        );
        assert_eq!(s.setpoints().motor_frequency_hz, 0.0);
        assert_eq!(s.state(), RigState::Disarmed);
        s.handle(2, arm(0, true)).unwrap();
        assert_eq!(s.state(), RigState::Armed);
        s.handle(3, servo(1, 0.2, 0.1, 2.0)).unwrap();
        s.handle(3, motor(1, 8.0, 10.0)).unwrap();
        assert_eq!(s.state(), RigState::Running);
        assert_eq!(s.setpoints().motor_frequency_hz, 8.0);
        assert_eq!(s.setpoints().servo.twist_ratio, 2.0);
        s.handle(4, motor(2, 0.0, 10.0)).unwrap();
        assert_eq!(s.state(), RigState::Armed);
        s.handle(5, arm(1, false)).unwrap();
        assert_eq!(s.state(), RigState::Disarmed);
        assert_eq!(s.setpoints().servo, ServoWave::CENTRED);
        assert_eq!((s.accepted, s.rejected), (5, 2));
    }

    #[test]
    fn out_of_range_is_refused_not_clamped() {
        let mut s = Safety::new(Limits::default(), 0);
        s.handle(0, arm(0, true)).unwrap();
        s.handle(0, motor(1, 5.0, 10.0)).unwrap();
        let cases = [
            (motor(2, 20.5, 10.0), Field::FrequencyHz),
            (motor(3, -1.0, 10.0), Field::FrequencyHz),
            (motor(4, 10.0, 51.0), Field::RampHzPerS),
            (motor(5, 10.0, 0.0), Field::RampHzPerS),
            (servo(6, 1.2, 0.0, 1.0), Field::PitchAmplitude),
            (servo(7, 0.5, 0.6, 1.0), Field::PitchOffset),
            (servo(8, 0.2, 0.0, 4.5), Field::TwistRatio),
        ];
        for (input, field) in cases {
            match s.handle(1, input) {
                Err(RejectReason::OutOfRange { field: f, .. }) => assert_eq!(f, field),
                other => panic!("{input:?} gave {other:?}"),
            }
            assert_eq!(s.last_rejection.unwrap().reason.field(), Some(field));
        }
        assert_eq!(
            s.handle(1, motor(9, f32::NAN, 10.0)),
            Err(RejectReason::NotFinite(Field::FrequencyHz))
        );
        // Nothing moved.
        assert_eq!(s.setpoints().motor_frequency_hz, 5.0);
        assert_eq!(s.setpoints().ramp_hz_per_s, 10.0);
        assert_eq!(s.setpoints().servo, ServoWave::CENTRED);
        assert_eq!(s.state(), RigState::Running);
    }

    #[test]
    fn watchdog_ramps_down_centres_and_reports() {
        let l = Limits::default();
        let mut s = Safety::new(l, 0);
        s.handle(0, arm(0, true)).unwrap();
        s.handle(0, servo(1, 0.2, 0.1, 2.0)).unwrap();
        s.handle(0, motor(1, 8.0, 10.0)).unwrap();
        for t in (10..=100).step_by(10) {
            s.handle(t * MS, heartbeat(t as u32)).unwrap();
            assert!(!s.tick(t * MS + MS / 2));
        }
        // Heartbeats skipped 9 numbers between each (10, 20, ...).
        assert_eq!(s.sequence_gaps, 81);
        assert!(!s.tick(200 * MS));
        assert_eq!(s.state(), RigState::Running);
        assert!(s.tick(200 * MS + 1));
        assert_eq!(s.state(), RigState::Disarmed);
        assert!(s.watchdog_tripped());
        assert_eq!(s.watchdog_trips, 1);
        assert_eq!(s.setpoints().motor_frequency_hz, 0.0);
        assert_eq!(s.setpoints().ramp_hz_per_s, l.safe_ramp_hz_per_s);
        assert_eq!(s.setpoints().servo, ServoWave::CENTRED);
        assert!(!s.tick(300 * MS), "trips once");
        assert_eq!(
            s.handle(300 * MS, motor(2, 8.0, 10.0)),
            Err(RejectReason::NotArmed)
        );
        s.handle(301 * MS, arm(1, true)).unwrap();
        assert!(!s.watchdog_tripped());
    }

    #[test]
    fn a_stall_of_the_controller_is_excused_up_to_its_budget() {
        let mut s = Safety::new(Limits::default(), 0);
        s.handle(0, arm(0, true)).unwrap();
        // The controller's loop stalled 400 ms: the link is not to blame.
        assert_eq!(s.excuse(400 * MS), 400 * MS);
        assert!(!s.tick(450 * MS));
        assert!(!s.tick(500 * MS));
        // The budget between two contacts is 1 s; beyond it the silence counts.
        assert_eq!(s.excuse(800 * MS), 600 * MS);
        assert_eq!(s.excuse(100 * MS), 0);
        assert!(!s.tick(1_100 * MS));
        assert!(s.tick(1_100 * MS + 1));
        // A contact renews the budget.
        s.handle(1_200 * MS, arm(1, true)).unwrap();
        assert_eq!(s.excuse(300 * MS), 300 * MS);
    }

    #[test]
    fn documented_defaults() {
        let l = Limits::default();
        assert_eq!(l.watchdog_ns, 100_000_000, "watchdog 100 ms");
        assert_eq!(l.safe_ramp_hz_per_s, 400.0, "ramp-down 400 Hz/s");
        assert_eq!(l.max_frequency_hz, 20.0);
        assert_eq!(l.max_ramp_hz_per_s, 50.0);
    }

    #[test]
    fn watchdog_sleeps_while_disarmed() {
        let mut s = Safety::new(Limits::default(), 0);
        assert!(!s.tick(10_000 * MS));
        assert_eq!(s.watchdog_trips, 0);
    }

    #[test]
    fn estop_latches_until_reset() {
        let mut s = Safety::new(Limits::default(), 0);
        s.handle(0, arm(0, true)).unwrap();
        s.handle(0, motor(1, 8.0, 10.0)).unwrap();
        s.handle(1, estop(0, EStopAction::Stop)).unwrap();
        assert_eq!(s.state(), RigState::EStopped);
        assert!(s.setpoints().brake);
        assert_eq!(s.setpoints().motor_frequency_hz, 0.0);
        for input in [
            arm(1, true),
            arm(2, false),
            motor(2, 5.0, 10.0),
            servo(3, 0.1, 0.0, 1.0),
        ] {
            assert_eq!(s.handle(2, input), Err(RejectReason::EStopLatched));
            assert_eq!(s.state(), RigState::EStopped);
        }
        // No watchdog business while latched, heartbeats are harmless.
        assert!(!s.tick(10_000 * MS));
        s.handle(3, heartbeat(0)).unwrap();
        s.handle(4, estop(1, EStopAction::Reset)).unwrap();
        assert_eq!(s.state(), RigState::Disarmed);
        assert!(!s.setpoints().brake);
        assert_eq!(
            s.handle(5, estop(2, EStopAction::Reset)),
            Err(RejectReason::NotLatched)
        );
        assert_eq!(
            s.handle(5, motor(3, 5.0, 10.0)),
            Err(RejectReason::NotArmed)
        );
        s.handle(6, arm(3, true)).unwrap();
        s.handle(6, motor(4, 5.0, 10.0)).unwrap();
        assert_eq!(s.state(), RigState::Running);
    }

    #[test]
    fn sequence_numbers_must_rise_and_gaps_are_counted() {
        let mut t = SeqTracker::default();
        assert_eq!(t.take(5), Ok(0));
        assert_eq!(t.take(6), Ok(0));
        assert_eq!(t.take(9), Ok(2));
        assert_eq!(t.take(9), Err(9), "a replay is stale");
        assert_eq!(t.take(0), Err(9), "so is an older number");
        assert_eq!(t.take(10), Ok(0), "a stale number is not taken");
    }

    const B: OwnerId = OwnerId([0xB2; 16]);
    const OPERATOR: OwnerId = OwnerId([0x0C; 16]);

    fn from(owner: OwnerId, input: Input) -> Input {
        match input {
            Input::Motor(c) => Input::Motor(MotorCommand { owner, ..c }),
            Input::Servo(c) => Input::Servo(ServoCommand { owner, ..c }),
            Input::Arm(c) => Input::Arm(ArmCommand { owner, ..c }),
            Input::EStop(c) => Input::EStop(EStop { owner, ..c }),
            Input::Heartbeat(c) => Input::Heartbeat(Heartbeat { owner, ..c }),
        }
    }

    #[test]
    fn another_controller_is_refused_naming_the_owner() {
        let mut s = Safety::new(Limits::default(), 0);
        s.handle(0, arm(0, true)).unwrap();
        assert_eq!(s.owner(), Some(A));
        s.handle(0, servo(1, 0.2, 0.1, 2.0)).unwrap();
        s.handle(0, motor(1, 8.0, 10.0)).unwrap();
        let foreign = [
            motor(100, 19.0, 50.0),
            servo(100, 0.0, 0.0, 1.0),
            heartbeat(100),
            arm(100, false),
            arm(101, true),
        ];
        for input in foreign {
            assert_eq!(
                s.handle(MS, from(B, input)),
                Err(RejectReason::NotOwner(A)),
                "{input:?}"
            );
        }
        assert_eq!(s.foreign, 5);
        assert_eq!(s.rejected, 5);
        assert_eq!(s.last_rejection.unwrap().reason, RejectReason::NotOwner(A));
        assert_eq!(
            RejectReason::NotOwner(A).to_string(),
            "rig is owned by a1a1a1a1a1a1a1a1a1a1a1a1a1a1a1a1"
        );
        // Nothing moved, and the owner kept the rig.
        assert_eq!(s.state(), RigState::Running);
        assert_eq!(s.setpoints().motor_frequency_hz, 8.0);
        assert_eq!(s.owner(), Some(A));
        // A foreign heartbeat is no contact: the owner's silence still trips the watchdog.
        for t in 1..=15 {
            let _ = s.handle(t * 10 * MS, from(B, heartbeat(200 + t as u32)));
            let _ = s.tick(t * 10 * MS);
        }
        assert_eq!(s.watchdog_trips, 1);
        assert_eq!(s.owner(), None, "a trip frees the rig");
        // The free rig can be armed by the other controller.
        s.handle(200 * MS, from(B, arm(0, true))).unwrap();
        assert_eq!(s.owner(), Some(B));
        assert_eq!(
            s.handle(200 * MS, arm(5, true)),
            Err(RejectReason::NotOwner(B))
        );
    }

    #[test]
    fn replayed_or_older_sequence_numbers_of_the_owner_are_refused() {
        let mut s = Safety::new(Limits::default(), 0);
        s.handle(0, arm(3, true)).unwrap();
        s.handle(0, motor(7, 8.0, 10.0)).unwrap();
        for stale in [motor(7, 1.0, 10.0), motor(2, 1.0, 10.0)] {
            assert_eq!(s.handle(1, stale), Err(RejectReason::StaleSeq { last: 7 }));
        }
        s.handle(1, heartbeat(4)).unwrap();
        assert_eq!(
            s.handle(2, heartbeat(4)),
            Err(RejectReason::StaleSeq { last: 4 })
        );
        assert_eq!(
            s.handle(2, arm(3, false)),
            Err(RejectReason::StaleSeq { last: 3 })
        );
        assert_eq!(s.stale_seq, 4);
        assert_eq!(
            s.setpoints().motor_frequency_hz,
            8.0,
            "the replay changed nothing"
        );
        assert_eq!(s.state(), RigState::Running);
        assert_eq!(
            RejectReason::StaleSeq { last: 4 }.to_string(),
            "stale_seq: not above the owner's last 4"
        );
        // A stale number is not taken: the next one above the last goes through.
        s.handle(3, motor(8, 6.0, 10.0)).unwrap();
        s.handle(3, arm(4, false)).unwrap();
        // The same owner arming again (a restarted controller) starts afresh, as does a
        // new owner.
        s.handle(4, arm(0, true)).unwrap();
        s.handle(4, motor(0, 6.0, 10.0)).unwrap();
        s.handle(5, arm(1, false)).unwrap();
        s.handle(6, from(B, arm(0, true))).unwrap();
        s.handle(6, from(B, motor(0, 6.0, 10.0))).unwrap();
        assert_eq!(s.state(), RigState::Running);
    }

    #[test]
    fn estop_is_everyones_and_its_release_is_recorded() {
        let mut s = Safety::new(Limits::default(), 0);
        s.handle(0, arm(0, true)).unwrap();
        s.handle(0, motor(1, 8.0, 10.0)).unwrap();
        // An operator (not the owner) presses the e-stop, with any sequence number.
        s.handle(1, from(OPERATOR, estop(0, EStopAction::Stop)))
            .unwrap();
        assert_eq!(s.state(), RigState::EStopped);
        assert!(s.setpoints().brake);
        assert_eq!(
            s.owner(),
            Some(A),
            "the stopped flight's owner stays on record"
        );
        // Foreign or owner: nothing but a reset while latched.
        assert_eq!(
            s.handle(2, from(B, arm(0, true))),
            Err(RejectReason::EStopLatched)
        );
        assert_eq!(
            s.handle(2, motor(2, 5.0, 10.0)),
            Err(RejectReason::EStopLatched)
        );
        s.handle(3, from(OPERATOR, estop(0, EStopAction::Reset)))
            .unwrap();
        assert_eq!(s.state(), RigState::Disarmed);
        assert_eq!(
            s.last_release,
            Some(Release {
                by: OPERATOR,
                by_owner: false,
                rig_time_ns: 3
            })
        );
        assert_eq!(s.owner(), None, "the release frees the rig");
        // The owner's own release, sequence-checked.
        s.handle(4, arm(1, true)).unwrap();
        s.handle(4, from(B, estop(7, EStopAction::Stop))).unwrap();
        s.handle(5, estop(4, EStopAction::Reset)).unwrap();
        assert_eq!(s.last_release.unwrap().by, A);
        assert!(s.last_release.unwrap().by_owner);
        // A new flight tracks afresh (replays across flights are the stamps' to refuse).
        s.handle(6, arm(0, true)).unwrap();
        s.handle(6, estop(5, EStopAction::Stop)).unwrap();
        s.handle(8, estop(0, EStopAction::Reset)).unwrap();
        assert_eq!(s.state(), RigState::Disarmed);
    }
}

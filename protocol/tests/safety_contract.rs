//! The rig's safety contract and wire codes as docs/protocol.md states them, through the
//! crate's public API only: the documented limits and defaults, the state machine's
//! transitions, its counters and status revision, the watchdog's contact time, and the
//! codes and flag bits a receiver on another language decodes by number.

use batwing_protocol::safety::{Input, Limits, Safety, ServoWave, MAX_EXCUSED_NS};
use batwing_protocol::{
    flags, ArmCommand, CommandKind, DecodeError, DropCounters, EStop, EStopAction, EncodeError,
    Field, Heartbeat, MotorCommand, OwnerId, RejectReason, RigState, ServoCommand, UnknownCode,
};

const MS: u64 = 1_000_000;
/// The one controller of these tests (ownership itself is tested in the crate's unit tests
/// and tests/rig_ownership.rs).
const OWNER: OwnerId = OwnerId([7; 16]);

fn arm(seq: u32, on: bool) -> Input {
    Input::Arm(ArmCommand {
        seq,
        owner: OWNER,
        arm: on,
    })
}
fn motor(seq: u32, hz: f32, ramp: f32) -> Input {
    Input::Motor(MotorCommand {
        seq,
        owner: OWNER,
        frequency_hz: hz,
        ramp_hz_per_s: ramp,
        stop: false,
    })
}
fn stop_motor(seq: u32) -> Input {
    Input::Motor(MotorCommand {
        seq,
        owner: OWNER,
        frequency_hz: 12.0,
        ramp_hz_per_s: 10.0,
        stop: true,
    })
}
fn servo(seq: u32, pitch_amplitude: f32, pitch_phase: f32, pitch_offset: f32, xi: f32) -> Input {
    Input::Servo(ServoCommand {
        seq,
        owner: OWNER,
        pitch_amplitude,
        pitch_phase,
        pitch_offset,
        twist_ratio: xi,
    })
}
fn heartbeat(seq: u32) -> Input {
    Input::Heartbeat(Heartbeat {
        seq,
        owner: OWNER,
        sender_time_ns: 0,
    })
}
fn estop(seq: u32, action: EStopAction) -> Input {
    Input::EStop(EStop {
        seq,
        owner: OWNER,
        action,
    })
}

#[test]
fn the_limits_are_the_documented_ones() {
    // docs/protocol.md: target 0…20 Hz, ramp 0 < r ≤ 50 Hz/s, |Θo| + Θr ≤ 60°, 0 ≤ ξ ≤ 4,
    // watchdog 100 ms, ramp-down 400 Hz/s, at most 1 s excused between two contacts.
    let l = Limits::default();
    assert_eq!(l.max_frequency_hz, 20.0);
    assert_eq!(l.max_ramp_hz_per_s, 50.0);
    assert!((l.servo_travel - 60f32 * std::f32::consts::PI / 180.0).abs() < 1e-7);
    assert_eq!(l.max_twist_ratio, 4.0);
    assert_eq!(l.watchdog_ns, 100 * MS);
    assert_eq!(l.safe_ramp_hz_per_s, 400.0);
    assert_eq!(MAX_EXCUSED_NS, 1_000 * MS);
    let s = Safety::new(l, 7);
    assert_eq!(*s.limits(), l);
    assert_eq!(s.state(), RigState::Disarmed);
    assert_eq!(
        s.last_contact_ns(),
        7,
        "the start counts as the first contact"
    );
    assert!(!s.watchdog_tripped());
    let sp = s.setpoints();
    assert_eq!(sp.motor_frequency_hz, 0.0);
    assert_eq!(
        sp.ramp_hz_per_s, 400.0,
        "a fresh rig stops at the safe ramp"
    );
    assert_eq!(sp.servo, ServoWave::CENTRED);
    assert!(!sp.brake);
    assert_eq!(
        ServoWave::CENTRED,
        ServoWave {
            pitch_amplitude: 0.0,
            pitch_phase: 0.0,
            pitch_offset: 0.0,
            twist_ratio: 1.0
        },
        "centred: zero pitch, flat wing"
    );
}

#[test]
fn the_watchdog_trips_just_after_100_ms_of_silence() {
    let mut s = Safety::new(Limits::default(), 0);
    s.handle(5 * MS, arm(0, true)).unwrap();
    s.handle(5 * MS, motor(1, 10.0, 20.0)).unwrap();
    assert!(!s.tick(105 * MS), "exactly 100 ms is not yet silence");
    let revision = s.revision();
    assert!(s.tick(105 * MS + 1));
    assert!(
        s.revision() > revision,
        "a trip is a change the status reports"
    );
    assert_eq!(s.watchdog_trips, 1);
    assert_eq!(s.state(), RigState::Disarmed);
    assert_eq!(s.setpoints().ramp_hz_per_s, 400.0, "ramps down at 400 Hz/s");
    assert_eq!(s.setpoints().motor_frequency_hz, 0.0);
    // A second run trips again and counts it.
    s.handle(200 * MS, arm(1, true)).unwrap();
    assert!(!s.watchdog_tripped(), "arming clears the trip flag");
    assert!(s.tick(300 * MS + 1));
    assert_eq!(s.watchdog_trips, 2);
}

#[test]
fn only_accepted_messages_count_as_contact() {
    let mut s = Safety::new(Limits::default(), 0);
    s.handle(10 * MS, arm(0, true)).unwrap();
    assert_eq!(s.last_contact_ns(), 10 * MS);
    s.handle(20 * MS, heartbeat(1)).unwrap();
    assert_eq!(s.last_contact_ns(), 20 * MS);
    // A refused command is no proof of a working link.
    assert!(s.handle(90 * MS, motor(2, 99.0, 10.0)).is_err());
    assert_eq!(s.last_contact_ns(), 20 * MS);
    assert!(
        s.tick(120 * MS + 1),
        "the refused command did not feed the watchdog"
    );
    // Excused stall time moves the contact time forward by what was excused.
    let mut s = Safety::new(Limits::default(), 0);
    s.handle(0, arm(0, true)).unwrap();
    assert_eq!(s.excuse(30 * MS), 30 * MS);
    assert_eq!(s.last_contact_ns(), 30 * MS);
}

#[test]
fn counters_and_the_revision_follow_every_message() {
    let mut s = Safety::new(Limits::default(), 0);
    assert_eq!(s.revision(), 0);
    assert_eq!((s.accepted, s.rejected, s.sequence_gaps), (0, 0, 0));
    assert_eq!(s.last_rejection, None);
    s.handle(1, arm(0, true)).unwrap();
    assert_eq!(s.revision(), 1);
    assert_eq!(
        s.handle(2, motor(1, -2.0, 10.0)),
        Err(RejectReason::OutOfRange {
            field: Field::FrequencyHz,
            value: -2.0,
            min: 0.0,
            max: 20.0
        })
    );
    assert_eq!(s.revision(), 2);
    let r = s.last_rejection.unwrap();
    assert_eq!((r.kind, r.seq, r.rig_time_ns), (CommandKind::Motor, 1, 2));
    // Gaps are counted per key: motor 1 → 4 skips 2 and 3; the first servo is no gap.
    s.handle(3, motor(4, 5.0, 10.0)).unwrap();
    s.handle(3, servo(9, 0.1, 0.0, 0.0, 1.0)).unwrap();
    assert_eq!(s.sequence_gaps, 2);
    // A repeated number (a replay) is refused as stale, counted as refused, and is no gap.
    s.handle(4, heartbeat(7)).unwrap();
    assert_eq!(
        s.handle(4, heartbeat(7)),
        Err(RejectReason::StaleSeq { last: 7 })
    );
    assert_eq!(s.sequence_gaps, 2);
    assert_eq!((s.accepted, s.rejected), (4, 2));
    assert_eq!(s.revision(), 6);
}

#[test]
fn motor_commands_set_the_running_state_and_stop_means_zero() {
    let mut s = Safety::new(Limits::default(), 0);
    s.handle(0, arm(0, true)).unwrap();
    // Both ends of the documented ranges are accepted.
    s.handle(0, motor(1, 20.0, 50.0)).unwrap();
    assert_eq!(s.state(), RigState::Running);
    assert_eq!(
        (
            s.setpoints().motor_frequency_hz,
            s.setpoints().ramp_hz_per_s
        ),
        (20.0, 50.0)
    );
    s.handle(0, stop_motor(2)).unwrap();
    assert_eq!(
        s.state(),
        RigState::Armed,
        "stop: target 0 Hz whatever frequency_hz says"
    );
    assert_eq!(s.setpoints().motor_frequency_hz, 0.0);
    assert_eq!(
        s.handle(0, motor(3, 5.0, f32::INFINITY)),
        Err(RejectReason::NotFinite(Field::RampHzPerS))
    );
    match s.handle(0, motor(4, 5.0, -1.0)) {
        Err(RejectReason::OutOfRange {
            field, min, max, ..
        }) => {
            assert_eq!((field, min, max), (Field::RampHzPerS, 0.0, 50.0))
        }
        other => panic!("{other:?}"),
    }
    // Arming an armed rig changes nothing; arming a running one does not stop it.
    s.handle(0, motor(5, 9.0, 10.0)).unwrap();
    s.handle(0, arm(1, true)).unwrap();
    assert_eq!(s.state(), RigState::Running);
    assert_eq!(s.setpoints().motor_frequency_hz, 9.0);
}

#[test]
fn servo_commands_are_checked_field_by_field() {
    let l = Limits::default();
    let travel = l.servo_travel;
    let mut s = Safety::new(l, 0);
    s.handle(0, arm(0, true)).unwrap();
    // The extremes of the documented ranges are accepted and stored as sent.
    s.handle(0, servo(1, travel, -2.0, 0.0, 4.0)).unwrap();
    assert_eq!(
        s.setpoints().servo,
        ServoWave {
            pitch_amplitude: travel,
            pitch_phase: -2.0,
            pitch_offset: 0.0,
            twist_ratio: 4.0
        }
    );
    s.handle(0, servo(2, 0.0, 0.0, -travel, 0.0)).unwrap();
    assert_eq!(s.setpoints().servo.pitch_offset, -travel);
    let refused = [
        (servo(3, -0.1, 0.0, 0.0, 1.0), Field::PitchAmplitude),
        (servo(4, 0.1, 0.0, -travel - 0.01, 1.0), Field::PitchOffset),
        (servo(5, 0.6, 0.0, -0.6, 1.0), Field::PitchOffset), // |Θo| + Θr > 60°
        (servo(6, 0.1, 0.0, 0.0, -0.5), Field::TwistRatio),
    ];
    for (input, field) in refused {
        match s.handle(0, input) {
            Err(RejectReason::OutOfRange { field: f, .. }) => assert_eq!(f, field, "{input:?}"),
            other => panic!("{input:?}: {other:?}"),
        }
    }
    assert_eq!(
        s.handle(0, servo(7, 0.1, f32::NAN, 0.0, 1.0)),
        Err(RejectReason::NotFinite(Field::PitchPhase))
    );
    assert_eq!(
        s.handle(0, servo(8, 0.1, 0.0, 0.0, f32::INFINITY)),
        Err(RejectReason::NotFinite(Field::TwistRatio))
    );
    assert_eq!(
        s.setpoints().servo.pitch_offset,
        -travel,
        "nothing refused moved the servo"
    );
}

#[test]
fn the_estop_brakes_from_any_state_and_a_second_stop_is_harmless() {
    for setup in [
        vec![],
        vec![arm(0, true)],
        vec![arm(0, true), motor(1, 8.0, 10.0)],
    ] {
        let mut s = Safety::new(Limits::default(), 0);
        for input in setup {
            s.handle(0, input).unwrap();
        }
        s.handle(1, estop(0, EStopAction::Stop)).unwrap();
        assert_eq!(s.state(), RigState::EStopped);
        assert!(s.setpoints().brake);
        assert_eq!(s.setpoints().servo, ServoWave::CENTRED);
        s.handle(2, estop(1, EStopAction::Stop)).unwrap();
        assert_eq!(s.state(), RigState::EStopped, "still latched");
        s.handle(3, estop(2, EStopAction::Reset)).unwrap();
        assert_eq!(s.state(), RigState::Disarmed);
        assert_eq!(s.setpoints().ramp_hz_per_s, 400.0);
        assert!(!s.setpoints().brake);
    }
}

#[test]
fn wire_codes_are_the_documented_numbers() {
    // docs/protocol.md: state 0 Disarmed … 3 EStopped, kind 0 motor … 4 heartbeat,
    // field 0 frequency_hz … 5 twist_ratio.
    let states = [
        RigState::Disarmed,
        RigState::Armed,
        RigState::Running,
        RigState::EStopped,
    ];
    for (code, state) in states.iter().enumerate() {
        assert_eq!(state.code() as usize, code);
        assert_eq!(RigState::try_from(code as u8), Ok(*state));
    }
    assert_eq!(RigState::try_from(4), Err(UnknownCode(4)));
    assert_eq!(UnknownCode(4).to_string(), "unknown code 4");
    assert_eq!(RigState::EStopped.to_string(), "EStopped");
    let kinds = ["motor", "servo", "arm", "estop", "heartbeat"];
    for (code, name) in kinds.iter().enumerate() {
        let kind = CommandKind::try_from(code as u8).unwrap();
        assert_eq!(kind.to_string(), *name);
    }
    let fields = [
        "frequency_hz",
        "ramp_hz_per_s",
        "pitch_amplitude",
        "pitch_phase",
        "pitch_offset",
        "twist_ratio",
    ];
    for (code, name) in fields.iter().enumerate() {
        assert_eq!(Field::try_from(code as u8).unwrap().name(), *name);
    }
    // Flags: 1 armed, 2 running, 4 e-stop latched, 8 watchdog tripped, 16 ramping,
    // 32 servo at slew limit, 64 command echo, 128 current limit.
    assert_eq!(
        [
            flags::ARMED,
            flags::RUNNING,
            flags::ESTOP_LATCHED,
            flags::WATCHDOG_TRIPPED,
            flags::RAMPING,
            flags::SERVO_SATURATED,
            flags::COMMAND_ECHO,
            flags::CURRENT_LIMIT
        ],
        [1, 2, 4, 8, 16, 32, 64, 128]
    );
}

#[test]
fn reasons_read_as_documented() {
    assert_eq!(RejectReason::NotArmed.to_string(), "not armed");
    assert_eq!(RejectReason::NotArmed.field(), None);
    assert_eq!(RejectReason::EStopLatched.field(), None);
    assert_eq!(
        RejectReason::NotFinite(Field::PitchPhase).to_string(),
        "pitch_phase is not finite"
    );
    let r = RejectReason::OutOfRange {
        field: Field::FrequencyHz,
        value: 25.0,
        min: 0.0,
        max: 20.0,
    };
    assert_eq!(r.to_string(), "frequency_hz = 25 outside 0…20");
    assert_eq!(r.field(), Some(Field::FrequencyHz));
    assert_eq!(
        RejectReason::NotFinite(Field::PitchPhase).field(),
        Some(Field::PitchPhase)
    );
    assert_eq!(RejectReason::NotLatched.field(), None);
}

#[test]
fn decode_and_encode_errors_say_what_was_wrong() {
    for (e, says) in [
        (DecodeError::Empty, "empty"),
        (DecodeError::WrongVersion(1), "version 1, expected 4"),
        (DecodeError::Malformed, "does not decode"),
        (DecodeError::TrailingBytes(3), "3 bytes left over"),
        (DecodeError::BadChecksum, "checksum"),
    ] {
        let text = e.to_string();
        assert!(text.contains(says), "{e:?}: {text}");
    }
    assert!(EncodeError.to_string().contains("too small"));
}

#[test]
fn dropped_payloads_are_counted_by_reason() {
    let mut d = DropCounters::default();
    let errors = [
        DecodeError::Empty,
        DecodeError::WrongVersion(1),
        DecodeError::WrongVersion(3),
        DecodeError::Malformed,
        DecodeError::Malformed,
        DecodeError::Malformed,
        DecodeError::TrailingBytes(2),
        DecodeError::BadChecksum,
        DecodeError::BadChecksum,
    ];
    for e in &errors {
        d.count(e);
    }
    assert_eq!(
        d,
        DropCounters {
            empty: 1,
            wrong_version: 2,
            malformed: 3,
            trailing: 1,
            checksum: 2,
            unsigned: 0,
            forged: 0,
            replayed: 0,
        }
    );
    assert_eq!(d.total(), errors.len() as u32);
}

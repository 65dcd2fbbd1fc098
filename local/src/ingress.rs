//! Local → bridge requests: the bridge's subscribers and a local controller's publishers.

use std::time::Duration;

use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::*;

use crate::service::{leaf, node, publisher, send, subscriber, Names};
use crate::{iox, Ipc, LocalError, MotorRequest, ServoRequest, EVENT_BUFFER};

/// The bridge side of local → bridge requests: motor and servo subscribers.
pub struct Ingress {
    motor: Subscriber<Ipc, MotorRequest, ()>,
    servo: Subscriber<Ipc, ServoRequest, ()>,
    _node: Node<Ipc>,
}

/// One request from a local process.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Request {
    /// A motor request.
    Motor(MotorRequest),
    /// A servo request.
    Servo(ServoRequest),
}

impl Ingress {
    /// Subscribes to `cmd/motor` and `cmd/servo` of rig `names.id`.
    pub fn new(names: &Names) -> Result<Self, LocalError> {
        let node = node(&format!("batwing-bridge-ingress-{}", std::process::id()))?;
        Ok(Self {
            motor: subscriber(&node, names, leaf::MOTOR, EVENT_BUFFER)?,
            servo: subscriber(&node, names, leaf::SERVO, EVENT_BUFFER)?,
            _node: node,
        })
    }

    /// Takes every pending request, motor first then servo, without waiting.
    pub fn drain(&self, mut f: impl FnMut(Request)) -> Result<(), LocalError> {
        while let Some(s) = self.motor.receive().map_err(iox("receiving cmd/motor"))? {
            f(Request::Motor(*s.payload()));
        }
        while let Some(s) = self.servo.receive().map_err(iox("receiving cmd/servo"))? {
            f(Request::Servo(*s.payload()));
        }
        Ok(())
    }
}

/// A local controller's side of the requests: publishers on `cmd/motor` and `cmd/servo`.
pub struct Controller {
    motor: Publisher<Ipc, MotorRequest, ()>,
    servo: Publisher<Ipc, ServoRequest, ()>,
    seq: u64,
    _node: Node<Ipc>,
}

impl Controller {
    /// Opens the request services of rig `names.id`.
    pub fn new(names: &Names) -> Result<Self, LocalError> {
        let node = node(&format!("batwing-controller-{}", std::process::id()))?;
        Ok(Self {
            motor: publisher(&node, names, leaf::MOTOR, EVENT_BUFFER)?,
            servo: publisher(&node, names, leaf::SERVO, EVENT_BUFFER)?,
            seq: 0,
            _node: node,
        })
    }

    /// Asks for a motor frequency (Hz) with a ramp (Hz/s); returns the request's seq and
    /// how many subscribers got it.
    pub fn motor(
        &mut self,
        frequency_hz: f32,
        ramp_hz_per_s: f32,
        stop: bool,
    ) -> Result<(u64, usize), LocalError> {
        self.seq += 1;
        let r = MotorRequest {
            seq: self.seq,
            frequency_hz,
            ramp_hz_per_s,
            stop: stop as u8,
            reserved: [0; 7],
        };
        let n = send(&self.motor, r).map_err(|e| LocalError::Iox {
            what: "sending cmd/motor".into(),
            error: e,
        })?;
        Ok((self.seq, n))
    }

    /// Asks for a servo waveform (angles rad); returns the request's seq and how many
    /// subscribers got it.
    pub fn servo(
        &mut self,
        pitch_amplitude: f32,
        pitch_phase: f32,
        pitch_offset: f32,
        twist_ratio: f32,
    ) -> Result<(u64, usize), LocalError> {
        self.seq += 1;
        let r = ServoRequest {
            seq: self.seq,
            pitch_amplitude,
            pitch_phase,
            pitch_offset,
            twist_ratio,
        };
        let n = send(&self.servo, r).map_err(|e| LocalError::Iox {
            what: "sending cmd/servo".into(),
            error: e,
        })?;
        Ok((self.seq, n))
    }
}

/// How long a receiver waits on the wake event before it looks again anyway.
pub const WAKE_TIMEOUT: Duration = Duration::from_millis(20);

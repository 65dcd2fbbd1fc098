//! One measurement of the rig at an instant between two telemetry samples: each channel
//! interpolated linearly in rig time, the crank angle by the whole turns its rate says it
//! made (samples can lie far apart after a stall of the rig's loop).

use std::f64::consts::{PI, TAU};

use batwing_protocol::{flags, RigInfo, Telemetry};

/// The rig's measured channels at one rig time, SI.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Sample {
    /// Rig time, s since the rig started.
    pub rig_time: f64,
    /// Crank angle = wingbeat phase ψ, rad in [0, 2π), 0 at the top of the stroke.
    pub wingbeat_phase: f64,
    /// Crank rate, rad/s.
    pub crank_rate: f64,
    /// Root flap angle φ_r from the linkage, rad, positive wing down.
    pub flap_angle: f64,
    /// Root pitch angle θ_r (the servo), rad, leading edge up.
    pub pitch_angle: f64,
    /// Motor current, A.
    pub motor_current: f64,
    /// Bus voltage, V.
    pub bus_voltage: f64,
    /// Crank torque = motor current × the rig's crank torque per amp, N m.
    pub crank_torque: f64,
    /// Shaft power = crank torque × crank rate, W.
    pub power: f64,
    /// Balance `[Fx, Fy, Fz]` N then `[Mx, My, Mz]` N m (x forward, y left, z up).
    pub balance: [f64; 6],
    /// Telemetry flags of the later sample (`batwing_protocol::flags`).
    pub flags: u16,
}

/// `a + w (b − a)`.
fn lerp(a: f64, b: f64, w: f64) -> f64 {
    a + w * (b - a)
}

/// How far the crank turned from `a` to `b`, `dt` s apart, rad: the wrapped difference of the
/// angles plus the whole turns that bring it closest to the mean rate × `dt`.
fn crank_advance(a: &Telemetry, b: &Telemetry, dt: f64) -> f64 {
    let mut d = b.crank_angle as f64 - a.crank_angle as f64;
    if d > PI {
        d -= TAU;
    } else if d < -PI {
        d += TAU;
    }
    let expected = 0.5 * (a.crank_rate as f64 + b.crank_rate as f64) * dt;
    d + TAU * ((expected - d) / TAU).round()
}

impl Sample {
    /// The measurement at rig time `at_ns` between samples `a` and `b` (`a` before `b`;
    /// at `b` when they coincide).
    pub fn between(a: &Telemetry, b: &Telemetry, at_ns: u64, info: &RigInfo) -> Self {
        let span = b.rig_time_ns.saturating_sub(a.rig_time_ns);
        let w = if span == 0 {
            1.0
        } else {
            (at_ns.saturating_sub(a.rig_time_ns) as f64 / span as f64).clamp(0.0, 1.0)
        };
        let l = |x: f32, y: f32| lerp(x as f64, y as f64, w);
        let d = crank_advance(a, b, span as f64 * 1e-9);
        let current = l(a.motor_current, b.motor_current);
        let crank_rate = l(a.crank_rate, b.crank_rate);
        let crank_torque = current * info.crank_torque_per_amp as f64;
        let mut balance = [0.0; 6];
        for (k, v) in balance.iter_mut().enumerate() {
            *v = l(a.balance[k], b.balance[k]);
        }
        Self {
            rig_time: lerp(a.rig_time_ns as f64, b.rig_time_ns as f64, w) * 1e-9,
            wingbeat_phase: (a.crank_angle as f64 + w * d).rem_euclid(TAU),
            crank_rate,
            flap_angle: l(a.flap_angle, b.flap_angle),
            pitch_angle: l(a.servo_angle, b.servo_angle),
            motor_current: current,
            bus_voltage: l(a.bus_voltage, b.bus_voltage),
            crank_torque,
            power: crank_torque * crank_rate,
            balance,
            flags: b.flags,
        }
    }

    /// The rig's state from the flags: 0 Disarmed, 1 Armed, 2 Running, 3 EStopped (the
    /// order of `batwing_protocol::RigState`).
    pub fn state_code(&self) -> i32 {
        if self.flags & flags::ESTOP_LATCHED != 0 {
            3
        } else if self.flags & flags::RUNNING != 0 {
            2
        } else if self.flags & flags::ARMED != 0 {
            1
        } else {
            0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(ns: u64, angle: f32, fz: f32) -> Telemetry {
        Telemetry {
            seq: 0,
            rig_time_ns: ns,
            crank_angle: angle,
            crank_rate: 60.0,
            flap_angle: 0.0,
            motor_current: 2.0,
            bus_voltage: 12.0,
            servo_angle: 0.0,
            balance: [0.0, 0.0, fz, 0.0, 0.0, 0.0],
            flags: flags::ARMED | flags::RUNNING,
            command_seq: 0,
        }
    }

    fn info() -> RigInfo {
        RigInfo {
            telemetry_hz: 1000.0,
            wind_speed: 5.0,
            flap_amplitude: 0.7,
            fold_amplitude: 0.7,
            crank_torque_per_amp: 0.01,
            max_frequency_hz: 20.0,
            max_ramp_hz_per_s: 50.0,
            servo_travel: 1.0,
        }
    }

    #[test]
    fn channels_are_interpolated_in_rig_time_and_the_crank_across_its_wrap() {
        let (a, b) = (t(1_000_000, 6.2, 1.0), t(2_000_000, 0.1, 3.0));
        let s = Sample::between(&a, &b, 1_250_000, &info());
        assert!((s.balance[2] - 1.5).abs() < 1e-12);
        assert!((s.rig_time - 1.25e-3).abs() < 1e-15);
        // 6.2 → 0.1 + 2π is a step of 0.183 rad; a quarter of it from 6.2.
        let want = (6.2f32 as f64 + 0.25 * (0.1f32 as f64 + TAU - 6.2f32 as f64)).rem_euclid(TAU);
        assert!(
            (s.wingbeat_phase - want).abs() < 1e-12,
            "{}",
            s.wingbeat_phase
        );
        assert!((s.power - 2.0 * 0.01 * 60.0).abs() < 1e-6);
        assert_eq!(s.state_code(), 2);
        let at_b = Sample::between(&b, &b, 5_000_000, &info());
        assert_eq!(at_b.balance[2], 3.0);
    }

    #[test]
    fn samples_a_stall_apart_keep_the_turns_the_rate_made() {
        // 60 rad/s for 0.2 s: 12 rad, one whole turn and 5.717 rad, seen as −0.566 rad.
        let a = t(0, 1.0, 0.0);
        let b = t(200_000_000, (1.0 + 12.0f64).rem_euclid(TAU) as f32, 0.0);
        let d = crank_advance(&a, &b, 0.2);
        assert!((d - 12.0).abs() < 1e-5, "{d}");
        let s = Sample::between(&a, &b, 100_000_000, &info());
        assert!((s.wingbeat_phase - 7.0f64.rem_euclid(TAU)).abs() < 1e-5);
    }
}

//! The virtual rig's physics: a brushless drive with a speed loop and current draw, the
//! four-bar linkage from crank to flap, a rate-limited pitch servo, the passive fold and a
//! six-axis balance whose loads come from the model's clamped-body mode.
//!
//! # The four-bar linkage
//!
//! Crank pivot O₂ at the origin, rocker (wing-root lever) pivot O₄ at distance `d` on the
//! x axis; crank radius `a`, coupler `b`, rocker `c`. Defaults: d = 40 mm, b = 40 mm,
//! c = 20 mm, and `a` solved at start so that the rocker swings ±[`RigParams::flap_amplitude`]
//! (default 45°: a ≈ 13.9 mm). The rocker angle (measured at O₄) is the flap angle φ_r
//! about its mid-swing; the crank phase ψ is the crank angle counted from the crank angle
//! at which the rocker is at its top (φ = −Φ), so ψ = 0 is the top of the stroke as in the
//! model. The linkage is not a sinusoid: its downstroke and upstroke take unequal crank
//! angles (quick return), which the bridge sees against the model's sinusoidal prediction.
//!
//! # The fold
//!
//! The fold is a passive compliant joint; here it follows the model's prescribed fold
//! σ = ½Σ(1 − sin ψ) with ψ the crank phase and Σ a rig parameter
//! ([`RigParams::fold_amplitude`]), i.e. a joint tuned to fold as the model assumes.
//!
//! Units: SI (m, kg, s, rad, N, N m, A, V, W).

use std::f64::consts::{PI, TAU};

use batwing_model::clamped::{loads_at_pose, Mount};
use batwing_model::dynamics::ClampedLoads;
use batwing_model::{Params, WingBody, WingPose};

use batwing_protocol::safety::Setpoints;

use crate::error::RigError;

/// The virtual rig's fixed parameters (SI units, angles in rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigParams {
    /// Flap amplitude Φ of the linkage, rad (±Φ about mid-swing).
    pub flap_amplitude: f64,
    /// Linkage ground length d, m.
    pub ground: f64,
    /// Coupler length b, m.
    pub coupler: f64,
    /// Rocker length c, m.
    pub rocker: f64,
    /// Fold amplitude Σ of the passive fold joint, rad.
    pub fold_amplitude: f64,
    /// Tunnel wind speed, m/s.
    pub wind_speed: f64,
    /// Body pitch on the balance, rad.
    pub mount_pitch: f64,
    /// Crank inertia (rotor through the gearbox, crank, flywheel), kg m².
    pub crank_inertia: f64,
    /// Crank torque per motor amp (torque constant × gear ratio), N m/A.
    pub torque_per_amp: f64,
    /// Motor current limit, A.
    pub current_limit: f64,
    /// Motor winding resistance, Ω.
    pub winding_resistance: f64,
    /// Supply voltage with no load, V.
    pub supply_voltage: f64,
    /// Supply source resistance, Ω.
    pub source_resistance: f64,
    /// Viscous friction at the crank, N m s/rad.
    pub viscous_friction: f64,
    /// Coulomb friction at the crank, N m.
    pub coulomb_friction: f64,
    /// Speed loop proportional gain, N m per rad/s.
    pub speed_kp: f64,
    /// Speed loop integral gain, N m per rad.
    pub speed_ki: f64,
    /// Servo position loop time constant, s.
    pub servo_time_constant: f64,
    /// Servo slew-rate limit, rad/s.
    pub servo_slew: f64,
    /// Servo mechanical travel, ± rad.
    pub servo_travel: f64,
}

impl Default for RigParams {
    fn default() -> Self {
        Self {
            flap_amplitude: 45f64.to_radians(),
            ground: 0.040,
            coupler: 0.040,
            rocker: 0.020,
            fold_amplitude: 45f64.to_radians(),
            wind_speed: 5.0,
            mount_pitch: 0.0,
            crank_inertia: 5e-5,
            torque_per_amp: 0.1,
            current_limit: 8.0,
            winding_resistance: 0.3,
            supply_voltage: 12.0,
            source_resistance: 0.05,
            viscous_friction: 2e-5,
            coulomb_friction: 2e-3,
            speed_kp: 0.02,
            speed_ki: 0.4,
            servo_time_constant: 0.002,
            servo_slew: 2000f64.to_radians(),
            servo_travel: 60f64.to_radians(),
        }
    }
}

/// A crank-rocker four-bar linkage (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FourBar {
    /// Crank radius a, m.
    pub crank: f64,
    /// Coupler b, m.
    pub coupler: f64,
    /// Rocker c, m.
    pub rocker: f64,
    /// Ground d, m.
    pub ground: f64,
    /// Rocker angle at mid-swing, rad.
    mid: f64,
    /// Crank angle at the top of the stroke, rad.
    top: f64,
}

impl FourBar {
    /// Solves the crank radius for a swing of ±`amplitude` (rad) with the given ground,
    /// coupler and rocker (m). None when no crank-rocker gives that swing.
    pub fn design(amplitude: f64, ground: f64, coupler: f64, rocker: f64) -> Option<Self> {
        let (b, c, d) = (coupler, rocker, ground);
        // Rocker angle ∠O₂O₄B when crank and coupler are collinear (|O₂B| = l).
        let at = |l: f64| {
            ((c * c + d * d - l * l) / (2.0 * c * d))
                .clamp(-1.0, 1.0)
                .acos()
        };
        let swing = |a: f64| at(b + a) - at(b - a);
        // Grashof crank-rocker: the crank is the shortest link and a + d ≤ b + c, and the
        // coupler must reach: |d − c| ≤ b − a, b + a ≤ d + c.
        let a_max = (b + c - d)
            .min(d + c - b)
            .min(b - (d - c).abs())
            .min(b.min(c).min(d));
        // Refused too when either is NaN.
        let positive = |v: f64| v > 0.0;
        if !positive(a_max) || !positive(amplitude) || swing(a_max) < 2.0 * amplitude {
            return None;
        }
        let (mut lo, mut hi) = (0.0, a_max);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if swing(mid) < 2.0 * amplitude {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let mut fb = Self {
            crank: 0.5 * (lo + hi),
            coupler,
            rocker,
            ground,
            mid: 0.0,
            top: 0.0,
        };
        // Find the extremes of the rocker angle over a crank turn, then refine the top.
        let n = 3600;
        let (mut gmin, mut tmin) = (f64::INFINITY, 0.0);
        for k in 0..n {
            let th = TAU * k as f64 / n as f64;
            let g = fb.rocker_angle(th);
            if g < gmin {
                gmin = g;
                tmin = th;
            }
        }
        let (mut lo, mut hi) = (tmin - TAU / n as f64, tmin + TAU / n as f64);
        for _ in 0..60 {
            // Golden-section-like ternary search for the minimum.
            let m1 = lo + (hi - lo) / 3.0;
            let m2 = hi - (hi - lo) / 3.0;
            if fb.rocker_angle(m1) < fb.rocker_angle(m2) {
                hi = m2;
            } else {
                lo = m1;
            }
        }
        fb.top = 0.5 * (lo + hi);
        let gmin = fb.rocker_angle(fb.top);
        fb.mid = gmin + amplitude;
        Some(fb)
    }

    /// Rocker angle at crank angle `theta` (both rad, absolute).
    fn rocker_angle(&self, theta: f64) -> f64 {
        let (a, b, c, d) = (self.crank, self.coupler, self.rocker, self.ground);
        let (ax, ay) = (a * theta.cos(), a * theta.sin());
        let (dx, dy) = (ax - d, ay);
        let l2 = dx * dx + dy * dy;
        let l = l2.sqrt();
        let beta = dy.atan2(dx);
        let delta = ((c * c + l2 - b * b) / (2.0 * c * l))
            .clamp(-1.0, 1.0)
            .acos();
        // Angle of O₄B; the ground direction O₄→O₂ is π.
        let g = beta + delta;
        // Report as the angle from O₄O₂, continuous over a turn.
        let mut rel = PI - g;
        while rel < -PI {
            rel += TAU;
        }
        while rel > PI {
            rel -= TAU;
        }
        rel
    }

    /// Flap angle φ_r (rad, positive wing down, −Φ at ψ = 0) at crank phase `psi` (rad).
    pub fn flap(&self, psi: f64) -> f64 {
        self.rocker_angle(psi + self.top) - self.mid
    }

    /// φ, dφ/dψ and d²φ/dψ² at crank phase `psi`.
    pub fn flap_derivatives(&self, psi: f64) -> (f64, f64, f64) {
        let h = 1e-4;
        let (fm, f0, fp) = (self.flap(psi - h), self.flap(psi), self.flap(psi + h));
        (f0, (fp - fm) / (2.0 * h), (fp - 2.0 * f0 + fm) / (h * h))
    }
}

/// The virtual rig's physical state and its measurements.
#[derive(Debug, Clone)]
pub struct VirtualRig {
    params: RigParams,
    model: WingBody,
    mount: Mount,
    linkage: FourBar,
    /// Crank phase ψ, rad, unwrapped.
    psi: f64,
    /// Crank rate, rad/s.
    omega: f64,
    /// Crank acceleration of the last step, rad/s².
    alpha: f64,
    /// Ramped frequency set point, Hz.
    f_ref: f64,
    integ: f64,
    servo: f64,
    servo_rate: f64,
    twist_ratio: f64,
    current: f64,
    bus_voltage: f64,
    loads: ClampedLoads,
    current_limited: bool,
    servo_saturated: bool,
    ramping: bool,
}

/// One instant's measurements (what the telemetry carries), SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurements {
    /// Crank phase in [0, 2π), rad.
    pub crank_angle: f64,
    /// Crank rate, rad/s.
    pub crank_rate: f64,
    /// Flap angle, rad.
    pub flap_angle: f64,
    /// Motor current, A.
    pub motor_current: f64,
    /// Bus voltage, V.
    pub bus_voltage: f64,
    /// Servo angle, rad.
    pub servo_angle: f64,
    /// Balance [Fx, Fy, Fz] N, [Mx, My (nose-up), Mz] N m.
    pub balance: [f64; 6],
    /// Motor current at its limit.
    pub current_limited: bool,
    /// Servo at its slew limit.
    pub servo_saturated: bool,
    /// Frequency set point still ramping.
    pub ramping: bool,
}

impl VirtualRig {
    /// A rig at rest with the default model parameters. Errors when the linkage cannot
    /// give the flap amplitude or the mount is out of range.
    pub fn new(params: RigParams) -> Result<Self, RigError> {
        let linkage = FourBar::design(
            params.flap_amplitude,
            params.ground,
            params.coupler,
            params.rocker,
        )
        .ok_or(RigError::InvalidOption {
            name: "flap amplitude",
            value: params.flap_amplitude.to_degrees(),
            allowed: "an amplitude the four-bar linkage can reach (0 to about 85°)",
        })?;
        let mount = Mount {
            wind_speed: params.wind_speed,
            pitch: params.mount_pitch,
        };
        mount.validate()?;
        let model = WingBody::new(Params::default());
        let mut rig = Self {
            params,
            model,
            mount,
            linkage,
            psi: 0.0,
            omega: 0.0,
            alpha: 0.0,
            f_ref: 0.0,
            integ: 0.0,
            servo: 0.0,
            servo_rate: 0.0,
            twist_ratio: 1.0,
            current: 0.0,
            bus_voltage: params.supply_voltage,
            loads: ClampedLoads {
                aero_force: Default::default(),
                balance_force: Default::default(),
                balance_pitch_moment: 0.0,
                flap_torque: 0.0,
                power: 0.0,
                fold_power: 0.0,
            },
            current_limited: false,
            servo_saturated: false,
            ramping: false,
        };
        rig.loads = rig.loads_at(0.0).0;
        Ok(rig)
    }

    /// The parameters.
    pub fn params(&self) -> &RigParams {
        &self.params
    }

    /// The linkage.
    pub fn linkage(&self) -> &FourBar {
        &self.linkage
    }

    fn pose(&self, flap_accel_extra: f64) -> (WingPose, f64) {
        let (phi, dphi, d2phi) = self.linkage.flap_derivatives(self.psi);
        let half_fold = 0.5 * self.params.fold_amplitude;
        let (s, c) = self.psi.sin_cos();
        (
            WingPose {
                flap: phi,
                flap_rate: dphi * self.omega,
                flap_accel: d2phi * self.omega * self.omega + dphi * flap_accel_extra,
                pitch: self.servo,
                pitch_rate: self.servo_rate,
                fold: half_fold * (1.0 - s),
                fold_rate: -half_fold * c * self.omega,
                twist_ratio: self.twist_ratio,
            },
            dphi,
        )
    }

    /// Loads with crank acceleration `alpha`, and dφ/dψ.
    fn loads_at(&self, alpha: f64) -> (ClampedLoads, f64) {
        let (pose, dphi) = self.pose(alpha);
        (loads_at_pose(&self.model, &self.mount, &pose), dphi)
    }

    /// Advances the rig by `dt` seconds under `sp`.
    pub fn step(&mut self, dt: f64, sp: &Setpoints) {
        let p = self.params;
        let target = self.ramp_frequency(dt, sp);
        let idle = !sp.brake && self.f_ref == 0.0 && target == 0.0 && self.omega.abs() < 0.5;
        let torque_cmd = self.drive_torque(dt, sp, idle);
        self.step_crank(dt, sp, torque_cmd, idle);
        self.step_servo(dt, sp);
        // Supply.
        let electrical =
            torque_cmd * self.omega + self.current * self.current * p.winding_resistance;
        let bus_current = (electrical / p.supply_voltage).max(0.0);
        self.bus_voltage = p.supply_voltage - p.source_resistance * bus_current;
        self.loads = self.loads_at(self.alpha).0;
    }

    /// Ramps the frequency reference towards the set point (Hz, at the ramp rate in Hz/s;
    /// to zero at once under the brake) and returns the set point.
    fn ramp_frequency(&mut self, dt: f64, sp: &Setpoints) -> f64 {
        let target = if sp.brake {
            0.0
        } else {
            sp.motor_frequency_hz as f64
        };
        let ramp = (sp.ramp_hz_per_s as f64).max(0.0) * dt;
        let diff = target - self.f_ref;
        self.f_ref += diff.clamp(-ramp, ramp);
        self.ramping = (target - self.f_ref).abs() > 1e-9;
        if sp.brake {
            self.f_ref = 0.0;
        }
        target
    }

    /// The drive's torque command, N m: dynamic braking, idle, or the PI speed loop with
    /// its current limit and anti-windup. Sets the motor current, A.
    fn drive_torque(&mut self, dt: f64, sp: &Setpoints, idle: bool) -> f64 {
        let p = self.params;
        let omega_ref = TAU * self.f_ref;
        let mut torque_cmd = if sp.brake {
            // Dynamic braking: full current against the motion.
            self.integ = 0.0;
            -self.omega.signum() * p.current_limit * p.torque_per_amp
        } else if idle {
            self.integ = 0.0;
            0.0
        } else {
            let e = omega_ref - self.omega;
            self.integ += e * dt;
            p.speed_kp * e + p.speed_ki * self.integ
        };
        let max_torque = p.current_limit * p.torque_per_amp;
        self.current_limited = torque_cmd.abs() >= max_torque;
        if self.current_limited {
            torque_cmd = torque_cmd.clamp(-max_torque, max_torque);
            // Anti-windup: hold the integrator where the limit is.
            if !sp.brake && !idle {
                self.integ = (torque_cmd - p.speed_kp * (omega_ref - self.omega)) / p.speed_ki;
            }
        }
        self.current = torque_cmd / p.torque_per_amp;
        torque_cmd
    }

    /// Integrates the crank under `torque_cmd` (N m) against the wing's load torque, linear
    /// in the crank acceleration (τ = τ₀ + J_w α), and friction.
    fn step_crank(&mut self, dt: f64, sp: &Setpoints, torque_cmd: f64, idle: bool) {
        let p = self.params;
        let (l0, dphi) = self.loads_at(0.0);
        let (l1, _) = self.loads_at(1.0);
        let tau0 = l0.flap_torque * dphi;
        let j_wing = (l1.flap_torque - l0.flap_torque) * dphi;
        let friction = p.viscous_friction * self.omega
            + p.coulomb_friction * (self.omega / 0.05).clamp(-1.0, 1.0);
        let j = p.crank_inertia + j_wing.max(0.0);
        let alpha = (torque_cmd - tau0 - friction) / j;
        self.alpha = alpha;
        let omega_new = self.omega + alpha * dt;
        // Braking or idle, the crank stops where the rate would cross zero and stays held
        // (the brake, the gearbox and friction hold it at rest).
        let crossed = self.omega == 0.0 || omega_new.signum() != self.omega.signum();
        if idle || (sp.brake && crossed) {
            self.omega = 0.0;
            self.alpha = 0.0;
            self.current = 0.0;
        } else {
            self.omega = omega_new;
        }
        self.psi += self.omega * dt;
        if self.psi >= TAU || self.psi < 0.0 {
            self.psi = self.psi.rem_euclid(TAU);
        }
    }

    /// The servo: a first-order position loop on the root pitch waveform, slew- and
    /// travel-limited.
    fn step_servo(&mut self, dt: f64, sp: &Setpoints) {
        let p = self.params;
        let w = sp.servo;
        let target_pitch = (-(w.pitch_amplitude as f64) * (self.psi + w.pitch_phase as f64).sin()
            + w.pitch_offset as f64)
            .clamp(-p.servo_travel, p.servo_travel);
        let mut rate = (target_pitch - self.servo) / p.servo_time_constant.max(dt);
        self.servo_saturated = rate.abs() > p.servo_slew;
        rate = rate.clamp(-p.servo_slew, p.servo_slew);
        self.servo = (self.servo + rate * dt).clamp(-p.servo_travel, p.servo_travel);
        self.servo_rate = rate;
        self.twist_ratio = w.twist_ratio as f64;
    }

    /// The measurements now.
    pub fn measure(&self) -> Measurements {
        let l = &self.loads;
        Measurements {
            crank_angle: self.psi.rem_euclid(TAU),
            crank_rate: self.omega,
            flap_angle: self.linkage.flap(self.psi),
            motor_current: self.current,
            bus_voltage: self.bus_voltage,
            servo_angle: self.servo,
            balance: [
                l.balance_force[0],
                0.0,
                l.balance_force[1],
                0.0,
                l.balance_pitch_moment,
                0.0,
            ],
            current_limited: self.current_limited,
            servo_saturated: self.servo_saturated,
            ramping: self.ramping,
        }
    }

    /// Shaft power at the crank (motor torque × crank rate), W.
    pub fn shaft_power(&self) -> f64 {
        self.current * self.params.torque_per_amp * self.omega
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use batwing_protocol::safety::{ServoWave, Setpoints};

    #[test]
    fn linkage_gives_the_amplitude_with_the_top_at_zero_phase() {
        let p = RigParams::default();
        let fb = FourBar::design(p.flap_amplitude, p.ground, p.coupler, p.rocker).unwrap();
        assert!((fb.crank - 0.0139).abs() < 0.0005, "crank {}", fb.crank);
        let amp = p.flap_amplitude;
        assert!((fb.flap(0.0) + amp).abs() < 1e-9);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for k in 0..3600 {
            let f = fb.flap(TAU * k as f64 / 3600.0);
            lo = lo.min(f);
            hi = hi.max(f);
        }
        assert!(
            (lo + amp).abs() < 1e-6 && (hi - amp).abs() < 1e-4,
            "{lo} {hi}"
        );
        // Derivatives agree with finite differences of the angle.
        let (_, d1, _) = fb.flap_derivatives(1.0);
        let fd = (fb.flap(1.001) - fb.flap(0.999)) / 0.002;
        assert!((d1 - fd).abs() < 1e-4);
        assert!(FourBar::design(89f64.to_radians(), 0.04, 0.04, 0.02).is_some());
        assert!(FourBar::design(0.0, 0.04, 0.04, 0.02).is_none());
    }

    fn run(rig: &mut VirtualRig, sp: &Setpoints, seconds: f64) {
        let dt = 2.5e-4;
        for _ in 0..(seconds / dt) as usize {
            rig.step(dt, sp);
        }
    }

    #[test]
    fn speed_loop_follows_the_ramp_and_draws_current() {
        let mut rig = VirtualRig::new(RigParams::default()).unwrap();
        let sp = Setpoints {
            motor_frequency_hz: 8.0,
            ramp_hz_per_s: 20.0,
            servo: ServoWave {
                pitch_amplitude: 15f32.to_radians(),
                pitch_phase: 0.5,
                pitch_offset: 0.05,
                twist_ratio: 2.0,
            },
            brake: false,
        };
        run(&mut rig, &sp, 1.5);
        // Mean crank rate over two seconds at the target.
        let dt = 2.5e-4;
        let (mut sum, mut power, mut fz, n) = (0.0, 0.0, 0.0, 8000);
        for _ in 0..n {
            rig.step(dt, &sp);
            sum += rig.measure().crank_rate;
            power += rig.shaft_power();
            fz += rig.measure().balance[2];
        }
        let f = sum / n as f64 / TAU;
        assert!((f - 8.0).abs() < 0.05, "mean frequency {f}");
        assert!(power / n as f64 > 0.0, "the drive does work");
        assert!(fz / n as f64 > 0.0, "flapping at 5 m/s lifts");
        let m = rig.measure();
        assert!(m.bus_voltage < 12.0 && m.bus_voltage > 10.0);
        assert!(m.servo_angle.abs() <= RigParams::default().servo_travel);
    }

    #[test]
    fn brake_stops_the_crank_fast_and_stays() {
        let mut rig = VirtualRig::new(RigParams::default()).unwrap();
        let mut sp = Setpoints {
            motor_frequency_hz: 10.0,
            ramp_hz_per_s: 50.0,
            ..Setpoints::safe(400.0)
        };
        run(&mut rig, &sp, 1.0);
        assert!(rig.measure().crank_rate > 50.0);
        sp.brake = true;
        sp.motor_frequency_hz = 0.0;
        run(&mut rig, &sp, 0.1);
        assert_eq!(rig.measure().crank_rate, 0.0);
        run(&mut rig, &sp, 0.5);
        assert_eq!(rig.measure().crank_rate, 0.0);
    }

    #[test]
    fn safe_ramp_stops_within_a_watchdog_time() {
        let mut rig = VirtualRig::new(RigParams::default()).unwrap();
        let sp = Setpoints {
            motor_frequency_hz: 12.0,
            ramp_hz_per_s: 50.0,
            ..Setpoints::safe(400.0)
        };
        run(&mut rig, &sp, 1.0);
        let stop = Setpoints::safe(400.0);
        run(&mut rig, &stop, 0.1);
        assert_eq!(rig.measure().crank_rate, 0.0);
    }

    #[test]
    fn servo_is_rate_limited() {
        let mut rig = VirtualRig::new(RigParams::default()).unwrap();
        let sp = Setpoints {
            servo: ServoWave {
                pitch_amplitude: 0.0,
                pitch_phase: 0.0,
                pitch_offset: 50f32.to_radians(),
                twist_ratio: 1.0,
            },
            ..Setpoints::safe(400.0)
        };
        rig.step(1e-3, &sp);
        let slew = RigParams::default().servo_slew;
        assert!(rig.measure().servo_angle <= slew * 1e-3 + 1e-12);
        assert!(rig.measure().servo_saturated);
        run(&mut rig, &sp, 0.2);
        assert!((rig.measure().servo_angle - 50f64.to_radians()).abs() < 1e-3);
    }
}

//! One wingbeat of a periodic orbit as a time series: the kinematics, the loads of the
//! segments at 1/4 and 3/4 semispan, the power and the body state (the paper's Fig. 4–7).

use std::f64::consts::TAU;

use serde::{Deserialize, Serialize};

use crate::dynamics::{BodyState, SegmentLoad, WingBody};
use crate::integrate::FlightState;
use crate::kinematics::WingPose;
use crate::orbit::Orbit;
use crate::params::MAX_SEGMENTS;

/// Lift, thrust (normalised by the weight m g) and eAoA of one blade element of one wing.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SegmentSample {
    /// Z force of the segment / (m g).
    pub lift: f64,
    /// X force of the segment / (m g).
    pub thrust: f64,
    /// Effective angle of attack, rad.
    pub alpha: f64,
}

impl SegmentSample {
    fn from_load(load: &SegmentLoad, weight: f64) -> Self {
        Self {
            lift: load.force.z / weight,
            thrust: load.force.x / weight,
            alpha: load.alpha(),
        }
    }
}

/// Everything the model reports at one instant of a wingbeat.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WingbeatSample {
    /// Time as a fraction of the wingbeat period, t/T.
    pub t_over_period: f64,
    /// The integrated state (body, phase, ∫P⁺dt from the start of the wingbeat).
    pub state: FlightState,
    /// Root flap angle φ_r, rad.
    pub flap: f64,
    /// Root pitch angle θ_r, rad.
    pub pitch: f64,
    /// Fold angle σ, rad.
    pub fold: f64,
    /// Segment at 1/4 semispan (index ⌊N/4⌋).
    pub quarter: SegmentSample,
    /// Segment at 3/4 semispan (index ⌊3N/4⌋).
    pub three_quarter: SegmentSample,
    /// Total lift of both wings / (m g).
    pub lift: f64,
    /// Total thrust of both wings / (m g).
    pub thrust: f64,
    /// Flapping joint torque of both wings, N m.
    pub flap_torque: f64,
    /// P_tot, W.
    pub power: f64,
    /// Fold-hinge power, W.
    pub fold_power: f64,
}

/// Indices (0-based) of the segments at 1/4 and 3/4 semispan.
pub fn reported_segments(segments: usize) -> (usize, usize) {
    (segments / 4, (3 * segments) / 4)
}

/// The instantaneous report at `state` under the orbit's command.
pub fn sample(
    model: &WingBody,
    orbit: &Orbit,
    state: &FlightState,
    t_over_period: f64,
) -> WingbeatSample {
    let p = model.params();
    let cmd = &orbit.command;
    let pose = WingPose::at_phase(p, cmd, state.wingbeat_phase, TAU * cmd.frequency_hz);
    let mut segs = [SegmentLoad::default(); MAX_SEGMENTS];
    let terms = model.terms(&state.body, &pose, Some(&mut segs[..]));
    let ff = WingBody::solve_free(&terms, pose.flap_accel);
    let w = p.weight();
    let (iq, i3) = reported_segments(p.segments);
    WingbeatSample {
        t_over_period,
        state: *state,
        flap: pose.flap,
        pitch: pose.pitch,
        fold: pose.fold,
        quarter: SegmentSample::from_load(&segs[iq], w),
        three_quarter: SegmentSample::from_load(&segs[i3], w),
        lift: ff.aero_force[1] / w,
        thrust: ff.aero_force[0] / w,
        flap_torque: ff.flap_torque,
        power: ff.power,
        fold_power: ff.fold_power,
    }
}

/// One wingbeat of `orbit`, sampled at every integration step (steps_per_wingbeat + 1
/// samples, the last at t = T). Each shooting interval is integrated from its own node, so
/// the unstable pitch mode cannot grow; X and Z are carried across the nodes.
pub fn wingbeat(model: &WingBody, orbit: &Orbit) -> Vec<WingbeatSample> {
    let p = model.params();
    let m = orbit.nodes.len();
    let steps = p.steps_per_wingbeat / m;
    let f = orbit.command.frequency_hz;
    let h = 1.0 / (f * (steps * m) as f64);
    let total = steps * m;
    let mut out = Vec::with_capacity(total + 1);
    let (mut x, mut z, mut work) = (0.0, 0.0, 0.0);
    let mut last = orbit.initial_state();
    for (j, node) in orbit.nodes.iter().enumerate() {
        let mut s = FlightState {
            body: BodyState::from_reduced(node, x, z),
            wingbeat_phase: TAU * j as f64 / m as f64,
            positive_work: work,
        };
        for k in 0..steps {
            let i = j * steps + k;
            out.push(sample(model, orbit, &s, i as f64 / total as f64));
            s = model.rk4_step(&orbit.command, &s, h);
        }
        x = s.body.x;
        z = s.body.z;
        work = s.positive_work;
        last = s;
    }
    out.push(sample(model, orbit, &last, 1.0));
    out
}

//! The wingbeat tracker: mean positive power and cost of transport over the last complete
//! wingbeat, from the crossings of the wingbeat phase ψ through multiples of 2π.

use std::f64::consts::TAU;

use batwing_model::FlightState;
use serde::{Deserialize, Serialize};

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

/// The index of the first boundary 2πk above `wingbeat_phase` ψ (rad), with a phase within
/// [`PHASE_TOLERANCE`] of a boundary counted as on it (saturating for huge phases).
pub fn next_boundary(wingbeat_phase: f64) -> i64 {
    ((wingbeat_phase + PHASE_TOLERANCE) / TAU).floor() as i64 + 1
}

impl Wingbeat {
    /// A tracker that counts a wingbeat as started when ψ(0) is a multiple of 2π.
    pub fn new(time: f64, state: &FlightState) -> Self {
        let k = (state.wingbeat_phase / TAU).round();
        let on_boundary = (state.wingbeat_phase - TAU * k).abs() <= PHASE_TOLERANCE;
        Self {
            start: on_boundary.then_some((time, state.body.x, state.positive_work)),
            next: next_boundary(state.wingbeat_phase),
            ..Self::default()
        }
    }

    /// Records the move from (t0, s0) to (t1, s1): at every multiple of 2π that ψ reaches
    /// (within [`PHASE_TOLERANCE`]) in the move, interpolates t, X and ∫P⁺dt linearly (ψ is
    /// linear in t within a sub-step) and closes a wingbeat. Only the last two boundaries
    /// of a move can set the averages; the ones before are counted without being visited.
    pub fn observe(&mut self, t0: f64, s0: &FlightState, t1: f64, s1: &FlightState, weight: f64) {
        let (p0, p1) = (s0.wingbeat_phase, s1.wingbeat_phase);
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

    /// Wraps `wingbeat_phase` ψ by the whole wingbeats it has passed in this tracker's frame (ψ − 2πm,
    /// m = next − 1), so that the integrated phase stays within a turn of [0, 2π) and keeps
    /// its precision at any time; the tracker's next boundary becomes 2π.
    pub fn wrap(&mut self, wingbeat_phase: &mut f64) {
        let m = self.next - 1;
        if m != 0 {
            *wingbeat_phase -= TAU * m as f64;
            self.next = 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::TAU;

    use batwing_model::BodyState;

    use super::*;

    fn at(phase: f64, x: f64, w: f64) -> FlightState {
        FlightState {
            body: BodyState {
                x,
                ..BodyState::default()
            },
            wingbeat_phase: phase,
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

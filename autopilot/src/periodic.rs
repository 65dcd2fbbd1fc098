//! The periodic design with the host's delay in it: the wingbeat split into M equal phase
//! intervals ψ_k = 2πk/M; over interval k the previous command u_{k−1} stays in force for
//! the delay δ (a host samples the crossing up to one communication step late and its
//! plant sees the new command one step later still: δ = 1.5 steps on average), then u_k
//! holds until ψ_{k+1}. Each interval's map is linearised about the trimmed orbit in the
//! state z_k = (s_k, u_{k−1}) (5 + 3), the periodic LQR runs on these maps, and the
//! closed loop's multipliers over one wingbeat are the eigenvalues of Π_k (F_k − G_kK_k).

use std::f64::consts::TAU;

use batwing_model::floquet::{self, FloquetMultiplier};
use batwing_model::{BodyState, FlightState, Orbit, WingBody};
use nalgebra::{DMatrix, DVector};

use crate::error::DesignError;
use crate::law::{Law, MAX_INTERVALS};
use crate::lqr::periodic_lqr;
use crate::map::{Held, Reduced, WingbeatMap, INPUT_LEN, STATE_LEN};
use crate::weights::{Weights, DIFFERENCE_STEP};

/// Length of the design's state z = (s, u_{k−1}).
const AUGMENTED_LEN: usize = STATE_LEN + INPUT_LEN;

/// Refuses a closed loop with a multiplier |μ| ≥ 1 (or one that is not a number).
pub fn refuse_unstable(closed_loop: &[FloquetMultiplier]) -> Result<(), DesignError> {
    let max_modulus = closed_loop
        .iter()
        .map(|m| m.modulus)
        .fold(0.0, |a: f64, m| if m.is_nan() { m } else { a.max(m) });
    let stable = max_modulus < 1.0;
    if stable {
        Ok(())
    } else {
        Err(DesignError::Unstable { max_modulus })
    }
}

/// The delay the design assumes for host communication steps of `host_step` s: the
/// crossing is sampled on average half a step late, and the command reaches the plant one
/// step after the sample, 1.5 steps in all.
pub fn host_delay(host_step: f64) -> f64 {
    1.5 * host_step
}

/// One interval's linearisation: ∂s_{k+1}/∂s_k, ∂s_{k+1}/∂u_{k−1}, ∂s_{k+1}/∂u_k.
struct Linear {
    a: DMatrix<f64>,
    e: DMatrix<f64>,
    b: DMatrix<f64>,
}

/// Central differences of `f` at `x` with relative step `eps`, one column per component
/// of `x`; `None` when a value is not finite.
fn jacobian<const N: usize>(
    x: &nalgebra::SVector<f64, N>,
    eps: f64,
    f: impl Fn(&nalgebra::SVector<f64, N>) -> Option<Reduced>,
) -> Option<DMatrix<f64>> {
    let mut j = DMatrix::zeros(STATE_LEN, N);
    for k in 0..N {
        let d = eps * (1.0 + x[k].abs());
        let (mut plus, mut minus) = (*x, *x);
        plus[k] += d;
        minus[k] -= d;
        let col = (f(&plus)? - f(&minus)?) / (2.0 * d);
        j.set_column(k, &col);
    }
    j.iter().all(|v| v.is_finite()).then_some(j)
}

/// The linearisation of interval `ends` = (ψ_k, ψ_{k+1}) at the orbit's state `s` with
/// the trim's inputs `u` on both sides of the delay `delay` s.
fn linearise(
    map: &WingbeatMap,
    s: &Reduced,
    ends: (f64, f64),
    u: &Held,
    delay: f64,
) -> Option<Linear> {
    let eps = DIFFERENCE_STEP;
    Some(Linear {
        a: jacobian(s, eps, |x| map.interval(x, ends, u, u, delay))?,
        e: jacobian(u, eps, |x| map.interval(s, ends, x, u, delay))?,
        b: jacobian(u, eps, |x| map.interval(s, ends, u, x, delay))?,
    })
}

/// F_k = [[A, E + B], [0, I]] and G_k = [[B], [I]]: z_{k+1} = F_k z_k + G_k v_k with the
/// step v_k = u_k − u_{k−1} as the design's input.
fn augmented(l: &Linear) -> (DMatrix<f64>, DMatrix<f64>) {
    let mut f = DMatrix::zeros(AUGMENTED_LEN, AUGMENTED_LEN);
    f.view_mut((0, 0), (STATE_LEN, STATE_LEN)).copy_from(&l.a);
    f.view_mut((0, STATE_LEN), (STATE_LEN, INPUT_LEN))
        .copy_from(&(&l.e + &l.b));
    f.view_mut((STATE_LEN, STATE_LEN), (INPUT_LEN, INPUT_LEN))
        .fill_with_identity();
    let mut g = DMatrix::zeros(AUGMENTED_LEN, INPUT_LEN);
    g.view_mut((0, 0), (STATE_LEN, INPUT_LEN)).copy_from(&l.b);
    g.view_mut((STATE_LEN, 0), (INPUT_LEN, INPUT_LEN))
        .fill_with_identity();
    (f, g)
}

/// Eigenvalues of a square `m` by falling modulus.
pub fn multipliers_of(m: &DMatrix<f64>) -> Vec<FloquetMultiplier> {
    floquet::sorted(m.complex_eigenvalues().iter())
}

/// The orbit's reduced state at each ψ_k (Z = 0 at ψ_0) under the trim's inputs, stepped
/// as the design's interval maps step it.
fn orbit_states(
    map: &WingbeatMap,
    start: Reduced,
    u: &Held,
    m: usize,
    delay: f64,
) -> Result<Vec<Reduced>, DesignError> {
    let mut states = vec![start];
    for k in 0..m - 1 {
        let ends = (TAU * k as f64 / m as f64, TAU * (k + 1) as f64 / m as f64);
        let next = map
            .interval(&states[k], ends, u, u, delay)
            .ok_or(DesignError::NonFiniteMap)?;
        states.push(next);
    }
    Ok(states)
}

/// Designs the periodic law about `orbit` of `model` with `weights` (its intervals M and
/// host step); returns the law and the closed loop's multipliers over one wingbeat (8, by
/// falling modulus). Refuses an M outside 1 ..= [`MAX_INTERVALS`], a delay that is not
/// shorter than an interval, and a closed loop with |μ| ≥ 1.
pub fn periodic_design(
    model: &WingBody,
    orbit: &Orbit,
    weights: &Weights,
) -> Result<(Law, Vec<FloquetMultiplier>), DesignError> {
    let c = orbit.command;
    let m = weights.intervals;
    let delay = host_delay(weights.host_step);
    if !(1..=MAX_INTERVALS).contains(&m) || delay * c.frequency_hz * m as f64 >= 0.5 {
        return Err(DesignError::Intervals {
            intervals: m,
            delay,
            interval: 1.0 / (c.frequency_hz * m as f64),
        });
    }
    let map = WingbeatMap::new(model.clone(), c.twist_ratio, c.fold_amplitude);
    let u = Held::new(c.frequency_hz, c.pitch_offset, c.pitch_phase);
    let r = orbit.initial_reduced();
    let states = orbit_states(
        &map,
        Reduced::new(r[0], r[1], r[2], r[3], 0.0),
        &u,
        m,
        delay,
    )?;
    let (mut f, mut g) = (Vec::new(), Vec::new());
    for (k, s) in states.iter().enumerate() {
        let ends = (TAU * k as f64 / m as f64, TAU * (k + 1) as f64 / m as f64);
        let l = linearise(&map, s, ends, &u, delay).ok_or(DesignError::NonFiniteMap)?;
        let (fk, gk) = augmented(&l);
        f.push(fk);
        g.push(gk);
    }
    let q = DVector::from_iterator(
        AUGMENTED_LEN,
        weights
            .state
            .iter()
            .chain(&weights.input)
            .map(|m| 1.0 / (m * m)),
    );
    let rw = DVector::from_iterator(INPUT_LEN, weights.input_step.iter().map(|m| 1.0 / (m * m)));
    let gains = periodic_lqr(&f, &g, &q, &rw)?;
    let product = (1..m).fold(&f[0] - &g[0] * &gains[0], |p, k| {
        (&f[k] - &g[k] * &gains[k]) * p
    });
    let closed_loop = multipliers_of(&product);
    refuse_unstable(&closed_loop)?;
    let mut law = Law {
        intervals: m,
        gain: [[[0.0; STATE_LEN]; INPUT_LEN]; MAX_INTERVALS],
        held_gain: [[[0.0; INPUT_LEN]; INPUT_LEN]; MAX_INTERVALS],
        trim_state: [[0.0; STATE_LEN]; MAX_INTERVALS],
        trim_rate: [[0.0; STATE_LEN]; MAX_INTERVALS],
        trim_input: u.into(),
        authority: weights.authority,
    };
    for (k, s) in states.iter().enumerate() {
        let kk = &gains[k];
        law.gain[k] = std::array::from_fn(|j| std::array::from_fn(|i| kk[(j, i)]));
        // v = −K z, u_k = u_{k−1} + v: the gain on u_{k−1} − u* is K_u − I.
        law.held_gain[k] = std::array::from_fn(|j| {
            std::array::from_fn(|i| kk[(j, STATE_LEN + i)] - if i == j { 1.0 } else { 0.0 })
        });
        law.trim_state[k] = (*s).into();
        let at = FlightState {
            body: BodyState::from_reduced(&[s[0], s[1], s[2], s[3]], 0.0, s[4]),
            wingbeat_phase: TAU * k as f64 / m as f64,
            positive_work: 0.0,
        };
        let d = model.derivative(&c, &at);
        law.trim_rate[k] = [d[2], d[3], d[4], d[5], d[1]];
    }
    Ok((law, closed_loop))
}

#[cfg(test)]
mod tests {
    use super::*;
    use batwing_model::trim::trim;
    use batwing_model::{FlightCase, Params};

    fn orbit(speed: f64, twist: f64) -> (WingBody, Orbit) {
        let params = Params::default();
        let case = FlightCase::level(speed, twist, 45f64.to_radians());
        let orbit = trim(&params, &case).unwrap().orbit.unwrap();
        (WingBody::new(params), orbit)
    }

    /// On the orbit with the trim's command in force the law commands the trim, at every
    /// interval; the loop has the 8 multipliers of (s, u_prev), all inside the unit circle.
    #[test]
    fn the_periodic_law_holds_the_orbit_and_is_stable() {
        let (model, orbit) = orbit(8.0, 2.0);
        let (law, mu) = periodic_design(&model, &orbit, &Weights::default()).unwrap();
        assert_eq!(law.intervals, MAX_INTERVALS);
        assert_eq!(mu.len(), AUGMENTED_LEN);
        assert!(mu[0].modulus < 1.0, "{mu:?}");
        for k in 0..law.intervals {
            let u = law.command(k, &law.trim_state[k], &law.trim_input);
            assert_eq!(u, law.trim_input, "interval {k}");
        }
        // The orbit's states step on to the next interval's and back to the start (to the
        // RK4 difference between the interval steps and the trim's 120 a wingbeat).
        let c = orbit.command;
        let map = WingbeatMap::new(model, c.twist_ratio, c.fold_amplitude);
        let u = Held::from(law.trim_input);
        let m = law.intervals;
        let last = Reduced::from(law.trim_state[m - 1]);
        let ends = (TAU * (m - 1) as f64 / m as f64, TAU);
        let back = map.interval(&last, ends, &u, &u, host_delay(1e-3)).unwrap();
        let start = Reduced::from(law.trim_state[0]);
        assert!((back - start).amax() < 1e-4, "{back} / {start}");
    }

    /// A delay of half an interval or more, or an M beyond the FMU's, is refused.
    #[test]
    fn a_delay_past_half_an_interval_or_too_many_intervals_is_refused() {
        let (model, orbit) = orbit(5.0, 1.0);
        let slow = Weights {
            host_step: 0.02,
            ..Weights::default()
        };
        let many = Weights {
            intervals: MAX_INTERVALS + 1,
            ..Weights::default()
        };
        for w in [slow, many] {
            assert!(matches!(
                periodic_design(&model, &orbit, &w),
                Err(DesignError::Intervals { .. })
            ));
        }
    }
}

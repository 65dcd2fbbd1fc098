//! The vocabulary of periodic flight that every solver above it shares: the flight case a
//! trim solves ([`FlightCase`]), a start guess ([`StartGuess`]), a periodic [`Orbit`],
//! phase wrapping ([`wrap_phase`]), the solver tolerances ([`SolverTolerances`]) and the
//! flyable limit on the body pitch ([`FLYABLE_BODY_PITCH_LIMIT`]).

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use serde::{Deserialize, Serialize};

use crate::dynamics::BodyState;
use crate::error::ModelError;
use crate::floquet::{max_modulus, FloquetMultiplier};
use crate::integrate::FlightState;
use crate::kinematics::{validate_fold, validate_twist, WingCommand};

/// Largest |θ_b| a flyable orbit may reach over its wingbeat, rad (π/2: the body stays upright).
pub const FLYABLE_BODY_PITCH_LIMIT: f64 = FRAC_PI_2;

/// One flight condition to trim: commanded mean velocities, twist and fold.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FlightCase {
    /// Mean forward speed U_x, m/s (> 0).
    pub speed: f64,
    /// Mean climb rate U_z, m/s (0 for level flight).
    pub climb_rate: f64,
    /// Twist ratio ξ.
    pub twist_ratio: f64,
    /// Fold amplitude Σ, rad.
    pub fold_amplitude: f64,
}

impl FlightCase {
    /// Level flight at `speed` (m/s) with twist ratio `twist_ratio` and fold `fold_amplitude` (rad).
    pub fn level(speed: f64, twist_ratio: f64, fold_amplitude: f64) -> Self {
        Self {
            speed,
            climb_rate: 0.0,
            twist_ratio,
            fold_amplitude,
        }
    }

    /// Checks the case: speed finite and > 0 (at most 40 m/s), climb finite, ξ and Σ in range.
    pub fn validate(&self) -> Result<(), ModelError> {
        if !(self.speed.is_finite() && self.speed > 0.0 && self.speed <= 40.0) {
            return Err(ModelError::invalid(
                "speed",
                self.speed,
                "a finite forward speed > 0 and ≤ 40 m/s",
            ));
        }
        if !(self.climb_rate.is_finite() && self.climb_rate.abs() <= self.speed) {
            return Err(ModelError::invalid(
                "climb_rate",
                self.climb_rate,
                "finite and no larger in size than the speed",
            ));
        }
        validate_twist(self.twist_ratio)?;
        validate_fold(self.fold_amplitude)
    }
}

/// A start guess of a periodic solve: the kinematics and the body pitch every node starts at.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StartGuess {
    /// Pitch phase Θ_p, rad.
    pub pitch_phase: f64,
    /// Pitch offset Θ_o, rad.
    pub pitch_offset: f64,
    /// Flapping frequency f, Hz.
    pub frequency_hz: f64,
    /// Initial body pitch θ_b(0), rad.
    pub body_pitch: f64,
}

/// A periodic orbit: the command and the body state at every shooting node.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Orbit {
    /// The wing command (f, Θ_p, Θ_o, ξ, Σ) of the orbit.
    pub command: WingCommand,
    /// Reduced body state (θ_b, Ẋ, Ż, θ̇_b) at the M shooting nodes, node 0 at ψ = 0.
    pub nodes: Vec<[f64; 4]>,
    /// Largest absolute residual of the periodicity, continuity and mean-velocity
    /// equations (rad, m/s, rad/s).
    pub residual: f64,
    /// f-component of the unit tangent of the family at this orbit (0 at the minimum of f).
    pub frequency_tangent: f64,
    /// Floquet multipliers of the reduced wingbeat map at fixed kinematics, by falling
    /// modulus ([`crate::floquet`]).
    #[serde(default)]
    pub multipliers: Vec<FloquetMultiplier>,
}

impl Orbit {
    /// Body state at ψ = 0 with X = Z = 0.
    pub fn initial_body(&self) -> BodyState {
        BodyState::from_reduced(&self.nodes[0], 0.0, 0.0)
    }
    /// The reduced state (θ_b rad, Ẋ m/s, Ż m/s, θ̇_b rad/s) at ψ = 0.
    pub fn initial_reduced(&self) -> [f64; 4] {
        self.nodes[0]
    }
    /// Largest Floquet multiplier modulus (NaN when none were computed).
    pub fn max_multiplier(&self) -> f64 {
        max_modulus(&self.multipliers)
    }
    /// Flight state at ψ = 0 with X = Z = 0 and no work done yet.
    pub fn initial_state(&self) -> FlightState {
        FlightState {
            body: self.initial_body(),
            wingbeat_phase: 0.0,
            positive_work: 0.0,
        }
    }
}

/// Tolerances and iteration limits of the periodic solvers (Newton, continuation, locator).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SolverTolerances {
    /// Residual (max norm) at which a periodic solve counts as converged (rad, m/s, rad/s).
    pub tolerance: f64,
    /// Newton iterations allowed for a cold periodic solve.
    pub max_newton: usize,
    /// Iterations of the turning-point locator (and steps of a local trim's descent).
    pub max_locator_iterations: usize,
    /// The locator stops when its bracket is shorter than this in the continuation's
    /// weighted metric (rad-like units).
    pub bracket_tolerance: f64,
}

impl Default for SolverTolerances {
    fn default() -> Self {
        Self {
            tolerance: 1e-11,
            max_newton: 40,
            max_locator_iterations: 80,
            bracket_tolerance: 1e-7,
        }
    }
}

/// Wraps a phase (rad) into (−π, π].
pub fn wrap_phase(phase: f64) -> f64 {
    let mut p = phase.rem_euclid(TAU);
    if p > PI {
        p -= TAU;
    }
    p
}

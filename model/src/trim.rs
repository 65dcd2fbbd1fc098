//! The minimum-frequency trim (docs/model.md §6, the paper's (10)): the types of a trim case and
//! its result, and the two searches.
//!
//! - [`trim_with`], the trim: the lowest *flyable* minimum of f over the whole atlas of
//!   periodic-orbit branches ([`crate::atlas`]). Global over the branches the atlas finds.
//! - [`trim_local`], the fast local trim: Newton solves from six fixed starts
//!   ([`default_starts`]) and warm orbits, each followed downhill in f by continuation to
//!   its nearest minimum ([`crate::continuation`]); keeps the lowest. It finds a local
//!   minimum only, and does not check flyability.
//!
//! The periodic orbits themselves are solved by multiple shooting ([`crate::shooting`]).

use std::f64::consts::{PI, TAU};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::atlas::{atlas, Atlas, AtlasMinimum, AtlasOptions, OrbitProfile, WingbeatCount};
use crate::continuation::{phase_tangent, tangent_f, Continuation};
use crate::dynamics::{BodyState, WingBody};
use crate::error::ModelError;
use crate::floquet::FloquetMultiplier;
use crate::integrate::FlightState;
use crate::kinematics::{validate_fold, validate_twist, WingCommand};
use crate::params::Params;
use crate::shooting::{unknowns, Shooting};

/// One flight condition to trim: commanded mean velocities, twist and fold.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrimCase {
    /// Mean forward speed U_x, m/s (> 0).
    pub speed: f64,
    /// Mean climb rate U_z, m/s (0 for level flight).
    pub climb_rate: f64,
    /// Twist ratio ξ.
    pub twist_ratio: f64,
    /// Fold amplitude Σ, rad.
    pub fold_amplitude: f64,
}

impl TrimCase {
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

/// A starting guess for the trim.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrimStart {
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
        crate::floquet::max_modulus(&self.multipliers)
    }
    /// Flight state at ψ = 0 with X = Z = 0 and no work done yet.
    pub fn initial_state(&self) -> FlightState {
        FlightState {
            body: self.initial_body(),
            phase: 0.0,
            positive_work: 0.0,
        }
    }
}

/// Why the trim stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// df/dΘ_p = 0 was met: the step in Θ_p fell below tolerance at a converged orbit.
    MinimumFound,
    /// The best branch's minimisation ran out of iterations; the best orbit so far is kept.
    IterationLimit,
    /// No start gave a converged periodic orbit.
    NoStartConverged,
    /// Periodic orbits exist, but no located minimum of f is flyable (|θ_b| stays below
    /// the limit over the wingbeat at none of them).
    NoFlyableMinimum,
}

impl StopReason {
    /// A short human-readable description.
    pub fn describe(&self) -> &'static str {
        match self {
            StopReason::MinimumFound => "minimum frequency found (df/dΘp = 0 at a converged orbit)",
            StopReason::IterationLimit => "iteration limit of the frequency minimisation",
            StopReason::NoStartConverged => "no start converged to a periodic orbit",
            StopReason::NoFlyableMinimum => {
                "no flyable minimum: every minimum of f found has |body pitch| beyond the limit"
            }
        }
    }
}

/// The result of a trim: the minimum-frequency periodic orbit and how it was found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrimResult {
    /// The case that was trimmed.
    pub case: TrimCase,
    /// True when a periodic orbit with residual ≤ tolerance was found at df/dΘ_p = 0.
    pub converged: bool,
    /// The best orbit found (None when no start converged).
    pub orbit: Option<Orbit>,
    /// Number of starts tried.
    pub starts: usize,
    /// Number of starts whose first periodic solve converged.
    pub starts_converged: usize,
    /// Number of distinct branches found (the local trim: distinct minima reached).
    pub branches: usize,
    /// Number of minima of f found over all branches.
    pub minima: usize,
    /// Why the search stopped.
    pub stop_reason: StopReason,
    /// Which search produced the result.
    pub method: TrimMethod,
    /// Body pitch and COT of the chosen orbit over the wingbeat (atlas trim only).
    pub profile: Option<OrbitProfile>,
    /// The next-lowest flyable minimum after the chosen one (atlas trim only).
    pub runner_up: Option<MinimumSummary>,
    /// The lowest unflyable minimum, when it is lower than the chosen orbit (or when no
    /// flyable one exists).
    pub lowest_unflyable: Option<MinimumSummary>,
    /// Wingbeats integrated, by where they went.
    pub wingbeats: WingbeatCount,
}

/// Which search a trim ran.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TrimMethod {
    /// The lowest flyable minimum over the atlas of branches.
    Atlas,
    /// The nearest minima from six fixed starts (local only).
    Local,
}

/// A minimum of f in short: where it is and whether it is flyable.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MinimumSummary {
    /// Flapping frequency f, Hz.
    pub frequency_hz: f64,
    /// Pitch phase Θ_p, rad.
    pub pitch_phase: f64,
    /// Pitch offset Θ_o, rad.
    pub pitch_offset: f64,
    /// Largest |θ_b| over the wingbeat, rad.
    pub max_abs_body_pitch: f64,
    /// |θ_b(t)| below the limit over the whole wingbeat.
    pub flyable: bool,
    /// Branch id in the atlas.
    pub branch: usize,
}

impl MinimumSummary {
    fn of(m: &AtlasMinimum) -> Self {
        Self {
            frequency_hz: m.orbit.command.frequency_hz,
            pitch_phase: m.orbit.command.pitch_phase,
            pitch_offset: m.orbit.command.pitch_offset,
            max_abs_body_pitch: m.profile.max_abs_body_pitch(),
            flyable: m.flyable,
            branch: m.branch,
        }
    }
}

impl TrimResult {
    /// The trimmed command, when an orbit was found.
    pub fn command(&self) -> Option<WingCommand> {
        self.orbit.as_ref().map(|o| o.command)
    }
}

/// Tuning of the trim's solvers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrimOptions {
    /// Residual (max norm) at which a periodic solve counts as converged.
    pub tolerance: f64,
    /// Newton iterations allowed for a cold periodic solve.
    pub max_newton: usize,
    /// Iterations of the turning-point locator (and steps of a local trim's descent).
    pub max_locator_iterations: usize,
    /// The locator stops when its bracket is shorter than this in the continuation's
    /// weighted metric (rad-like units).
    pub bracket_tolerance: f64,
    /// Starting guesses of the local trim; warm starts are added in front.
    pub starts: Vec<TrimStart>,
    /// Run the starts (seeds) in parallel with rayon.
    pub parallel: bool,
    /// Flyable limit on |θ_b(t)| over the wingbeat, rad (default 90°).
    pub max_body_pitch: f64,
    /// The atlas's seed lattice and tracing limits.
    pub atlas: AtlasOptions,
    /// Which search [`trim_with`] runs.
    pub method: TrimMethod,
}

impl Default for TrimOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-11,
            max_newton: 40,
            max_locator_iterations: 80,
            bracket_tolerance: 1e-7,
            starts: default_starts(),
            parallel: true,
            max_body_pitch: crate::findings::FLYABLE_BODY_PITCH_LIMIT,
            atlas: AtlasOptions::default(),
            method: TrimMethod::Atlas,
        }
    }
}

/// The local trim's start set: six pitch phases Θ_p ∈ {0°, 40°, 90°, 180°, 270°, 315°}
/// with Θ_o = 10° and θ_b(0) = 0, at f = 14 Hz (8 Hz at 40° and 315°, where the slow
/// branches of the fast-flight cases lie). The branches lie far apart in Θ_p.
pub fn default_starts() -> Vec<TrimStart> {
    [
        (0.0, 14.0),
        (40.0, 8.0),
        (90.0, 14.0),
        (180.0, 14.0),
        (270.0, 14.0),
        (315.0, 8.0),
    ]
    .iter()
    .map(|&(phase_deg, frequency_hz): &(f64, f64)| TrimStart {
        pitch_phase: phase_deg.to_radians(),
        pitch_offset: 10f64.to_radians(),
        frequency_hz,
        body_pitch: 0.0,
    })
    .collect()
}

/// Wraps a phase into (−π, π].
pub fn wrap_phase(phase: f64) -> f64 {
    let mut p = phase.rem_euclid(TAU);
    if p > PI {
        p -= TAU;
    }
    p
}

/// Finds the periodic orbit at fixed pitch phase Θ_p = `start.pitch_phase` from a
/// start guess (the nodes all begin at θ_b(0) and Ẋ = U), without minimising f.
pub fn periodic_orbit(
    model: &WingBody,
    case: &TrimCase,
    start: &TrimStart,
    opts: &TrimOptions,
) -> Result<Option<Orbit>, ModelError> {
    case.validate()?;
    let sh = Shooting::new(model, *case);
    let y0 = sh.initial_unknowns(start);
    Ok(sh
        .solve(y0, start.pitch_phase, opts.tolerance, opts.max_newton)
        .map(|p| {
            let tf = phase_tangent(&p).map_or(f64::NAN, |t| tangent_f(&t));
            sh.orbit(&p, tf)
        }))
}

/// Trims `case` with the default options: the lowest flyable minimum over the atlas.
pub fn trim(params: &Params, case: &TrimCase) -> Result<TrimResult, ModelError> {
    params.validate()?;
    trim_with(
        &WingBody::new(params.clone()),
        case,
        &TrimOptions::default(),
        &[],
    )
}

/// The trim of a finished atlas: the lowest flyable minimum whose location converged;
/// the runner-up is the next flyable one, and the lowest unflyable minimum is reported
/// when it lies below the choice (or when nothing is flyable).
pub fn choose(atlas: &Atlas) -> TrimResult {
    let best = atlas.lowest_flyable();
    let runner_up = best.and_then(|b| {
        atlas
            .minima
            .iter()
            .filter(|m| m.flyable && m.converged && !std::ptr::eq(*m, b))
            .map(MinimumSummary::of)
            .next()
    });
    let lowest_unflyable = atlas
        .minima
        .iter()
        .find(|m| !m.flyable && m.converged)
        .filter(|u| {
            best.is_none_or(|b| u.orbit.command.frequency_hz < b.orbit.command.frequency_hz)
        })
        .map(MinimumSummary::of);
    let stop_reason = match best {
        Some(_) => StopReason::MinimumFound,
        None if atlas.seeds_converged == 0 => StopReason::NoStartConverged,
        None if atlas.minima.iter().any(|m| m.converged) => StopReason::NoFlyableMinimum,
        None if atlas.minima.is_empty() => StopReason::NoFlyableMinimum,
        None => StopReason::IterationLimit,
    };
    TrimResult {
        case: atlas.case,
        converged: best.is_some(),
        orbit: best.map(|b| b.orbit.clone()),
        starts: atlas.seeds,
        starts_converged: atlas.seeds_converged,
        branches: atlas.branches.len(),
        minima: atlas.minima.len(),
        stop_reason,
        method: TrimMethod::Atlas,
        profile: best.map(|b| b.profile),
        runner_up,
        lowest_unflyable,
        wingbeats: atlas.wingbeats,
    }
}

/// Trims `case` by `opts.method`: with [`TrimMethod::Atlas`] it builds the atlas
/// ([`crate::atlas::atlas`]; `warm` orbits from neighbouring cases are extra seeds) and
/// keeps its lowest flyable minimum ([`choose`]); with [`TrimMethod::Local`] it runs
/// [`trim_local`].
pub fn trim_with(
    model: &WingBody,
    case: &TrimCase,
    opts: &TrimOptions,
    warm: &[Orbit],
) -> Result<TrimResult, ModelError> {
    match opts.method {
        TrimMethod::Atlas => Ok(choose(&atlas(model, case, opts, warm)?)),
        TrimMethod::Local => trim_local(model, case, opts, warm),
    }
}

/// The local trim: Newton solves from `opts.starts` (warm orbits first), each followed
/// downhill in f to its nearest minimum; keeps the lowest f. Fast (about 50 ms at 5 m/s),
/// but only a local minimum, and flyability is not checked.
pub fn trim_local(
    model: &WingBody,
    case: &TrimCase,
    opts: &TrimOptions,
    warm: &[Orbit],
) -> Result<TrimResult, ModelError> {
    case.validate()?;
    let sh = Shooting::new(model, *case);
    let cont = Continuation {
        shooting: &sh,
        tolerance: opts.tolerance,
        max_iterations: opts.max_locator_iterations,
        bracket_tolerance: opts.bracket_tolerance,
    };
    let mut guesses: Vec<(f64, nalgebra::DVector<f64>)> = Vec::new();
    for o in warm {
        if o.nodes.len() == sh.intervals {
            guesses.push((
                o.command.pitch_phase,
                unknowns(&o.nodes, o.command.pitch_offset, o.command.frequency_hz),
            ));
        }
    }
    for s in &opts.starts {
        guesses.push((s.pitch_phase, sh.initial_unknowns(s)));
    }
    let cold = |(phase, y0): &(f64, nalgebra::DVector<f64>)| {
        sh.solve(y0.clone(), *phase, opts.tolerance, opts.max_newton)
    };
    let firsts: Vec<_> = if opts.parallel {
        guesses.par_iter().map(cold).collect()
    } else {
        guesses.iter().map(cold).collect()
    };
    let after_cold = sh.wingbeats_integrated();
    let starts = guesses.len();
    let mut firsts: Vec<_> = firsts.into_iter().flatten().collect();
    let starts_converged = firsts.len();
    // Descents in order of rising f of their first orbit; one that joins the path of an
    // earlier one is on the same branch and stops there.
    firsts.sort_by(|a, b| a.frequency().total_cmp(&b.frequency()));
    let mut paths = Vec::new();
    let mut found: Vec<(Orbit, bool)> = Vec::new();
    for p in firsts {
        let d = cont.descend(p, &paths);
        if !d.merged {
            if d.converged {
                paths.push(d.path);
            }
            found.push((d.orbit, d.converged));
        }
    }
    let wingbeats = WingbeatCount {
        seeds: after_cold,
        tracing: sh.wingbeats_integrated() - after_cold,
        profiles: 0.0,
    };
    // Distinct minima: apart in Θ_p (mod 2π) or in f.
    let mut distinct: Vec<&(Orbit, bool)> = Vec::new();
    for o in &found {
        let same = distinct.iter().any(|b| {
            wrap_phase(b.0.command.pitch_phase - o.0.command.pitch_phase).abs() < 1e-3
                && (b.0.command.frequency_hz - o.0.command.frequency_hz).abs()
                    < 1e-6 * o.0.command.frequency_hz
        });
        if !same {
            distinct.push(o);
        }
    }
    let best = found
        .iter()
        .filter(|(o, _)| o.residual <= opts.tolerance * 100.0)
        .min_by(|a, b| {
            // Prefer minima that met df/dΘp = 0, then the lowest frequency.
            (!a.1).cmp(&!b.1).then(
                a.0.command
                    .frequency_hz
                    .total_cmp(&b.0.command.frequency_hz),
            )
        })
        .cloned();
    let (orbit, converged, stop_reason) = match best {
        Some((o, true)) => (Some(o), true, StopReason::MinimumFound),
        Some((o, false)) => (Some(o), false, StopReason::IterationLimit),
        None => (None, false, StopReason::NoStartConverged),
    };
    Ok(TrimResult {
        case: *case,
        converged,
        orbit,
        starts,
        starts_converged,
        branches: distinct.len(),
        minima: distinct.iter().filter(|d| d.1).count(),
        stop_reason,
        method: TrimMethod::Local,
        profile: None,
        runner_up: None,
        lowest_unflyable: None,
        wingbeats,
    })
}

//! The minimum-frequency trim (docs/model.md §6, the paper's (10)): its options, its
//! result, and the two searches.
//!
//! - [`trim_with`], the trim: the lowest *flyable* minimum of f over the whole atlas of
//!   periodic-orbit branches ([`crate::atlas`]). Global over the branches the atlas finds.
//! - [`trim_local`], the fast local trim: Newton solves from six fixed starts
//!   ([`default_starts`]) and warm orbits, each followed downhill in f by continuation to
//!   its nearest minimum ([`crate::continuation`]); keeps the lowest. It finds a local
//!   minimum only, and does not check flyability.
//!
//! The periodic orbits themselves are solved by multiple shooting ([`crate::shooting`]).

use nalgebra::DVector;
use serde::{Deserialize, Serialize};

use crate::atlas::{
    atlas, orbit_profile, Atlas, AtlasMinimum, AtlasOptions, OrbitProfile, WingbeatSummary,
};
use crate::continuation::Continuation;
use crate::dynamics::WingBody;
use crate::error::ModelError;
use crate::kinematics::WingCommand;
use crate::orbit::{wrap_phase, FlightCase, Orbit, SolverTolerances, StartGuess};
use crate::params::Params;
use crate::shooting::{solve_guesses, unknowns, Point, Shooting};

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
    pub case: FlightCase,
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
    pub wingbeats: WingbeatSummary,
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

/// Tuning of the trim.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrimOptions {
    /// Tolerances and iteration limits of the periodic solvers.
    pub tolerances: SolverTolerances,
    /// Start guesses of the local trim; warm starts are added in front.
    pub starts: Vec<StartGuess>,
    /// Run the starts in parallel with rayon.
    pub parallel: bool,
    /// The atlas's start lattice, tracing limits and flyable limit.
    pub atlas: AtlasOptions,
    /// Which search [`trim_with`] runs.
    pub method: TrimMethod,
}

impl Default for TrimOptions {
    fn default() -> Self {
        Self {
            tolerances: SolverTolerances::default(),
            starts: default_starts(),
            parallel: true,
            atlas: AtlasOptions::default(),
            method: TrimMethod::Atlas,
        }
    }
}

/// The local trim's start set: six pitch phases Θ_p ∈ {0°, 40°, 90°, 180°, 270°, 315°}
/// with Θ_o = 10° and θ_b(0) = 0, at f = 14 Hz (8 Hz at 40° and 315°, where the slow
/// branches of the fast-flight cases lie). The branches lie far apart in Θ_p.
pub fn default_starts() -> Vec<StartGuess> {
    [
        (0.0, 14.0),
        (40.0, 8.0),
        (90.0, 14.0),
        (180.0, 14.0),
        (270.0, 14.0),
        (315.0, 8.0),
    ]
    .iter()
    .map(|&(phase_deg, frequency_hz): &(f64, f64)| StartGuess {
        pitch_phase: phase_deg.to_radians(),
        pitch_offset: 10f64.to_radians(),
        frequency_hz,
        body_pitch: 0.0,
    })
    .collect()
}

/// Trims `case` with the default options: the lowest flyable minimum over the atlas.
pub fn trim(params: &Params, case: &FlightCase) -> Result<TrimResult, ModelError> {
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
        None if atlas.starts_converged == 0 => StopReason::NoStartConverged,
        None if atlas.minima.iter().any(|m| m.converged) => StopReason::NoFlyableMinimum,
        None if atlas.minima.is_empty() => StopReason::NoFlyableMinimum,
        None => StopReason::IterationLimit,
    };
    TrimResult {
        case: atlas.case,
        converged: best.is_some(),
        orbit: best.map(|b| b.orbit.clone()),
        starts: atlas.starts,
        starts_converged: atlas.starts_converged,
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
/// ([`crate::atlas::atlas`]; `warm` orbits from neighbouring cases are extra starts) and
/// keeps its lowest flyable minimum ([`choose`]); with [`TrimMethod::Local`] it runs
/// [`trim_local`].
pub fn trim_with(
    model: &WingBody,
    case: &FlightCase,
    opts: &TrimOptions,
    warm: &[Orbit],
) -> Result<TrimResult, ModelError> {
    match opts.method {
        TrimMethod::Atlas => Ok(choose(&atlas(
            model,
            case,
            &opts.tolerances,
            &opts.atlas,
            opts.parallel,
            warm,
        )?)),
        TrimMethod::Local => trim_local(model, case, opts, warm),
    }
}

/// The local trim: Newton solves from `opts.starts` (warm orbits first), each followed
/// downhill in f to its nearest minimum; keeps the lowest f. Fast (about 50 ms at 5 m/s),
/// but only a local minimum, and flyability is not checked.
pub fn trim_local(
    model: &WingBody,
    case: &FlightCase,
    opts: &TrimOptions,
    warm: &[Orbit],
) -> Result<TrimResult, ModelError> {
    case.validate()?;
    let sh = Shooting::new(model, *case);
    let cont = Continuation::new(&sh, &opts.tolerances);
    let guesses = local_guesses(&sh, &opts.starts, warm);
    let firsts = solve_guesses(&sh, &guesses, &opts.tolerances, opts.parallel);
    let after_cold = sh.wingbeats_integrated();
    let starts_converged = firsts.len();
    let found = descend_all(&cont, firsts);
    let wingbeats = WingbeatSummary {
        starts: after_cold,
        tracing: sh.wingbeats_integrated() - after_cold,
        profiles: 0.0,
    };
    let distinct = distinct_minima(&found);
    let (orbit, converged, stop_reason) = match lowest_minimum(&found, opts.tolerances.tolerance) {
        Some((o, true)) => (Some(o), true, StopReason::MinimumFound),
        Some((o, false)) => (Some(o), false, StopReason::IterationLimit),
        None => (None, false, StopReason::NoStartConverged),
    };
    Ok(TrimResult {
        case: *case,
        converged,
        orbit,
        starts: guesses.len(),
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

/// The seeded check of a trim: Newton solves from every one of `starts`, each followed
/// downhill in f by the local trim's descent ([`Continuation::descend`], not the atlas's
/// two-way walk) to its nearest minimum; returns the distinct located minima by rising f,
/// each with its body-pitch profile and flyability under `opts.atlas.max_body_pitch`
/// (`branch` numbers the minima, there are no branches). Its lowest flyable minimum is an
/// independent answer to the question the atlas trim answers, for the starts given.
pub fn seeded_minima(
    model: &WingBody,
    case: &FlightCase,
    opts: &TrimOptions,
    starts: &[StartGuess],
) -> Result<Vec<AtlasMinimum>, ModelError> {
    case.validate()?;
    let sh = Shooting::new(model, *case);
    let cont = Continuation::new(&sh, &opts.tolerances);
    let guesses = local_guesses(&sh, starts, &[]);
    let firsts = solve_guesses(&sh, &guesses, &opts.tolerances, opts.parallel);
    let found = descend_all(&cont, firsts);
    let mut minima: Vec<AtlasMinimum> = distinct_minima(&found)
        .into_iter()
        .filter(|(o, converged)| *converged && o.residual <= opts.tolerances.tolerance * 100.0)
        .enumerate()
        .map(|(k, (o, converged))| {
            let profile = orbit_profile(model, o, case.speed);
            AtlasMinimum {
                branch: k,
                orbit: o.clone(),
                flyable: profile.flyable(opts.atlas.max_body_pitch),
                profile,
                converged: *converged,
            }
        })
        .collect();
    minima.sort_by(|a, b| {
        a.orbit
            .command
            .frequency_hz
            .total_cmp(&b.orbit.command.frequency_hz)
    });
    Ok(minima)
}

/// The local trim's guesses (Θ_p, unknowns): the `warm` orbits that fit the shooting
/// grid first, then the `starts`.
fn local_guesses(
    sh: &Shooting<'_>,
    starts: &[StartGuess],
    warm: &[Orbit],
) -> Vec<(f64, DVector<f64>)> {
    let mut guesses: Vec<(f64, DVector<f64>)> = Vec::new();
    for o in warm {
        if o.nodes.len() == sh.intervals {
            guesses.push((
                o.command.pitch_phase,
                unknowns(&o.nodes, o.command.pitch_offset, o.command.frequency_hz),
            ));
        }
    }
    for s in starts {
        guesses.push((s.pitch_phase, sh.initial_unknowns(s)));
    }
    guesses
}

/// Descents in order of rising f of their first orbit; one that joins the path of an
/// earlier one is on the same branch and stops there. Returns each descent's orbit and
/// whether it located a minimum.
fn descend_all(cont: &Continuation<'_, '_>, mut firsts: Vec<Point>) -> Vec<(Orbit, bool)> {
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
    found
}

/// The distinct minima of `found`: apart in Θ_p (mod 2π) or in f.
fn distinct_minima(found: &[(Orbit, bool)]) -> Vec<&(Orbit, bool)> {
    let mut distinct: Vec<&(Orbit, bool)> = Vec::new();
    for o in found {
        let same = distinct.iter().any(|b| {
            wrap_phase(b.0.command.pitch_phase - o.0.command.pitch_phase).abs() < 1e-3
                && (b.0.command.frequency_hz - o.0.command.frequency_hz).abs()
                    < 1e-6 * o.0.command.frequency_hz
        });
        if !same {
            distinct.push(o);
        }
    }
    distinct
}

/// The local trim's choice: among the orbits with residual ≤ 100 × `tolerance`, those
/// that met df/dΘp = 0 first, then the lowest frequency.
fn lowest_minimum(found: &[(Orbit, bool)], tolerance: f64) -> Option<(Orbit, bool)> {
    found
        .iter()
        .filter(|(o, _)| o.residual <= tolerance * 100.0)
        .min_by(|a, b| {
            (!a.1).cmp(&!b.1).then(
                a.0.command
                    .frequency_hz
                    .total_cmp(&b.0.command.frequency_hz),
            )
        })
        .cloned()
}

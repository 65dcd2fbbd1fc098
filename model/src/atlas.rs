//! The atlas of periodic-orbit branches of one case (docs/model.md §6): every family of
//! periodic orbits the starts reach, traced over the whole circle of Θ_p, with every
//! minimum of f on it and whether each orbit is flyable.
//!
//! 1. **Starts.** A lattice of guesses (Θ_p, f, Θ_o) over the whole Θ_p circle with the
//!    body level, plus any warm orbits, and a ring of nose-up starts ([`AtlasOptions`]),
//!    each solved by Newton at fixed Θ_p ([`crate::shooting`]), in parallel.
//! 2. **Merge.** Converged starts are taken in order of rising f, the nose-up ones after
//!    all others; one that lies on a branch already traced (within 0.03 of its polyline in
//!    the weighted (f, Θ_p) plane and 5 % in every unknown) is a duplicate and is dropped.
//! 3. **Trace.** Each new start's family is followed by pseudo-arclength continuation
//!    ([`crate::continuation`]) in both directions until it closes on itself, leaves the
//!    physical box (f, Θ_o or the body state out of range), stalls, runs onto a branch
//!    traced before (then it is that branch) or takes [`AtlasOptions::max_steps`] steps.
//! 4. **Minima.** Wherever the tangent's f-component turns from negative to positive, the
//!    turning-point locator finds the minimum of f.
//! 5. **Flyable.** Every traced point and every minimum is integrated over one wingbeat
//!    for its body pitch range; flyable means |θ_b(t)| < the limit over the whole wingbeat.
//!
//! The trim (`trim::trim_with`, the module above this one) is the lowest flyable minimum
//! over all branches.

use std::f64::consts::TAU;

use nalgebra::DVector;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::continuation::{
    phase_tangent, tangent_f, Continuation, CorrectorFailure, Minimum, FREQUENCY_WEIGHT,
};
use crate::dynamics::{BodyState, WingBody};
use crate::integrate::FlightState;
use crate::orbit::{
    wrap_phase, FlightCase, Orbit, SolverTolerances, StartGuess, FLYABLE_BODY_PITCH_LIMIT,
};
use crate::shooting::{solve_guesses, unknowns, Point, Shooting};

/// The start lattice, the tracing limits and the flyable limit of an atlas.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AtlasOptions {
    /// Number of pitch phases Θ_p of the lattice, equally spaced over [0, 2π).
    pub phases: usize,
    /// Start flapping frequencies, Hz.
    pub frequencies_hz: Vec<f64>,
    /// Start pitch offsets Θ_o, rad.
    pub pitch_offsets: Vec<f64>,
    /// Starts with the body pitched nose-up, tried beside the lattice (whose nodes all
    /// start at θ_b = 0): families flown with the body 20°–60° up are reached from the
    /// level lattice only in a few narrow windows of Θ_p, from these over most of them.
    #[serde(default)]
    pub nose_up_starts: Vec<StartGuess>,
    /// Continuation steps allowed in each direction of a branch.
    pub max_steps: usize,
    /// Longest continuation step in the weighted (f/10 Hz, Θ_p) plane.
    pub max_step: f64,
    /// Flyable limit on |θ_b(t)| over the wingbeat, rad (default
    /// [`FLYABLE_BODY_PITCH_LIMIT`]).
    pub max_body_pitch: f64,
}

impl Default for AtlasOptions {
    /// The starts measured to find every branch of the documented cases and of the speed
    /// scan (docs/model.md): 12 phases (π/6 apart) × f ∈ {7, 12, 20} Hz × Θ_o = 10°, and the
    /// [`nose_up_lattice`]; flyable below [`FLYABLE_BODY_PITCH_LIMIT`].
    fn default() -> Self {
        Self {
            phases: 12,
            frequencies_hz: vec![7.0, 12.0, 20.0],
            pitch_offsets: vec![10f64.to_radians()],
            nose_up_starts: nose_up_lattice(),
            max_steps: 200,
            max_step: 0.2,
            max_body_pitch: FLYABLE_BODY_PITCH_LIMIT,
        }
    }
}

/// The default nose-up starts: 12 phases (π/6 apart) at f = 8 Hz, Θ_o = −20° and every
/// node at θ_b = 30°.
pub fn nose_up_lattice() -> Vec<StartGuess> {
    (0..12)
        .map(|i| StartGuess {
            pitch_phase: TAU * f64::from(i) / 12.0,
            pitch_offset: (-20f64).to_radians(),
            frequency_hz: 8.0,
            body_pitch: 30f64.to_radians(),
        })
        .collect()
}

impl AtlasOptions {
    /// The lattice's starts, phase-major.
    pub fn lattice(&self) -> Vec<StartGuess> {
        let mut out = Vec::new();
        for i in 0..self.phases {
            let pitch_phase = TAU * i as f64 / self.phases as f64;
            for &f in &self.frequencies_hz {
                for &o in &self.pitch_offsets {
                    out.push(StartGuess {
                        pitch_phase,
                        pitch_offset: o,
                        frequency_hz: f,
                        body_pitch: 0.0,
                    });
                }
            }
        }
        out
    }
}

/// Body pitch and cost of transport of an orbit over one wingbeat.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OrbitProfile {
    /// Lowest body pitch θ_b over the wingbeat, rad.
    pub body_pitch_min: f64,
    /// Mean body pitch over the wingbeat, rad.
    pub body_pitch_mean: f64,
    /// Highest body pitch over the wingbeat, rad.
    pub body_pitch_max: f64,
    /// Cost of transport P̄/(m g U_x) from the RK4 integral of P⁺ (13).
    pub cost_of_transport: f64,
}

impl OrbitProfile {
    /// Largest |θ_b| over the wingbeat, rad.
    pub fn max_abs_body_pitch(&self) -> f64 {
        self.body_pitch_min.abs().max(self.body_pitch_max.abs())
    }

    /// Flyable: |θ_b(t)| < `max_body_pitch` (rad) over the whole wingbeat.
    pub fn flyable(&self, max_body_pitch: f64) -> bool {
        self.max_abs_body_pitch() < max_body_pitch
    }
}

/// The body pitch range and COT of `orbit` over one wingbeat: every RK4 step of every
/// shooting interval, each interval integrated from its own node.
pub fn orbit_profile(model: &WingBody, orbit: &Orbit, speed: f64) -> OrbitProfile {
    let p = model.params();
    let m = orbit.nodes.len();
    let steps = p.steps_per_wingbeat / m;
    let f = orbit.command.frequency_hz;
    let h = 1.0 / (f * (steps * m) as f64);
    let (mut lo, mut hi, mut sum, mut work) = (f64::INFINITY, f64::NEG_INFINITY, 0.0, 0.0);
    for (j, node) in orbit.nodes.iter().enumerate() {
        let mut s = FlightState {
            body: BodyState::from_reduced(node, 0.0, 0.0),
            wingbeat_phase: TAU * j as f64 / m as f64,
            positive_work: 0.0,
        };
        for _ in 0..steps {
            lo = lo.min(s.body.pitch);
            hi = hi.max(s.body.pitch);
            sum += s.body.pitch;
            s = model.rk4_step(&orbit.command, &s, h);
        }
        work += s.positive_work;
    }
    OrbitProfile {
        body_pitch_min: lo,
        body_pitch_mean: sum / (steps * m) as f64,
        body_pitch_max: hi,
        cost_of_transport: work * f / (p.weight() * speed.abs().max(1e-12)),
    }
}

/// How one direction of a branch's continuation ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BranchEnd {
    /// The branch came back to its start: a closed family (the other direction is not walked).
    Closed,
    /// The continuation left the physical box (f, Θ_o or the body state out of range).
    LeftBox,
    /// The corrector failed at the smallest step inside the box.
    Stalled,
    /// The step limit was reached.
    StepLimit,
}

impl BranchEnd {
    /// A short human-readable description.
    pub fn describe(&self) -> &'static str {
        match self {
            BranchEnd::Closed => "closed on itself",
            BranchEnd::LeftBox => "left the physical box",
            BranchEnd::Stalled => "continuation stalled",
            BranchEnd::StepLimit => "step limit",
        }
    }
}

/// One traced point of a branch.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AtlasPoint {
    /// Pitch phase Θ_p, rad in (−π, π].
    pub pitch_phase: f64,
    /// Flapping frequency f, Hz.
    pub frequency_hz: f64,
    /// Pitch offset Θ_o, rad.
    pub pitch_offset: f64,
    /// Body pitch and COT over the wingbeat.
    pub profile: OrbitProfile,
    /// |θ_b(t)| below the limit over the whole wingbeat.
    pub flyable: bool,
}

/// One branch (a connected family of periodic orbits) of the atlas.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Branch {
    /// Branch id (its index in [`Atlas::branches`]).
    pub id: usize,
    /// Traced points in order along the branch.
    pub points: Vec<AtlasPoint>,
    /// How the walk along +Θ_p (at the start) ended.
    pub forward_end: BranchEnd,
    /// How the walk along −Θ_p ended (None when the branch closed in the forward walk).
    pub backward_end: Option<BranchEnd>,
    /// Starts that converged onto this branch.
    pub starts: usize,
}

impl Branch {
    /// True when the branch is a closed family.
    pub fn closed(&self) -> bool {
        self.forward_end == BranchEnd::Closed || self.backward_end == Some(BranchEnd::Closed)
    }
}

/// A minimum of f on a branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AtlasMinimum {
    /// Id of the branch it lies on.
    pub branch: usize,
    /// The orbit at the minimum (with its Floquet multipliers).
    pub orbit: Orbit,
    /// Body pitch and COT over the wingbeat.
    pub profile: OrbitProfile,
    /// |θ_b(t)| below the limit over the whole wingbeat.
    pub flyable: bool,
    /// The locator met its tolerance.
    pub converged: bool,
}

/// Wingbeats integrated by an atlas, by where they went (RK4 steps / steps_per_wingbeat).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct WingbeatSummary {
    /// Newton solves of the starts.
    pub starts: f64,
    /// Continuation along the branches and the minima's location.
    pub tracing: f64,
    /// Body-pitch profiles of the traced points and minima.
    pub profiles: f64,
}

impl WingbeatSummary {
    /// All wingbeats.
    pub fn total(&self) -> f64 {
        self.starts + self.tracing + self.profiles
    }
}

/// The branches and minima of one case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Atlas {
    /// The case.
    pub case: FlightCase,
    /// The flyable limit on |θ_b| used, rad.
    pub max_body_pitch: f64,
    /// Starts tried (lattice, nose-up starts and warm orbits).
    pub starts: usize,
    /// Starts whose Newton solve converged.
    pub starts_converged: usize,
    /// The branches.
    pub branches: Vec<Branch>,
    /// Every minimum of f found, by rising f.
    pub minima: Vec<AtlasMinimum>,
    /// Cost.
    pub wingbeats: WingbeatSummary,
}

impl Atlas {
    /// The lowest flyable minimum whose location converged.
    pub fn lowest_flyable(&self) -> Option<&AtlasMinimum> {
        self.minima.iter().find(|m| m.flyable && m.converged)
    }
}

/// A branch while it is traced: its points (Θ_p unwrapped, f, y) and the located minima.
struct Trace {
    path: Vec<Point>,
    tangents_f: Vec<f64>,
    forward_end: BranchEnd,
    backward_end: Option<BranchEnd>,
    minima: Vec<Minimum>,
    starts: usize,
}

/// Where a walk ended.
enum WalkEnd {
    Branch(BranchEnd),
    /// It ran onto branch `k` traced before.
    Joined(usize),
}

/// True when point `s` lies near the segment a–b of a path: within 0.03 in the weighted
/// (f, Θ_p mod 2π) plane, and every unknown within 5 % of the segment's interpolation.
fn near_segment(s: &Point, a: &Point, b: &Point) -> bool {
    let bx = wrap_phase(b.pitch_phase - a.pitch_phase);
    let by = FREQUENCY_WEIGHT * (b.frequency() - a.frequency());
    let sx = wrap_phase(s.pitch_phase - a.pitch_phase);
    let sy = FREQUENCY_WEIGHT * (s.frequency() - a.frequency());
    let len2 = bx * bx + by * by;
    let u = if len2 > 0.0 {
        ((sx * bx + sy * by) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (dx, dy) = (sx - u * bx, sy - u * by);
    if (dx * dx + dy * dy).sqrt() > 0.03 {
        return false;
    }
    let yi = &a.y * (1.0 - u) + &b.y * u;
    yi.iter()
        .zip(s.y.iter())
        .all(|(p, q)| (p - q).abs() <= 0.05 * (1.0 + p.abs()))
}

fn near_path(s: &Point, path: &[Point]) -> bool {
    match path.len() {
        0 => false,
        1 => near_segment(s, &path[0], &path[0]),
        _ => path.windows(2).any(|w| near_segment(s, &w[0], &w[1])),
    }
}

/// The longest predictor step, as a fraction of [`AtlasOptions::max_step`]: with
/// the continuation's landing check ([`Continuation::landed_step`]) it keeps every accepted
/// point within `max_step` of the last.
const PREDICTOR_FRACTION: f64 = 0.8;

struct Walk {
    points: Vec<Point>,
    tangents_f: Vec<f64>,
    minima: Vec<Minimum>,
    end: WalkEnd,
}

/// Walks the family from `start` along `t` (start not included in the result).
fn walk(
    cont: &Continuation<'_, '_>,
    opts: &AtlasOptions,
    start: &Point,
    t: DVector<f64>,
    own: &[Point],
    traced: &[Trace],
) -> Walk {
    let mut points = Vec::new();
    let mut tangents_f = Vec::new();
    let mut minima = Vec::new();
    let mut p = start.clone();
    let mut t = t;
    let mut ds = 0.5 * PREDICTOR_FRACTION * opts.max_step;
    let mut travelled = 0.0;
    let mut steps = 0;
    let min_step = 1e-3 * opts.max_step;
    let end = loop {
        if steps >= opts.max_steps {
            break WalkEnd::Branch(BranchEnd::StepLimit);
        }
        match cont.landed_step(&p, &t, ds) {
            Ok((q, tq)) => {
                steps += 1;
                if tangent_f(&t) < 0.0 && tangent_f(&tq) >= 0.0 {
                    minima.push(cont.locate(p.clone(), t.clone(), q.clone(), tq.clone()));
                }
                travelled += ds;
                if travelled > 4.0 * opts.max_step
                    && (near_segment(start, &p, &q) || near_path(&q, own))
                {
                    break WalkEnd::Branch(BranchEnd::Closed);
                }
                if let Some(k) = traced.iter().position(|b| near_path(&q, &b.path)) {
                    break WalkEnd::Joined(k);
                }
                tangents_f.push(tangent_f(&tq));
                points.push(q.clone());
                p = q;
                t = tq;
                ds = (ds * 1.5).min(PREDICTOR_FRACTION * opts.max_step);
            }
            Err(failure) => {
                ds *= 0.4;
                if ds < min_step {
                    break WalkEnd::Branch(match failure {
                        CorrectorFailure::LeftBox => BranchEnd::LeftBox,
                        CorrectorFailure::NoConvergence | CorrectorFailure::TooFar => {
                            BranchEnd::Stalled
                        }
                    });
                }
            }
        }
    };
    Walk {
        points,
        tangents_f,
        minima,
        end,
    }
}

/// Builds the atlas of `case`: starts from `options`'s lattice and the `warm` orbits,
/// solved with `tolerances` (in parallel with `parallel`), each new one traced into a
/// branch; then the profile and flyability of every traced point and minimum.
pub fn atlas(
    model: &WingBody,
    case: &FlightCase,
    tolerances: &SolverTolerances,
    options: &AtlasOptions,
    parallel: bool,
    warm: &[Orbit],
) -> Result<Atlas, crate::ModelError> {
    case.validate()?;
    let sh = Shooting::new(model, *case);
    let cont = Continuation::new(&sh, tolerances);
    let guesses = start_guesses(&sh, options, warm);
    let nose_up: Vec<(f64, DVector<f64>)> = options
        .nose_up_starts
        .iter()
        .map(|s| (s.pitch_phase, sh.initial_unknowns(s)))
        .collect();
    // The nose-up starts come after the others: the branches the lattice reaches are
    // traced from the lattice's starts alone, so the nose-up starts can only add families.
    let mut starts = solve_starts(&sh, &guesses, tolerances, parallel);
    starts.extend(solve_starts(&sh, &nose_up, tolerances, parallel));
    let starts_converged = starts.len();
    let after_starts = sh.wingbeats_integrated();
    let traces = trace_branches(&cont, options, starts);
    let after_tracing = sh.wingbeats_integrated();
    let (branches, profiled) = profile_branches(model, &sh, case, options, &traces);
    let minima = profile_minima(model, case, options, traces);
    sh.count_wingbeats(profiled + minima.len());
    let total = sh.wingbeats_integrated();
    let wingbeats = WingbeatSummary {
        starts: after_starts,
        tracing: after_tracing - after_starts,
        profiles: total - after_tracing,
    };
    tracing::debug!(
        ?wingbeats,
        branches = branches.len(),
        minima = minima.len(),
        "atlas"
    );
    Ok(Atlas {
        case: *case,
        max_body_pitch: options.max_body_pitch,
        starts: guesses.len() + nose_up.len(),
        starts_converged,
        branches,
        minima,
        wingbeats,
    })
}

/// The guesses (Θ_p, unknowns) of an atlas: the `warm` orbits that fit the shooting grid,
/// then the lattice of `options`.
fn start_guesses(
    sh: &Shooting<'_>,
    options: &AtlasOptions,
    warm: &[Orbit],
) -> Vec<(f64, DVector<f64>)> {
    let mut guesses: Vec<(f64, DVector<f64>)> = warm
        .iter()
        .filter(|o| o.nodes.len() == sh.intervals)
        .map(|o| {
            (
                o.command.pitch_phase,
                unknowns(&o.nodes, o.command.pitch_offset, o.command.frequency_hz),
            )
        })
        .collect();
    guesses.extend(
        options
            .lattice()
            .iter()
            .map(|s| (s.pitch_phase, sh.initial_unknowns(s))),
    );
    guesses
}

/// The converged starts of `guesses` by rising f (ties: rising wrapped Θ_p).
fn solve_starts(
    sh: &Shooting<'_>,
    guesses: &[(f64, DVector<f64>)],
    tolerances: &SolverTolerances,
    parallel: bool,
) -> Vec<Point> {
    let mut starts = solve_guesses(sh, guesses, tolerances, parallel);
    starts.sort_by(|a, b| {
        a.frequency()
            .total_cmp(&b.frequency())
            .then(wrap_phase(a.pitch_phase).total_cmp(&wrap_phase(b.pitch_phase)))
    });
    starts
}

/// Traces a branch from every start that lies on none traced before; a start whose walk
/// runs onto an earlier branch adds to that branch.
fn trace_branches(
    cont: &Continuation<'_, '_>,
    options: &AtlasOptions,
    starts: Vec<Point>,
) -> Vec<Trace> {
    let mut traces: Vec<Trace> = Vec::new();
    for start in starts {
        if let Some(k) = traces.iter().position(|b| near_path(&start, &b.path)) {
            traces[k].starts += 1;
            continue;
        }
        let Some((trace, joined)) = trace_from(cont, options, &start, &traces) else {
            continue;
        };
        match joined {
            // The same family as branch k, reached from a start off its traced polyline.
            Some(k) => {
                let b = &mut traces[k];
                b.starts += 1;
                b.minima.extend(trace.minima);
                b.path.extend(trace.path);
                b.tangents_f.extend(trace.tangents_f);
            }
            None => traces.push(trace),
        }
    }
    traces
}

/// The branch through `start`: the walk along +Θ_p, then (unless it closed or joined an
/// earlier branch) the walk along −Θ_p. Returns the trace and the earlier branch it ran
/// onto, if any; None where the tangent at `start` is singular.
fn trace_from(
    cont: &Continuation<'_, '_>,
    options: &AtlasOptions,
    start: &Point,
    traces: &[Trace],
) -> Option<(Trace, Option<usize>)> {
    let t0 = phase_tangent(start)?;
    let fwd = walk(cont, options, start, t0.clone(), &[], traces);
    let mut trace = Trace {
        path: vec![start.clone()],
        tangents_f: vec![tangent_f(&t0)],
        forward_end: BranchEnd::StepLimit,
        backward_end: None,
        minima: fwd.minima,
        starts: 1,
    };
    trace.path.extend(fwd.points);
    trace.tangents_f.extend(fwd.tangents_f);
    let joined = match fwd.end {
        WalkEnd::Joined(k) => Some(k),
        WalkEnd::Branch(e) => {
            trace.forward_end = e;
            None
        }
    };
    let joined = match (joined, trace.forward_end) {
        (Some(k), _) => Some(k),
        (None, BranchEnd::Closed) => None,
        (None, _) => {
            let bwd = walk(cont, options, start, -t0, &trace.path, traces);
            prepend_backward(&mut trace, bwd)
        }
    };
    Some((trace, joined))
}

/// Puts the backward walk `bwd` in front of `trace` (reversed, its tangents turned
/// round); returns the earlier branch it ran onto, if any.
fn prepend_backward(trace: &mut Trace, bwd: Walk) -> Option<usize> {
    trace.minima.extend(bwd.minima);
    let mut path: Vec<Point> = bwd.points.into_iter().rev().collect();
    let mut tf: Vec<f64> = bwd.tangents_f.into_iter().rev().map(|g| -g).collect();
    path.append(&mut trace.path);
    tf.append(&mut trace.tangents_f);
    trace.path = path;
    trace.tangents_f = tf;
    match bwd.end {
        WalkEnd::Joined(k) => Some(k),
        WalkEnd::Branch(e) => {
            trace.backward_end = Some(e);
            None
        }
    }
}

/// The branches of `traces` with the profile of every traced point (in parallel), and the
/// number of profiles integrated.
fn profile_branches(
    model: &WingBody,
    sh: &Shooting<'_>,
    case: &FlightCase,
    options: &AtlasOptions,
    traces: &[Trace],
) -> (Vec<Branch>, usize) {
    let point_orbits: Vec<(usize, Orbit)> = traces
        .iter()
        .enumerate()
        .flat_map(|(k, b)| {
            b.path
                .iter()
                .zip(&b.tangents_f)
                .map(move |(p, &g)| (k, (p, g)))
        })
        .map(|(k, (p, g))| (k, sh.orbit(p, g)))
        .collect();
    let point_profiles: Vec<OrbitProfile> = point_orbits
        .par_iter()
        .map(|(_, o)| orbit_profile(model, o, case.speed))
        .collect();
    let mut branches: Vec<Branch> = traces
        .iter()
        .enumerate()
        .map(|(id, b)| Branch {
            id,
            points: Vec::with_capacity(b.path.len()),
            forward_end: b.forward_end,
            backward_end: b.backward_end,
            starts: b.starts,
        })
        .collect();
    for ((k, o), pr) in point_orbits.iter().zip(&point_profiles) {
        branches[*k].points.push(AtlasPoint {
            pitch_phase: o.command.pitch_phase,
            frequency_hz: o.command.frequency_hz,
            pitch_offset: o.command.pitch_offset,
            profile: *pr,
            flyable: pr.flyable(options.max_body_pitch),
        });
    }
    (branches, point_profiles.len())
}

/// The distinct minima of all branches with their profiles and flyability, by rising f.
fn profile_minima(
    model: &WingBody,
    case: &FlightCase,
    options: &AtlasOptions,
    traces: Vec<Trace>,
) -> Vec<AtlasMinimum> {
    let mut minima: Vec<AtlasMinimum> = Vec::new();
    for (k, b) in traces.into_iter().enumerate() {
        for m in b.minima {
            let dup = minima.iter().any(|x| {
                wrap_phase(x.orbit.command.pitch_phase - m.orbit.command.pitch_phase).abs() < 1e-4
                    && (x.orbit.command.frequency_hz - m.orbit.command.frequency_hz).abs()
                        < 1e-7 * m.orbit.command.frequency_hz
            });
            if !dup {
                let profile = orbit_profile(model, &m.orbit, case.speed);
                minima.push(AtlasMinimum {
                    branch: k,
                    flyable: profile.flyable(options.max_body_pitch),
                    profile,
                    converged: m.converged,
                    orbit: m.orbit,
                });
            }
        }
    }
    minima.sort_by(|a, b| {
        a.orbit
            .command
            .frequency_hz
            .total_cmp(&b.orbit.command.frequency_hz)
    });
    minima
}

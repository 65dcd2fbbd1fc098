//! Steady periodic flight (MODEL.md §6, the paper's (10)) and the minimum-frequency trim.
//!
//! **Periodic orbit at fixed pitch phase.** For a given Θ_p the six conditions of (10) fix
//! the six unknowns Ẋ(0), Ż(0), θ_b(0), θ̇_b(0), Θ_o and f. They are solved by multiple
//! shooting: the wingbeat is cut into M intervals; the unknowns are the reduced body
//! state r_j = (θ_b, Ẋ, Ż, θ̇_b) at every node plus Θ_o and f (X and Z do not enter the
//! dynamics, so only their increments matter); the equations are continuity
//! Φ_j(r_j) = r_{j+1} (with r_M = r_0, which is periodicity) and the mean velocities
//! ΣΔX_j / T = U_x, ΣΔZ_j / T = U_z. Damped Newton with a forward-difference Jacobian of
//! each interval map; the unstable body-pitch mode only grows over T/M, not over T.
//!
//! **Minimum frequency.** The periodic orbits form a one-parameter family, parametrised
//! here by Θ_p. Along it f(Θ_p) is smooth and the minimum is where df/dΘ_p = 0; the
//! implicit-function theorem gives df/dΘ_p from the same Jacobian (one more column), and
//! a safeguarded secant iteration on df/dΘ_p = 0 (warm-started Newton solves with a
//! first-order predictor) finds it. The family has several branches far apart in Θ_p,
//! so the trim runs from a documented set of starts ([`default_starts`]) plus any warm
//! starts, keeps the lowest converged f and reports the branch, the residual, how many
//! starts converged and why it stopped.

use std::f64::consts::{PI, TAU};

use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::dynamics::{BodyState, WingBody};
use crate::error::ModelError;
use crate::integrate::{FlightState, PoseTrack};
use crate::kinematics::{validate_fold, validate_twist, WingCommand};
use crate::params::Params;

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
}

impl Orbit {
    /// Body state at ψ = 0 with X = Z = 0.
    pub fn initial_body(&self) -> BodyState {
        BodyState::from_reduced(&self.nodes[0], 0.0, 0.0)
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
}

impl StopReason {
    /// A short human-readable description.
    pub fn describe(&self) -> &'static str {
        match self {
            StopReason::MinimumFound => "minimum frequency found (df/dΘp = 0 at a converged orbit)",
            StopReason::IterationLimit => "iteration limit of the frequency minimisation",
            StopReason::NoStartConverged => "no start converged to a periodic orbit",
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
    /// Number of distinct local minima (branches) found.
    pub branches: usize,
    /// Why the search stopped.
    pub stop_reason: StopReason,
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
    /// Secant iterations allowed in the minimisation over Θ_p.
    pub max_secant: usize,
    /// Stop when the step in Θ_p is smaller than this, rad.
    pub phase_tolerance: f64,
    /// Starting guesses; warm starts are added in front by [`trim_with`].
    pub starts: Vec<TrimStart>,
    /// Run the starts in parallel with rayon.
    pub parallel: bool,
}

impl Default for TrimOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-11,
            max_newton: 40,
            max_secant: 80,
            phase_tolerance: 1e-7,
            starts: default_starts(),
            parallel: true,
        }
    }
}

/// The documented start set: six pitch phases Θ_p ∈ {0°, 40°, 90°, 180°, 270°, 315°}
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

/// Lowest and highest flapping frequencies the solver may visit, Hz.
const FREQUENCY_RANGE: (f64, f64) = (0.3, 60.0);

/// The multiple-shooting problem of one trim case.
struct Shooting<'a> {
    model: &'a WingBody,
    case: TrimCase,
    intervals: usize,
    steps_per_interval: usize,
    /// Shooting intervals integrated so far (a cost counter for the logs).
    integrated: std::sync::atomic::AtomicUsize,
}

/// Unknowns of the periodic solve: nodes (4 each), then Θ_o, then f.
fn unknowns(orbit_nodes: &[[f64; 4]], offset: f64, frequency: f64) -> DVector<f64> {
    let m = orbit_nodes.len();
    let mut y = DVector::zeros(4 * m + 2);
    for (j, r) in orbit_nodes.iter().enumerate() {
        for k in 0..4 {
            y[4 * j + k] = r[k];
        }
    }
    y[4 * m] = offset;
    y[4 * m + 1] = frequency;
    y
}

impl<'a> Shooting<'a> {
    fn new(model: &'a WingBody, case: TrimCase) -> Self {
        let p = model.params();
        Self {
            model,
            case,
            intervals: p.shooting_intervals,
            steps_per_interval: p.steps_per_wingbeat / p.shooting_intervals,
            integrated: std::sync::atomic::AtomicUsize::new(0),
        }
    }

    /// Wingbeats integrated so far (intervals / M).
    fn wingbeats_integrated(&self) -> f64 {
        self.integrated.load(std::sync::atomic::Ordering::Relaxed) as f64 / self.intervals as f64
    }

    fn command(&self, phase: f64, offset: f64, frequency: f64) -> WingCommand {
        WingCommand {
            frequency_hz: frequency,
            pitch_phase: phase,
            pitch_offset: offset,
            twist_ratio: self.case.twist_ratio,
            fold_amplitude: self.case.fold_amplitude,
        }
    }

    /// Integrates interval `j` from reduced state `r`: returns the end state (θ, Ẋ, Ż, θ̇)
    /// and the increments ΔX, ΔZ.
    /// Step length of the RK4 steps at frequency `frequency` (Hz), s.
    fn step(&self, frequency: f64) -> f64 {
        1.0 / (frequency * (self.steps_per_interval * self.intervals) as f64)
    }

    /// Wingbeat phase at node `j`, rad.
    fn node_phase(&self, j: usize) -> f64 {
        TAU * j as f64 / self.intervals as f64
    }

    /// Start state of interval `j` from node state `r`.
    fn interval_start(&self, j: usize, r: &[f64; 4]) -> FlightState {
        FlightState {
            body: BodyState::from_reduced(r, 0.0, 0.0),
            phase: self.node_phase(j),
            positive_work: 0.0,
        }
    }

    /// The end of interval `j` from node state `r`: (θ_b, Ẋ, Ż, θ̇_b, ΔX, ΔZ).
    fn interval(&self, j: usize, r: &[f64; 4], cmd: &WingCommand) -> [f64; 6] {
        self.integrated
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let h = self.step(cmd.frequency_hz);
        let start = self.interval_start(j, r);
        Self::outcome(
            &self
                .model
                .integrate_steps(cmd, &start, h, self.steps_per_interval),
        )
    }

    /// [`Shooting::interval`] along the precomputed pose terms of interval `j` (the same
    /// result, bit for bit).
    fn interval_on(&self, j: usize, r: &[f64; 4], track: &PoseTrack) -> [f64; 6] {
        self.integrated
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        Self::outcome(
            &self
                .model
                .integrate_on_track(&self.interval_start(j, r), track),
        )
    }

    fn outcome(end: &FlightState) -> [f64; 6] {
        let end = &end.body;
        [end.pitch, end.vx, end.vz, end.pitch_rate, end.x, end.z]
    }

    fn node(y: &DVector<f64>, j: usize) -> [f64; 4] {
        [y[4 * j], y[4 * j + 1], y[4 * j + 2], y[4 * j + 3]]
    }

    /// Residual of the periodic problem at unknowns `y` and pitch phase `phase`.
    fn residual(&self, y: &DVector<f64>, phase: f64) -> DVector<f64> {
        let m = self.intervals;
        let (offset, f) = (y[4 * m], y[4 * m + 1]);
        let cmd = self.command(phase, offset, f);
        let mut res = DVector::zeros(4 * m + 2);
        let (mut dx, mut dz) = (0.0, 0.0);
        for j in 0..m {
            let out = self.interval(j, &Self::node(y, j), &cmd);
            let next = Self::node(y, (j + 1) % m);
            for k in 0..4 {
                res[4 * j + k] = out[k] - next[k];
            }
            dx += out[4];
            dz += out[5];
        }
        res[4 * m] = dx * f - self.case.speed;
        res[4 * m + 1] = dz * f - self.case.climb_rate;
        res
    }

    /// The map of interval `j` and its forward-difference derivatives with respect to
    /// the node state (4 columns), Θ_o, f and, with `with_phase`, Θ_p.
    fn interval_derivatives(
        &self,
        j: usize,
        y: &DVector<f64>,
        phase: f64,
        with_phase: bool,
    ) -> ([f64; 6], [[f64; 6]; 7]) {
        let m = self.intervals;
        let (offset, f) = (y[4 * m], y[4 * m + 1]);
        let r = Self::node(y, j);
        // The base and the four node-state columns share one pose track (the pose depends
        // on the phase only); Θ_o, f and Θ_p move it.
        let cmd = self.command(phase, offset, f);
        let track = self.model.pose_track(
            &cmd,
            self.node_phase(j),
            self.step(f),
            self.steps_per_interval,
        );
        let base = self.interval_on(j, &r, &track);
        let mut columns = [[0.0; 6]; 7];
        let eps = 1e-7;
        let kinds = if with_phase { 7 } else { 6 };
        for (k, column) in columns.iter_mut().enumerate().take(kinds) {
            let mut rr = r;
            let (mut c_phase, mut c_offset, mut c_f) = (phase, offset, f);
            let h = match k {
                0..=3 => {
                    let h = eps * (1.0 + r[k].abs());
                    rr[k] += h;
                    h
                }
                4 => {
                    c_offset += eps;
                    eps
                }
                5 => {
                    c_f += eps * f;
                    eps * f
                }
                _ => {
                    c_phase += eps;
                    eps
                }
            };
            let out = if k < 4 {
                self.interval_on(j, &rr, &track)
            } else {
                self.interval(j, &rr, &self.command(c_phase, c_offset, c_f))
            };
            for i in 0..6 {
                column[i] = (out[i] - base[i]) / h;
            }
        }
        (base, columns)
    }

    /// Residual and its Jacobian with respect to y (square) and to Θ_p (one column); the
    /// intervals are differentiated in parallel.
    fn linearise(
        &self,
        y: &DVector<f64>,
        phase: f64,
        with_phase: bool,
    ) -> (DVector<f64>, DMatrix<f64>, DVector<f64>) {
        let m = self.intervals;
        let n = 4 * m + 2;
        let f = y[4 * m + 1];
        let blocks: Vec<([f64; 6], [[f64; 6]; 7])> = (0..m)
            .into_par_iter()
            .map(|j| self.interval_derivatives(j, y, phase, with_phase))
            .collect();
        let mut res = DVector::zeros(n);
        let mut jac = DMatrix::zeros(n, n);
        let mut dphase = DVector::zeros(n);
        let (mut dx, mut dz) = (0.0, 0.0);
        for (j, (base, columns)) in blocks.iter().enumerate() {
            let next = (j + 1) % m;
            for k in 0..4 {
                res[4 * j + k] = base[k] - y[4 * next + k];
                jac[(4 * j + k, 4 * next + k)] -= 1.0;
            }
            dx += base[4];
            dz += base[5];
            // Columns: the node's 4 states, then Θ_o and f (shared), then Θ_p.
            let targets = [4 * j, 4 * j + 1, 4 * j + 2, 4 * j + 3, 4 * m, 4 * m + 1];
            for (d, &col) in columns.iter().zip(targets.iter()) {
                for k in 0..4 {
                    jac[(4 * j + k, col)] += d[k];
                }
                // Mean-velocity rows: ΣΔX f − U_x, ΣΔZ f − U_z.
                jac[(4 * m, col)] += d[4] * f;
                jac[(4 * m + 1, col)] += d[5] * f;
            }
            if with_phase {
                let d = &columns[6];
                for k in 0..4 {
                    dphase[4 * j + k] += d[k];
                }
                dphase[4 * m] += d[4] * f;
                dphase[4 * m + 1] += d[5] * f;
            }
        }
        res[4 * m] = dx * f - self.case.speed;
        res[4 * m + 1] = dz * f - self.case.climb_rate;
        // ∂(ΣΔX f)/∂f has the extra term ΣΔX.
        jac[(4 * m, 4 * m + 1)] += dx;
        jac[(4 * m + 1, 4 * m + 1)] += dz;
        (res, jac, dphase)
    }

    fn admissible(&self, y: &DVector<f64>) -> bool {
        let m = self.intervals;
        let f = y[4 * m + 1];
        y.iter().all(|v| v.is_finite())
            && (FREQUENCY_RANGE.0..=FREQUENCY_RANGE.1).contains(&f)
            && y[4 * m].abs() < 80f64.to_radians()
            && (0..m).all(|j| y[4 * j].abs() < PI && y[4 * j + 3].abs() < 1e3)
    }

    /// Damped Newton on the periodic problem at fixed Θ_p. With `chord` (the factorised
    /// Jacobian of a nearby orbit) it first runs chord iterations, which cost one residual
    /// each, and refreshes the Jacobian only when they stop contracting. Returns the
    /// converged unknowns with a fresh Jacobian, the residual, df/dΘ_p and dy/dΘ_p; None
    /// if it did not converge.
    fn solve(
        &self,
        mut y: DVector<f64>,
        phase: f64,
        tolerance: f64,
        max_iter: usize,
    ) -> Option<Point> {
        let mut fresh: Option<Lu> = None;
        let mut use_chord = false;
        let mut res = self.residual(&y, phase);
        let mut norm = res.amax();
        let initial = norm;
        let mut stalls = 0;
        for iter in 0..max_iter {
            if !norm.is_finite() {
                return None;
            }
            if norm <= tolerance {
                return self.finish(y, phase, tolerance);
            }
            tracing::trace!(phase, iter, norm, "newton");
            // Fail fast on a cold start that is going nowhere.
            if iter >= 10 && norm > 1e-3 * initial {
                return None;
            }
            if fresh.is_none() {
                let (_, jac, _) = self.linearise(&y, phase, false);
                fresh = Some(jac.lu());
            }
            let lu = fresh.as_ref().unwrap();
            let step = lu.solve(&(-&res))?;
            // Backtracking on the max-norm of the residual.
            let mut lambda = 1.0;
            let mut accepted = None;
            while lambda >= 1.0 / 256.0 {
                let trial = &y + &step * lambda;
                if self.admissible(&trial) {
                    let r = self.residual(&trial, phase);
                    let rn = r.amax();
                    if rn.is_finite() && rn < (1.0 - 0.25 * lambda) * norm {
                        accepted = Some((trial, r, rn, lambda));
                        break;
                    }
                }
                if use_chord {
                    break; // a chord step that does not help: refresh instead of damping
                }
                lambda *= 0.5;
            }
            match accepted {
                Some((trial, r, rn, lambda)) => {
                    let contraction = rn / norm;
                    // A Newton step that cut the residual by less than 1 %: the start
                    // is in no basin of attraction; four such steps end it.
                    if !use_chord && contraction > 0.99 {
                        stalls += 1;
                        if stalls >= 4 {
                            return None;
                        }
                    }
                    y = trial;
                    res = r;
                    norm = rn;
                    // Keep the Jacobian while it contracts fast (chord steps), else refresh.
                    if contraction > 0.2 || lambda < 1.0 {
                        use_chord = false;
                        fresh = None;
                    } else {
                        use_chord = true;
                    }
                }
                None if use_chord => {
                    use_chord = false;
                    fresh = None;
                }
                None => return None,
            }
        }
        if norm <= tolerance {
            return self.finish(y, phase, tolerance);
        }
        None
    }

    /// A fresh linearisation at a converged orbit: the point on the family with its Jacobian.
    fn finish(&self, y: DVector<f64>, phase: f64, tolerance: f64) -> Option<Point> {
        let (res, jac, dphase) = self.linearise(&y, phase, true);
        let residual = res.amax();
        if residual.is_nan() || residual > tolerance * 10.0 {
            return None;
        }
        Some(Point {
            y,
            phase,
            residual,
            jac,
            dphase,
        })
    }

    fn orbit(&self, p: &Point, tangent_f: f64) -> Orbit {
        let m = self.intervals;
        Orbit {
            command: self.command(wrap_phase(p.phase), p.y[4 * m], p.y[4 * m + 1]),
            nodes: (0..m).map(|j| Self::node(&p.y, j)).collect(),
            residual: p.residual,
            frequency_tangent: tangent_f,
        }
    }

    /// Corrector of the pseudo-arclength continuation: Newton (chord iterations with the
    /// factorised matrix `chord` of a nearby point, refreshed when they stop contracting) on
    /// F(y, Θ_p) = 0 together with tᵀ(z − z_pred) = 0.
    fn correct(
        &self,
        z_pred: &DVector<f64>,
        t: &DVector<f64>,
        chord: &Lu,
        tolerance: f64,
    ) -> Option<Point> {
        let n = z_pred.len() - 1;
        let mut z = z_pred.clone();
        let mut fresh: Option<Lu> = None;
        let mut previous = f64::INFINITY;
        let mut refreshes = 0;
        for _ in 0..16 {
            let y = z.rows(0, n).into_owned();
            if !self.admissible(&y) {
                return None;
            }
            let f = self.residual(&y, z[n]);
            let norm = f.amax();
            if !norm.is_finite() {
                return None;
            }
            if norm <= tolerance {
                return self.finish(y, z[n], tolerance);
            }
            if norm > 0.3 * previous {
                if refreshes >= 4 || norm > 10.0 * previous {
                    return None;
                }
                refreshes += 1;
                let (_, jac, dphase) = self.linearise(&y, z[n], true);
                fresh = Some(bordered(&jac, &dphase, t).lu());
            }
            previous = norm;
            let mut g = DVector::zeros(n + 1);
            g.rows_mut(0, n).copy_from(&f);
            g[n] = arclength_row(t).dot(&(&z - z_pred));
            let lu = fresh.as_ref().unwrap_or(chord);
            let dz = lu.solve(&(-g))?;
            z += dz;
        }
        None
    }

    /// Pseudo-arclength continuation of the family from `start` in the direction of
    /// falling f, with a turning-point locator (Illinois regula falsi on the f-component of
    /// the unit tangent) once f starts to rise. Returns the minimum-f orbit and whether the
    /// locator converged.
    fn minimise(
        &self,
        start: Point,
        opts: &TrimOptions,
        seen: &[Vec<(f64, DVector<f64>)>],
    ) -> Continuation {
        let mut path = vec![(start.phase, start.y.clone())];
        let (orbit, converged, merged) = self.walk(start, opts, seen, &mut path);
        Continuation {
            orbit,
            converged,
            merged,
            path,
        }
    }

    fn walk(
        &self,
        start: Point,
        opts: &TrimOptions,
        seen: &[Vec<(f64, DVector<f64>)>],
        path: &mut Vec<(f64, DVector<f64>)>,
    ) -> (Orbit, bool, bool) {
        let n = start.y.len();
        let mut e_phase = DVector::zeros(n + 1);
        e_phase[n] = 1.0;
        let Some(mut t) = start.tangent(&e_phase) else {
            return (self.orbit(&start, f64::NAN), false, false);
        };
        if t[n - 1] > 0.0 {
            t = -t;
        }
        let mut p = start;
        let mut ds = 0.1;
        for _ in 0..opts.max_secant {
            if t[n - 1].abs() < 1e-12 {
                let tf = t[n - 1];
                return (self.orbit(&p, tf), true, false);
            }
            let chord = bordered(&p.jac, &p.dphase, &t).lu();
            let z_pred = p.z() + &t * ds;
            match self.correct(&z_pred, &t, &chord, opts.tolerance) {
                Some(q) => {
                    let Some(tq) = q.tangent(&t) else {
                        return (self.orbit(&q, f64::NAN), false, false);
                    };
                    tracing::trace!(
                        phase = q.phase,
                        f = q.frequency(),
                        tangent_f = tq[n - 1],
                        ds,
                        "continuation"
                    );
                    if tq[n - 1] >= 0.0 {
                        let (o, c) = self.locate(p, t, q, tq, opts);
                        return (o, c, false);
                    }
                    path.push((q.phase, q.y.clone()));
                    if on_a_seen_path(seen, q.phase, &q.y) {
                        let tf = tq[n - 1];
                        return (self.orbit(&q, tf), false, true);
                    }
                    p = q;
                    t = tq;
                    ds = (ds * 1.5).min(0.6);
                }
                None => {
                    ds *= 0.4;
                    if ds < 1e-7 {
                        break;
                    }
                }
            }
        }
        let tf = t[n - 1];
        (self.orbit(&p, tf), false, false)
    }

    /// Locates the zero of the tangent's f-component between `p` (negative, tangent `t`)
    /// and `q` (non-negative, tangent `tq`): regula falsi (Illinois) in the local
    /// arclength, each trial predicted and corrected from the bracket end `lo` along its
    /// own tangent, so the strongly curved family near its turning point is followed.
    fn locate(
        &self,
        p: Point,
        t: DVector<f64>,
        q: Point,
        tq: DVector<f64>,
        opts: &TrimOptions,
    ) -> (Orbit, bool) {
        let n = p.y.len();
        let mut lo = (p, t);
        let mut hi = (q, tq);
        // Illinois weights: the end kept twice in a row has its value halved.
        let (mut g_lo, mut g_hi) = (lo.1[n - 1], hi.1[n - 1]);
        let mut last_side = 0i8;
        let mut previous_f = f64::NAN;
        let mut converged = false;
        for _ in 0..opts.max_secant {
            let gap = arclength_distance(&lo.0, &hi.0);
            if gap < opts.phase_tolerance || g_lo.abs() < 1e-10 {
                converged = true;
                break;
            }
            let s = gap * (-g_lo) / (g_hi - g_lo);
            let chord = bordered(&lo.0.jac, &lo.0.dphase, &lo.1).lu();
            let z_pred = lo.0.z() + &lo.1 * s;
            let Some(r) = self.correct(&z_pred, &lo.1, &chord, opts.tolerance) else {
                break;
            };
            let Some(tr) = r.tangent(&lo.1) else { break };
            let g = tr[n - 1];
            let f = r.frequency();
            tracing::trace!(phase = r.phase, f, tangent_f = g, s, "locate");
            // f is stationary at the turning point: once successive trials agree to
            // 1e-11 relative, the minimum is found to the noise of the FD tangent.
            let stationary = (f - previous_f).abs() <= 1e-11 * f;
            previous_f = f;
            if g < 0.0 {
                lo = (r, tr);
                g_lo = g;
                if last_side == -1 {
                    g_hi *= 0.5;
                }
                last_side = -1;
            } else {
                hi = (r, tr);
                g_hi = g;
                if last_side == 1 {
                    g_lo *= 0.5;
                }
                last_side = 1;
            }
            if stationary {
                converged = true;
                break;
            }
        }
        let (g_lo, g_hi) = (lo.1[n - 1], hi.1[n - 1]);
        // The lower-frequency end of the final bracket.
        if lo.0.frequency() <= hi.0.frequency() {
            (self.orbit(&lo.0, g_lo), converged)
        } else {
            (self.orbit(&hi.0, g_hi), converged)
        }
    }
}

/// Distance of two points on the family in the weighted (f, Θ_p) plane.
fn arclength_distance(a: &Point, b: &Point) -> f64 {
    let df = FREQUENCY_WEIGHT * (a.frequency() - b.frequency());
    let dp = a.phase - b.phase;
    (df * df + dp * dp).sqrt()
}

type Lu = nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>;

/// The outcome of one continuation.
struct Continuation {
    orbit: Orbit,
    converged: bool,
    /// It joined the path of an earlier continuation (same branch), so it stopped.
    merged: bool,
    path: Vec<(f64, DVector<f64>)>,
}

/// True when (Θ_p, y) is within 2 % of one of the earlier continuation paths: of a point
/// on it, or of the straight line between two neighbouring points whose Θ_p bracket this
/// one. That is the same branch, whose minimum the earlier continuation already located.
fn on_a_seen_path(seen: &[Vec<(f64, DVector<f64>)>], phase: f64, y: &DVector<f64>) -> bool {
    let close = |yy: &DVector<f64>| {
        yy.iter()
            .zip(y.iter())
            .all(|(a, b)| (a - b).abs() <= 0.02 * (1.0 + a.abs()))
    };
    seen.iter().any(|path| {
        path.iter()
            .any(|(ph, yy)| wrap_phase(ph - phase).abs() < 0.02 && close(yy))
            || path.windows(2).any(|w| {
                let ((p0, y0), (p1, y1)) = (&w[0], &w[1]);
                let span = wrap_phase(p1 - p0);
                let at = wrap_phase(phase - p0);
                span != 0.0 && (0.0..=1.0).contains(&(at / span)) && {
                    let u = at / span;
                    close(&(y0 * (1.0 - u) + y1 * u))
                }
            })
    })
}

/// Weight of f (per Hz) against Θ_p (per rad) in the arclength of the continuation.
const FREQUENCY_WEIGHT: f64 = 0.1;

/// The arclength row of the continuation: the tangent projected on the (f, Θ_p) plane
/// with the weighted metric, so that the step is measured where the family is regular
/// (the node states vary much faster along it and would swamp a plain Euclidean metric).
fn arclength_row(t: &DVector<f64>) -> DVector<f64> {
    let n = t.len() - 1;
    let mut c = DVector::zeros(n + 1);
    c[n - 1] = FREQUENCY_WEIGHT * FREQUENCY_WEIGHT * t[n - 1];
    c[n] = t[n];
    c
}

/// The bordered matrix [J_y  J_p; cᵀ] of the continuation, c the arclength row of `t`.
fn bordered(jac: &DMatrix<f64>, dphase: &DVector<f64>, t: &DVector<f64>) -> DMatrix<f64> {
    let n = jac.nrows();
    let c = arclength_row(t);
    let mut m = DMatrix::zeros(n + 1, n + 1);
    m.view_mut((0, 0), (n, n)).copy_from(jac);
    m.view_mut((0, n), (n, 1)).copy_from(dphase);
    m.view_mut((n, 0), (1, n + 1)).copy_from(&c.transpose());
    m
}

/// A converged periodic orbit on the family, z = (y, Θ_p), with its Jacobian.
struct Point {
    y: DVector<f64>,
    phase: f64,
    residual: f64,
    jac: DMatrix<f64>,
    dphase: DVector<f64>,
}

impl Point {
    fn z(&self) -> DVector<f64> {
        let n = self.y.len();
        let mut z = DVector::zeros(n + 1);
        z.rows_mut(0, n).copy_from(&self.y);
        z[n] = self.phase;
        z
    }

    fn frequency(&self) -> f64 {
        self.y[self.y.len() - 1]
    }

    /// Unit tangent of the family here, oriented along `orient`.
    fn tangent(&self, orient: &DVector<f64>) -> Option<DVector<f64>> {
        let n = self.y.len();
        let m = bordered(&self.jac, &self.dphase, orient);
        let mut rhs = DVector::zeros(n + 1);
        rhs[n] = 1.0;
        let t = m.lu().solve(&rhs)?;
        let norm = (t[n] * t[n] + FREQUENCY_WEIGHT * FREQUENCY_WEIGHT * t[n - 1] * t[n - 1]).sqrt();
        if !norm.is_finite() || norm == 0.0 {
            return None;
        }
        Some(t / norm)
    }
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
    let y0 = initial_unknowns(&sh, start);
    Ok(sh
        .solve(y0, start.pitch_phase, opts.tolerance, opts.max_newton)
        .map(|p| {
            let n = p.y.len();
            let mut e = DVector::zeros(n + 1);
            e[n] = 1.0;
            let tf = p.tangent(&e).map_or(f64::NAN, |t| t[n - 1]);
            sh.orbit(&p, tf)
        }))
}

fn initial_unknowns(sh: &Shooting<'_>, start: &TrimStart) -> DVector<f64> {
    let node = [start.body_pitch, sh.case.speed, sh.case.climb_rate, 0.0];
    unknowns(
        &vec![node; sh.intervals],
        start.pitch_offset,
        start.frequency_hz,
    )
}

/// Trims `case` with the default parameters' model and options.
pub fn trim(params: &Params, case: &TrimCase) -> Result<TrimResult, ModelError> {
    params.validate()?;
    trim_with(
        &WingBody::new(params.clone()),
        case,
        &TrimOptions::default(),
        &[],
    )
}

/// Trims `case`: multi-start periodic solves, then the minimum of f over Θ_p on every
/// converged branch; keeps the lowest f. `warm` orbits (from neighbouring cases of a
/// sweep) are tried first, with their node states as the start.
pub fn trim_with(
    model: &WingBody,
    case: &TrimCase,
    opts: &TrimOptions,
    warm: &[Orbit],
) -> Result<TrimResult, ModelError> {
    case.validate()?;
    let sh = Shooting::new(model, *case);
    let mut guesses: Vec<(f64, DVector<f64>)> = Vec::new();
    for o in warm {
        if o.nodes.len() == sh.intervals {
            guesses.push((
                o.command.pitch_phase,
                unknowns(&o.nodes, o.command.pitch_offset, o.command.frequency_hz),
            ));
        }
    }
    for s in &opts.starts {
        guesses.push((s.pitch_phase, initial_unknowns(&sh, s)));
    }
    let cold = |(phase, y0): &(f64, DVector<f64>)| -> Option<Point> {
        sh.solve(y0.clone(), *phase, opts.tolerance, opts.max_newton)
    };
    let firsts: Vec<Option<Point>> = if opts.parallel {
        guesses.par_iter().map(cold).collect()
    } else {
        guesses.iter().map(cold).collect()
    };
    let after_cold = sh.wingbeats_integrated();
    let starts = guesses.len();
    let firsts: Vec<Point> = firsts.into_iter().flatten().collect();
    let starts_converged = firsts.len();
    // Continuations in order of rising f of their first orbit; one that joins the path of
    // an earlier one is on the same branch and stops there.
    let mut firsts = firsts;
    firsts.sort_by(|a, b| a.frequency().total_cmp(&b.frequency()));
    // Only the paths of continuations that located their minimum count as seen.
    let mut paths: Vec<Vec<(f64, DVector<f64>)>> = Vec::new();
    let mut found: Vec<(Orbit, bool)> = Vec::new();
    for p in firsts {
        let c = sh.minimise(p, opts, &paths);
        if !c.merged {
            if c.converged {
                paths.push(c.path);
            }
            found.push((c.orbit, c.converged));
        }
    }
    tracing::debug!(
        cold_wingbeats = after_cold,
        continuation_wingbeats = sh.wingbeats_integrated() - after_cold,
        starts,
        starts_converged,
        "trim cost"
    );
    // Distinct branches: minima apart in Θ_p (mod 2π) or in f.
    let mut branches: Vec<&(Orbit, bool)> = Vec::new();
    for o in &found {
        let same = branches.iter().any(|b| {
            wrap_phase(b.0.command.pitch_phase - o.0.command.pitch_phase).abs() < 1e-3
                && (b.0.command.frequency_hz - o.0.command.frequency_hz).abs()
                    < 1e-6 * o.0.command.frequency_hz
        });
        if !same {
            branches.push(o);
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
        branches: branches.len(),
        stop_reason,
    })
}

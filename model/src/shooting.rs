//! Multiple shooting of one wingbeat: the periodic-orbit equations (docs/model.md §6, the
//! paper's (10)) at a fixed pitch phase Θ_p, their Jacobian and a damped Newton solve.
//!
//! The wingbeat is cut into M intervals. The unknowns y are the reduced body state
//! r_j = (θ_b, Ẋ, Ż, θ̇_b) at every node, then Θ_o, then f (X and Z do not enter the
//! dynamics, so only their increments matter). The equations are continuity
//! Φ_j(r_j) = r_{j+1} (with r_M = r_0, which is periodicity) and the mean velocities
//! ΣΔX_j f = U_x, ΣΔZ_j f = U_z: 4M + 2 equations in 4M + 2 unknowns at fixed Θ_p. The
//! Jacobian is assembled from forward differences of each interval map; the unstable body
//! pitch mode only grows over T/M, not over T. Exact interval Jacobians by forward-mode AD
//! exist behind a hidden switch for the benchmark only: they cost about five times the
//! trim's CPU time (docs/benchmarks.md). The 4×4 state blocks of the interval
//! Jacobians are kept: their product is the monodromy of the wingbeat map ([`crate::floquet`]).

use std::f64::consts::{PI, TAU};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use nalgebra::{Const, DMatrix, DVector, Matrix4, U1};
use num_dual::{Derivative, DualSVec64};
use rayon::prelude::*;

use crate::dynamics::{BodyState, WingBody};
use crate::floquet::multipliers;
use crate::integrate::{FlightState, PoseTrack};
use crate::kinematics::WingCommand;
use crate::orbit::{wrap_phase, FlightCase, Orbit, SolverTolerances, StartGuess};
use crate::tangent::{evaluate, Knowns, Real};

/// Lowest and highest flapping frequencies the solver may visit, Hz (the physical box in f).
pub const FREQUENCY_RANGE: (f64, f64) = (0.3, 60.0);
/// Largest |Θ_o| the solver may visit, rad (80°).
pub const MAX_PITCH_OFFSET: f64 = 80.0 * PI / 180.0;

/// When set, [`Shooting::linearise`] takes the interval Jacobians from forward-mode
/// automatic differentiation instead of forward differences (the benchmark's switch).
static EXACT_INTERVALS: AtomicBool = AtomicBool::new(false);

/// Not API: makes the trim's interval Jacobians exact (`true`, forward-mode AD through
/// [`crate::tangent::evaluate`]) or forward differences (`false`, the default), for every
/// thread of the process. Exists for model/benches/trim_jacobian.rs.
#[doc(hidden)]
pub fn set_exact_interval_jacobians(exact: bool) {
    EXACT_INTERVALS.store(exact, Ordering::Relaxed);
}

/// Not API: the map of shooting interval `j` of `model`'s wingbeat for `case`, from node
/// state `node` under `cmd`, and its derivatives with respect to the node state (4 columns),
/// Θ_o, f and Θ_p, in that order, by forward differences (`exact` false) or by forward-mode
/// AD (`exact` true). Each column has 6 rows: θ_b, Ẋ, Ż, θ̇_b, ΔX, ΔZ at the interval's
/// end (rad, m/s, m/s, rad/s, m, m). For the bench and the agreement test.
#[doc(hidden)]
pub fn interval_jacobian(
    model: &WingBody,
    case: FlightCase,
    (j, node): (usize, [f64; 4]),
    cmd: &WingCommand,
    exact: bool,
) -> ([f64; 6], [[f64; 6]; 7]) {
    let s = Shooting::new(model, case);
    let m = s.intervals;
    let mut y = DVector::zeros(4 * m + 2);
    for k in 0..4 {
        y[4 * j + k] = node[k];
    }
    y[4 * m] = cmd.pitch_offset;
    y[4 * m + 1] = cmd.frequency_hz;
    if exact {
        s.interval_derivatives_exact::<7>(j, &y, cmd.pitch_phase)
    } else {
        s.interval_derivatives(j, &y, cmd.pitch_phase, true)
    }
}

/// One classical RK4 step of the generic right-hand side over scalars `D`, the command and
/// disturbance of `k` held and its state replaced by `state`; `h` in s.
fn rk4_generic<D: Real>(model: &WingBody, k: &Knowns<D>, state: [D; 8], h: D) -> [D; 8] {
    let rhs = |x: [D; 8]| {
        let at = Knowns { state: x, ..*k };
        evaluate(model, None, &at).derivative
    };
    let along =
        |x: [D; 8], d: &[D; 8], t: D| -> [D; 8] { std::array::from_fn(|i| x[i] + d[i] * t) };
    let half = h * 0.5;
    let k1 = rhs(state);
    let k2 = rhs(along(state, &k1, half));
    let k3 = rhs(along(state, &k2, half));
    let k4 = rhs(along(state, &k3, h));
    std::array::from_fn(|i| state[i] + (k1[i] + (k2[i] + k3[i]) * 2.0 + k4[i]) * (h / 6.0))
}

/// LU factors of a dense matrix.
pub(crate) type Lu = nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>;

/// The multiple-shooting problem of one flight case.
pub(crate) struct Shooting<'a> {
    pub(crate) model: &'a WingBody,
    pub(crate) case: FlightCase,
    /// M, the number of shooting intervals.
    pub(crate) intervals: usize,
    steps_per_interval: usize,
    /// Shooting intervals integrated so far (the cost counter).
    integrated: AtomicUsize,
}

/// The residual of the periodic problem and its derivatives at one point.
pub(crate) struct Linearisation {
    /// Residual F(y, Θ_p).
    pub(crate) residual: DVector<f64>,
    /// ∂F/∂y (square).
    pub(crate) jac: DMatrix<f64>,
    /// ∂F/∂Θ_p.
    pub(crate) dphase: DVector<f64>,
    /// ∂Φ_j/∂r_j, the 4×4 state block of every interval map.
    pub(crate) state_blocks: Vec<Matrix4<f64>>,
}

/// A converged periodic orbit on the family, z = (y, Θ_p), with its Jacobian.
#[derive(Clone)]
pub(crate) struct Point {
    pub(crate) y: DVector<f64>,
    /// Pitch phase Θ_p, rad (not wrapped: a continuation may wind round the circle).
    pub(crate) pitch_phase: f64,
    pub(crate) residual: f64,
    pub(crate) jac: DMatrix<f64>,
    pub(crate) dphase: DVector<f64>,
    pub(crate) state_blocks: Vec<Matrix4<f64>>,
}

impl Point {
    /// z = (y, Θ_p).
    pub(crate) fn z(&self) -> DVector<f64> {
        let n = self.y.len();
        let mut z = DVector::zeros(n + 1);
        z.rows_mut(0, n).copy_from(&self.y);
        z[n] = self.pitch_phase;
        z
    }

    /// Flapping frequency f, Hz.
    pub(crate) fn frequency(&self) -> f64 {
        self.y[self.y.len() - 1]
    }

    /// The monodromy of the reduced wingbeat map, Φ_{M−1}' ⋯ Φ_0'.
    pub(crate) fn monodromy(&self) -> Matrix4<f64> {
        self.state_blocks
            .iter()
            .fold(Matrix4::identity(), |acc, a| a * acc)
    }
}

/// Unknowns of the periodic solve: nodes (4 each), then Θ_o, then f.
pub(crate) fn unknowns(orbit_nodes: &[[f64; 4]], offset: f64, frequency: f64) -> DVector<f64> {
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
    pub(crate) fn new(model: &'a WingBody, case: FlightCase) -> Self {
        let p = model.params();
        Self {
            model,
            case,
            intervals: p.shooting_intervals,
            steps_per_interval: p.steps_per_wingbeat / p.shooting_intervals,
            integrated: AtomicUsize::new(0),
        }
    }

    /// Wingbeats integrated so far (intervals / M).
    pub(crate) fn wingbeats_integrated(&self) -> f64 {
        self.integrated.load(Ordering::Relaxed) as f64 / self.intervals as f64
    }

    /// Counts `wingbeats` integrated outside the shooting intervals (profiles of orbits).
    pub(crate) fn count_wingbeats(&self, wingbeats: usize) {
        self.integrated
            .fetch_add(wingbeats * self.intervals, Ordering::Relaxed);
    }

    pub(crate) fn command(&self, pitch_phase: f64, offset: f64, frequency: f64) -> WingCommand {
        WingCommand {
            frequency_hz: frequency,
            pitch_phase,
            pitch_offset: offset,
            twist_ratio: self.case.twist_ratio,
            fold_amplitude: self.case.fold_amplitude,
        }
    }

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
            wingbeat_phase: self.node_phase(j),
            positive_work: 0.0,
        }
    }

    /// The end of interval `j` from node state `r`: (θ_b, Ẋ, Ż, θ̇_b, ΔX, ΔZ).
    fn interval(&self, j: usize, r: &[f64; 4], cmd: &WingCommand) -> [f64; 6] {
        self.integrated.fetch_add(1, Ordering::Relaxed);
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
        self.integrated.fetch_add(1, Ordering::Relaxed);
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

    pub(crate) fn node(y: &DVector<f64>, j: usize) -> [f64; 4] {
        [y[4 * j], y[4 * j + 1], y[4 * j + 2], y[4 * j + 3]]
    }

    /// Residual of the periodic problem at unknowns `y` and pitch phase `pitch_phase`.
    pub(crate) fn residual(&self, y: &DVector<f64>, pitch_phase: f64) -> DVector<f64> {
        let m = self.intervals;
        let (offset, f) = (y[4 * m], y[4 * m + 1]);
        let cmd = self.command(pitch_phase, offset, f);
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
        pitch_phase: f64,
        with_phase: bool,
    ) -> ([f64; 6], [[f64; 6]; 7]) {
        let m = self.intervals;
        let (offset, f) = (y[4 * m], y[4 * m + 1]);
        let r = Self::node(y, j);
        // The base and the four node-state columns share one pose track (the pose depends
        // on the phase only); Θ_o, f and Θ_p move it.
        let cmd = self.command(pitch_phase, offset, f);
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
            let (mut c_phase, mut c_offset, mut c_f) = (pitch_phase, offset, f);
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

    /// [`Shooting::interval_derivatives`] by forward-mode AD: one RK4 integration of the
    /// generic right-hand side in `N`-direction dual numbers seeded with the node state,
    /// Θ_o, f and (when `N` is 7) Θ_p. The step h = 1/(f·steps) and with it the phase ψ at
    /// every stage carry their dependence on f.
    fn interval_derivatives_exact<const N: usize>(
        &self,
        j: usize,
        y: &DVector<f64>,
        pitch_phase: f64,
    ) -> ([f64; 6], [[f64; 6]; 7]) {
        type Dn<const N: usize> = DualSVec64<N>;
        self.integrated.fetch_add(1, Ordering::Relaxed);
        let m = self.intervals;
        let r = Self::node(y, j);
        let seed = |v: f64, i: usize| -> Dn<N> {
            if i < N {
                Dn::new(v, Derivative::derivative_generic(Const::<N>, U1, i))
            } else {
                Dn::from(v)
            }
        };
        let f = seed(y[4 * m + 1], 5);
        let c = Dn::<N>::from;
        let k = Knowns {
            command: [
                f,
                seed(pitch_phase, 6),
                seed(y[4 * m], 4),
                c(self.case.twist_ratio),
                c(self.case.fold_amplitude),
            ],
            disturbance: [c(0.0); 5],
            state: [
                c(0.0),
                c(0.0),
                seed(r[0], 0),
                seed(r[1], 1),
                seed(r[2], 2),
                seed(r[3], 3),
                c(self.node_phase(j)),
                c(0.0),
            ],
        };
        let h = Dn::<N>::from(1.0) / (f * (self.steps_per_interval * m) as f64);
        let mut x = k.state;
        for _ in 0..self.steps_per_interval {
            x = rk4_generic(self.model, &k, x, h);
        }
        let out = [x[2], x[3], x[4], x[5], x[0], x[1]];
        let mut columns = [[0.0; 6]; 7];
        for (i, o) in out.iter().enumerate() {
            let d = o.eps.unwrap_generic(Const::<N>, U1);
            for (col, column) in columns.iter_mut().enumerate().take(N) {
                column[i] = d[col];
            }
        }
        (out.map(|o| o.re), columns)
    }

    /// Residual and its Jacobian with respect to y (square), to Θ_p (one column, zero
    /// without `with_phase`) and the intervals' state blocks; the intervals are
    /// differentiated in parallel.
    pub(crate) fn linearise(
        &self,
        y: &DVector<f64>,
        pitch_phase: f64,
        with_phase: bool,
    ) -> Linearisation {
        let m = self.intervals;
        let n = 4 * m + 2;
        let f = y[4 * m + 1];
        let blocks: Vec<([f64; 6], [[f64; 6]; 7])> = (0..m)
            .into_par_iter()
            .map(
                |j| match (EXACT_INTERVALS.load(Ordering::Relaxed), with_phase) {
                    (false, _) => self.interval_derivatives(j, y, pitch_phase, with_phase),
                    (true, true) => self.interval_derivatives_exact::<7>(j, y, pitch_phase),
                    (true, false) => self.interval_derivatives_exact::<6>(j, y, pitch_phase),
                },
            )
            .collect();
        let mut res = DVector::zeros(n);
        let mut jac = DMatrix::zeros(n, n);
        let mut dphase = DVector::zeros(n);
        let mut state_blocks = Vec::with_capacity(m);
        let (mut dx, mut dz) = (0.0, 0.0);
        for (j, (base, columns)) in blocks.iter().enumerate() {
            let next = (j + 1) % m;
            for k in 0..4 {
                res[4 * j + k] = base[k] - y[4 * next + k];
                jac[(4 * j + k, 4 * next + k)] -= 1.0;
            }
            dx += base[4];
            dz += base[5];
            state_blocks.push(Matrix4::from_fn(|i, k| columns[k][i]));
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
        Linearisation {
            residual: res,
            jac,
            dphase,
            state_blocks,
        }
    }

    /// True when `y` lies in the physical box: finite, f in [`FREQUENCY_RANGE`],
    /// |Θ_o| < [`MAX_PITCH_OFFSET`], |θ_b| < π and |θ̇_b| < 1000 rad/s at every node.
    pub(crate) fn admissible(&self, y: &DVector<f64>) -> bool {
        let m = self.intervals;
        let f = y[4 * m + 1];
        y.iter().all(|v| v.is_finite())
            && (FREQUENCY_RANGE.0..=FREQUENCY_RANGE.1).contains(&f)
            && y[4 * m].abs() < MAX_PITCH_OFFSET
            && (0..m).all(|j| y[4 * j].abs() < PI && y[4 * j + 3].abs() < 1e3)
    }

    /// Damped Newton on the periodic problem at fixed Θ_p from unknowns `y`: a fresh
    /// Jacobian per step, kept for chord steps (one residual each) while they contract
    /// by 5× or more; backtracking on the max-norm of the residual inside the physical
    /// box. Gives up early on a start that contracts by less than 1e3 in 10 steps or
    /// stalls. Returns the converged point with a fresh linearisation; None otherwise.
    pub(crate) fn solve(
        &self,
        mut y: DVector<f64>,
        pitch_phase: f64,
        tolerance: f64,
        max_iter: usize,
    ) -> Option<Point> {
        let mut fresh: Option<Lu> = None;
        let mut use_chord = false;
        let mut res = self.residual(&y, pitch_phase);
        let mut norm = res.amax();
        let initial = norm;
        let mut stalls = 0;
        for iter in 0..max_iter {
            if !norm.is_finite() {
                return None;
            }
            if norm <= tolerance {
                return self.finish(y, pitch_phase, tolerance);
            }
            tracing::trace!(pitch_phase, iter, norm, "newton");
            if iter >= 10 && norm > 1e-3 * initial {
                return None;
            }
            if fresh.is_none() {
                fresh = Some(self.linearise(&y, pitch_phase, false).jac.lu());
            }
            let lu = fresh.as_ref().expect("factorised above");
            let step = lu.solve(&(-&res))?;
            let mut lambda = 1.0;
            let mut accepted = None;
            while lambda >= 1.0 / 256.0 {
                let trial = &y + &step * lambda;
                if self.admissible(&trial) {
                    let r = self.residual(&trial, pitch_phase);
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
                    if !use_chord && contraction > 0.99 {
                        stalls += 1;
                        if stalls >= 4 {
                            return None;
                        }
                    }
                    y = trial;
                    res = r;
                    norm = rn;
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
            return self.finish(y, pitch_phase, tolerance);
        }
        None
    }

    /// A fresh linearisation at a converged orbit: the point on the family with its
    /// Jacobian (None when the residual there exceeds 10 × `tolerance`).
    pub(crate) fn finish(
        &self,
        y: DVector<f64>,
        pitch_phase: f64,
        tolerance: f64,
    ) -> Option<Point> {
        let lin = self.linearise(&y, pitch_phase, true);
        let residual = lin.residual.amax();
        if residual.is_nan() || residual > tolerance * 10.0 {
            return None;
        }
        Some(Point {
            y,
            pitch_phase,
            residual,
            jac: lin.jac,
            dphase: lin.dphase,
            state_blocks: lin.state_blocks,
        })
    }

    /// The orbit of point `p`, with `tangent_f` the f-component of the family's unit
    /// tangent there and its Floquet multipliers.
    pub(crate) fn orbit(&self, p: &Point, tangent_f: f64) -> Orbit {
        let m = self.intervals;
        Orbit {
            command: self.command(wrap_phase(p.pitch_phase), p.y[4 * m], p.y[4 * m + 1]),
            nodes: (0..m).map(|j| Self::node(&p.y, j)).collect(),
            residual: p.residual,
            frequency_tangent: tangent_f,
            multipliers: multipliers(&p.monodromy()),
        }
    }

    /// The unknowns of a cold start: every node at θ_b(0) with Ẋ = U_x, Ż = U_z, θ̇_b = 0.
    pub(crate) fn initial_unknowns(&self, start: &StartGuess) -> DVector<f64> {
        let node = [start.body_pitch, self.case.speed, self.case.climb_rate, 0.0];
        unknowns(
            &vec![node; self.intervals],
            start.pitch_offset,
            start.frequency_hz,
        )
    }
}

/// Solves every guess (Θ_p, unknowns) by [`Shooting::solve`] with `tolerances`, in
/// parallel with `parallel`; keeps the converged points in the order of the guesses.
pub(crate) fn solve_guesses(
    sh: &Shooting<'_>,
    guesses: &[(f64, DVector<f64>)],
    tolerances: &SolverTolerances,
    parallel: bool,
) -> Vec<Point> {
    let solve = |(pitch_phase, y0): &(f64, DVector<f64>)| {
        sh.solve(
            y0.clone(),
            *pitch_phase,
            tolerances.tolerance,
            tolerances.max_newton,
        )
    };
    let points: Vec<Option<Point>> = if parallel {
        guesses.par_iter().map(solve).collect()
    } else {
        guesses.iter().map(solve).collect()
    };
    points.into_iter().flatten().collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Params;

    /// The AD interval Jacobian equals the forward-difference one to the differences'
    /// own error, column by column.
    #[test]
    fn exact_interval_columns_agree_with_forward_differences() {
        let model = WingBody::new(Params::default());
        let case = FlightCase::level(5.0, 1.0, 45f64.to_radians());
        let cmd = WingCommand {
            frequency_hz: 9.0,
            pitch_phase: 0.5,
            pitch_offset: 0.2,
            twist_ratio: case.twist_ratio,
            fold_amplitude: case.fold_amplitude,
        };
        let node = (1, [0.1, 5.0, 0.1, 0.2]);
        let (base_fd, fd) = interval_jacobian(&model, case, node, &cmd, false);
        let (base_ad, ad) = interval_jacobian(&model, case, node, &cmd, true);
        for i in 0..6 {
            assert!(
                (base_fd[i] - base_ad[i]).abs() <= 1e-10 * (1.0 + base_fd[i].abs()),
                "value {i}: {} vs {}",
                base_fd[i],
                base_ad[i]
            );
        }
        for (k, (a, b)) in ad.iter().zip(&fd).enumerate() {
            let scale = b.iter().fold(0.0f64, |s, x| s.max(x.abs()));
            for i in 0..6 {
                assert!(
                    (a[i] - b[i]).abs() <= 1e-6 * scale,
                    "column {k} row {i}: AD {} vs FD {}",
                    a[i],
                    b[i]
                );
            }
        }
    }
}

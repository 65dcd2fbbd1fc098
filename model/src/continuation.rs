//! Pseudo-arclength continuation of the one-parameter family of periodic orbits and the
//! turning-point locator that finds its minima in f.
//!
//! The family is F(y, Θ_p) = 0 ([`crate::shooting`]): 4M + 2 equations in 4M + 3 unknowns
//! z = (y, Θ_p). A step predicts along the unit tangent t and corrects with Newton on
//! F(z) = 0 together with the arclength row c(t)ᵀ(z − z_pred) = 0. The arclength is
//! measured in a weighted metric ([`metric_weight`]): Θ_p and Θ_o in rad, f in units of
//! 10 Hz, and the node states scaled down (the body pitch by 0.3, the velocities by 0.03,
//! the pitch rate by 0.01) so that they count where the family moves in them alone (at
//! fixed f and Θ_p) without swamping the metric where it does not. A minimum of f along the family is where the tangent's f-component
//! changes sign from negative to positive; [`Continuation::locate`] brackets it.

use nalgebra::{DMatrix, DVector};

use crate::orbit::{wrap_phase, Orbit, SolverTolerances};
use crate::shooting::{Lu, Point, Shooting};

/// Weight of f (per Hz) against Θ_p (per rad) in the arclength of the continuation.
pub(crate) const FREQUENCY_WEIGHT: f64 = 0.1;

/// Weight of component `i` of z = (nodes, Θ_o, f, Θ_p) (length `len`) in the arclength.
pub(crate) fn metric_weight(i: usize, len: usize) -> f64 {
    match len - 1 - i {
        0 => 1.0,              // Θ_p, rad
        1 => FREQUENCY_WEIGHT, // f, Hz
        2 => 1.0,              // Θ_o, rad
        _ => match i % 4 {
            0 => 0.3,      // θ_b, rad
            1 | 2 => 0.03, // Ẋ, Ż, m/s
            _ => 0.01,     // θ̇_b, rad/s
        },
    }
}

/// The arclength row of the continuation: W² t, W the weights of [`metric_weight`].
fn arclength_row(t: &DVector<f64>) -> DVector<f64> {
    let len = t.len();
    DVector::from_fn(len, |i, _| metric_weight(i, len).powi(2) * t[i])
}

/// The weighted norm of a difference of two z vectors.
fn metric_norm(dz: &DVector<f64>) -> f64 {
    let len = dz.len();
    dz.iter()
        .enumerate()
        .map(|(i, v)| (metric_weight(i, len) * v).powi(2))
        .sum::<f64>()
        .sqrt()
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

/// Unit tangent of the family at `p` (unit in the weighted metric), oriented so
/// that its arclength component along `orient` is positive; None where it is singular.
pub(crate) fn tangent(p: &Point, orient: &DVector<f64>) -> Option<DVector<f64>> {
    let n = p.y.len();
    let m = bordered(&p.jac, &p.dphase, orient);
    let mut rhs = DVector::zeros(n + 1);
    rhs[n] = 1.0;
    let t = m.lu().solve(&rhs)?;
    let norm = metric_norm(&t);
    if !norm.is_finite() || norm == 0.0 {
        return None;
    }
    Some(t / norm)
}

/// The tangent along +Θ_p (or along −f where the family is vertical in Θ_p).
pub(crate) fn phase_tangent(p: &Point) -> Option<DVector<f64>> {
    let n = p.y.len();
    let mut e_phase = DVector::zeros(n + 1);
    e_phase[n] = 1.0;
    tangent(p, &e_phase)
}

/// f-component of tangent `t`.
pub(crate) fn tangent_f(t: &DVector<f64>) -> f64 {
    t[t.len() - 2]
}

/// Distance of two points on the family in the weighted metric, Θ_p mod 2π.
pub(crate) fn arclength_distance(a: &Point, b: &Point) -> f64 {
    let mut dz = a.z() - b.z();
    let n = dz.len() - 1;
    dz[n] = wrap_phase(dz[n]);
    metric_norm(&dz)
}

/// Why a corrector step failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum CorrectorFailure {
    /// An iterate left the physical box (f, Θ_o or the body state out of range).
    LeftBox,
    /// Newton stopped contracting or the bordered matrix was singular.
    NoConvergence,
    /// The corrector converged, but farther from the step's start than the step allows
    /// (the walks refuse such a step: it may have jumped onto another family).
    TooFar,
}

/// A located minimum of f on the family.
pub(crate) struct Minimum {
    /// The orbit at the minimum (the bracket end with the smaller tangent f-component).
    pub(crate) orbit: Orbit,
    /// True when the bracket shrank below tolerance or f became stationary.
    pub(crate) converged: bool,
}

/// The result of [`Continuation::descend`], the local trim's one-way walk.
pub(crate) struct Descent {
    /// The lowest orbit reached (the located minimum when `converged`).
    pub(crate) orbit: Orbit,
    /// A minimum was located to tolerance.
    pub(crate) converged: bool,
    /// The walk ran onto the path of an earlier descent (the same branch) and stopped.
    pub(crate) merged: bool,
    /// The points visited, (Θ_p, y).
    pub(crate) path: Vec<(f64, DVector<f64>)>,
}

/// Continuation and minimum location on one case's shooting problem.
pub(crate) struct Continuation<'s, 'a> {
    pub(crate) shooting: &'s Shooting<'a>,
    /// Residual (max norm) at which a corrected point counts as on the family.
    pub(crate) tolerance: f64,
    /// Iterations of the locator (and steps of a descent).
    pub(crate) max_iterations: usize,
    /// The locator stops when its bracket is shorter than this in the weighted plane.
    pub(crate) bracket_tolerance: f64,
}

/// How far the corrector may land from the point it stepped from, in units of the
/// predictor step: 1.25 lets it move up to 0.75 of the step across the tangent.
const LANDING_FACTOR: f64 = 1.25;

impl<'s, 'a> Continuation<'s, 'a> {
    /// Continuation on `shooting` with the tolerances and iteration limits of `tolerances`.
    pub(crate) fn new(shooting: &'s Shooting<'a>, tolerances: &SolverTolerances) -> Self {
        Self {
            shooting,
            tolerance: tolerances.tolerance,
            max_iterations: tolerances.max_locator_iterations,
            bracket_tolerance: tolerances.bracket_tolerance,
        }
    }

    /// Corrector: Newton (chord iterations with `chord`, refreshed at most four times when
    /// they stop contracting by 0.3) on F(z) = 0 with the arclength row of `t` through
    /// `z_pred`.
    pub(crate) fn correct(
        &self,
        z_pred: &DVector<f64>,
        t: &DVector<f64>,
        chord: &Lu,
    ) -> Result<Point, CorrectorFailure> {
        let sh = self.shooting;
        let n = z_pred.len() - 1;
        let mut z = z_pred.clone();
        let mut fresh: Option<Lu> = None;
        let mut previous = f64::INFINITY;
        let mut refreshes = 0;
        for _ in 0..16 {
            let y = z.rows(0, n).into_owned();
            if !sh.admissible(&y) {
                return Err(CorrectorFailure::LeftBox);
            }
            let f = sh.residual(&y, z[n]);
            let norm = f.amax();
            if !norm.is_finite() {
                return Err(CorrectorFailure::NoConvergence);
            }
            if norm <= self.tolerance {
                return sh
                    .finish(y, z[n], self.tolerance)
                    .ok_or(CorrectorFailure::NoConvergence);
            }
            if norm > 0.3 * previous {
                if refreshes >= 4 || norm > 10.0 * previous {
                    return Err(CorrectorFailure::NoConvergence);
                }
                refreshes += 1;
                let lin = sh.linearise(&y, z[n], true);
                fresh = Some(bordered(&lin.jac, &lin.dphase, t).lu());
            }
            previous = norm;
            let mut g = DVector::zeros(n + 1);
            g.rows_mut(0, n).copy_from(&f);
            g[n] = arclength_row(t).dot(&(&z - z_pred));
            let lu = fresh.as_ref().unwrap_or(chord);
            let dz = lu.solve(&(-g)).ok_or(CorrectorFailure::NoConvergence)?;
            z += dz;
        }
        Err(CorrectorFailure::NoConvergence)
    }

    /// One continuation step of predictor length `ds` from `p`, refused
    /// ([`CorrectorFailure::TooFar`]) when the corrector lands farther than
    /// [`LANDING_FACTOR`] × `ds` from `p` in the weighted metric. The corrector moves on the
    /// hyperplane across the tangent; a long slide along it is how a step leaves its family
    /// for a neighbouring one, skipping whatever lay between, so the atlas's walk and the
    /// local descent shorten the step instead of taking it.
    pub(crate) fn landed_step(
        &self,
        p: &Point,
        t: &DVector<f64>,
        ds: f64,
    ) -> Result<(Point, DVector<f64>), CorrectorFailure> {
        let (q, tq) = self.step(p, t, ds)?;
        let landed = arclength_distance(p, &q);
        if landed > LANDING_FACTOR * ds {
            tracing::trace!(
                landed,
                ds,
                "continuation step refused: the corrector landed too far"
            );
            return Err(CorrectorFailure::TooFar);
        }
        Ok((q, tq))
    }

    /// One predictor–corrector step of length `ds` from `p` along its tangent `t`: the new
    /// point and its tangent (oriented along `t`).
    pub(crate) fn step(
        &self,
        p: &Point,
        t: &DVector<f64>,
        ds: f64,
    ) -> Result<(Point, DVector<f64>), CorrectorFailure> {
        let chord = bordered(&p.jac, &p.dphase, t).lu();
        let z_pred = p.z() + t * ds;
        let q = self.correct(&z_pred, t, &chord)?;
        let tq = tangent(&q, t).ok_or(CorrectorFailure::NoConvergence)?;
        Ok((q, tq))
    }

    /// Locates the zero of the tangent's f-component between `p` (negative, tangent `t`)
    /// and `q` (non-negative, tangent `tq`): regula falsi (Illinois) in the local
    /// arclength, each trial predicted and corrected from the bracket end `lo` along its
    /// own tangent, so the strongly curved family near its turning point is followed.
    pub(crate) fn locate(&self, p: Point, t: DVector<f64>, q: Point, tq: DVector<f64>) -> Minimum {
        let sh = self.shooting;
        let mut lo = (p, t);
        let mut hi = (q, tq);
        let (mut g_lo, mut g_hi) = (tangent_f(&lo.1), tangent_f(&hi.1));
        let mut last_side = 0i8;
        let mut previous_f = f64::NAN;
        let mut stationary_trials = 0;
        let mut converged = false;
        for _ in 0..self.max_iterations {
            let gap = arclength_distance(&lo.0, &hi.0);
            if gap < self.bracket_tolerance || g_lo.abs() < 1e-10 {
                converged = true;
                break;
            }
            // The regula-falsi step; where the corrector fails (a sharply curved family),
            // shorter steps from `lo` still shrink the bracket.
            let mut s = gap * (-g_lo) / (g_hi - g_lo);
            let chord = bordered(&lo.0.jac, &lo.0.dphase, &lo.1).lu();
            let mut trial = None;
            for _ in 0..8 {
                let z_pred = lo.0.z() + &lo.1 * s;
                if let Ok(r) = self.correct(&z_pred, &lo.1, &chord) {
                    if let Some(tr) = tangent(&r, &lo.1) {
                        trial = Some((r, tr));
                        break;
                    }
                }
                s *= 0.5;
            }
            let Some((r, tr)) = trial else { break };
            let g = tangent_f(&tr);
            let f = r.frequency();
            tracing::trace!(pitch_phase = r.pitch_phase, f, tangent_f = g, s, "locate");
            // f is stationary at the turning point: once three successive trials agree
            // to 1e-11 relative, the minimum is found to the noise of the FD tangent (two
            // can agree while the tangent's f-component is still 1e-4 on either side).
            if (f - previous_f).abs() <= 1e-11 * f {
                stationary_trials += 1;
            } else {
                stationary_trials = 0;
            }
            let stationary = stationary_trials >= 2;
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
        // The end of the final bracket nearer the turning point: the smaller |f-component|
        // of the tangent (both ends lie within the stationarity tolerance of f when the
        // locator converged; the nearer one also has the right Θ_p).
        let (point, t) = if tangent_f(&lo.1).abs() <= tangent_f(&hi.1).abs() {
            lo
        } else {
            hi
        };
        Minimum {
            orbit: sh.orbit(&point, tangent_f(&t)),
            converged,
        }
    }

    /// The local trim's walk: from `start`, continuation in the direction of falling f
    /// (steps 0.1 growing to 0.6, each refused and shortened when its corrector lands too
    /// far, [`Continuation::landed_step`]) until f turns, then [`Continuation::locate`]. Stops early
    /// when it runs onto one of the `seen` paths.
    pub(crate) fn descend(&self, start: Point, seen: &[Vec<(f64, DVector<f64>)>]) -> Descent {
        let sh = self.shooting;
        let mut path = vec![(start.pitch_phase, start.y.clone())];
        let end = |orbit, converged, merged, path| Descent {
            orbit,
            converged,
            merged,
            path,
        };
        let Some(mut t) = phase_tangent(&start) else {
            return end(sh.orbit(&start, f64::NAN), false, false, path);
        };
        if tangent_f(&t) > 0.0 {
            t = -t;
        }
        let mut p = start;
        let mut ds = 0.1;
        for _ in 0..self.max_iterations {
            if tangent_f(&t).abs() < 1e-12 {
                return end(sh.orbit(&p, tangent_f(&t)), true, false, path);
            }
            match self.landed_step(&p, &t, ds) {
                Ok((q, tq)) => {
                    if tangent_f(&tq) >= 0.0 {
                        let m = self.locate(p, t, q, tq);
                        return end(m.orbit, m.converged, false, path);
                    }
                    path.push((q.pitch_phase, q.y.clone()));
                    if on_a_seen_path(seen, q.pitch_phase, &q.y) {
                        return end(sh.orbit(&q, tangent_f(&tq)), false, true, path);
                    }
                    p = q;
                    t = tq;
                    ds = (ds * 1.5).min(0.6);
                }
                Err(_) => {
                    ds *= 0.4;
                    if ds < 1e-7 {
                        break;
                    }
                }
            }
        }
        end(sh.orbit(&p, tangent_f(&t)), false, false, path)
    }
}

/// True when (Θ_p, y) is within 2 % of one of the earlier descent paths: of a point on it,
/// or of the straight line between two neighbouring points whose Θ_p bracket this one.
fn on_a_seen_path(seen: &[Vec<(f64, DVector<f64>)>], pitch_phase: f64, y: &DVector<f64>) -> bool {
    let close = |yy: &DVector<f64>| {
        yy.iter()
            .zip(y.iter())
            .all(|(a, b)| (a - b).abs() <= 0.02 * (1.0 + a.abs()))
    };
    seen.iter().any(|path| {
        path.iter()
            .any(|(ph, yy)| wrap_phase(ph - pitch_phase).abs() < 0.02 && close(yy))
            || path.windows(2).any(|w| {
                let ((p0, y0), (p1, y1)) = (&w[0], &w[1]);
                let span = wrap_phase(p1 - p0);
                let at = wrap_phase(pitch_phase - p0);
                span != 0.0 && (0.0..=1.0).contains(&(at / span)) && {
                    let u = at / span;
                    close(&(y0 * (1.0 - u) + y1 * u))
                }
            })
    })
}

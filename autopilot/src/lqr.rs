//! The discrete-time LQR: the stabilising solution P of the discrete algebraic Riccati
//! equation P = Q + AᵀPA − AᵀPB (R + BᵀPB)⁻¹ BᵀPA by fixed-point iteration from P = Q,
//! and the gain K = (R + BᵀPB)⁻¹ BᵀPA of the law u = −K s, which minimises
//! Σ sₖᵀQsₖ + uₖᵀRuₖ over the wingbeats k.

use nalgebra::{DMatrix, DVector, SMatrix, SVector};

use crate::error::DesignError;
use crate::map::{InputMatrix, StateMatrix, INPUT_LEN, STATE_LEN};

/// The LQR gain K (inputs × states): u = −K s.
pub type Gain = SMatrix<f64, INPUT_LEN, STATE_LEN>;

/// Most Riccati iterations before the design is refused.
pub const MAX_ITERATIONS: usize = 100_000;
/// Relative change of P (max norm) at which the iteration has converged.
pub const TOLERANCE: f64 = 1e-13;

/// The Riccati solution P and the gain K for the map (`a`, `b`) with state weights `q`
/// and input weights `r` (the diagonals of Q and R, each > 0).
pub fn lqr(
    a: &StateMatrix,
    b: &InputMatrix,
    q: &SVector<f64, STATE_LEN>,
    r: &SVector<f64, INPUT_LEN>,
) -> Result<(StateMatrix, Gain), DesignError> {
    let q = StateMatrix::from_diagonal(q);
    let r = SMatrix::<f64, INPUT_LEN, INPUT_LEN>::from_diagonal(r);
    let mut p = q;
    let mut change = f64::INFINITY;
    for iteration in 0..MAX_ITERATIONS {
        let k = gain(a, b, &r, &p).ok_or(DesignError::RiccatiDiverged {
            iterations: iteration,
            change,
        })?;
        let next = q + a.transpose() * p * (a - b * k);
        let next = (next + next.transpose()) * 0.5;
        change = (next - p).amax() / next.amax().max(f64::MIN_POSITIVE);
        if !change.is_finite() {
            break;
        }
        p = next;
        if change < TOLERANCE {
            let k = gain(a, b, &r, &p).ok_or(DesignError::RiccatiDiverged {
                iterations: iteration,
                change,
            })?;
            return Ok((p, k));
        }
    }
    Err(DesignError::RiccatiDiverged {
        iterations: MAX_ITERATIONS,
        change,
    })
}

/// The periodic LQR of the M interval maps z_{k+1} = `a`[k] z_k + `b`[k] u_k (k = 0..M,
/// the last back to k = 0) with state weights `q` (≥ 0) and input weights `r` (> 0), the
/// diagonals of Q and R: the M-step backward Riccati recursion
/// P_k = Q + A_kᵀP_{k+1}(A_k − B_kK_k), K_k = (R + B_kᵀP_{k+1}B_k)⁻¹B_kᵀP_{k+1}A_k with
/// P_M = P_0, iterated from P_0 = Q until P_0 converges. Returns the gains K_k of the law
/// u_k = −K_k z_k.
pub fn periodic_lqr(
    a: &[DMatrix<f64>],
    b: &[DMatrix<f64>],
    q: &DVector<f64>,
    r: &DVector<f64>,
) -> Result<Vec<DMatrix<f64>>, DesignError> {
    let m = a.len().min(b.len());
    let qq = DMatrix::from_diagonal(q);
    let rr = DMatrix::from_diagonal(r);
    let mut p0 = qq.clone();
    let mut k = vec![DMatrix::zeros(r.len(), q.len()); m];
    let mut change = f64::INFINITY;
    for iteration in 0..MAX_ITERATIONS {
        let mut next = p0.clone();
        for j in (0..m).rev() {
            let bt = b[j].transpose();
            let s = &rr + &bt * &next * &b[j];
            k[j] = s
                .cholesky()
                .map(|c| c.solve(&(&bt * &next * &a[j])))
                .ok_or(DesignError::RiccatiDiverged {
                    iterations: iteration,
                    change,
                })?;
            let pj = &qq + a[j].transpose() * &next * (&a[j] - &b[j] * &k[j]);
            next = (&pj + pj.transpose()) * 0.5;
        }
        change = (&next - &p0).amax() / next.amax().max(f64::MIN_POSITIVE);
        if !change.is_finite() {
            break;
        }
        p0 = next;
        if change < TOLERANCE {
            return Ok(k);
        }
    }
    Err(DesignError::RiccatiDiverged {
        iterations: MAX_ITERATIONS,
        change,
    })
}

/// K = (R + BᵀPB)⁻¹ BᵀPA, `None` when R + BᵀPB is singular.
fn gain(
    a: &StateMatrix,
    b: &InputMatrix,
    r: &SMatrix<f64, INPUT_LEN, INPUT_LEN>,
    p: &StateMatrix,
) -> Option<Gain> {
    let s = r + b.transpose() * p * b;
    s.cholesky().map(|c| c.solve(&(b.transpose() * p * a)))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A scalar-like check: for a double integrator made unstable, the gain stabilises it
    /// and P satisfies the Riccati equation.
    #[test]
    fn riccati_residual_vanishes_and_loop_is_stable() {
        let mut a = StateMatrix::identity() * 0.9;
        a[(0, 0)] = 1.3;
        a[(0, 1)] = 0.2;
        a[(3, 4)] = 0.5;
        let mut b = InputMatrix::zeros();
        b[(0, 0)] = 1.0;
        b[(1, 1)] = 0.5;
        b[(4, 2)] = 0.3;
        let q = SVector::<f64, STATE_LEN>::repeat(1.0);
        let r = SVector::<f64, INPUT_LEN>::repeat(0.1);
        let (p, k) = lqr(&a, &b, &q, &r).unwrap();
        let rr = SMatrix::<f64, INPUT_LEN, INPUT_LEN>::from_diagonal(&r);
        let qq = StateMatrix::from_diagonal(&q);
        let inv = (rr + b.transpose() * p * b).try_inverse().unwrap();
        let residual =
            qq + a.transpose() * p * a - a.transpose() * p * b * inv * b.transpose() * p * a - p;
        assert!(residual.amax() < 1e-9 * p.amax(), "{residual}");
        let mu = (a - b * k).complex_eigenvalues();
        assert!(mu.iter().all(|m| m.norm() < 1.0), "{mu}");
    }

    #[test]
    fn an_uncontrollable_unstable_mode_is_refused() {
        let mut a = StateMatrix::identity() * 0.5;
        a[(4, 4)] = 1.5;
        let b = InputMatrix::zeros();
        let q = SVector::<f64, STATE_LEN>::repeat(1.0);
        let r = SVector::<f64, INPUT_LEN>::repeat(1.0);
        assert!(matches!(
            lqr(&a, &b, &q, &r),
            Err(DesignError::RiccatiDiverged { .. })
        ));
    }
}

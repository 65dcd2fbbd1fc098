//! Trim of one case with its wingbeat figures, and sweeps over speed, twist and fold.

use std::time::Instant;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::dynamics::WingBody;
use crate::error::ModelError;
use crate::orbit::{FlightCase, Orbit};
use crate::power::{wingbeat_metrics, WingbeatMetrics};
use crate::trim::{trim_with, TrimMethod, TrimOptions, TrimResult};
use crate::wingbeat::wingbeat;

/// A trimmed case: the trim and, when an orbit was found, its wingbeat figures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseResult {
    /// The trim.
    pub trim: TrimResult,
    /// Power, COT and body-pitch figures of the trimmed wingbeat.
    pub metrics: Option<WingbeatMetrics>,
    /// Wall-clock time of the trim and the figures, s.
    pub wall_s: f64,
}

impl CaseResult {
    /// The cost of transport, if the case converged.
    pub fn cot(&self) -> Option<f64> {
        if self.trim.converged {
            self.metrics.map(|m| m.cost_of_transport)
        } else {
            None
        }
    }
}

/// Trims `case` ([`trim_with`], `warm` orbits as extra starts) and computes its wingbeat figures.
pub fn solve_case(
    model: &WingBody,
    case: &FlightCase,
    opts: &TrimOptions,
    warm: &[Orbit],
) -> Result<CaseResult, ModelError> {
    let start = Instant::now();
    let trim = trim_with(model, case, opts, warm)?;
    let metrics = trim.orbit.as_ref().map(|o| {
        let samples = wingbeat(model, o);
        wingbeat_metrics(model.params(), &samples, o.command.frequency_hz)
    });
    Ok(CaseResult {
        trim,
        metrics,
        wall_s: start.elapsed().as_secs_f64(),
    })
}

/// A grid of level-flight cases: every speed × twist × fold.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepGrid {
    /// Forward speeds, m/s.
    pub speeds: Vec<f64>,
    /// Twist ratios ξ.
    pub twists: Vec<f64>,
    /// Fold amplitudes Σ, rad.
    pub folds: Vec<f64>,
}

impl SweepGrid {
    /// Number of cases.
    pub fn len(&self) -> usize {
        self.speeds.len() * self.twists.len() * self.folds.len()
    }
    /// True when the grid has no case.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Checks every value of the grid.
    pub fn validate(&self) -> Result<(), ModelError> {
        for &u in &self.speeds {
            for &xi in &self.twists {
                for &s in &self.folds {
                    FlightCase::level(u, xi, s).validate()?;
                }
            }
        }
        Ok(())
    }
}

/// Runs every case of `grid`. Rows of constant speed and twist run in parallel (rayon),
/// the folds of a row in order. The atlas trim takes no warm starts here, so every case
/// gets exactly the answer `trim` gives it; the local trim warm-starts each fold from the
/// previous fold's orbit as well as its default starts. `progress` is called after every
/// case.
pub fn sweep(
    model: &WingBody,
    grid: &SweepGrid,
    opts: &TrimOptions,
    progress: &(dyn Fn(&CaseResult) + Sync),
) -> Result<Vec<CaseResult>, ModelError> {
    grid.validate()?;
    let rows: Vec<(f64, f64)> = grid
        .speeds
        .iter()
        .flat_map(|&u| grid.twists.iter().map(move |&xi| (u, xi)))
        .collect();
    let results: Result<Vec<Vec<CaseResult>>, ModelError> = rows
        .par_iter()
        .map(|&(u, xi)| {
            let mut row = Vec::with_capacity(grid.folds.len());
            let mut warm: Vec<Orbit> = Vec::new();
            for &fold in &grid.folds {
                let r = solve_case(model, &FlightCase::level(u, xi, fold), opts, &warm)?;
                if opts.method == TrimMethod::Local {
                    warm = r.trim.orbit.iter().cloned().collect();
                }
                progress(&r);
                row.push(r);
            }
            Ok(row)
        })
        .collect();
    Ok(results?.into_iter().flatten().collect())
}

//! `batwing autopilot design`: the LQR autopilot about one trimmed orbit, printed and
//! written to a JSON file (the parameters of BatWingAutopilot.fmu and of the SSP's
//! parameter set).

use std::path::PathBuf;

use anyhow::{Context, Result};
use batwing_autopilot::map::{INPUT_NAMES, STATE_NAMES};
use batwing_autopilot::{design, Design, Weights};
use batwing_model::floquet::FloquetMultiplier;
use clap::{Args, Subcommand};

use crate::args::{CaseArgs, ModelArgs};

/// Arguments of `batwing autopilot`.
#[derive(Debug, Args)]
pub struct AutopilotArgs {
    #[command(subcommand)]
    command: AutopilotCommand,
}

/// Subcommands of `batwing autopilot`.
#[derive(Debug, Subcommand)]
enum AutopilotCommand {
    /// Trim the case, linearise its wingbeat map, solve the LQR; print the gains and the
    /// open- and closed-loop multipliers and write the design (JSON).
    Design(DesignArgs),
}

/// Arguments of `batwing autopilot design`.
#[derive(Debug, Args)]
struct DesignArgs {
    #[command(flatten)]
    case: CaseArgs,
    /// Where to write the design (JSON).
    #[arg(long, default_value = "autopilot.json")]
    out: PathBuf,
    #[command(flatten)]
    model: ModelArgs,
}

impl AutopilotArgs {
    /// Runs the subcommand.
    pub fn run(self) -> Result<()> {
        match self.command {
            AutopilotCommand::Design(a) => a.run(),
        }
    }
}

impl DesignArgs {
    fn run(self) -> Result<()> {
        let case = self.case.case()?;
        let params = self.model.params()?;
        let d = design(&params, &case, &Weights::default())?;
        print_design(&d);
        d.write(&self.out)
            .with_context(|| format!("writing {}", self.out.display()))?;
        println!("wrote {}", self.out.display());
        Ok(())
    }
}

/// "|μ|∠arg°" of each multiplier.
fn polar(mu: &[FloquetMultiplier]) -> String {
    mu.iter()
        .map(|m| format!("{:.4}∠{:.1}°", m.modulus, m.argument.to_degrees()))
        .collect::<Vec<_>>()
        .join("  ")
}

/// Prints one gain block: a row per input, a column per name in `columns`.
fn print_gain<const C: usize>(title: &str, columns: &[&str; C], gain: &[[f64; C]; 3]) {
    println!("{title}");
    print!("  {:<14}", "");
    for n in columns {
        print!("{n:>13}");
    }
    println!();
    for (j, row) in gain.iter().enumerate() {
        print!("  {:<14}", INPUT_NAMES[j]);
        for k in row {
            print!("{k:>13.5}");
        }
        println!();
    }
}

/// Prints the trim, the gains of the first interval (SI) and the multipliers.
fn print_design(d: &Design) {
    let l = &d.law;
    println!(
        "autopilot at U = {} m/s, ξ = {}, Σ = {:.1}°: trim f = {:.6} Hz, Θo = {:.4}°, Θp = {:.4}°",
        d.case.speed,
        d.case.twist_ratio,
        d.case.fold_amplitude.to_degrees(),
        l.trim_input[0],
        l.trim_input[1].to_degrees(),
        l.trim_input[2].to_degrees()
    );
    println!(
        "M = {} phase intervals per wingbeat; host step {} ms (the design's delay: 1.5 of them)",
        l.intervals,
        d.weights.host_step * 1e3
    );
    let s = &l.trim_state[0];
    println!(
        "wingbeat-start state s*_0 = (θb {:.4}°, Ẋ {:.4} m/s, Ż {:.4} m/s, θ̇b {:.3}°/s, Z 0 m)",
        s[0].to_degrees(),
        s[1],
        s[2],
        s[3].to_degrees()
    );
    print_gain(
        "gains K_0 at ψ = 0 (u = u* − K_k (s − s*_k) − H_k (u_prev − u*), SI units: Hz or rad per rad, m/s, m/s, rad/s, m):",
        &STATE_NAMES,
        &l.gain[0],
    );
    print_gain(
        "gains H_0 on the command in force (per Hz, rad, rad):",
        &INPUT_NAMES,
        &l.held_gain[0],
    );
    println!("(every interval's K_k and H_k is in the file)");
    println!(
        "orbit multipliers (θb, Ẋ, Ż, θ̇b): {}",
        polar(&d.orbit_multipliers)
    );
    println!("open loop  (with Z):             {}", polar(&d.open_loop));
    println!("closed loop (s and u_prev):      {}", polar(&d.closed_loop));
    println!("largest closed-loop |μ| = {:.4} < 1", d.max_closed_loop());
}

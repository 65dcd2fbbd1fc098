//! BatWing.fmu in body_mode 1 (the body clamped on a balance in a wind tunnel) against
//! `batwing_model::clamped`, through the `fmi` importer, in Co-Simulation and in Model
//! Exchange. The reference is computed here at the same times, not read back from the FMU's
//! state: ψ(t) = ψ₀ + 2πf t, the body at the mount (X = U t), the loads of
//! `clamped::loads_at_pose` at the pose of ψ(t), the blade elements of the mount's body, and
//! ∫P⁺dt by Simpson's rule on the 1 ms grid.
//!
//! Why round-off tolerances: with the body held, every right-hand side but ψ' = 2πf and
//! P⁺ is constant, and P⁺ depends on the time alone. Classical RK4 on such a system (the
//! FMU's own in CS, the host's here in ME, both on the same 1 ms grid) advances the
//! constants exactly and ∫P⁺dt by Simpson's rule with the stage phases ψ, ψ + πf h, ψ + 2πf h.
//! So FMU and reference differ only by rounding: of ψ (the FMU accumulates it step by step
//! and wraps it by 2π; ≈1e-14 rad over these runs) and of the sums. Each value is held to
//! 1e-11 of its largest magnitude over the run (the largest gap measured is 1.4e-13 of it,
//! on fold_power); a value that is zero throughout must be exactly zero. The wingbeat boundaries ψ = 2πk fall on the grid
//! (ψ₀ = π/2, 100 steps per wingbeat), so the FMU's wingbeat averages are round-off close
//! to differences of the Simpson sum too.
//!
//! BatWing.fmu exposes no balance force or moment; the test says so by failing on any
//! output it has no reference for.

mod common;

use std::f64::consts::{FRAC_PI_2, TAU};

use batwing_fmi::variable::Causality;
use batwing_fmu::variables::{variables, Access};
use batwing_model::clamped::{loads_at_pose, wingbeat_average, Mount};
use batwing_model::dynamics::SegmentLoad;
use batwing_model::{Params, WingBody, WingCommand, WingPose};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, ModelExchange};
use fmi::traits::FmiInstance;

use common::{fmu, vr};

/// The grid both integrators run on, s: one FMU sub-step (the default step_size) and one
/// host RK4 step.
const H: f64 = 1e-3;
/// Flapping frequency, Hz: 100 grid steps per wingbeat.
const FREQUENCY: f64 = 10.0;
/// Initial wingbeat phase ψ₀, rad: a quarter wingbeat, so the boundaries 2πk fall on the
/// grid at t = (k − ¼)/f.
const PHASE0: f64 = FRAC_PI_2;
/// Grid steps run: three wingbeats.
const STEPS: usize = 300;
/// Relative tolerance on each value's largest magnitude over the run (see the module doc).
const ROUND_OFF: f64 = 1e-11;

const INPUTS: [&str; 5] = [
    "frequency",
    "pitch_phase",
    "pitch_offset",
    "twist_ratio",
    "fold_amplitude",
];

fn cmd() -> WingCommand {
    WingCommand {
        frequency_hz: FREQUENCY,
        pitch_phase: 0.3,
        pitch_offset: 0.15,
        twist_ratio: 1.7,
        fold_amplitude: 0.7,
    }
}

fn mount() -> Mount {
    Mount {
        wind_speed: 6.0,
        pitch: 0.12,
    }
}

/// The index of the blade element whose width covers `fraction` of the semispan (N equal
/// elements from root to tip).
fn element_at(fraction: f64, n: usize) -> usize {
    (0..n)
        .find(|&k| (k as f64) / n as f64 <= fraction && fraction < (k + 1) as f64 / n as f64)
        .unwrap()
}

/// The clamped solution of the model, computed independently of the FMU's state.
struct Clamped {
    model: WingBody,
    mount: Mount,
    cmd: WingCommand,
    /// ∫P⁺dt at the grid times n·H, n = 0..=STEPS, J (Simpson's rule per step).
    work: Vec<f64>,
}

impl Clamped {
    fn new() -> Self {
        let mut c = Self {
            model: WingBody::new(Params::default()),
            mount: mount(),
            cmd: cmd(),
            work: vec![0.0],
        };
        for n in 0..STEPS {
            let t = n as f64 * H;
            let p = |t: f64| c.positive_power(t);
            let w = c.work[n] + H / 6.0 * (p(t) + 4.0 * p(t + 0.5 * H) + p(t + H));
            c.work.push(w);
        }
        c
    }

    /// ψ(t) = ψ₀ + 2πf t, rad (not wrapped).
    fn phase(&self, t: f64) -> f64 {
        PHASE0 + TAU * self.cmd.frequency_hz * t
    }

    fn pose(&self, t: f64) -> WingPose {
        let rate = TAU * self.cmd.frequency_hz;
        WingPose::at_phase(self.model.params(), &self.cmd, self.phase(t), rate)
    }

    /// P⁺ = max(P_tot, 0) of the clamped wing at time `t`, W.
    fn positive_power(&self, t: f64) -> f64 {
        loads_at_pose(&self.model, &self.mount, &self.pose(t))
            .power
            .max(0.0)
    }

    /// (mean P⁺ over the last complete wingbeat, W; its cost of transport) at grid step `n`:
    /// the boundaries ψ = 2πk are at grid steps 100k − 25; zero before the second.
    fn averages(&self, n: usize) -> (f64, f64) {
        let per_beat = (1.0 / (FREQUENCY * H)).round() as usize;
        let first = per_beat - per_beat / 4;
        if n < first + per_beat {
            return (0.0, 0.0);
        }
        let last = first + (n - first) / per_beat * per_beat;
        let mean = (self.work[last] - self.work[last - per_beat]) * FREQUENCY;
        let weight = self.model.params().weight();
        (mean, mean / (weight * self.mount.wind_speed))
    }

    /// Every FMU value the test knows, by name, at grid step `n` (t = n·H).
    fn values(&self, n: usize) -> Vec<(&'static str, f64)> {
        let t = n as f64 * H;
        let p = self.model.params();
        let weight = p.weight();
        let pose = self.pose(t);
        let loads = loads_at_pose(&self.model, &self.mount, &pose);
        let body = self.mount.body();
        let mut segs = vec![SegmentLoad::default(); p.segments];
        self.model.terms(&body, &pose, Some(&mut segs));
        let (q, tq) = (element_at(0.25, p.segments), element_at(0.75, p.segments));
        let (mean, cot) = self.averages(n);
        let u = self.mount.wind_speed;
        vec![
            ("x", u * t),
            ("z", 0.0),
            ("pitch", self.mount.pitch),
            ("vx", u),
            ("vz", 0.0),
            ("pitch_rate", 0.0),
            ("phase", self.phase(t)),
            ("positive_work", self.work[n]),
            ("lift", loads.aero_force[1] / weight),
            ("thrust", loads.aero_force[0] / weight),
            ("lift_quarter", segs[q].force.z / weight),
            ("thrust_quarter", segs[q].force.x / weight),
            ("aoa_quarter", segs[q].alpha()),
            ("lift_three_quarter", segs[tq].force.z / weight),
            ("thrust_three_quarter", segs[tq].force.x / weight),
            ("aoa_three_quarter", segs[tq].alpha()),
            ("flap_angle", pose.flap),
            ("pitch_angle", pose.pitch),
            ("fold_angle", pose.fold),
            ("joint_torque", loads.flap_torque),
            ("power", loads.power),
            ("mean_positive_power", mean),
            ("cost_of_transport", cot),
            ("fold_power", loads.fold_power),
            ("wingbeat_phase", self.phase(t).rem_euclid(TAU)),
            ("ax", 0.0),
            ("az", 0.0),
            ("pitch_accel", 0.0),
            ("phase_rate", TAU * self.cmd.frequency_hz),
            ("positive_power", loads.power.max(0.0)),
        ]
    }

    /// The largest magnitude of every value over the run, by name (the tolerance's scale).
    fn scales(&self) -> Vec<(&'static str, f64)> {
        let mut scales = self.values(0);
        for n in 1..=STEPS {
            for (s, (_, v)) in scales.iter_mut().zip(self.values(n)) {
                s.1 = s.1.abs().max(v.abs());
            }
        }
        scales
    }
}

/// The FMU's variables the test reads: its outputs, its states and its computed locals (the
/// derivatives), with their value references.
fn read_back() -> Vec<(&'static str, u32)> {
    variables()
        .iter()
        .filter(|v| {
            v.causality == Causality::Output
                || matches!(v.access, Access::State(_) | Access::Computed(_))
        })
        .map(|v| (v.name, v.vr))
        .collect()
}

/// Checks every value the FMU reports at grid step `n` against the reference; returns how
/// many. Phases are compared on the circle (the FMU wraps ψ by whole wingbeats).
fn compare(inst: &mut impl Common, reference: &Clamped, scales: &[(&str, f64)], n: usize) -> usize {
    let want = reference.values(n);
    let vars = read_back();
    for &(name, vr) in &vars {
        let w = want
            .iter()
            .find(|(k, _)| *k == name)
            .unwrap_or_else(|| panic!("no clamped reference for the FMU's {name}"))
            .1;
        let scale = scales.iter().find(|(k, _)| *k == name).unwrap().1;
        let mut got = [0.0];
        inst.get_real(&[vr], &mut got).unwrap();
        let mut diff = got[0] - w;
        if name == "phase" || name == "wingbeat_phase" {
            diff -= TAU * (diff / TAU).round();
        }
        if name == "wingbeat_phase" {
            assert!((0.0..TAU).contains(&got[0]), "wingbeat_phase {}", got[0]);
        }
        assert!(
            diff.abs() <= ROUND_OFF * scale,
            "t = {:.3} s: {name} = {} from the FMU, {w} from the clamped model (|Δ| = {:.2e}, \
             allowed {:.2e})",
            n as f64 * H,
            got[0],
            diff.abs(),
            ROUND_OFF * scale
        );
    }
    vars.len()
}

fn import() -> Fmi2Import {
    fmi::import::from_path(fmu()).expect("import BatWing.fmu")
}

/// Sets the clamped mode, the mount, ψ₀ and the command on a fresh instance.
fn set_up(inst: &mut impl Common, reference: &Clamped) {
    inst.set_integer(&[vr("body_mode")], &[1]).unwrap();
    inst.set_real(
        &[
            vr("wind_speed"),
            vr("mount_pitch"),
            vr("phase0"),
            vr("step_size"),
        ],
        &[reference.mount.wind_speed, reference.mount.pitch, PHASE0, H],
    )
    .unwrap();
    let c = &reference.cmd;
    inst.set_real(
        &INPUTS.map(vr),
        &[
            c.frequency_hz,
            c.pitch_phase,
            c.pitch_offset,
            c.twist_ratio,
            c.fold_amplitude,
        ],
    )
    .unwrap();
}

#[test]
fn the_reference_tells_the_aerodynamic_force_from_the_balance_force() {
    // The mutation this file must catch: lift and thrust replaced by the balance force. The
    // two differ by far more than the tolerance at almost every sample of the run (the wing
    // inertia's force passes through zero at some instants, ψ₀ = π/2 among them).
    let r = Clamped::new();
    let scales = r.scales();
    let lift_scale = scales.iter().find(|(k, _)| *k == "lift").unwrap().1;
    let weight = r.model.params().weight();
    let apart = (0..=STEPS)
        .filter(|&n| {
            let loads = loads_at_pose(&r.model, &r.mount, &r.pose(n as f64 * H));
            let d = (loads.balance_force - loads.aero_force) / weight;
            d.amax() > 1e3 * ROUND_OFF * lift_scale
        })
        .count();
    assert!(
        apart >= STEPS * 9 / 10,
        "{apart} of {} samples apart",
        STEPS + 1
    );
}

#[test]
fn the_simpson_wingbeat_mean_is_the_models_wingbeat_average() {
    // The reference's mean P⁺ (Simpson on the grid) against clamped::wingbeat_average at
    // 20 000 phases: the kinks of max(P, 0) limit both rules to O(h²) there (measured:
    // 5.5e-6 relative at h = 1 ms; the bound leaves a factor of 18).
    let r = Clamped::new();
    let (mean, _) = r.averages(STEPS);
    let avg = wingbeat_average(&r.model, &r.mount, &r.cmd, 20_000).unwrap();
    let rel = (mean - avg.mean_positive_power).abs() / avg.mean_positive_power;
    assert!(
        rel < 1e-4,
        "Simpson {mean} W, wingbeat_average {} W",
        avg.mean_positive_power
    );
}

#[test]
fn co_simulation_outputs_are_the_clamped_models_at_the_same_times() {
    let reference = Clamped::new();
    let scales = reference.scales();
    let imp = import();
    let mut inst = imp.instantiate_cs("clamped-cs", false, true).unwrap();
    set_up(&mut inst, &reference);
    FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut inst).unwrap();
    let mut checked = compare(&mut inst, &reference, &scales, 0);
    // Communication steps of 1, 2 and 5 grid steps: each lands on the grid in 1 ms sub-steps.
    let (mut n, mut k) = (0, 0);
    while n < STEPS {
        let m = [1, 2, 5][k % 3].min(STEPS - n);
        inst.do_step(n as f64 * H, m as f64 * H, true).unwrap();
        n += m;
        k += 1;
        checked += compare(&mut inst, &reference, &scales, n);
    }
    assert!(checked >= 110 * 30, "{checked} comparisons");
}

#[test]
fn model_exchange_outputs_and_derivatives_are_the_clamped_models_along_a_host_rk4() {
    let reference = Clamped::new();
    let scales = reference.scales();
    let imp = import();
    let mut inst = imp.instantiate_me("clamped-me", false, true).unwrap();
    set_up(&mut inst, &reference);
    FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut inst).unwrap();
    let mut flags = fmi::EventFlags::default();
    ModelExchange::new_discrete_states(&mut inst, &mut flags).unwrap();
    ModelExchange::enter_continuous_time_mode(&mut inst).unwrap();
    let mut x = [0.0; 8];
    ModelExchange::get_continuous_states(&mut inst, &mut x).unwrap();
    let mut checked = compare(&mut inst, &reference, &scales, 0);
    // The host's classical RK4 on the FMU's derivatives, every stage checked.
    for n in 0..STEPS {
        let t = n as f64 * H;
        let add = |k: &[f64; 8], a: f64| std::array::from_fn(|i| x[i] + a * k[i]);
        let k1 = stage(&mut inst, &reference, &scales, t, &x);
        let k2 = stage(
            &mut inst,
            &reference,
            &scales,
            t + 0.5 * H,
            &add(&k1, 0.5 * H),
        );
        let k3 = stage(
            &mut inst,
            &reference,
            &scales,
            t + 0.5 * H,
            &add(&k2, 0.5 * H),
        );
        let k4 = stage(&mut inst, &reference, &scales, t + H, &add(&k3, H));
        for i in 0..8 {
            x[i] += H / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
        let t1 = (n + 1) as f64 * H;
        stage(&mut inst, &reference, &scales, t1, &x);
        let (mut enter, mut terminate) = (false, false);
        ModelExchange::completed_integrator_step(&mut inst, true, &mut enter, &mut terminate)
            .unwrap();
        assert!(!enter && !terminate);
        checked += compare(&mut inst, &reference, &scales, n + 1);
    }
    assert!(checked >= STEPS * 30, "{checked} comparisons");
}

/// One stage of the host's RK4: the FMU's derivatives at (t, s), checked against the
/// clamped right-hand side [U, 0, 0, 0, 0, 0, 2πf, P⁺(t)].
fn stage(
    inst: &mut impl ModelExchange,
    reference: &Clamped,
    scales: &[(&str, f64)],
    t: f64,
    s: &[f64; 8],
) -> [f64; 8] {
    ModelExchange::set_time(inst, t).unwrap();
    ModelExchange::set_continuous_states(inst, s).unwrap();
    let mut dx = [0.0; 8];
    ModelExchange::get_derivatives(inst, &mut dx).unwrap();
    let (u, rate) = (reference.mount.wind_speed, TAU * reference.cmd.frequency_hz);
    let want = [
        u,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        rate,
        reference.positive_power(t),
    ];
    let power_scale = scales.iter().find(|(k, _)| *k == "power").unwrap().1;
    let tol = [u, 0.0, 0.0, 0.0, 0.0, 0.0, rate, power_scale].map(|s| ROUND_OFF * s);
    for i in 0..8 {
        assert!(
            (dx[i] - want[i]).abs() <= tol[i],
            "t = {t}: derivative {i} = {} from the FMU, {} from the clamped model",
            dx[i],
            want[i]
        );
    }
    dx
}

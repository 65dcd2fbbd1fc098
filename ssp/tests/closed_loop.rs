//! The closed loop flown through FMPy, by hand (examples/fly_by_hand.py) and as the SSP
//! `batwing_ssp::write_ssp` writes (examples/fly_ssp.py, fmpy.ssp.simulate_ssp), for three
//! trims: 10 s within the bands (wingbeat-start pitch within 2° of the trim's, height
//! within 1 cm, each wingbeat's mean speed within 1 %), the open loop of the same start
//! leaving them, and a vertical gust and a pitch-moment pulse, each started at four points
//! of the wingbeat, rejected within 10 wingbeats.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use batwing_autopilot::{design, Design, Weights};
use batwing_model::{FlightCase, Params};
use batwing_ssp::flight::{wingbeats_to_recover, Bands, Flight};

/// target/<profile>.
fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("current exe");
    exe.parent()
        .and_then(Path::parent)
        .expect("target/<profile>")
        .to_path_buf()
}

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The newest of `name` in target/<profile>/ and its deps/.
fn newest(name: &str) -> Option<PathBuf> {
    let dir = profile_dir();
    [dir.join("deps").join(name), dir.join(name)]
        .into_iter()
        .filter(|p| p.is_file())
        .max_by_key(|p| p.metadata().and_then(|m| m.modified()).ok())
}

/// Both FMUs packed from this build's libraries: BatWing's is a dependency of this crate;
/// the autopilot's cdylib crate is built here (a no-op when it is fresh).
fn fmus() -> &'static (PathBuf, PathBuf) {
    static FMUS: OnceLock<(PathBuf, PathBuf)> = OnceLock::new();
    FMUS.get_or_init(|| {
        let dir = profile_dir();
        let mut cmd = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
        cmd.args(["build", "-p", "batwing-autopilot-fmu", "--lib"])
            .env("CARGO_TARGET_DIR", dir.parent().expect("target"))
            .current_dir(workspace());
        if dir.file_name().is_some_and(|n| n == "release") {
            cmd.arg("--release");
        }
        assert!(
            cmd.status().expect("run cargo").success(),
            "cargo build -p batwing-autopilot-fmu"
        );
        let plant_lib =
            newest(&batwing_fmu_pack::locate::library_file_name()).expect("libbatwing_fmu");
        let pilot_lib = newest(&batwing_fmu_pack::locate::autopilot_library_file_name())
            .expect("libbatwing_autopilot_fmu");
        let out = dir
            .parent()
            .unwrap()
            .join("ssp-test")
            .join(std::process::id().to_string());
        let plant = batwing_fmu_pack::pack(&plant_lib, &out.join("BatWing.fmu")).expect("pack");
        let pilot = batwing_fmu_pack::pack_autopilot(&pilot_lib, &out.join("BatWingAutopilot.fmu"))
            .expect("pack the autopilot");
        (plant, pilot)
    })
}

fn python() -> PathBuf {
    std::env::var_os("BATWING_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace().join(".venv/bin/python"))
}

/// Runs an example script with `args`; panics with its output when it fails.
fn run_example(script: &str, args: &[String]) {
    let out = Command::new(python())
        .arg(workspace().join("examples").join(script))
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {script}: {e} (scripts/setup.sh makes the venv)"));
    assert!(
        out.status.success(),
        "{script} {args:?} failed:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// One case's design, written where the scripts read it, and its SSP.
struct Case {
    design: Design,
    dir: PathBuf,
    design_file: PathBuf,
    ssp: PathBuf,
}

impl Case {
    /// The case at `speed` and `twist`, its files in a directory of its own for the test
    /// `purpose` (tests run in parallel threads).
    fn new(speed: f64, twist: f64, purpose: &str) -> Self {
        let case = FlightCase::level(speed, twist, 45f64.to_radians());
        let design = design(&Params::default(), &case, &Weights::default()).expect("design");
        let (plant, pilot) = fmus();
        let dir = plant
            .parent()
            .unwrap()
            .join(format!("U{speed}-xi{twist}-{purpose}"));
        std::fs::create_dir_all(&dir).unwrap();
        let design_file = dir.join("design.json");
        design.write(&design_file).unwrap();
        let ssp = batwing_ssp::write_ssp(&design, plant, pilot, 10.0, &dir.join("closed_loop.ssp"))
            .expect("write the SSP");
        Self {
            design,
            dir,
            design_file,
            ssp,
        }
    }

    fn bands(&self) -> Bands {
        Bands::of_trim(self.design.law.trim_state[0][0], self.design.case.speed)
    }

    /// Flies by hand for `stop` s with the extra arguments `extra`; returns the flight.
    fn by_hand(&self, name: &str, stop: f64, extra: &[&str]) -> Flight {
        let (plant, pilot) = fmus();
        let csv = self.dir.join(format!("{name}.csv"));
        let mut args: Vec<String> = [plant, pilot, &self.design_file]
            .iter()
            .map(|p| p.display().to_string())
            .collect();
        args.extend([
            "--stop".into(),
            stop.to_string(),
            "--csv".into(),
            csv.display().to_string(),
        ]);
        args.extend(extra.iter().map(|s| s.to_string()));
        run_example("fly_by_hand.py", &args);
        Flight::read_csv(&csv).unwrap()
    }

    /// Flies the SSP for `stop` s with the extra arguments `extra`; returns the flight.
    fn through_ssp(&self, name: &str, stop: f64, extra: &[&str]) -> Flight {
        let csv = self.dir.join(format!("{name}.csv"));
        let mut args = vec![
            self.ssp.display().to_string(),
            "--stop".into(),
            stop.to_string(),
            "--csv".into(),
            csv.display().to_string(),
        ];
        args.extend(extra.iter().map(|s| s.to_string()));
        run_example("fly_ssp.py", &args);
        Flight::read_csv(&csv).unwrap()
    }
}

/// Asserts that `flight` flew 10 s, more than 80 wingbeats, every start within the bands.
fn assert_holds(case: &Case, flight: &Flight, how: &str) {
    let starts = flight.wingbeat_starts();
    let bands = case.bands();
    let (p, z, u) = bands.worst(&starts);
    println!(
        "{how} {} m/s ξ {}: {} wingbeats in {:.3} s; worst |Δθ| {:.3}°, |Z| {:.3} cm, |Ū/U − 1| {:.4} %",
        case.design.case.speed,
        case.design.case.twist_ratio,
        starts.len(),
        flight.duration(),
        p.to_degrees(),
        z * 100.0,
        u * 100.0
    );
    assert!(
        flight.duration() >= 10.0 - 1e-9,
        "{how}: flew {} s",
        flight.duration()
    );
    assert!(starts.len() > 80, "{how}: {} wingbeats", starts.len());
    let out: Vec<_> = starts.iter().filter(|w| !bands.holds(w)).collect();
    assert!(
        out.is_empty(),
        "{how}: wingbeat starts outside the bands: {out:?}"
    );
}

/// The pitch moment (N m) that alone would turn the body by 5° over a pulse of `pulse` s:
/// ½ (M / I_b) τ² = 5°.
fn moment_worth_five_degrees(pulse: f64) -> f64 {
    2.0 * Params::default().body_pitch_inertia * 5f64.to_radians() / (pulse * pulse)
}

/// How many times the undisturbed closed loop's largest excursion a disturbance must move
/// the flight by, to count as one the autopilot had to reject.
const DISTURBANCE_SIZE: f64 = 5.0;

/// Asserts that the disturbance from `start` to `end` s moved the flight (its wingbeat
/// starts strayed [`DISTURBANCE_SIZE`] times as far as those of `calm`, the undisturbed
/// closed loop, as a fraction of the bands) and that it was back within the bands, for
/// good, within 10 wingbeats of `end`.
fn assert_rejected(
    case: &Case,
    flight: &Flight,
    calm: &Flight,
    (start, end): (f64, f64),
    how: &str,
) {
    let starts = flight.wingbeat_starts();
    let bands = case.bands();
    let after: Vec<_> = starts.iter().copied().filter(|w| w.time >= start).collect();
    let (p, z, u) = bands.worst(&after);
    let moved = bands.excursion(&after);
    let quiet = bands.excursion(&calm.wingbeat_starts());
    let n = wingbeats_to_recover(&starts, &bands, end);
    println!(
        "{how} {} m/s ξ {} from {start} s: worst |Δθ| {:.2}°, |Z| {:.2} cm, |Ū/U − 1| {:.2} % ({moved:.2} of a band, undisturbed {quiet:.3}); back within the bands after {n:?} wingbeats",
        case.design.case.speed,
        case.design.case.twist_ratio,
        p.to_degrees(),
        z * 100.0,
        u * 100.0
    );
    assert!(
        moved >= DISTURBANCE_SIZE * quiet,
        "{how}: the disturbance moved the flight by {moved} of a band, the undisturbed loop strays {quiet}"
    );
    let n = n.unwrap_or_else(|| panic!("{how}: still outside the bands at the end"));
    assert!(n <= 10, "{how}: {n} wingbeats to recover");
}

/// The closed loop holds the trim for 10 s, by hand and through the SSP; the open loop of
/// the same start leaves the bands.
fn holds_the_trim(speed: f64, twist: f64) {
    let case = Case::new(speed, twist, "hold");
    assert!(case.design.max_closed_loop() < 1.0);
    assert_holds(&case, &case.by_hand("closed", 10.0, &[]), "by hand");
    assert_holds(&case, &case.through_ssp("ssp", 10.0, &[]), "SSP");
    let open = case.by_hand("open", 10.0, &["--open-loop"]);
    let starts = open.wingbeat_starts();
    let (p, z, u) = case.bands().worst(&starts);
    println!(
        "open loop {speed} m/s ξ {twist}: worst |Δθ| {:.2}°, |Z| {:.2} cm, |Ū/U − 1| {:.2} %",
        p.to_degrees(),
        z * 100.0,
        u * 100.0
    );
    assert!(
        starts.iter().any(|w| !case.bands().holds(w)),
        "the open loop stayed within the bands"
    );
}

/// Disturbance start times, s: spread over a wingbeat's phases.
const STARTS: [f64; 4] = [0.5, 0.75, 1.0, 1.06];

/// A 1 m/s vertical gust for 0.1 s and a pitch-moment pulse worth 5° are rejected within
/// 10 wingbeats, by hand and through the SSP (the system's own inputs), from each start
/// in [`STARTS`].
fn rejects_disturbances(speed: f64, twist: f64) {
    let case = Case::new(speed, twist, "reject");
    let stop = |t0: f64| t0 + 2.0;
    let last = STARTS.iter().copied().fold(0.0, f64::max);
    let calm = case.by_hand("calm", stop(last), &[]);
    let m = moment_worth_five_degrees(0.02).to_string();
    for t0 in STARTS {
        let at = t0.to_string();
        let gust = [
            "--gust-vz",
            "1",
            "--gust-start",
            &at,
            "--gust-duration",
            "0.1",
        ];
        let pulse = [
            "--pitch-moment",
            &m,
            "--moment-start",
            &at,
            "--moment-duration",
            "0.02",
        ];
        for (name, args, end) in [("gust", &gust, t0 + 0.1), ("moment", &pulse, t0 + 0.02)] {
            let hand = case.by_hand(&format!("{name}_{t0}"), stop(t0), args);
            assert_rejected(&case, &hand, &calm, (t0, end), &format!("{name} by hand"));
            let ssp = case.through_ssp(&format!("{name}_ssp_{t0}"), stop(t0), args);
            assert_rejected(&case, &ssp, &calm, (t0, end), &format!("{name} SSP"));
        }
    }
}

#[test]
fn five_metres_per_second_twist_1_holds_the_trim() {
    holds_the_trim(5.0, 1.0);
}

#[test]
fn eight_metres_per_second_twist_2_holds_the_trim() {
    holds_the_trim(8.0, 2.0);
}

#[test]
fn two_metres_per_second_twist_3_holds_the_trim() {
    holds_the_trim(2.0, 3.0);
}

#[test]
fn five_metres_per_second_twist_1_rejects_disturbances() {
    rejects_disturbances(5.0, 1.0);
}

#[test]
fn eight_metres_per_second_twist_2_rejects_disturbances() {
    rejects_disturbances(8.0, 2.0);
}

#[test]
fn two_metres_per_second_twist_3_rejects_disturbances() {
    rejects_disturbances(2.0, 3.0);
}

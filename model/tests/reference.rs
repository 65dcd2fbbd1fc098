//! Reference output: one wingbeat at fixed kinematics from a fixed start, checked in as
//! `tests/data/wingbeat_reference.csv` and compared here, so that any change that moves
//! the physics shows up as a diff (on purpose or not). Regenerate deliberately with
//! `BATWING_BLESS=1 cargo test -p batwing-model --test reference`.

use std::f64::consts::TAU;
use std::fmt::Write as _;
use std::path::Path;

use batwing_model::dynamics::{BodyState, SegmentLoad};
use batwing_model::kinematics::{WingCommand, WingPose};
use batwing_model::params::MAX_SEGMENTS;
use batwing_model::{FlightState, Params, WingBody};

const COLUMNS: &str = "t,x,z,pitch,vx,vz,pitch_rate,phase,positive_work,power,lift_n,thrust_n,alpha_quarter,alpha_three_quarter";

fn reference_run() -> String {
    let model = WingBody::new(Params::default());
    let cmd = WingCommand {
        frequency_hz: 9.0,
        pitch_phase: 0.1,
        pitch_offset: 0.25,
        twist_ratio: 2.0,
        fold_amplitude: 45f64.to_radians(),
    };
    let mut s = FlightState {
        body: BodyState {
            x: 0.0,
            z: 0.0,
            pitch: 0.1,
            vx: 5.0,
            vz: 0.0,
            pitch_rate: 0.0,
        },
        wingbeat_phase: 0.0,
        positive_work: 0.0,
    };
    let steps = 120;
    let h = 1.0 / (cmd.frequency_hz * steps as f64);
    let mut out = String::from(COLUMNS);
    out.push('\n');
    for k in 0..=steps {
        let pose = WingPose::at_phase(
            model.params(),
            &cmd,
            s.wingbeat_phase,
            TAU * cmd.frequency_hz,
        );
        let mut segs = [SegmentLoad::default(); MAX_SEGMENTS];
        let t = model.terms(&s.body, &pose, Some(&mut segs[..]));
        let ff = WingBody::solve_free(&t, pose.flap_accel);
        let b = s.body;
        writeln!(
            out,
            "{:.17e},{:.17e},{:.17e},{:.17e},{:.17e},{:.17e},{:.17e},{:.17e},{:.17e},{:.17e},{:.17e},{:.17e},{:.17e},{:.17e}",
            k as f64 * h, b.x, b.z, b.pitch, b.vx, b.vz, b.pitch_rate, s.wingbeat_phase, s.positive_work,
            ff.power, ff.aero_force[1], ff.aero_force[0], segs[2].alpha(), segs[7].alpha()
        )
        .unwrap();
        s = model.rk4_step(&cmd, &s, h);
    }
    out
}

#[test]
fn one_wingbeat_matches_the_checked_in_reference() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/wingbeat_reference.csv");
    let now = reference_run();
    if std::env::var_os("BATWING_BLESS").is_some() {
        std::fs::write(&path, &now).unwrap();
    }
    let want = std::fs::read_to_string(&path).expect("tests/data/wingbeat_reference.csv");
    let parse = |text: &str| -> Vec<Vec<f64>> {
        text.lines()
            .skip(1)
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect()
    };
    let (a, b) = (parse(&now), parse(&want));
    assert_eq!(a.len(), b.len(), "row count");
    for (i, (ra, rb)) in a.iter().zip(&b).enumerate() {
        for (j, (x, y)) in ra.iter().zip(rb).enumerate() {
            let col = COLUMNS.split(',').nth(j).unwrap();
            assert!(
                (x - y).abs() <= 1e-12 * (1.0 + y.abs()),
                "row {i}, {col}: now {x:e}, reference {y:e}"
            );
        }
    }
}

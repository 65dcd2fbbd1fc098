//! DoStep wall time of BatWingRig's model against a virtual rig in this process (the
//! `batwing rig sim` node on its own thread, loopback Zenoh): p50, p99 and max per step size
//! h (1 ms, 5 ms) and real-time factor (1, 0.1), over 1 s of FMU time each. A step's wall
//! time is its share of the rig's wall clock, h / real_time_factor, plus whatever the link
//! adds. Prints a table.
//!
//!     cargo bench -p batwing-rig-hil --bench do_step

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use batwing_protocol::safety::Limits;
use batwing_rig_hil::config::Config;
use batwing_rig_hil::inputs::Inputs;
use batwing_rig_hil::Sim;
use batwing_rig_sim::node::{RigConfig, RigNode};
use batwing_rig_sim::physics::RigParams;
use batwing_session::signing::{write_new, KeyArgs};
use batwing_session::ZenohArgs;

const PORT: u16 = 47_311;

fn main() {
    let dir = std::env::temp_dir().join(format!("batwing-rig-bench-{}", std::process::id()));
    let key = dir.join("key");
    write_new(&key, "bench").expect("a key");
    let rig = RigConfig {
        id: "bench".into(),
        telemetry_hz: 1000.0,
        params: RigParams::default(),
        limits: Limits {
            watchdog_ns: 500_000_000,
            ..Limits::default()
        },
        duration: None,
        keys: KeyArgs {
            key: Some(key.clone()),
        }
        .keyring(None)
        .expect("keyring"),
        replay_state: None,
    };
    let stop = Arc::new(AtomicBool::new(false));
    let s = stop.clone();
    let node = std::thread::spawn(move || {
        let n = RigNode::open(&ZenohArgs::loopback(PORT), &rig).expect("rig");
        n.run(&s).expect("rig run");
    });
    println!("| h | real-time factor | steps | p50 | p99 | max | h / factor |");
    println!("|---|---|---|---|---|---|---|");
    for rtf in [1.0, 0.1] {
        for h in [1e-3, 5e-3] {
            row(h, rtf, &key);
        }
    }
    stop.store(true, Ordering::Relaxed);
    let _ = node.join();
    let _ = std::fs::remove_dir_all(dir);
}

fn row(h: f64, rtf: f64, key: &std::path::Path) {
    let config = Config {
        rig_port: PORT,
        watchdog_period: 0.5,
        real_time_factor: rtf,
        rig_id: "bench".into(),
        rig_key: key.display().to_string(),
        ..Config::default()
    };
    let inputs = Inputs {
        frequency: 9.0,
        ..Inputs::default()
    };
    let mut sim = Sim::start(&config, inputs, 0.0).expect("arm the rig").0;
    let n = (1.0 / h).round() as usize;
    let mut walls: Vec<Duration> = Vec::with_capacity(n);
    for _ in 0..n {
        let t0 = Instant::now();
        sim.do_step(h).expect("a step");
        walls.push(t0.elapsed());
    }
    drop(sim);
    walls.sort();
    let ms = |d: Duration| format!("{:.3} ms", d.as_secs_f64() * 1e3);
    println!(
        "| {} ms | {rtf} | {n} | {} | {} | {} | {:.1} ms |",
        h * 1e3,
        ms(walls[n / 2]),
        ms(walls[(n * 99) / 100]),
        ms(walls[n - 1]),
        h / rtf * 1e3
    );
}

//! Command-to-telemetry round trip between the bridge client and the virtual rig (its own
//! process) over Zenoh on loopback, paced at 1 kHz, measured in the same run as a bare
//! Zenoh ping-pong (also across processes) with payloads of the same sizes and the same
//! QoS. Prints a table of p50/p99/max. Run: `cargo bench -p batwing-bridge --bench latency`.
//! `BENCH_SAMPLES` (default 5000 per side) sets the sample count.

#![allow(
    clippy::too_many_lines,
    reason = "each test (or bench) reads as one scenario from start to end"
)]

use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::sync_channel;
use std::sync::Arc;
use std::time::{Duration, Instant};

use batwing_bridge::client::RigClient;
use batwing_protocol::safety::{Limits, ServoWave};
use batwing_protocol::{encode, flags, RigState, ServoCommand, Telemetry, MAX_MESSAGE_LEN};
use batwing_rig_sim::{RigConfig, RigNode, RigParams};
use batwing_session::{RigKeys, Role, ZenohArgs, COMMAND_QOS, TELEMETRY_ECHO_QOS};
use zenoh::Wait;

fn sizes() -> (usize, usize) {
    let mut buf = [0u8; MAX_MESSAGE_LEN];
    let cmd = encode(
        &ServoCommand {
            seq: 1000,
            owner: batwing_protocol::OwnerId([0x5A; 16]),
            pitch_amplitude: 0.26,
            pitch_phase: 0.5,
            pitch_offset: 0.05,
            twist_ratio: 2.0,
        },
        &mut buf,
    )
    .unwrap()
    .len()
        + batwing_protocol::auth::TRAILER_LEN;
    let t = Telemetry {
        seq: 1_000_000,
        rig_time_ns: 100_000_000_000,
        crank_angle: 1.0,
        crank_rate: 50.0,
        flap_angle: 0.1,
        motor_current: 1.0,
        bus_voltage: 12.0,
        servo_angle: 0.1,
        balance: [0.1; 6],
        flags: 0x43,
        command_seq: 1000,
    };
    (cmd, encode(&t, &mut buf).unwrap().len())
}

/// The key the bench's client signs with and its rig accepts.
fn bench_key() -> batwing_protocol::auth::Key {
    batwing_protocol::auth::Key::new([0x42; batwing_protocol::auth::SECRET_LEN])
}

/// The virtual rig `bench` at 1 kHz on `port` (this binary re-run with BATWING_RIG_PORT),
/// until killed.
fn rig(port: u16) {
    let cfg = RigConfig {
        id: "bench".into(),
        telemetry_hz: 1000.0,
        params: RigParams::default(),
        limits: Limits::default(),
        duration: None,
        keys: {
            let mut k = batwing_protocol::auth::Keyring::default();
            k.add(bench_key()).unwrap();
            k
        },
        replay_state: None,
    };
    let node = RigNode::open(&ZenohArgs::loopback(port), &cfg).unwrap();
    node.run(&AtomicBool::new(false)).unwrap();
}

/// The pong side of the bare ping-pong (this binary re-run with BATWING_PONG_PORT).
fn pong(port: u16) {
    let (_, pong_len) = sizes();
    let s = ZenohArgs::loopback(port).open(Role::Listen).unwrap();
    let publisher = s
        .declare_publisher("bench/pong")
        .congestion_control(TELEMETRY_ECHO_QOS.congestion)
        .priority(TELEMETRY_ECHO_QOS.priority)
        .express(TELEMETRY_ECHO_QOS.express)
        .wait()
        .unwrap();
    let _sub = s
        .declare_subscriber("bench/ping")
        .callback(move |sample| {
            let mut reply = sample.payload().to_bytes().into_owned();
            reply.resize(pong_len, 0);
            publisher.put(reply).wait().unwrap();
        })
        .wait()
        .unwrap();
    let _token = s
        .liveliness()
        .declare_token("bench/pong/alive")
        .wait()
        .unwrap();
    std::thread::sleep(Duration::from_secs(600));
}

fn pace(next: &mut Instant) {
    *next += Duration::from_millis(1);
    let now = Instant::now();
    if *next > now {
        std::thread::sleep(*next - now);
    } else {
        *next = now;
    }
}

fn stats(mut v: Vec<f64>) -> (f64, f64, f64, usize) {
    v.sort_by(f64::total_cmp);
    let q = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
    (q(0.5), q(0.99), *v.last().unwrap(), v.len())
}

fn main() {
    if let Ok(p) = std::env::var("BATWING_PONG_PORT") {
        pong(p.parse().unwrap());
        return;
    }
    if let Ok(p) = std::env::var("BATWING_RIG_PORT") {
        rig(p.parse().unwrap());
        return;
    }
    if std::env::args().any(|a| a == "--list") {
        return;
    }
    let n: usize = std::env::var("BENCH_SAMPLES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(5000);
    let base = 30_000 + (std::process::id() % 1000) as u16 * 2;
    let (ping_len, pong_len) = sizes();

    // Bare side: a pong process.
    let mut pong_proc = Command::new(std::env::current_exe().unwrap())
        .env("BATWING_PONG_PORT", base.to_string())
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    let bare = ZenohArgs::loopback(base).open(Role::Connect).unwrap();
    let ping = bare
        .declare_publisher("bench/ping")
        .congestion_control(COMMAND_QOS.congestion)
        .priority(COMMAND_QOS.priority)
        .express(COMMAND_QOS.express)
        .wait()
        .unwrap();
    let (tx, pongs) = sync_channel::<(Instant, u64)>(1024);
    let _sub = bare
        .declare_subscriber("bench/pong")
        .callback(move |s| {
            let b = s.payload().to_bytes();
            let _ = tx.try_send((
                Instant::now(),
                u64::from_le_bytes(b[..8].try_into().unwrap()),
            ));
        })
        .wait()
        .unwrap();
    let alive = bare
        .liveliness()
        .declare_subscriber("bench/pong/alive")
        .history(true)
        .wait()
        .unwrap();
    alive
        .recv_timeout(Duration::from_secs(20))
        .unwrap()
        .expect("pong process up");

    // Our side: the virtual rig process and the bridge client.
    let mut rig = Command::new(std::env::current_exe().unwrap())
        .env("BATWING_RIG_PORT", (base + 1).to_string())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let session = ZenohArgs::loopback(base + 1).open(Role::Connect).unwrap();
    let client = Arc::new(
        RigClient::new(
            session,
            RigKeys::new("bench").unwrap(),
            batwing_protocol::auth::Signer::new(bench_key(), 0, 0),
        )
        .unwrap(),
    );
    client.wait_for_rig(Duration::from_secs(20)).unwrap();
    let telemetry = client.take_telemetry().unwrap();
    let stop = Arc::new(AtomicBool::new(false));
    let hb = {
        let (c, s) = (client.clone(), stop.clone());
        std::thread::spawn(move || {
            while !s.load(Ordering::Relaxed) {
                c.heartbeat(0).unwrap();
                std::thread::sleep(Duration::from_millis(25));
            }
        })
    };
    client.arm(true).unwrap();
    client
        .wait_status(Duration::from_secs(5), |s| s.state == RigState::Armed)
        .expect("armed");

    let bare_round = |k: usize, out: &mut Vec<f64>| {
        let mut next = Instant::now();
        for i in 0..k as u64 {
            let mut payload = vec![0u8; ping_len];
            payload[..8].copy_from_slice(&i.to_le_bytes());
            let t0 = Instant::now();
            ping.put(payload).wait().unwrap();
            loop {
                let (at, j) = pongs.recv_timeout(Duration::from_secs(2)).expect("pong");
                if j == i {
                    out.push(at.duration_since(t0).as_secs_f64() * 1e6);
                    break;
                }
            }
            pace(&mut next);
        }
    };
    let ours_round = |k: usize, out: &mut Vec<f64>| {
        let mut next = Instant::now();
        for i in 0..k {
            let w = ServoWave {
                pitch_amplitude: 0.26,
                pitch_phase: 0.5 + (i % 7) as f32 * 0.01,
                pitch_offset: 0.05,
                twist_ratio: 2.0,
            };
            while telemetry.try_recv().is_ok() {}
            let t0 = Instant::now();
            let seq = client.servo(w).unwrap();
            loop {
                let (at, t) = telemetry
                    .recv_timeout(Duration::from_secs(2))
                    .expect("echo");
                if t.flags & flags::COMMAND_ECHO != 0 && t.command_seq == seq {
                    out.push(at.duration_since(t0).as_secs_f64() * 1e6);
                    break;
                }
            }
            pace(&mut next);
        }
    };
    // Warm up, then alternate blocks so that both sides see the same machine.
    let (mut b, mut o) = (Vec::new(), Vec::new());
    bare_round(300, &mut Vec::new());
    ours_round(300, &mut Vec::new());
    let block = 500;
    while b.len() < n {
        bare_round(block.min(n - b.len()), &mut b);
        ours_round(block.min(n - o.len()), &mut o);
    }
    stop.store(true, Ordering::Relaxed);
    let _ = hb.join();
    let _ = client.arm(false);
    client.close();
    let _ = rig.kill();
    let _ = pong_proc.kill();
    let _ = rig.wait();
    let _ = pong_proc.wait();

    let (bp50, bp99, bmax, bn) = stats(b);
    let (op50, op99, omax, on) = stats(o);
    println!(
        "round trip over Zenoh loopback at 1 kHz (µs), command {ping_len} B → reply {pong_len} B"
    );
    println!("| path | n | p50 | p99 | max |");
    println!("|---|---|---|---|---|");
    println!(
        "| bare Zenoh ping-pong (process ↔ process) | {bn} | {bp50:.0} | {bp99:.0} | {bmax:.0} |"
    );
    println!("| bridge client → virtual rig → telemetry echo | {on} | {op50:.0} | {op99:.0} | {omax:.0} |");
    println!(
        "| ratio ours/bare | | {:.2} | {:.2} | {:.2} |",
        op50 / bp50,
        op99 / bp99,
        omax / bmax
    );
}

//! The local iceoryx2 path: publish-to-logger latency (the bridge's republisher → the
//! `batwing-log` process writing MCAP) in the same run as two bare iceoryx2 paths with the
//! same payload (`LocalTelemetry`, 96 B) across processes: a ping-pong (closed loop: the
//! ping waits for the echo) and a one-way publish to a subscriber that only receives (open
//! loop, as the bridge publishes to the logger). Every receiver is woken by an iceoryx2 event
//! after every sample; each path runs at 1 kHz, the three interleaved 1/3 ms apart. Then the
//! logger's sustained rate writing MCAP (100 000 samples/s by default; the figure is
//! 1 M samples/s for 10 s). Prints a table, and the load average beside each figure.
//!
//! Every one-way latency ends where the receiving process takes the sample (the pong before
//! it echoes, the logger before it queues, encodes or writes it): publish-to-receipt, the
//! same definition on every path.
//!
//! Run: `cargo bench -p batwing-log --bench local`. `BENCH_SAMPLES` (default 5000) sets the
//! latency sample count (`BENCH_LATENCY=0` skips the latency run), `BENCH_RATE` (default
//! 100 000/s) and `BENCH_RATE_S` (seconds, default 5) or `BENCH_RATE_SAMPLES` (samples,
//! instead of the seconds) the throughput run; `BENCH_LOGGER_ARGS` (whitespace-separated)
//! adds arguments to both logger runs, e.g. `--compression none`, and `BENCH_RATE_ARGS` to
//! the throughput run only (default `--encoding cdr`); `BENCH_LOGGER_WAIT_MS` (default 700)
//! is how long a logger gets to subscribe before the publisher starts (longer under
//! valgrind); `BENCH_LOGGER` runs another `batwing-log`
//! binary (an older build, to compare two versions in the same harness); `BENCH_SEQUENTIAL`
//! runs the three paths one after the other instead of interleaving them; `BENCH_KEEP` keeps
//! the recorded files; `BENCH_PUBLISHER=spin` runs the throughput run's spinning publisher (a
//! wake-up per sample, and paced as the latency runs are: sleep, then spin the last 200 µs of
//! every ms) instead of one wake-up per 1 ms burst and sleeping only.

#![allow(
    clippy::too_many_lines,
    reason = "each test (or bench) reads as one scenario from start to end"
)]

use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use batwing_local::{self as local, now_ns, LocalTelemetry, Names, Republisher};
use batwing_log::read::scan;
use batwing_log::schema::TELEMETRY_TOPIC;
use iceoryx2::prelude::*;

const LOGGER: &str = env!("CARGO_BIN_EXE_batwing-log");

fn env_or(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn pct(v: &mut [u64], p: f64) -> u64 {
    v.sort_unstable();
    v[((v.len() - 1) as f64 * p).round() as usize]
}

fn sample(i: u64) -> LocalTelemetry {
    LocalTelemetry {
        seq: i,
        rig_time_ns: i * 1_000_000,
        crank_angle: (i % 628) as f32 * 0.01,
        crank_rate: 50.0,
        flap_angle: 0.1,
        motor_current: 1.0,
        bus_voltage: 12.0,
        servo_angle: 0.1,
        balance: [0.1, 0.0, 0.3, 0.0, 0.01, 0.0],
        flags: 3,
        command_seq: 7,
        ..LocalTelemetry::default()
    }
}

struct Ports {
    publisher: iceoryx2::port::publisher::Publisher<ipc::Service, LocalTelemetry, ()>,
    subscriber: iceoryx2::port::subscriber::Subscriber<ipc::Service, LocalTelemetry, ()>,
    notifier: iceoryx2::port::notifier::Notifier<ipc::Service>,
    listener: iceoryx2::port::listener::Listener<ipc::Service>,
    _node: Node<ipc::Service>,
}

/// Bare iceoryx2: publish on `<p>/<out>`, notify `<p>/<out>_ev`; subscribe `<p>/<inp>`, listen
/// on `<p>/<inp>_ev`.
fn ports(prefix: &str, out: &str, inp: &str) -> Ports {
    let node = NodeBuilder::new()
        .signal_handling_mode(SignalHandlingMode::Disabled)
        .create::<ipc::Service>()
        .unwrap();
    let name = |s: &str| ServiceName::new(&format!("{prefix}/{s}")).unwrap();
    let ps = |s: &str| {
        node.service_builder(&name(s))
            .publish_subscribe::<LocalTelemetry>()
            .enable_safe_overflow(true)
            .subscriber_max_buffer_size(local::TELEMETRY_BUFFER)
            .open_or_create()
            .unwrap()
    };
    let ev = |s: &str| {
        node.service_builder(&name(&format!("{s}_ev")))
            .event()
            .open_or_create()
            .unwrap()
    };
    Ports {
        publisher: ps(out).publisher_builder().create().unwrap(),
        subscriber: ps(inp).subscriber_builder().create().unwrap(),
        notifier: ev(out).notifier_builder().create().unwrap(),
        listener: ev(inp).listener_builder().create().unwrap(),
        _node: node,
    }
}

fn recv(p: &Ports) -> LocalTelemetry {
    loop {
        if let Some(s) = p.subscriber.receive().unwrap() {
            return *s.payload();
        }
        let _ = p.listener.timed_wait(|_| {}, Duration::from_millis(100));
    }
}

/// The pong side (this binary re-run with BATWING_IOX_PONG=prefix): echoes every sample,
/// and measures its one-way latency as the logger does (wall clock at receipt minus the
/// publish time in the payload); prints `p50 p99 max` in ns at the end.
fn pong(prefix: &str, n: u64) {
    let p = ports(prefix, "pong", "ping");
    let mut one_way = Vec::with_capacity(n as usize);
    for _ in 0..n {
        let v = recv(&p);
        one_way.push(now_ns().saturating_sub(v.header.publish_time_ns));
        p.publisher.send_copy(v).unwrap();
        p.notifier.notify().unwrap();
    }
    let max = *one_way.iter().max().unwrap();
    println!(
        "{} {} {max}",
        pct(&mut one_way, 0.5),
        pct(&mut one_way, 0.99)
    );
}

/// The bare one-way subscriber (this binary re-run with BATWING_IOX_SINK=prefix): takes the
/// samples published on `<p>/sink`, sleeping on `<p>/sink_ev` between them as the logger's
/// receiving thread does, and measures their one-way latency at receipt; it neither echoes
/// nor writes, so the publisher never waits for it (open loop, like the logger). Prints
/// `p50 p99 max` in ns at the end.
fn sink(prefix: &str, n: u64) {
    let p = ports(prefix, "sink_unused", "sink");
    let mut one_way = Vec::with_capacity(n as usize);
    while (one_way.len() as u64) < n {
        let v = recv(&p);
        one_way.push(now_ns().saturating_sub(v.header.publish_time_ns));
    }
    let max = *one_way.iter().max().unwrap();
    println!(
        "{} {} {max}",
        pct(&mut one_way, 0.5),
        pct(&mut one_way, 0.99)
    );
}

/// The latency runs' pacing: waits until `*next + period` (sleeps, then spins the last
/// 200 µs, so that the three paths keep their 1/3 ms spacing). A missed slot restarts the
/// schedule from now, so a publisher held up by the machine never sends a burst of samples
/// back to back (a burst queues up in an open-loop subscriber such as the logger but never
/// in the closed-loop ping-pong, which would compare different traffic). Returns whether
/// the slot was missed.
fn pace(next: &mut Instant, period: Duration) -> bool {
    *next += period;
    let now = Instant::now();
    if now > *next {
        *next = now;
        return true;
    }
    while Instant::now() < *next {
        std::hint::spin_loop();
        if *next - Instant::now() > Duration::from_micros(200) {
            std::thread::sleep(Duration::from_micros(100));
        }
    }
    false
}

/// Waits until `*next + period` by sleeping only (no spin), and makes a missed slot up at
/// once, so the average rate holds: the sustained run's publisher, which like a rig
/// publisher sends a burst per tick and sleeps, leaving the cores to the logger.
fn tick(next: &mut Instant, period: Duration) {
    *next += period;
    let now = Instant::now();
    if *next > now {
        std::thread::sleep(*next - now);
    }
}

/// The spinning publisher's pacing (`BENCH_PUBLISHER=spin`): as [`pace`], but a missed
/// slot is made up at once.
fn pace_catching_up(next: &mut Instant, period: Duration) {
    let late = *next + period;
    if pace(next, period) {
        *next = late;
    }
}

/// Run time (user and kernel) of the calling thread so far, ns, from
/// `/proc/thread-self/schedstat` (0 if it cannot be read).
fn thread_cpu_ns() -> u64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse().ok())
        .unwrap_or(0)
}

/// The ping side of the bare ping-pong; the pong is this binary re-run as a child.
struct Bare {
    child: Child,
    p: Ports,
    rtt: Vec<u64>,
}

/// This binary re-run as the pong (`role` BATWING_IOX_PONG) or the sink (BATWING_IOX_SINK).
fn child(role: &str, prefix: &str, n: u64) -> Child {
    Command::new(std::env::current_exe().unwrap())
        .env(role, prefix)
        .env("BENCH_SAMPLES", n.to_string())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap()
}

/// `p50 p99 max` ns as a child printed them.
fn child_result(c: Child) -> [u64; 3] {
    let out = c.wait_with_output().unwrap();
    let v: Vec<u64> = String::from_utf8_lossy(&out.stdout)
        .split_whitespace()
        .map(|s| s.parse().unwrap())
        .collect();
    [v[0], v[1], v[2]]
}

/// The publishing side of the bare one-way path.
struct Sink {
    child: Child,
    p: Ports,
}

impl Sink {
    fn start(prefix: &str, n: u64) -> Self {
        let child = child("BATWING_IOX_SINK", prefix, n);
        let p = ports(prefix, "sink", "sink_unused");
        std::thread::sleep(Duration::from_millis(500));
        Sink { child, p }
    }

    /// Publishes sample `i` and notifies, without waiting.
    fn send(&self, i: u64) {
        let mut v = sample(i);
        v.header.publish_time_ns = now_ns();
        self.p.publisher.send_copy(v).unwrap();
        self.p.notifier.notify().unwrap();
    }
}

impl Bare {
    fn start(prefix: &str, n: u64) -> Self {
        let child = child("BATWING_IOX_PONG", prefix, n);
        let p = ports(prefix, "ping", "pong");
        std::thread::sleep(Duration::from_millis(500));
        Bare {
            child,
            p,
            rtt: Vec::with_capacity(n as usize),
        }
    }

    /// One round trip of sample `i`.
    fn ping(&mut self, i: u64) {
        let t0 = Instant::now();
        let mut v = sample(i);
        v.header.publish_time_ns = now_ns();
        self.p.publisher.send_copy(v).unwrap();
        self.p.notifier.notify().unwrap();
        let back = recv(&self.p);
        assert_eq!(back.seq, i, "pong out of step");
        self.rtt.push(t0.elapsed().as_nanos() as u64);
    }

    /// Round trips, and the pong's one-way `p50 p99 max`, ns.
    fn finish(self) -> (Vec<u64>, [u64; 3]) {
        let one_way = child_result(self.child);
        (self.rtt, one_way)
    }
}

/// The load average as /proc/loadavg gives it (1, 5, 15 min), for the figures' record.
fn loadavg() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|l| l.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "n/a".into())
}

struct Logger(Child);

impl Logger {
    fn start(prefix: &str, out: &std::path::Path, extra: &str) -> Self {
        let logger = std::env::var("BENCH_LOGGER").unwrap_or_else(|_| LOGGER.into());
        let c = Command::new(logger)
            .args([
                "record",
                "--out",
                out.to_str().unwrap(),
                "--id",
                "bench",
                "--iox-prefix",
                prefix,
                "--json",
            ])
            .args(
                std::env::var("BENCH_LOGGER_ARGS")
                    .unwrap_or_default()
                    .split_whitespace(),
            )
            .args(extra.split_whitespace())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(env_or("BENCH_LOGGER_WAIT_MS", 700)));
        Logger(c)
    }

    /// Each thread of the logger process by name, and its run time so far, ns (from
    /// `/proc/<pid>/task/*/schedstat`).
    fn threads(&self) -> Vec<(String, u64)> {
        let dir = format!("/proc/{}/task", self.0.id());
        let mut v: Vec<(String, u64)> = std::fs::read_dir(dir)
            .into_iter()
            .flatten()
            .flatten()
            .filter_map(|t| {
                let p = t.path();
                let name = std::fs::read_to_string(p.join("comm")).ok()?;
                let ns = std::fs::read_to_string(p.join("schedstat")).ok()?;
                let ns = ns.split_whitespace().next()?.parse().ok()?;
                Some((name.trim().to_string(), ns))
            })
            .filter(|(_, ns)| *ns > 0)
            .collect();
        v.sort();
        v
    }

    fn stop(self) -> serde_json::Value {
        std::thread::sleep(Duration::from_millis(300));
        Command::new("kill")
            .args(["-INT", &self.0.id().to_string()])
            .status()
            .unwrap();
        let out = self.0.wait_with_output().unwrap();
        assert!(out.status.success(), "logger failed");
        serde_json::from_slice(&out.stdout).unwrap()
    }
}

/// The three latency paths (see the module docs); prints their table. `rp` publishes to
/// the logger.
fn latency(prefix: &str, dir: &std::path::Path, rp: &Republisher, n: u64) {
    let sequential = std::env::var_os("BENCH_SEQUENTIAL").is_some();
    let load0 = loadavg();
    // The three paths, same payload, across processes: 1. a bare iceoryx2 ping-pong (closed
    // loop: the ping waits for the echo), 2. bare iceoryx2 one way to a subscriber that only
    // receives (open loop, as the bridge publishes to the logger), 3. the republisher → the
    // logger process writing MCAP (open loop). One way = receipt minus the publish time in
    // the payload. Interleaved by default: a ping, 1/3 ms later a sample to the bare
    // subscriber, 1/3 ms later one to the logger, each path at 1 kHz, so all three see the
    // same load on a shared machine; BENCH_SEQUENTIAL runs them one after the other.
    let mut bare = Bare::start(&format!("{prefix}-bare"), n);
    let sink = Sink::start(&format!("{prefix}-sink"), n);
    let mut next = Instant::now();
    let mut missed = 0;
    let ms = Duration::from_millis(1);
    if sequential {
        for i in 0..n {
            missed += pace(&mut next, ms) as u64;
            bare.ping(i);
        }
        for i in 0..n {
            missed += pace(&mut next, ms) as u64;
            sink.send(i);
        }
    }
    let logger = Logger::start(prefix, &dir.join("latency.mcap"), "");
    let mut next = Instant::now();
    let third = ms / 3;
    for i in 0..n {
        if sequential {
            missed += pace(&mut next, ms) as u64;
        } else {
            missed += pace(&mut next, third) as u64;
            bare.ping(i);
            missed += pace(&mut next, third) as u64;
            sink.send(i);
            missed += pace(&mut next, third) as u64;
        }
        rp.telemetry_record(sample(i));
    }
    let (mut rtt, [b50, b99, bmax]) = bare.finish();
    let [o50, o99, omax] = child_result(sink.child);
    let s = logger.stop();
    let lat = &s["latency"];
    assert_eq!(
        s["telemetry"]["received"].as_u64(),
        Some(n),
        "latency run lost samples: {s}"
    );
    let us = |v: u64| v as f64 / 1000.0;
    let (l50, l99, lmax) = (
        lat["p50_ns"].as_u64().unwrap(),
        lat["p99_ns"].as_u64().unwrap(),
        lat["max_ns"].as_u64().unwrap(),
    );
    println!();
    println!(
        "local iceoryx2 path, {n} samples each at 1 kHz, {}, 96 B payload, event wake-up, across processes (load {load0} → {})",
        if sequential { "one path after the other" } else { "the three paths interleaved" },
        loadavg()
    );
    println!("| path | p50 µs | p99 µs | max µs |");
    println!("|---|---|---|---|");
    let (r50, r99) = (pct(&mut rtt, 0.5), pct(&mut rtt, 0.99));
    println!(
        "| bare iceoryx2 ping-pong, round trip | {:.1} | {:.1} | {:.1} |",
        us(r50),
        us(r99),
        us(*rtt.last().unwrap())
    );
    println!(
        "| bare iceoryx2 ping-pong, round trip / 2 | {:.1} | {:.1} | |",
        us(r50 / 2),
        us(r99 / 2)
    );
    println!(
        "| bare iceoryx2, one way at the pong side | {:.1} | {:.1} | {:.1} |",
        us(b50),
        us(b99),
        us(bmax)
    );
    println!(
        "| bare iceoryx2, one way to a subscriber that only receives | {:.1} | {:.1} | {:.1} |",
        us(o50),
        us(o99),
        us(omax)
    );
    println!(
        "| republisher → logger writing MCAP, one way | {:.1} | {:.1} | {:.1} |",
        us(l50),
        us(l99),
        us(lmax)
    );
    println!(
        "| ratio logger / bare one way at the pong side | {:.2} | {:.2} | {:.2} |",
        l50 as f64 / b50 as f64,
        l99 as f64 / b99 as f64,
        lmax as f64 / bmax as f64
    );
    println!(
        "| ratio logger / bare one way to the subscriber | {:.2} | {:.2} | {:.2} |",
        l50 as f64 / o50 as f64,
        l99 as f64 / o99 as f64,
        lmax as f64 / omax as f64
    );
    println!(
        "publisher late for {missed} of {} slots (held up by the machine; not made up with a burst); logger: queue full {}, longest writer step {} µs",
        3 * n,
        s.get("queue_full").map_or("n/a".into(), |v| v.to_string()),
        s.get("max_write_us").map_or("n/a".into(), |v| v.to_string()),
    );
}

/// The sustained run: `rate` samples/s in bursts of rate/1000 per ms, each burst published
/// back to back with one wake-up after it, the publisher sleeping between bursts (a missed
/// ms is made up at once, so the offered rate holds on average; the line says what it
/// reached), for `BENCH_RATE_S` seconds (or `BENCH_RATE_SAMPLES` samples); prints what the
/// logger wrote and lost, and the CPU time per sample of the publisher and of each logger
/// thread.
fn sustained(prefix: &str, dir: &std::path::Path, rp: &Republisher) {
    let rate = env_or("BENCH_RATE", 100_000);
    let m = std::env::var("BENCH_RATE_SAMPLES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| rate * env_or("BENCH_RATE_S", 5));
    let burst = (rate / 1000).max(1);
    let file = dir.join("rate.mcap");
    let args = std::env::var("BENCH_RATE_ARGS").unwrap_or_else(|_| "--encoding cdr".into());
    let load0 = loadavg();
    let logger = Logger::start(prefix, &file, &args);
    // BENCH_PUBLISHER=spin: the spinning publisher (a wake-up per sample; sleep, then spin the
    // last 200 µs of every ms), to measure what it cost.
    let spin = std::env::var("BENCH_PUBLISHER").is_ok_and(|v| v == "spin");
    let cpu0 = thread_cpu_ns();
    let t0 = Instant::now();
    let mut next = Instant::now();
    let mut i = 0;
    while i < m {
        let n = burst.min(m - i);
        if spin {
            for k in i..i + n {
                rp.telemetry_record(sample(k));
            }
        } else {
            rp.telemetry_burst((i..i + n).map(sample));
        }
        i += n;
        if spin {
            pace_catching_up(&mut next, Duration::from_millis(1));
        } else {
            tick(&mut next, Duration::from_millis(1));
        }
    }
    let publish_s = t0.elapsed().as_secs_f64();
    let publisher_ns = thread_cpu_ns().saturating_sub(cpu0);
    let load1 = loadavg();
    let threads = logger.threads();
    let r = logger.stop();
    let info = scan(&file, |_| {}).unwrap();
    let ch = info
        .channels
        .iter()
        .find(|c| c.topic == TELEMETRY_TOPIC)
        .unwrap();
    let span = (ch.last_log_time_ns.unwrap() - ch.first_log_time_ns.unwrap()) as f64 * 1e-9;
    let batches = r.get("batches").and_then(serde_json::Value::as_u64);
    println!();
    println!(
        "sustained ({args}): published {m} samples in {publish_s:.2} s ({:.0}/s); logger wrote {} in {span:.2} s ({:.0}/s), gaps {}, lost {}; file {:.1} MB ({:.0} B/sample); queue full {} (waited {}), longest writer step {} µs, mean batch {}; load {load0} → {load1}",
        m as f64 / publish_s,
        ch.messages,
        ch.messages as f64 / span.max(1e-9),
        r["telemetry"]["gaps"],
        r["telemetry"]["missing"],
        info.bytes as f64 / 1e6,
        info.bytes as f64 / ch.messages.max(1) as f64,
        r.get("queue_full").map_or("n/a".into(), |v| v.to_string()),
        r.get("queue_waits").map_or("n/a".into(), |v| v.to_string()),
        r.get("max_write_us").map_or("n/a".into(), |v| v.to_string()),
        batches.map_or("n/a".into(), |b| format!("{:.0}", ch.messages as f64 / b.max(1) as f64)),
    );
    // CPU time (user and kernel, from schedstat) per sample published: the publisher's
    // thread over the publishing loop, each logger thread over its whole life.
    let per = |ns: u64| ns as f64 / m.max(1) as f64;
    let pacing = if spin {
        "a wake-up per sample, sleep then spin"
    } else {
        "a wake-up per burst, sleep"
    };
    let mut cpu = format!(
        "CPU ns per sample: publisher ({pacing}) {:.0}",
        per(publisher_ns)
    );
    let mut total = publisher_ns;
    for (name, ns) in &threads {
        cpu += &format!(", logger {name} {:.0}", per(*ns));
        total += ns;
    }
    println!(
        "{cpu}; all {:.0} (of 2 cores: {:.0} % busy at the offered rate)",
        per(total),
        per(total) * rate as f64 / 2e9 * 100.0
    );
}

fn main() {
    if let Ok(prefix) = std::env::var("BATWING_IOX_PONG") {
        pong(&prefix, env_or("BENCH_SAMPLES", 5000));
        return;
    }
    if let Ok(prefix) = std::env::var("BATWING_IOX_SINK") {
        sink(&prefix, env_or("BENCH_SAMPLES", 5000));
        return;
    }
    if std::env::args().any(|a| a == "--list" || a == "--test") {
        return;
    }
    let n = env_or("BENCH_SAMPLES", 5000);
    let dir = std::env::temp_dir().join(format!("batwing-bench-local-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let prefix = format!("batwing-bench-{}", std::process::id());
    let rp = Republisher::new(Names::new(&prefix, "bench")).unwrap();
    if env_or("BENCH_LATENCY", 1) != 0 {
        latency(&prefix, &dir, &rp, n);
    }
    sustained(&prefix, &dir, &rp);
    if std::env::var_os("BENCH_KEEP").is_some() {
        println!("files kept in {}", dir.display());
    } else {
        let _ = std::fs::remove_dir_all(&dir);
    }
}

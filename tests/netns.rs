//! A deployment across hosts, on Zenoh's own mechanisms: the router, the rig, the bridge, an
//! observer, an operator and an outsider, each in its own network namespace, linked through
//! a Linux bridge in the router's namespace. Every process runs the shipped configurations
//! of configs/ unchanged, from a folder holding the certificates `batwing certs` made; each
//! client namespace maps `batwing-router` to the router's address in its own hosts file
//! (`/etc/netns/<ns>/hosts`, which `ip netns exec` mounts over /etc/hosts).
//!
//! Checked: the bridge flies; the observer sees telemetry, status and the bridge's commands
//! through the router; a second holder of a bridge certificate from the same CA, with a
//! signing key of its own that the rig accepts, cannot fly the rig while the first bridge's
//! key owns it: `bridge run` with its key refuses to start, its own signed commands are
//! refused naming the owner (and name it as the sender), and its frames that copy the
//! owner's id are dropped as forged, while the first flight goes on to a normal end; a
//! client without a certificate or with a certificate from another CA (over QUIC, which the
//! shipped clients dial, and over TLS) or over plain TCP cannot connect (so cannot publish);
//! an observer's and an operator's puts on the command keys are refused by the router while
//! the bridge role's identical puts reach the rig;
//! the operator's e-stop and its release work.
//!
//! Needs root (`ip netns`). Not root: the test fails, unless BATWING_SKIP_NETNS=1.

#![allow(
    clippy::too_many_lines,
    reason = "each test (or bench) reads as one scenario from start to end"
)]

mod common;
mod scratch;
use scratch::TestDir;

use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Output, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

const EXE: &str = env!("CARGO_BIN_EXE_batwing");
const WAIT: Duration = Duration::from_secs(20);
/// Prefix of every namespace this test makes: `bwt<pid>-<role>`.
const PREFIX: &str = "bwt";
/// The router's address on the test network; clients get .2, .3, ...
const ROUTER_IP: &str = "10.77.0.1";
/// The client namespaces.
const CLIENTS: [&str; 6] = [
    "rig", "bridge", "observer", "operator", "outsider", "second",
];
/// The log filter of every process: the programs' default, and Zenoh's link closures.
const LOG_FILTER: &str = "warn,batwing_rig_sim=info,batwing_bridge=info,\
                          zenoh_transport::unicast::universal::link=debug";
/// Garbage puts per command key from the bridge role (passed) and from the others (refused).
const CONTROL_PUTS: u32 = 3;
const REFUSED_PUTS: u32 = 5;
/// Rounds of the second bridge holder's signed frames (arm, motor, heartbeat, disarm each),
/// once under its own id and once under the owner's.
const SECOND_ROUNDS: u32 = 5;
/// The second holder's frequency, Hz: the flight must never show it.
const SECOND_HZ: f64 = 14.35;

fn is_root() -> bool {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("Uid:"))
                .map(|l| l.split_whitespace().nth(1) == Some("0"))
        })
        .unwrap_or(false)
}

fn ip(args: &[&str]) {
    let out = Command::new("ip")
        .args(args)
        .output()
        .expect("running `ip` (Debian package iproute2)");
    assert!(
        out.status.success(),
        "ip {}: {}",
        args.join(" "),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The test network: namespaces, links, hosts files. Dropping it deletes them all.
struct Net {
    tag: String,
    made: Vec<String>,
}

impl Net {
    fn ns(&self, role: &str) -> String {
        format!("{}-{role}", self.tag)
    }

    fn hosts_dir(ns: &str) -> PathBuf {
        Path::new("/etc/netns").join(ns)
    }

    fn add_ns(&mut self, ns: String) {
        ip(&["netns", "add", &ns]);
        self.made.push(ns.clone());
        ip(&["-n", &ns, "link", "set", "lo", "up"]);
    }

    /// Removes what an earlier run killed before its clean-up left behind.
    fn remove_stale() {
        let Ok(out) = Command::new("ip").args(["netns", "list"]).output() else {
            return;
        };
        for line in String::from_utf8_lossy(&out.stdout).lines() {
            let Some(name) = line.split_whitespace().next() else {
                continue;
            };
            let Some(pid) = name
                .strip_prefix(PREFIX)
                .and_then(|r| r.split_once('-'))
                .and_then(|(pid, _)| pid.parse::<u32>().ok())
            else {
                continue;
            };
            if !Path::new(&format!("/proc/{pid}")).exists() {
                let _ = Command::new("ip").args(["netns", "del", name]).status();
                let _ = std::fs::remove_dir_all(Self::hosts_dir(name));
            }
        }
    }

    /// The router's namespace with a bridge at [`ROUTER_IP`]/24, and one namespace per
    /// client, linked to that bridge by a veth pair.
    fn new() -> Self {
        Self::remove_stale();
        let mut net = Net {
            tag: format!("{PREFIX}{}", std::process::id()),
            made: vec![],
        };
        let router = net.ns("router");
        net.add_ns(router.clone());
        ip(&["-n", &router, "link", "add", "br0", "type", "bridge"]);
        ip(&[
            "-n",
            &router,
            "addr",
            "add",
            &format!("{ROUTER_IP}/24"),
            "dev",
            "br0",
        ]);
        ip(&["-n", &router, "link", "set", "br0", "up"]);
        for (i, role) in CLIENTS.iter().enumerate() {
            let ns = net.ns(role);
            net.add_ns(ns.clone());
            let port = format!("p-{role}");
            ip(&[
                "link", "add", "eth0", "netns", &ns, "type", "veth", "peer", "name", &port,
                "netns", &router,
            ]);
            ip(&[
                "-n",
                &ns,
                "addr",
                "add",
                &format!("10.77.0.{}/24", i + 2),
                "dev",
                "eth0",
            ]);
            ip(&["-n", &ns, "link", "set", "eth0", "up"]);
            ip(&["-n", &router, "link", "set", &port, "master", "br0"]);
            ip(&["-n", &router, "link", "set", &port, "up"]);
            let dir = Self::hosts_dir(&ns);
            std::fs::create_dir_all(&dir).expect("creating /etc/netns/<ns>");
            std::fs::write(
                dir.join("hosts"),
                format!("127.0.0.1 localhost\n{ROUTER_IP} batwing-router\n"),
            )
            .expect("writing /etc/netns/<ns>/hosts");
        }
        net
    }

    /// `program args` in `role`'s namespace, working directory `cwd`. The programs' logs
    /// also name a Zenoh link that closes (a lease that expired, a failed TLS task), so
    /// that a failure says which link went.
    fn command(&self, role: &str, program: &Path, args: &[&str], cwd: &Path) -> Command {
        let mut c = Command::new("ip");
        c.args(["netns", "exec", &self.ns(role)])
            .arg(program)
            .args(args)
            .current_dir(cwd)
            .env("RUST_LOG", LOG_FILTER)
            // The default signing key of every program: `<cwd>/home/batwing/key`.
            .env("XDG_CONFIG_HOME", cwd.join("home"))
            .stdin(Stdio::null());
        c
    }
}

impl Drop for Net {
    fn drop(&mut self) {
        for ns in self.made.iter().rev() {
            let _ = Command::new("ip").args(["netns", "del", ns]).status();
            let _ = std::fs::remove_dir_all(Self::hosts_dir(ns));
        }
    }
}

type Lines = Arc<Mutex<Vec<String>>>;

fn collect(r: impl Read + Send + 'static) -> Lines {
    let lines: Lines = Arc::default();
    let l = lines.clone();
    std::thread::spawn(move || {
        for line in BufReader::new(r).lines() {
            let Ok(line) = line else { break };
            l.lock().unwrap().push(line);
        }
    });
    lines
}

/// A long-running process whose output lines are collected; killed on drop.
struct Proc {
    name: &'static str,
    child: Child,
    out: Lines,
    err: Lines,
}

impl Proc {
    fn spawn(name: &'static str, mut c: Command) -> Self {
        let mut child = c
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap_or_else(|e| panic!("spawning the {name}: {e}"));
        let out = collect(child.stdout.take().unwrap());
        let err = collect(child.stderr.take().unwrap());
        Self {
            name,
            child,
            out,
            err,
        }
    }

    fn tail(&self) -> String {
        let e = self.err.lock().unwrap();
        e[e.len().saturating_sub(15)..].join("\n")
    }

    /// Waits until a line of `lines` passes `pred`.
    fn wait_line(&mut self, stdout: bool, what: &str, pred: impl Fn(&str) -> bool) {
        let start = Instant::now();
        while start.elapsed() < WAIT {
            let lines = if stdout { &self.out } else { &self.err };
            if lines.lock().unwrap().iter().any(|l| pred(l)) {
                return;
            }
            if let Ok(Some(status)) = self.child.try_wait() {
                std::thread::sleep(Duration::from_millis(100));
                panic!(
                    "the {} exited ({status}) before {what}:\n{}",
                    self.name,
                    self.tail()
                );
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        panic!(
            "the {}: no {what} within {WAIT:?}:\n{}",
            self.name,
            self.tail()
        );
    }

    /// Waits for the exit (at most [`WAIT`] after the program's own end).
    fn wait_exit(&mut self) -> ExitStatus {
        let start = Instant::now();
        loop {
            if let Ok(Some(s)) = self.child.try_wait() {
                // Let the readers take the last lines.
                std::thread::sleep(Duration::from_millis(200));
                return s;
            }
            assert!(
                start.elapsed() < 2 * WAIT,
                "the {} did not exit:\n{}",
                self.name,
                self.tail()
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    /// SIGINT (the programs' Ctrl-C), then waits for the exit.
    fn interrupt(&mut self) -> ExitStatus {
        // SAFETY: kill(2) on our own child's pid; it has not been waited for, so the pid
        // is still this child's.
        unsafe {
            libc::kill(self.child.id() as libc::pid_t, libc::SIGINT);
        }
        let start = Instant::now();
        loop {
            if let Ok(Some(s)) = self.child.try_wait() {
                // Let the readers take the last lines.
                std::thread::sleep(Duration::from_millis(200));
                return s;
            }
            assert!(
                start.elapsed() < WAIT,
                "the {} did not stop on SIGINT:\n{}",
                self.name,
                self.tail()
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }
}

impl Drop for Proc {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn text(out: &Output) -> String {
    format!(
        "exit {}\nstdout: {}\nstderr: {}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

/// A second bridge certificate (common name `bridge`) from the deployment's own CA, as a
/// lab gives a second operator: `second/bridge-cert.pem` and `second/bridge-key.pem`.
fn second_bridge_certificate(dir: &Path) {
    use rcgen::{
        BasicConstraints, CertificateParams, DnType, ExtendedKeyUsagePurpose, IsCa, Issuer,
        KeyPair, KeyUsagePurpose,
    };
    let read = |f: &str| std::fs::read_to_string(dir.join("certs").join(f)).unwrap();
    // The CA as `batwing certs` made it: its key, and its name as its certificate states
    // it (checked against the certificate below, so that the new one names its issuer).
    let ca_key = KeyPair::from_pem(&read("ca-key.pem")).unwrap();
    let mut ca = CertificateParams::new(Vec::<String>::new()).unwrap();
    ca.distinguished_name
        .push(DnType::CommonName, "BatWing deployment CA");
    ca.distinguished_name
        .push(DnType::OrganizationName, "BatWing");
    ca.is_ca = IsCa::Ca(BasicConstraints::Constrained(0));
    ca.key_usages = vec![
        KeyUsagePurpose::KeyCertSign,
        KeyUsagePurpose::CrlSign,
        KeyUsagePurpose::DigitalSignature,
    ];
    let issuer = Issuer::new(ca, ca_key);
    let mut p = CertificateParams::new(Vec::<String>::new()).unwrap();
    p.distinguished_name.push(DnType::CommonName, "bridge");
    p.distinguished_name
        .push(DnType::OrganizationName, "BatWing");
    p.use_authority_key_identifier_extension = true;
    p.key_usages = vec![KeyUsagePurpose::DigitalSignature];
    p.extended_key_usages = vec![ExtendedKeyUsagePurpose::ClientAuth];
    let key = KeyPair::generate().unwrap();
    let cert = p.signed_by(&key, &issuer).unwrap();
    let ca_pem = read("ca-cert.pem");
    let (_, ca_der) = x509_parser::pem::parse_x509_pem(ca_pem.as_bytes()).unwrap();
    let ca_cert = ca_der.parse_x509().unwrap();
    let (_, new) = x509_parser::parse_x509_certificate(cert.der()).unwrap();
    assert_eq!(
        new.issuer().as_raw(),
        ca_cert.subject().as_raw(),
        "the second certificate names the deployment's CA"
    );
    let out = dir.join("second");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("bridge-cert.pem"), cert.pem()).unwrap();
    std::fs::write(out.join("bridge-key.pem"), key.serialize_pem()).unwrap();
    // The shipped bridge configuration with the second holder's certificate.
    let shipped = std::fs::read_to_string(dir.join("configs/bridge.json5")).unwrap();
    assert!(shipped.contains("\"certs/bridge-cert.pem\""), "{shipped}");
    std::fs::write(
        dir.join("second-bridge.json5"),
        shipped.replace("\"certs/bridge-", "\"second/bridge-"),
    )
    .unwrap();
}

/// `batwing keys new` for the owner (the default key under `home/`) and the second holder
/// (`second/operator.key`), and the rig's `authorized_keys` holding both; the owner's and
/// the second holder's key ids.
fn signing_keys(dir: &Path) -> (String, String) {
    let new_key = |args: &[&str]| {
        let o = Command::new(EXE)
            .args(["keys", "new"])
            .args(args)
            .env("XDG_CONFIG_HOME", dir.join("home"))
            .current_dir(dir)
            .output()
            .unwrap();
        assert!(o.status.success(), "batwing keys new: {}", text(&o));
        // `<key id> <path>`
        String::from_utf8_lossy(&o.stdout)
            .split_whitespace()
            .next()
            .unwrap()
            .to_string()
    };
    let owner = new_key(&["--name", "owner"]);
    let second = new_key(&["--out", "second/operator.key", "--name", "second"]);
    let mut authorized = std::fs::read_to_string(dir.join("home/batwing/key")).unwrap();
    authorized.push_str(&std::fs::read_to_string(dir.join("second/operator.key")).unwrap());
    let path = dir.join("authorized_keys");
    std::fs::write(&path, authorized).unwrap();
    std::fs::set_permissions(&path, std::os::unix::fs::PermissionsExt::from_mode(0o600)).unwrap();
    (owner, second)
}

/// The bytes of a key id as the programs print it (a little-endian `u128` in hex), as the
/// observer's JSON shows an `OwnerId`.
fn id_json(id: &str) -> serde_json::Value {
    let n = u128::from_str_radix(id, 16).unwrap_or_else(|e| panic!("key id {id}: {e}"));
    serde_json::json!(n.to_le_bytes())
}

/// The deployment folder: certs/ (ours), rogue/ (another CA's), second/ (a second bridge
/// holder's), configs/ (the shipped files) and the outsiders' configurations.
fn deployment(dir: &Path) {
    std::fs::create_dir_all(dir.join("configs")).unwrap();
    for (out, extra) in [
        ("certs", &["--router-san", "batwing-router"][..]),
        ("rogue", &[]),
    ] {
        let o = Command::new(EXE)
            .args(["certs", "--out", out])
            .args(extra)
            .current_dir(dir)
            .output()
            .unwrap();
        assert!(o.status.success(), "batwing certs: {}", text(&o));
    }
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs");
    for e in std::fs::read_dir(&shipped).unwrap() {
        let p = e.unwrap().path();
        std::fs::copy(&p, dir.join("configs").join(p.file_name().unwrap())).unwrap();
    }
    let client = |endpoint: &str, tls: &str| {
        format!(
            "{{ mode: \"client\", connect: {{ endpoints: [\"{endpoint}\"], timeout_ms: 2000 }}, \
             listen: {{ endpoints: [] }}, scouting: {{ multicast: {{ enabled: false }} }}, \
             transport: {{ link: {{ tls: {{ {tls} }} }} }} }}"
        )
    };
    for link in ["quic", "tls"] {
        // Trusts the router, shows no certificate.
        std::fs::write(
            dir.join(format!("no-cert-{link}.json5")),
            client(
                &format!("{link}/batwing-router:7447"),
                "root_ca_certificate: \"certs/ca-cert.pem\"",
            ),
        )
        .unwrap();
        // A "bridge" certificate signed by another CA.
        std::fs::write(
            dir.join(format!("rogue-bridge-{link}.json5")),
            client(
                &format!("{link}/batwing-router:7447"),
                "root_ca_certificate: \"certs/ca-cert.pem\", enable_mtls: true, \
                 connect_certificate: \"rogue/bridge-cert.pem\", \
                 connect_private_key: \"rogue/bridge-key.pem\"",
            ),
        )
        .unwrap();
    }
    // Plain TCP to the TLS port.
    std::fs::write(
        dir.join("plain-tcp.json5"),
        client("tcp/batwing-router:7447", ""),
    )
    .unwrap();
    second_bridge_certificate(dir);
}

fn json_lines(lines: &[String]) -> Vec<serde_json::Value> {
    lines
        .iter()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .collect()
}

fn count_type(msgs: &[serde_json::Value], ty: &str) -> usize {
    msgs.iter().filter(|m| m["type"] == ty).count()
}

/// Says that the test was skipped, and why, on the process's own stderr: past the test
/// harness's output capture (which holds back `eprintln!` of a passing test), so that the
/// line stands in every log of the run, CI's included.
fn report_skip(why: &str) {
    use std::io::Write;
    let _ = writeln!(
        std::io::stderr().lock(),
        "SKIP rig_router_bridge_observer_across_namespaces: {why}"
    );
}

#[test]
fn rig_router_bridge_observer_across_namespaces() {
    if !is_root() {
        if std::env::var("BATWING_SKIP_NETNS").as_deref() == Ok("1") {
            report_skip("not root and BATWING_SKIP_NETNS=1");
            return;
        }
        panic!(
            "the netns test needs root (ip netns, veth, /etc/netns); \
             set BATWING_SKIP_NETNS=1 to skip it"
        );
    }
    let started = Instant::now();
    let exe = Path::new(EXE);
    let py = common::python();
    let put_script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/python/zenoh_put.py");
    let signed_script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/python/signed_put.py");

    let net = Net::new();
    let dir = TestDir::new("netns");
    deployment(&dir);
    let d = dir.path();
    let (owner_id, second_id) = signing_keys(d);
    let example = common::write_doc_example(d);

    let mut router = Proc::spawn(
        "router",
        net.command(
            "router",
            exe,
            &["router", "--zenoh-config", "configs/router.json5"],
            d,
        ),
    );
    router.wait_line(false, "listening line", |l| l.contains("listening on"));

    let mut rig = Proc::spawn(
        "rig",
        net.command(
            "rig",
            exe,
            &[
                "rig",
                "sim",
                "--zenoh-config",
                "configs/rig.json5",
                "--authorized-keys",
                "authorized_keys",
                // The test is about access, not the watchdog: a loaded 2-core machine may
                // hold a 25 ms heartbeat past the default 100 ms.
                "--watchdog-ms",
                "1000",
            ],
            d,
        ),
    );
    rig.wait_line(false, "\"virtual rig up\"", |l| {
        l.contains("virtual rig up")
    });

    let mut observer = Proc::spawn(
        "observer",
        net.command(
            "observer",
            exe,
            &["tail", "--zenoh-config", "configs/observer.json5", "--json"],
            d,
        ),
    );
    observer.wait_line(true, "telemetry through the router", |l| {
        l.contains("\"type\":\"telemetry\"")
    });
    let t_observer = Instant::now();

    // The Python example of docs/deployment.md through the router, during the flight.
    let py_client = net
        .command(
            "observer",
            &py,
            &[example.to_str().unwrap(), "configs/observer.json5", "2"],
            d,
        )
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();

    // The bridge flies, with the owner's key (the default key).
    let mut bridge = Proc::spawn(
        "bridge",
        net.command(
            "bridge",
            exe,
            &[
                "bridge",
                "run",
                "--zenoh-config",
                "configs/bridge.json5",
                "--duration",
                "10",
                "--json",
                "--no-local",
                "--rig-timeout",
                "15",
            ],
            d,
        ),
    );
    let flying = |l: &str| {
        serde_json::from_str::<serde_json::Value>(l).is_ok_and(|m| {
            m["type"] == "telemetry"
                && m["message"]["running"] == true
                && m["message"]["crank_hz"].as_f64() > Some(4.0)
        })
    };
    // The bridge trims before it arms: on a loaded machine that takes a while.
    let start = Instant::now();
    while !observer.out.lock().unwrap().iter().any(|l| flying(l)) {
        if let Ok(Some(s)) = bridge.child.try_wait() {
            std::thread::sleep(Duration::from_millis(200));
            panic!("the bridge exited ({s}) before flying:\n{}", bridge.tail());
        }
        assert!(
            start.elapsed() < 3 * WAIT,
            "no flight through the router within {:?}:\nbridge:\n{}\nobserver:\n{}",
            3 * WAIT,
            bridge.tail(),
            observer.tail()
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    let flight_seen_from = observer.out.lock().unwrap().len();

    // The second bridge holder, through the router: `bridge run` with its own key refuses
    // to touch the owned rig; its own signed frames are refused by the rig naming the
    // owner; its frames that copy the owner's id are dropped as forged.
    let second_run = net
        .command(
            "second",
            exe,
            &[
                "bridge",
                "run",
                "--zenoh-config",
                "second-bridge.json5",
                "--key",
                "second/operator.key",
                "--duration",
                "3",
                "--no-local",
                "--rig-timeout",
                "15",
            ],
            d,
        )
        .output()
        .unwrap();
    assert!(
        !second_run.status.success()
            && String::from_utf8_lossy(&second_run.stderr)
                .contains(&format!("is owned by key {owner_id}")),
        "a second bridge run names the owner and leaves: {}",
        text(&second_run)
    );
    let rounds = SECOND_ROUNDS.to_string();
    for claimed in ["self", owner_id.as_str()] {
        let o = net
            .command(
                "second",
                &py,
                &[
                    signed_script.to_str().unwrap(),
                    "second-bridge.json5",
                    "second/operator.key",
                    "rig1",
                    claimed,
                    &rounds,
                ],
                d,
            )
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "the second holder's frames ({claimed}): {}",
            text(&o)
        );
        let v = common::example_summary(&o.stdout);
        assert_eq!(v["key_id"].as_str(), Some(second_id.as_str()), "{v}");
        assert_eq!(v["sent"], 4 * SECOND_ROUNDS, "{v}");
    }
    let second_sent = 4 * SECOND_ROUNDS;

    let flight = bridge.wait_exit();
    let stdout = bridge.out.lock().unwrap().clone();
    let stderr = bridge.err.lock().unwrap().join("\n");
    assert!(
        flight.success(),
        "bridge run: {flight}\n{stderr}\nrig:\n{}\nrouter:\n{}",
        rig.tail(),
        router.tail()
    );
    let summary: serde_json::Value = stdout
        .last()
        .and_then(|l| serde_json::from_str(l).ok())
        .unwrap_or_else(|| panic!("no JSON summary: {stdout:?}\n{stderr}"));
    assert_eq!(summary["final_state"], "Disarmed", "{summary}");
    assert_eq!(summary["watchdog_trips"], 0, "{summary}");
    // Every refusal the rig made was of the second holder's own frames.
    assert_eq!(summary["rig_rejected"], second_sent, "{summary}");
    assert!(
        summary["link"]["received"].as_u64().unwrap_or(0) > 0,
        "{summary}"
    );
    assert!(
        stderr.contains("rig refused another controller's Motor #")
            && stderr.contains(&format!("(key {second_id})")),
        "the owner's bridge names the second holder's refusals as theirs:\n{stderr}"
    );
    // The flight as the observer saw it from the first running sample to the first sample
    // after the bridge's planned stop: always running, never at the second holder's
    // frequency.
    let seen = observer.out.lock().unwrap()[flight_seen_from..].to_vec();
    let during = json_lines(&seen);
    let telemetry: Vec<_> = during
        .iter()
        .filter(|m| m["type"] == "telemetry")
        .take_while(|m| m["message"]["running"] == true)
        .collect();
    assert!(
        telemetry.len() > 3000,
        "{} running samples",
        telemetry.len()
    );
    for m in &telemetry {
        let hz = m["message"]["crank_hz"].as_f64().unwrap_or(f64::NAN);
        assert!(
            (hz - SECOND_HZ).abs() > 1.0,
            "the second holder's frequency: {m}"
        );
    }
    // The rig's own account, as every listener sees it: the second holder's refusals name
    // it as the sender and the owner as the reason; its frames under the owner's id are
    // forged.
    let statuses: Vec<_> = during.iter().filter(|m| m["type"] == "status").collect();
    let by_second = id_json(&second_id);
    assert!(
        statuses
            .iter()
            .any(|m| m["message"]["last_rejection"]["by"] == by_second
                && m["message"]["last_rejection"]["reason"]["NotOwner"] == id_json(&owner_id)),
        "no refusal by {second_id} naming {owner_id}: {:?}",
        statuses.last()
    );
    assert!(
        statuses
            .iter()
            .all(|m| m["message"]["last_rejection"].is_null()
                || m["message"]["last_rejection"]["by"] == by_second),
        "a refusal of someone else's frames: {statuses:?}"
    );
    let last = statuses.last().expect("statuses during the flight");
    assert!(
        last["message"]["dropped"]["forged"].as_u64() >= Some(second_sent.into()),
        "the frames under the owner's id: {last}"
    );
    assert!(
        last["message"]["foreign"].as_u64() >= Some(second_sent.into()),
        "the frames under its own id: {last}"
    );

    let o = py_client.wait_with_output().unwrap();
    assert!(o.status.success(), "the Python example: {}", text(&o));
    let py_summary = common::example_summary(&o.stdout);
    let decoded = py_summary["decoded"].as_u64().unwrap_or(0);
    assert!(decoded > 0, "{py_summary}");
    assert_eq!(
        py_summary["samples"].as_u64(),
        Some(decoded),
        "{py_summary}"
    );

    // Outsiders: no certificate or another CA's certificate (over QUIC and over TLS), plain
    // TCP. None connects, so none e-stops the rig (the observer must see no e-stop before
    // the operator's).
    let outsiders: Vec<_> = [
        "no-cert-quic.json5",
        "rogue-bridge-quic.json5",
        "no-cert-tls.json5",
        "rogue-bridge-tls.json5",
        "plain-tcp.json5",
    ]
    .into_iter()
    .map(|cfg| {
        let c = net
            .command(
                "outsider",
                exe,
                &["bridge", "estop", "--zenoh-config", cfg],
                d,
            )
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        (cfg, c)
    })
    .collect();
    // An observer and an operator try the command keys; the bridge role's identical puts
    // are the control that shows such puts do reach the rig when the router passes them.
    let command_keys = [
        "batwing/rig/rig1/cmd/motor",
        "batwing/rig/rig1/cmd/servo",
        "batwing/rig/rig1/arm",
        "batwing/rig/rig1/heartbeat",
    ];
    // Each waits until its keys match the rig's subscribers before it puts (a new session
    // may not know them yet, and a put routed to no subscriber is lost), so that what stops
    // the observer's and the operator's puts is the router's access control.
    let puts = |role: &str, cfg: &str, count: u32, keys: &[&str]| {
        let mut args = vec![
            put_script.to_str().unwrap().to_string(),
            cfg.to_string(),
            count.to_string(),
        ];
        args.extend(keys.iter().map(|k| k.to_string()));
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = net.command(role, &py, &args, d).output().unwrap();
        assert!(o.status.success(), "{role} puts: {}", text(&o));
    };
    puts(
        "observer",
        "configs/observer.json5",
        REFUSED_PUTS,
        &command_keys,
    );
    puts(
        "operator",
        "configs/operator.json5",
        REFUSED_PUTS,
        &command_keys,
    );
    puts(
        "bridge",
        "configs/bridge.json5",
        CONTROL_PUTS,
        &["batwing/rig/rig1/cmd/motor"],
    );
    for (cfg, c) in outsiders {
        let o = c.wait_with_output().unwrap();
        assert!(!o.status.success(), "{cfg} connected: {}", text(&o));
        assert!(
            String::from_utf8_lossy(&o.stderr).contains("Unable to connect"),
            "{cfg}: {}",
            text(&o)
        );
    }
    std::thread::sleep(Duration::from_millis(500));
    let before_operator = observer.out.lock().unwrap().len();

    // The operator presses and releases the e-stop.
    for args in [&[][..], &["--reset"][..]] {
        let mut a = vec![
            "bridge",
            "estop",
            "--zenoh-config",
            "configs/operator.json5",
        ];
        a.extend_from_slice(args);
        let o = net.command("operator", exe, &a, d).output().unwrap();
        assert!(o.status.success(), "operator estop {args:?}: {}", text(&o));
    }
    std::thread::sleep(Duration::from_millis(500));

    assert!(observer.interrupt().success(), "{}", observer.tail());
    let observed_for = t_observer.elapsed();
    let lines = observer.out.lock().unwrap().clone();
    let msgs = json_lines(&lines);
    let early = json_lines(&lines[..before_operator.min(lines.len())]);
    for ty in ["telemetry", "status", "heartbeat", "arm", "motor", "servo"] {
        assert!(
            count_type(&msgs, ty) > 0,
            "the observer saw no {ty} through the router"
        );
    }
    assert_eq!(
        count_type(&early, "estop"),
        0,
        "an outsider's e-stop reached the rig"
    );
    assert!(
        count_type(&msgs, "estop") >= 2,
        "the observer saw the operator's e-stop and reset"
    );
    // Garbage on a command key reaches subscribers only from the bridge role.
    let garbage: Vec<_> = msgs.iter().filter(|m| m["type"] == "dropped").collect();
    assert_eq!(
        garbage.len(),
        CONTROL_PUTS as usize,
        "dropped payloads the observer saw: {garbage:?}"
    );

    assert!(rig.interrupt().success(), "{}", rig.tail());
    let rig_summary: serde_json::Value = rig
        .err
        .lock()
        .unwrap()
        .iter()
        .find_map(|l| l.strip_prefix("rig stopped: "))
        .and_then(|s| serde_json::from_str(s).ok())
        .unwrap_or_else(|| panic!("no rig summary:\n{}", rig.tail()));
    // Only the bridge role's puts arrived: the observer's and the operator's
    // 2 × 4 × REFUSED_PUTS were stopped at the router. Besides those, the rig dropped the
    // second holder's forged frames and refused its own.
    assert_eq!(
        rig_summary["dropped"],
        CONTROL_PUTS + second_sent,
        "rig summary {rig_summary}"
    );
    assert_eq!(
        rig_summary["rejected"], second_sent,
        "rig summary {rig_summary}"
    );
    assert!(router.interrupt().success(), "{}", router.tail());

    let statuses = count_type(&msgs, "status");
    eprintln!("netns: the Python example through the router: {py_summary}");
    eprintln!(
        "netns: observer saw {} telemetry, {statuses} status ({:.1} Hz over {:.1} s), {} heartbeats; \
         rig {rig_summary}; test took {:.1} s",
        count_type(&msgs, "telemetry"),
        statuses as f64 / observed_for.as_secs_f64(),
        observed_for.as_secs_f64(),
        count_type(&msgs, "heartbeat"),
        started.elapsed().as_secs_f64()
    );
}

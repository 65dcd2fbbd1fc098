//! `batwing certs` and `batwing router` at the command line: what they write, what they
//! refuse and how they say it. Their use across hosts is tests/netns.rs.

use std::path::Path;
use std::process::{Command, Output};

mod scratch;
use scratch::TestDir;

const EXE: &str = env!("CARGO_BIN_EXE_batwing");
const ROLES: [&str; 5] = ["router", "rig", "bridge", "operator", "observer"];
/// The router's two links, both mutual TLS: QUIC (what the shipped clients dial) and TLS
/// over TCP.
const LINKS: [&str; 2] = ["quic", "tls"];

fn run(dir: &Path, args: &[&str]) -> Output {
    Command::new(EXE)
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn files(dir: &Path) -> Vec<String> {
    let mut v = vec!["ca-cert.pem".to_string(), "ca-key.pem".to_string()];
    for r in ROLES {
        v.push(format!("{r}-cert.pem"));
        v.push(format!("{r}-key.pem"));
    }
    v.retain(|f| dir.join(f).exists());
    v
}

#[test]
fn certs_writes_a_ca_and_a_pair_per_role_and_never_overwrites_without_force() {
    use std::os::unix::fs::PermissionsExt;
    let d = TestDir::new("certs");
    let o = run(&d, &["certs", "--out", "out", "--router-san", "10.1.2.3"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = d.join("out");
    assert_eq!(files(&out).len(), 12, "{:?}", files(&out));
    for f in files(&out) {
        let text = std::fs::read_to_string(out.join(&f)).unwrap();
        let mode = std::fs::metadata(out.join(&f))
            .unwrap()
            .permissions()
            .mode()
            & 0o777;
        if f.ends_with("-key.pem") {
            assert!(text.starts_with("-----BEGIN PRIVATE KEY-----"), "{f}");
            assert_eq!(mode, 0o600, "{f}");
        } else {
            assert!(text.starts_with("-----BEGIN CERTIFICATE-----"), "{f}");
        }
    }
    let before = std::fs::read(out.join("bridge-key.pem")).unwrap();

    // A second run refuses, names the files, and changes nothing.
    let o = run(&d, &["certs", "--out", "out"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("refusing to overwrite"),
        "{}",
        stderr(&o)
    );
    assert!(stderr(&o).contains("bridge-key.pem"), "{}", stderr(&o));
    assert_eq!(std::fs::read(out.join("bridge-key.pem")).unwrap(), before);

    // One key left over is enough to refuse.
    let lone = d.join("lone");
    std::fs::create_dir_all(&lone).unwrap();
    std::fs::write(lone.join("rig-key.pem"), "mine").unwrap();
    let o = run(&d, &["certs", "--out", "lone"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(lone.join("rig-key.pem")).unwrap(),
        "mine"
    );
    assert_eq!(files(&lone), vec!["rig-key.pem"]);

    // --force makes a new CA and new keys.
    let o = run(&d, &["certs", "--out", "out", "--force"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_ne!(std::fs::read(out.join("bridge-key.pem")).unwrap(), before);

    let o = run(&d, &["certs", "--out", "zero", "--days", "0"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(!d.join("zero").exists());
}

#[test]
fn router_names_a_missing_certificate_and_refuses_a_client_config() {
    let d = TestDir::new("router-cfg");
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs");
    // No certs/ beside the config: the router says which file, relative to where.
    let o = run(
        &d,
        &[
            "router",
            "--zenoh-config",
            shipped.join("router.json5").to_str().unwrap(),
        ],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("transport/link/tls/root_ca_certificate")
            && e.contains("certs/ca-cert.pem")
            && e.contains("working directory"),
        "{e}"
    );
    // A client's configuration is not a router's.
    let o = run(
        &d,
        &[
            "router",
            "--zenoh-config",
            shipped.join("observer.json5").to_str().unwrap(),
        ],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("mode \"client\""), "{}", stderr(&o));
}

#[test]
fn every_shipped_config_loads_and_each_client_is_a_mutual_tls_client_of_its_own_role() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs");
    let get =
        |c: &zenoh::Config, key: &str| c.get_json(key).unwrap_or_else(|e| panic!("{key}: {e}"));
    let router = zenoh::Config::from_file(dir.join("router.json5")).expect("configs/router.json5");
    assert_eq!(get(&router, "mode"), "\"router\"");
    assert_eq!(get(&router, "access_control/enabled"), "true");
    assert_eq!(
        get(&router, "access_control/default_permission"),
        "\"deny\""
    );
    assert_eq!(get(&router, "transport/link/tls/enable_mtls"), "true");
    assert_eq!(
        get(&router, "listen/endpoints"),
        "[\"quic/0.0.0.0:7447\",\"tls/0.0.0.0:7447\"]"
    );
    for role in ["rig", "bridge", "operator", "observer"] {
        let path = dir.join(format!("{role}.json5"));
        let c =
            zenoh::Config::from_file(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(get(&c, "mode"), "\"client\"", "{role}");
        assert_eq!(
            get(&c, "connect/endpoints"),
            "[\"quic/batwing-router:7447\"]",
            "{role}"
        );
        assert_eq!(get(&c, "listen/endpoints"), "[]", "{role}");
        assert_eq!(get(&c, "scouting/multicast/enabled"), "false", "{role}");
        assert_eq!(get(&c, "transport/link/tls/enable_mtls"), "true", "{role}");
        assert_eq!(
            get(&c, "transport/link/tls/root_ca_certificate"),
            "\"certs/ca-cert.pem\"",
            "{role}"
        );
        assert_eq!(
            get(&c, "transport/link/tls/connect_certificate"),
            format!("\"certs/{role}-cert.pem\""),
        );
        assert_eq!(
            get(&c, "transport/link/tls/connect_private_key"),
            format!("\"certs/{role}-key.pem\""),
        );
    }
}

/// Kills the child on drop.
struct Proc(std::process::Child);

impl Drop for Proc {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Spawns `batwing args` and waits for a stderr line containing `ready`.
fn spawn_until(dir: &Path, args: &[&str], ready: &str) -> Proc {
    use std::io::{BufRead, BufReader};
    use std::process::Stdio;
    let mut p = Proc(
        Command::new(EXE)
            .args(args)
            .current_dir(dir)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap(),
    );
    let mut err = BufReader::new(p.0.stderr.take().unwrap());
    let mut line = String::new();
    loop {
        line.clear();
        assert!(
            err.read_line(&mut line).unwrap() > 0,
            "batwing {args:?} ended before {ready:?}"
        );
        if line.contains(ready) {
            break;
        }
    }
    std::thread::spawn(move || std::io::copy(&mut err, &mut std::io::sink()));
    p
}

#[test]
fn loopback_router_shows_observers_the_bridges_commands() {
    use std::process::Stdio;
    let d = TestDir::new("loopback-router");
    let port = 23_000 + (std::process::id() % 2000) as u16 * 2;
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/loopback-client.json5");
    let text = std::fs::read_to_string(shipped).unwrap();
    assert!(text.contains("tcp/127.0.0.1:7447"));
    std::fs::write(
        d.join("client.json5"),
        text.replace("tcp/127.0.0.1:7447", &format!("tcp/127.0.0.1:{port}")),
    )
    .unwrap();
    let p = port.to_string();
    let _router = spawn_until(&d, &["router", "--port", &p], "listening on");
    let _rig = spawn_until(
        &d,
        &[
            "rig",
            "sim",
            "--zenoh-config",
            "client.json5",
            "--watchdog-ms",
            "1000",
        ],
        "virtual rig up",
    );
    let tail = Command::new(EXE)
        .args(["tail", "--zenoh-config", "client.json5", "--json"])
        .args(["--duration", "12"])
        .current_dir(&d)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut tail = Proc(tail);
    // Read while it runs: a full pipe would stop the tail.
    let mut stdout = tail.0.stdout.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut out = String::new();
        let _ = std::io::Read::read_to_string(&mut stdout, &mut out);
        out
    });
    std::thread::sleep(std::time::Duration::from_millis(500));
    let flight = run(
        &d,
        &[
            "bridge",
            "run",
            "--zenoh-config",
            "client.json5",
            "--duration",
            "2",
            "--no-local",
            "--rig-timeout",
            "15",
        ],
    );
    assert!(flight.status.success(), "bridge run: {}", stderr(&flight));
    let _ = tail.0.kill();
    let _ = tail.0.wait();
    let out = reader.join().unwrap();
    let count = |ty: &str| {
        out.lines()
            .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
            .filter(|v| v["type"] == ty)
            .count()
    };
    let seen: Vec<(&str, usize)> = ["telemetry", "status", "heartbeat", "arm", "motor", "servo"]
        .into_iter()
        .map(|ty| (ty, count(ty)))
        .collect();
    eprintln!("loopback router: the observer saw {seen:?}");
    for ty in ["telemetry", "status", "heartbeat", "arm", "motor", "servo"] {
        assert!(
            count(ty) > 0,
            "the observer saw no {ty} through the loopback router"
        );
    }
}

/// What a certificate of `batwing certs` must say, parsed with x509-parser: `Err` names the
/// first thing that is wrong. `sans` are the router's expected names (empty for the
/// others), `ca` the CA certificate it must be issued by.
fn check_cert(
    pem: &str,
    role: &str,
    sans: &[&str],
    ca: &x509_parser::certificate::X509Certificate<'_>,
) -> Result<(), String> {
    use x509_parser::extensions::GeneralName;
    let (_, pem) = x509_parser::pem::parse_x509_pem(pem.as_bytes()).map_err(|e| e.to_string())?;
    let cert = pem.parse_x509().map_err(|e| e.to_string())?;
    let cn: Vec<_> = cert
        .subject()
        .iter_common_name()
        .map(|c| c.as_str().unwrap_or(""))
        .collect();
    if cn != [role] {
        return Err(format!("common name {cn:?}, not {role}"));
    }
    if cert.issuer() != ca.subject() {
        return Err(format!(
            "issuer {}, not the CA {}",
            cert.issuer(),
            ca.subject()
        ));
    }
    use x509_parser::extensions::ParsedExtension;
    let ca_ski = ca
        .extensions()
        .iter()
        .find_map(|e| match e.parsed_extension() {
            ParsedExtension::SubjectKeyIdentifier(k) => Some(k.0.to_vec()),
            _ => None,
        });
    let aki = cert
        .extensions()
        .iter()
        .find_map(|e| match e.parsed_extension() {
            ParsedExtension::AuthorityKeyIdentifier(a) => {
                a.key_identifier.as_ref().map(|k| k.0.to_vec())
            }
            _ => None,
        });
    if ca_ski.is_none() || aki != ca_ski {
        return Err("authority key identifier is not the CA's key".into());
    }
    let now = x509_parser::time::ASN1Time::now();
    if !(cert.validity().not_before <= now && now < cert.validity().not_after) {
        return Err(format!("not valid now: {:?}", cert.validity()));
    }
    let ku = cert
        .key_usage()
        .map_err(|e| e.to_string())?
        .ok_or("no key usage")?;
    if !ku.value.digital_signature() || ku.value.key_cert_sign() {
        return Err(format!("key usage {}", ku.value));
    }
    let eku = cert
        .extended_key_usage()
        .map_err(|e| e.to_string())?
        .ok_or("no extended key usage")?;
    let router = role == "router";
    if !eku.value.client_auth || eku.value.server_auth != router {
        return Err(format!("extended key usage {:?}", eku.value));
    }
    let names: Vec<String> = cert
        .subject_alternative_name()
        .map_err(|e| e.to_string())?
        .map(|s| {
            s.value
                .general_names
                .iter()
                .map(|n| match n {
                    GeneralName::DNSName(d) => d.to_string(),
                    GeneralName::IPAddress(ip) if ip.len() == 4 => {
                        format!("{}.{}.{}.{}", ip[0], ip[1], ip[2], ip[3])
                    }
                    other => format!("{other:?}"),
                })
                .collect()
        })
        .unwrap_or_default();
    if names != sans {
        return Err(format!("subject alternative names {names:?}, not {sans:?}"));
    }
    Ok(())
}

/// The certificates `batwing certs` writes, parsed: the CA is a CA for signing
/// certificates and issued by itself; each role's certificate names its role, is issued by
/// that CA (issuer and authority key identifier), is valid now, may sign but not issue,
/// is a TLS client (the router also a server), and only the router's names hosts: exactly
/// the `--router-san` given. A router certificate without those names fails the check.
#[test]
fn certs_output_has_the_sans_issuer_key_usages_and_validity_of_each_role() {
    let d = TestDir::new("certs-parsed");
    let args = ["certs", "--out", "out", "--days", "30"];
    let o = run(
        &d,
        &[
            &args[..],
            &["--router-san", "batwing-router", "--router-san", "10.1.2.3"],
        ]
        .concat(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let read = |f: &str| std::fs::read_to_string(d.join("out").join(f)).unwrap();
    let ca_pem = read("ca-cert.pem");
    let (_, ca_pem) = x509_parser::pem::parse_x509_pem(ca_pem.as_bytes()).unwrap();
    let ca = ca_pem.parse_x509().unwrap();
    assert!(ca.is_ca(), "the CA is a CA");
    assert_eq!(ca.issuer(), ca.subject(), "the CA is self-issued");
    let ku = ca.key_usage().unwrap().unwrap().value;
    assert!(ku.key_cert_sign() && ku.crl_sign(), "{ku}");
    let days = (ca.validity().not_after.timestamp()
        - x509_parser::time::ASN1Time::now().timestamp())
        / 86_400;
    assert!((29..=30).contains(&days), "valid {days} more days");
    for role in ROLES {
        let sans: &[&str] = if role == "router" {
            &["batwing-router", "10.1.2.3"]
        } else {
            &[]
        };
        check_cert(&read(&format!("{role}-cert.pem")), role, sans, &ca)
            .unwrap_or_else(|e| panic!("{role}: {e}"));
    }
    // A router certificate with no SAN (here: the rig's) does not pass as the router's.
    let wrong = check_cert(
        &read("rig-cert.pem"),
        "router",
        &["batwing-router", "10.1.2.3"],
        &ca,
    );
    assert!(
        wrong.is_err(),
        "a router certificate without names must fail"
    );
    let no_san = run(&d, &["certs", "--out", "nosan", "--router-san", ""]);
    if no_san.status.success() {
        let text = std::fs::read_to_string(d.join("nosan").join("router-cert.pem")).unwrap();
        let ca2 = std::fs::read_to_string(d.join("nosan").join("ca-cert.pem")).unwrap();
        let (_, ca2) = x509_parser::pem::parse_x509_pem(ca2.as_bytes()).unwrap();
        let ca2 = ca2.parse_x509().unwrap();
        assert!(
            check_cert(&text, "router", &["batwing-router"], &ca2).is_err(),
            "a router certificate without the names clients connect to must fail"
        );
    }
    // Another CA's certificate is not issued by this one.
    let o = run(&d, &["certs", "--out", "other"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let foreign = std::fs::read_to_string(d.join("other").join("bridge-cert.pem")).unwrap();
    assert!(check_cert(&foreign, "bridge", &[], &ca).is_err());
}

/// A client's Zenoh configuration: the shipped operator's, dialling `{link}/{host}:{port}`
/// (`link` "quic" or "tls"), with the CA of `ca_dir` and, when given, the operator
/// certificate of `cert_dir`.
fn operator_config(
    link: &str,
    ca_dir: &Path,
    cert_dir: Option<&Path>,
    host: &str,
    port: u16,
) -> zenoh::Config {
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/operator.json5");
    let mut c = zenoh::Config::from_file(shipped).unwrap();
    let json = |p: &Path| serde_json::to_string(&p.display().to_string()).unwrap();
    let set = |c: &mut zenoh::Config, key: &str, value: &str| {
        c.insert_json5(key, value)
            .unwrap_or_else(|e| panic!("{key} = {value}: {e}"));
    };
    set(
        &mut c,
        "connect/endpoints",
        &format!("[\"{link}/{host}:{port}\"]"),
    );
    set(&mut c, "connect/timeout_ms", "3000");
    set(
        &mut c,
        "transport/link/tls/root_ca_certificate",
        &json(&ca_dir.join("ca-cert.pem")),
    );
    match cert_dir {
        Some(d) => {
            set(
                &mut c,
                "transport/link/tls/connect_certificate",
                &json(&d.join("operator-cert.pem")),
            );
            set(
                &mut c,
                "transport/link/tls/connect_private_key",
                &json(&d.join("operator-key.pem")),
            );
        }
        None => {
            set(&mut c, "transport/link/tls/connect_certificate", "null");
            set(&mut c, "transport/link/tls/connect_private_key", "null");
            set(&mut c, "transport/link/tls/enable_mtls", "false");
        }
    }
    c
}

/// `batwing router` with the shipped router configuration on `quic/127.0.0.1:port` (UDP)
/// and `tls/127.0.0.1:port` (TCP), its certificates from `dir/certs`.
fn mtls_router(dir: &Path, port: u16) -> Proc {
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/router.json5");
    let mut text = std::fs::read_to_string(shipped).unwrap();
    for link in LINKS {
        let shipped = format!("{link}/0.0.0.0:7447");
        assert!(text.contains(&shipped), "{shipped}");
        text = text.replace(&shipped, &format!("{link}/127.0.0.1:{port}"));
    }
    std::fs::write(dir.join("router.json5"), text).unwrap();
    spawn_until(
        dir,
        &["router", "--zenoh-config", "router.json5"],
        "listening on",
    )
}

/// Opens a client session: Ok when the router took it, with the number of routers it sees.
fn connect(config: zenoh::Config) -> Result<usize, String> {
    use zenoh::Wait as _;
    let s = zenoh::open(config).wait().map_err(|e| e.to_string())?;
    let routers = s.info().routers_zid().wait().count();
    let _ = s.close().wait();
    Ok(routers)
}

#[test]
fn mtls_on_loopback_admits_the_cas_clients_and_refuses_the_rest() {
    let d = TestDir::new("mtls-loopback");
    let port = 25_000 + (std::process::id() % 2000) as u16 * 2;
    assert!(run(&d, &["certs", "--out", "certs"]).status.success());
    assert!(run(&d, &["certs", "--out", "other"]).status.success());
    let (ca, other) = (d.join("certs"), d.join("other"));
    let _router = mtls_router(&d, port);

    for link in LINKS {
        // The CA's operator, by the router's DNS name and by its IP address (both SANs).
        for host in ["localhost", "127.0.0.1"] {
            let seen = connect(operator_config(link, &ca, Some(&ca), host, port));
            assert_eq!(
                seen,
                Ok(1),
                "a client of the router's CA, dialling {link}/{host}"
            );
        }
        // No client certificate, or one of another CA: the handshake fails, no session.
        assert!(
            connect(operator_config(link, &ca, None, "localhost", port)).is_err(),
            "a client without a certificate was admitted over {link}"
        );
        assert!(
            connect(operator_config(link, &ca, Some(&other), "localhost", port)).is_err(),
            "a client certificate of another CA was admitted over {link}"
        );
    }

    // A router whose certificate does not name the host the client dials is refused by the
    // client (verify_name_on_connect), though its CA is the client's.
    let named = d.join("named");
    std::fs::create_dir_all(&named).unwrap();
    let made = run(
        &named,
        &["certs", "--out", "certs", "--router-san", "batwing-router"],
    );
    assert!(made.status.success(), "{}", stderr(&made));
    let _named_router = mtls_router(&named, port + 1);
    let certs = named.join("certs");
    for link in LINKS {
        assert!(
            connect(operator_config(
                link,
                &certs,
                Some(&certs),
                "localhost",
                port + 1
            ))
            .is_err(),
            "the {link} client accepted a router certificate that does not name localhost"
        );
    }
}

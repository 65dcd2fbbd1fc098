//! `batwing certs`: the certificates of a deployment across hosts. A certificate authority
//! and, per role, a certificate and key signed by it (PEM), whose common name is the role:
//! the router's access-control rules (`configs/router.json5`) match clients by that name.

use std::fs::OpenOptions;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use clap::Args;
use rcgen::{
    BasicConstraints, CertificateParams, DnType, ExtendedKeyUsagePurpose, IsCa, Issuer, KeyPair,
    KeyUsagePurpose,
};
use time::{Duration, OffsetDateTime};

/// The roles that get a certificate; each is its certificate's common name.
pub const ROLES: [&str; 5] = ["router", "rig", "bridge", "operator", "observer"];

/// Default subject alternative names of the router's certificate: loopback, and the host
/// name the shipped client configurations connect to (replace it, or map it to the
/// router's address in `/etc/hosts`).
pub const DEFAULT_ROUTER_SANS: [&str; 3] = ["localhost", "127.0.0.1", "batwing-router"];

/// File name of the CA's certificate (every host needs it).
pub const CA_CERT: &str = "ca-cert.pem";
/// File name of the CA's private key (keep it off the hosts; it signs new certificates).
pub const CA_KEY: &str = "ca-key.pem";

/// File name of a role's certificate.
pub fn cert_file(role: &str) -> String {
    format!("{role}-cert.pem")
}

/// File name of a role's private key.
pub fn key_file(role: &str) -> String {
    format!("{role}-key.pem")
}

/// `batwing certs`.
#[derive(Debug, Args)]
pub struct CertsArgs {
    /// Folder to write the CA and the role certificates into (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Subject alternative name of the router's certificate: a host name or IP address that
    /// clients put in their `quic/HOST:PORT` or `tls/HOST:PORT` endpoint (repeatable;
    /// replaces the defaults).
    #[arg(long = "router-san", value_name = "NAME", default_values_t = DEFAULT_ROUTER_SANS.map(String::from))]
    pub router_san: Vec<String>,
    /// Validity of every certificate, days from now.
    #[arg(long, default_value_t = 825)]
    pub days: u32,
    /// Replace existing keys and certificates. This makes a new CA: every host then needs
    /// its new files, and the old certificates are no longer accepted.
    #[arg(long)]
    pub force: bool,
}

/// One PEM file to write: its name, its text, and whether it is a private key (mode 0600).
struct PemFile {
    name: String,
    text: String,
    secret: bool,
}

impl CertsArgs {
    /// Makes the CA and the role certificates and writes them into `out`.
    pub fn run(self) -> Result<()> {
        if self.days == 0 {
            bail!("--days must be at least 1");
        }
        let names: Vec<String> = std::iter::once(CA_CERT.to_string())
            .chain(std::iter::once(CA_KEY.to_string()))
            .chain(ROLES.iter().flat_map(|r| [cert_file(r), key_file(r)]))
            .collect();
        let existing: Vec<&String> = names.iter().filter(|n| self.out.join(n).exists()).collect();
        if !existing.is_empty() && !self.force {
            bail!(
                "{} already holds {}: refusing to overwrite keys (--force makes a new CA; \
                 every host then needs its new files)",
                self.out.display(),
                existing
                    .iter()
                    .map(|s| s.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
        let files = make_files(&self.router_san, self.days)?;
        std::fs::create_dir_all(&self.out)
            .with_context(|| format!("creating {}", self.out.display()))?;
        for f in &files {
            write_pem(&self.out.join(&f.name), &f.text, f.secret, self.force)?;
        }
        eprintln!(
            "certs: wrote {} files into {} (valid {} days; router names: {})",
            files.len(),
            self.out.display(),
            self.days,
            self.router_san.join(", ")
        );
        eprintln!(
            "  every host: {CA_CERT}; each host: its role's -cert.pem and -key.pem; \
             keep {CA_KEY} off the hosts"
        );
        Ok(())
    }
}

/// The CA and every role's certificate and key, as PEM files.
fn make_files(router_sans: &[String], days: u32) -> Result<Vec<PemFile>> {
    // An hour back, so that a host whose clock is a little behind accepts them at once.
    let not_before = OffsetDateTime::now_utc() - Duration::hours(1);
    let not_after = OffsetDateTime::now_utc() + Duration::days(days.into());

    let mut ca = CertificateParams::new(Vec::<String>::new())?;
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
    ca.not_before = not_before;
    ca.not_after = not_after;
    let ca_key = KeyPair::generate().context("generating the CA key")?;
    let ca_cert = ca.self_signed(&ca_key).context("signing the CA")?;
    let mut files = vec![
        PemFile {
            name: CA_CERT.into(),
            text: ca_cert.pem(),
            secret: false,
        },
        PemFile {
            name: CA_KEY.into(),
            text: ca_key.serialize_pem(),
            secret: true,
        },
    ];
    let issuer = Issuer::new(ca, ca_key);

    for role in ROLES {
        let router = role == "router";
        let sans = if router { router_sans.to_vec() } else { vec![] };
        let mut p = CertificateParams::new(sans)
            .with_context(|| format!("router names {router_sans:?}"))?;
        p.distinguished_name.push(DnType::CommonName, role);
        p.distinguished_name
            .push(DnType::OrganizationName, "BatWing");
        p.use_authority_key_identifier_extension = true;
        p.key_usages = vec![KeyUsagePurpose::DigitalSignature];
        // The router also accepts links from other routers; every other role is a client.
        p.extended_key_usages = if router {
            vec![
                ExtendedKeyUsagePurpose::ServerAuth,
                ExtendedKeyUsagePurpose::ClientAuth,
            ]
        } else {
            vec![ExtendedKeyUsagePurpose::ClientAuth]
        };
        p.not_before = not_before;
        p.not_after = not_after;
        let key = KeyPair::generate().with_context(|| format!("generating the {role} key"))?;
        let cert = p
            .signed_by(&key, &issuer)
            .with_context(|| format!("signing the {role} certificate"))?;
        files.push(PemFile {
            name: cert_file(role),
            text: cert.pem(),
            secret: false,
        });
        files.push(PemFile {
            name: key_file(role),
            text: key.serialize_pem(),
            secret: true,
        });
    }
    Ok(files)
}

/// Writes one file; a new file unless `replace`; private keys readable by the owner only.
fn write_pem(path: &Path, text: &str, secret: bool, replace: bool) -> Result<()> {
    let mut opts = OpenOptions::new();
    opts.write(true);
    if replace {
        opts.create(true).truncate(true);
    } else {
        opts.create_new(true);
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        opts.mode(if secret { 0o600 } else { 0o644 });
    }
    let mut f = opts
        .open(path)
        .with_context(|| format!("writing {}", path.display()))?;
    #[cfg(unix)]
    if secret {
        // A replaced key file keeps its old mode through open(); narrow it.
        use std::os::unix::fs::PermissionsExt;
        f.set_permissions(std::fs::Permissions::from_mode(0o600))
            .with_context(|| format!("restricting {}", path.display()))?;
    }
    f.write_all(text.as_bytes())
        .with_context(|| format!("writing {}", path.display()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_role_gets_a_certificate_and_a_key() {
        let files = make_files(&["batwing-router".into(), "10.0.0.1".into()], 30).unwrap();
        assert_eq!(files.len(), 2 + 2 * ROLES.len());
        for f in &files {
            let tag = if f.secret {
                "PRIVATE KEY"
            } else {
                "CERTIFICATE"
            };
            assert!(
                f.text.contains(&format!("-----BEGIN {tag}-----")),
                "{}",
                f.name
            );
        }
    }
}

//! `batwing keys`: the keys that sign rig commands. `keys new` writes a controller's key
//! (mode 0600); `keys id` prints a key file's key ids, the owner ids a rig reports.

use std::path::PathBuf;

use anyhow::{Context, Result};
use batwing_session::signing::{default_key, default_key_path, read_keys, write_new};
use clap::{Args, Subcommand};

/// `batwing keys ...`.
#[derive(Debug, Args)]
pub struct KeysArgs {
    /// What to do.
    #[command(subcommand)]
    pub command: KeysCommand,
}

/// Key subcommands.
#[derive(Debug, Subcommand)]
pub enum KeysCommand {
    /// Writes a new random key (a 256-bit HMAC-SHA256 secret, mode 0600). An existing
    /// file is never overwritten.
    New {
        /// The key file to write. Default: the user's default key, `<config dir>/batwing/key`.
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
        /// A name written after the key (shown beside it in authorized-keys files).
        #[arg(long, default_value = "")]
        name: String,
    },
    /// Prints the id of each key of a key file (the owner id a rig reports for it).
    Id {
        /// The key file. Default: the user's default key (created on first use).
        #[arg(long, value_name = "FILE")]
        key: Option<PathBuf>,
    },
}

impl KeysArgs {
    /// Runs the subcommand.
    pub fn run(self) -> Result<()> {
        match self.command {
            KeysCommand::New { out, name } => {
                let path = match out {
                    Some(p) => p,
                    None => default_key_path()?,
                };
                let key = write_new(&path, &name)
                    .with_context(|| format!("writing a new key to {}", path.display()))?;
                println!("{} {}", key.id(), path.display());
            }
            KeysCommand::Id { key } => {
                let keys = match key {
                    Some(path) => read_keys(&path)?,
                    None => vec![(default_key()?, String::new())],
                };
                for (k, name) in keys {
                    println!("{} {name}", k.id());
                }
            }
        }
        Ok(())
    }
}

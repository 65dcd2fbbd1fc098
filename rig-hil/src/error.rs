//! What goes wrong between BatWingRig.fmu and its rig, by what happened: each becomes
//! fmi2Error with its message through the host's logger.

use batwing_bridge::watch::RigEvent;
use batwing_fmi::FmuError;

/// A fault of the rig or of the link to it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RigFault {
    /// The session, the key or the arming at initialisation failed.
    #[error("rig setup: {0}")]
    Setup(String),
    /// The rig fell silent, its liveliness token went, or its telemetry did not cover a
    /// step within the watchdog period.
    #[error("rig lost: {0}")]
    Lost(String),
    /// The rig's e-stop latched.
    #[error("rig e-stopped: {0}")]
    EStopped(String),
    /// Another controller owns or commands the rig.
    #[error("rig foreign-commanded: {0}")]
    Foreign(String),
    /// The rig disarmed itself (its watchdog) or was disarmed by someone else.
    #[error("rig disarmed: {0}")]
    Disarmed(String),
}

impl From<RigEvent> for RigFault {
    fn from(e: RigEvent) -> Self {
        let text = e.to_string();
        match e {
            RigEvent::EStopped => RigFault::EStopped(text),
            RigEvent::ForeignCommand { .. } => RigFault::Foreign(text),
            RigEvent::Disarmed | RigEvent::WatchdogTripped { .. } => RigFault::Disarmed(text),
            // Their text names the loss ("rig X lost: …"); the fault's prefix says it once.
            RigEvent::TokenGone(id) => {
                RigFault::Lost(format!("rig {id}: its liveliness token is gone"))
            }
            RigEvent::Silent { id, silent_ms } => RigFault::Lost(format!(
                "rig {id}: no telemetry and no status for {silent_ms} ms"
            )),
            RigEvent::WhileFrozen { found, .. } => {
                let inner = RigFault::from(*found);
                inner.with_prefix("this process was frozen")
            }
        }
    }
}

impl RigFault {
    fn with_prefix(self, p: &str) -> Self {
        match self {
            RigFault::Setup(m) => RigFault::Setup(format!("{p}: {m}")),
            RigFault::Lost(m) => RigFault::Lost(format!("{p}: {m}")),
            RigFault::EStopped(m) => RigFault::EStopped(format!("{p}: {m}")),
            RigFault::Foreign(m) => RigFault::Foreign(format!("{p}: {m}")),
            RigFault::Disarmed(m) => RigFault::Disarmed(format!("{p}: {m}")),
        }
    }

    /// Code of the fault in the `rig_fault` output: 0 none, 1 setup, 2 lost, 3 e-stopped,
    /// 4 foreign-commanded, 5 disarmed.
    pub fn code(&self) -> i32 {
        match self {
            RigFault::Setup(_) => 1,
            RigFault::Lost(_) => 2,
            RigFault::EStopped(_) => 3,
            RigFault::Foreign(_) => 4,
            RigFault::Disarmed(_) => 5,
        }
    }
}

impl From<RigFault> for FmuError {
    fn from(f: RigFault) -> Self {
        FmuError::Model(f.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each message names its fault once.
    #[test]
    fn a_lost_rig_is_named_lost_once() {
        let gone = RigFault::from(RigEvent::TokenGone("kill".into())).to_string();
        assert_eq!(gone, "rig lost: rig kill: its liveliness token is gone");
        let silent = RigFault::from(RigEvent::Silent {
            id: "r".into(),
            silent_ms: 500,
        })
        .to_string();
        assert_eq!(
            silent,
            "rig lost: rig r: no telemetry and no status for 500 ms"
        );
        let frozen = RigFault::from(RigEvent::WhileFrozen {
            frozen_ms: 300,
            found: Box::new(RigEvent::TokenGone("k".into())),
        })
        .to_string();
        assert_eq!(frozen.matches("lost").count(), 1, "{frozen}");
        assert!(RigFault::from(RigEvent::EStopped)
            .to_string()
            .starts_with("rig e-stopped: "));
    }
}

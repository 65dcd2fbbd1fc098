//! The status a call returns, common to FMI 2.0 and FMI 3.0 (both number OK, Warning,
//! Discard, Error and Fatal 0 to 4); each FMI adapter converts it to its C type.

/// The outcome of an FMI call.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    /// All well.
    Ok = 0,
    /// Done, with a warning logged.
    Warning = 1,
    /// The step or evaluation was not done; the host may retry or restore a state.
    Discard = 2,
    /// The call failed; the instance is unchanged unless the call says otherwise.
    Error = 3,
    /// The instance is unusable (a caught panic).
    Fatal = 4,
}

impl Status {
    /// The log category a call ending with this status is logged under.
    pub fn log_category(self) -> &'static str {
        match self {
            Status::Warning => "logStatusWarning",
            Status::Discard => "logStatusDiscard",
            Status::Fatal => "logStatusFatal",
            _ => "logStatusError",
        }
    }
}

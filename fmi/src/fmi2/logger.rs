//! The host's FMI 2.0 logger and which categories are on.

use std::ffi::CString;
use std::os::raw::{c_char, c_void};

use super::ffi::{fmi2CallbackFunctions, fmi2Status};
use crate::error::FmuError;
use crate::log_categories::{Categories, LOG_CALLS, LOG_CATEGORIES};

/// The FMI 3.0 host's logger, `fmi3LogMessageCallback`: `(instanceEnvironment, status,
/// category, message)`, no format string.
pub type Fmi3LogMessage =
    unsafe extern "C" fn(*mut c_void, fmi2Status, *const c_char, *const c_char);

/// The host's logger and which categories are on. FMI 2.0 and FMI 3.0 instances share it;
/// only the callback differs.
#[derive(Debug, Clone)]
pub struct Logger {
    callbacks: Option<fmi2CallbackFunctions>,
    fmi3: Option<(*mut c_void, Fmi3LogMessage)>,
    name: CString,
    categories: Categories,
}

impl Logger {
    /// A logger with the host's callbacks for the instance `name`. With `logging_on` every
    /// category is on; without, only the warning, discard, error and fatal categories.
    pub fn new(callbacks: Option<fmi2CallbackFunctions>, name: &str, logging_on: bool) -> Self {
        Self {
            callbacks,
            fmi3: None,
            name: CString::new(name.replace('\0', " ")).unwrap_or_default(),
            categories: Categories::new(logging_on),
        }
    }

    /// A logger for an FMI 3.0 instance `name`: the host's `logMessage` (None: no logging)
    /// called with `environment`. Categories as [`Logger::new`].
    pub fn fmi3(
        environment: *mut c_void,
        log_message: Option<Fmi3LogMessage>,
        name: &str,
        logging_on: bool,
    ) -> Self {
        Self {
            fmi3: log_message.map(|f| (environment, f)),
            ..Self::new(None, name, logging_on)
        }
    }

    /// fmi2SetDebugLogging: with no categories switches all; otherwise the named ones
    /// (`logAll` names all). An unknown category is an error.
    pub fn set(&mut self, on: bool, categories: &[String]) -> Result<(), FmuError> {
        self.categories.set(on, categories).map_err(|c| {
            FmuError::out_of_range(
                format!("log category \"{c}\""),
                f64::NAN,
                format!("one of {}", LOG_CATEGORIES.map(|(n, _)| n).join(", ")),
            )
        })
    }

    /// True when `logCalls` is on (checked on every call, so by index).
    pub fn calls_enabled(&self) -> bool {
        self.categories.at(LOG_CALLS)
    }

    /// True when `category` is on.
    pub fn enabled(&self, category: &str) -> bool {
        self.categories.enabled(category)
    }

    /// Sends `message` to the host under `category` with `status`, when that category is on.
    pub fn log(&self, status: fmi2Status, category: &str, message: &str) {
        if !self.enabled(category) {
            return;
        }
        if let Some((env, f)) = self.fmi3 {
            let msg = CString::new(message.replace('\0', " ")).unwrap_or_default();
            let cat = CString::new(category).unwrap_or_default();
            // SAFETY: the host gave us this function pointer and its environment.
            unsafe { f(env, status, cat.as_ptr(), msg.as_ptr()) };
            return;
        }
        let Some(cb) = self.callbacks else { return };
        let Some(logger) = cb.logger else { return };
        // The text is the format itself, with every '%' doubled and no arguments: a host that
        // formats it (as the standard asks) and one that prints it as it is (FMPy's default
        // logger) both show the text.
        let msg = CString::new(message.replace('\0', " ").replace('%', "%%")).unwrap_or_default();
        let cat = CString::new(category).unwrap_or_default();
        // SAFETY: the host gave us this function pointer; a format without conversions
        // takes no arguments.
        unsafe {
            logger(
                cb.componentEnvironment,
                self.name.as_ptr(),
                status,
                cat.as_ptr(),
                msg.as_ptr(),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_calls_category_is_found_by_index() {
        assert_eq!(LOG_CATEGORIES[LOG_CALLS].0, "logCalls");
        let mut logger = Logger::new(None, "t", false);
        assert!(!logger.calls_enabled());
        logger.set(true, &["logCalls".to_string()]).unwrap();
        assert!(logger.calls_enabled() && logger.enabled("logCalls"));
    }
}

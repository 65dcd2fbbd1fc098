//! The host's FMI 2.0 logger and which categories are on.

use std::ffi::CString;

use super::ffi::{fmi2CallbackFunctions, fmi2Status};
use crate::error::FmuError;
use crate::log_categories::{Categories, LOG_CALLS, LOG_CATEGORIES};

/// The host's logger and which categories are on.
#[derive(Debug, Clone)]
pub struct Logger {
    callbacks: Option<fmi2CallbackFunctions>,
    name: CString,
    categories: Categories,
}

impl Logger {
    /// A logger with the host's callbacks for the instance `name`. With `logging_on` every
    /// category is on; without, only the warning, discard, error and fatal categories.
    pub fn new(callbacks: Option<fmi2CallbackFunctions>, name: &str, logging_on: bool) -> Self {
        Self {
            callbacks,
            name: CString::new(name.replace('\0', " ")).unwrap_or_default(),
            categories: Categories::new(logging_on),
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
        let Some(cb) = self.callbacks else { return };
        let Some(logger) = cb.logger else { return };
        let msg = CString::new(message.replace('\0', " ")).unwrap_or_default();
        let cat = CString::new(category).unwrap_or_default();
        // SAFETY: the host gave us this function pointer; "%s" with one C string matches
        // the printf-style contract.
        unsafe {
            logger(
                cb.componentEnvironment,
                self.name.as_ptr(),
                status,
                cat.as_ptr(),
                c"%s".as_ptr(),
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

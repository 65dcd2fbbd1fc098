//! The log categories every FMU declares, and which of them an instance has switched on.

/// Log categories declared in modelDescription.xml, with what each one carries.
pub const LOG_CATEGORIES: [(&str, &str); 7] = [
    (
        "logEvents",
        "State changes of the instance, the trim result, saved and restored states",
    ),
    ("logStatusWarning", "Calls that returned fmi2Warning"),
    (
        "logStatusDiscard",
        "Calls that returned fmi2Discard (a diverged step)",
    ),
    (
        "logStatusError",
        "Calls that returned fmi2Error, with the reason",
    ),
    (
        "logStatusFatal",
        "Calls that returned fmi2Fatal (a caught panic)",
    ),
    ("logCalls", "Every FMI call as it is made"),
    ("logAll", "All of the above"),
];

/// Index of `logCalls` in [`LOG_CATEGORIES`].
pub const LOG_CALLS: usize = 5;

/// Index of `logAll` in [`LOG_CATEGORIES`]: it names all the others.
const LOG_ALL: usize = 6;

/// Which categories are on (all but `logAll`, which is not a category of its own).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Categories([bool; LOG_ALL]);

impl Categories {
    /// With `logging_on` every category is on; without, only the warning, discard, error
    /// and fatal categories.
    pub fn new(logging_on: bool) -> Self {
        let mut c = Categories([logging_on; LOG_ALL]);
        if !logging_on {
            c.0[1..5].fill(true);
        }
        c
    }

    /// fmi2SetDebugLogging: with no categories switches all; otherwise the named ones
    /// (`logAll` names all). Returns the first unknown name.
    pub fn set<'a>(&mut self, on: bool, names: &'a [String]) -> Result<(), &'a str> {
        if names.is_empty() {
            self.0 = [on; LOG_ALL];
            return Ok(());
        }
        for c in names {
            match LOG_CATEGORIES.iter().position(|(n, _)| n == c) {
                Some(LOG_ALL) => self.0 = [on; LOG_ALL],
                Some(k) => self.0[k] = on,
                None => return Err(c),
            }
        }
        Ok(())
    }

    /// True when the category at `index` of [`LOG_CATEGORIES`] is on.
    pub fn at(&self, index: usize) -> bool {
        self.0.get(index).copied().unwrap_or(false)
    }

    /// True when `category` is on.
    pub fn enabled(&self, category: &str) -> bool {
        LOG_CATEGORIES[..LOG_ALL]
            .iter()
            .position(|(n, _)| *n == category)
            .is_some_and(|k| self.0[k])
    }
}

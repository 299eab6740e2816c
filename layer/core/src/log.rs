//! Logging through the importer's callback, filtered as `fmi*SetDebugLogging` asks.
//!
//! Errors and fatal errors are always sent; everything else only while logging is on and
//! its category is enabled. Nothing is formatted unless it will be sent, so a filtered
//! message costs no allocation.
//!
//! The categories are declared in the model's variable table (they appear in the model
//! description); [`Category`] is what the layer emits into them, and the generator refuses a
//! table that does not declare every [`Category::name`].

use crate::Status;
use std::fmt;

/// Where messages go: a front-end wraps the importer's C callback in one of these.
/// Arguments: status, category (one of the declared names), message text.
pub type LogSink = Box<dyn Fn(Status, &str, &str) + Send>;

/// What the layer logs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    /// Mode changes worth knowing (status OK).
    Events,
    StatusWarning,
    StatusDiscard,
    StatusError,
    StatusFatal,
    /// Every FMI call with its arguments.
    Calls,
}

impl Category {
    /// Every category the layer emits; a model table must declare each of them.
    pub const ALL: [Category; 6] = [
        Category::Events,
        Category::StatusWarning,
        Category::StatusDiscard,
        Category::StatusError,
        Category::StatusFatal,
        Category::Calls,
    ];

    pub const fn name(self) -> &'static str {
        match self {
            Category::Events => "logEvents",
            Category::StatusWarning => "logStatusWarning",
            Category::StatusDiscard => "logStatusDiscard",
            Category::StatusError => "logStatusError",
            Category::StatusFatal => "logStatusFatal",
            Category::Calls => "logCalls",
        }
    }

    /// The category of a message that carries `status`.
    pub fn for_status(status: Status) -> Category {
        match status {
            Status::Ok => Category::Events,
            Status::Warning => Category::StatusWarning,
            Status::Discard => Category::StatusDiscard,
            Status::Error => Category::StatusError,
            Status::Fatal => Category::StatusFatal,
        }
    }
}

/// The pseudo-category that enables every declared one.
pub const LOG_ALL: &str = "logAll";

/// Why `fmi*SetDebugLogging` refused a category list.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownCategory(pub String);

/// One instance's logger. Categories are a bit set over the declared names (at most 64).
pub struct Logger {
    sink: Option<LogSink>,
    declared: &'static [&'static str],
    logging_on: bool,
    enabled: u64,
}

impl fmt::Debug for Logger {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Logger")
            .field("logging_on", &self.logging_on)
            .field("enabled", &format_args!("{:#x}", self.enabled))
            .finish()
    }
}

impl Logger {
    /// A logger over the declared categories. `logging_on` as passed at instantiation
    /// enables every category but [`Category::Calls`]: an importer that switches logging on
    /// that way (and never calls `SetDebugLogging`) wants events, warnings and errors, not a
    /// line per call; the per-call trace is on only when asked for by name (or by an empty
    /// list, which the standard defines as "all").
    pub fn new(
        sink: Option<LogSink>,
        declared: &'static [&'static str],
        logging_on: bool,
    ) -> Logger {
        let mut logger = Logger {
            sink,
            declared,
            logging_on,
            enabled: 0,
        };
        logger.enabled = logger.all() & !logger.bit(Category::Calls.name());
        logger
    }

    fn all(&self) -> u64 {
        match self.declared.len() {
            64.. => u64::MAX,
            n => (1u64 << n) - 1,
        }
    }

    fn bit(&self, name: &str) -> u64 {
        self.declared
            .iter()
            .position(|d| *d == name)
            .filter(|&i| i < 64)
            .map_or(0, |i| 1u64 << i)
    }

    /// Back to the configuration of a fresh instance (`fmi*Reset`).
    pub fn restore_initial(&mut self, logging_on: bool) {
        self.logging_on = logging_on;
        self.enabled = self.all() & !self.bit(Category::Calls.name());
    }

    /// `fmi*SetDebugLogging`: no categories means all; `logAll` means all.
    pub fn configure(&mut self, logging_on: bool, names: &[&str]) -> Result<(), UnknownCategory> {
        let mut enabled = if names.is_empty() { self.all() } else { 0 };
        for &name in names {
            if name == LOG_ALL {
                enabled = self.all();
                continue;
            }
            match self.bit(name) {
                0 => return Err(UnknownCategory(name.to_string())),
                b => enabled |= b,
            }
        }
        self.logging_on = logging_on;
        self.enabled = enabled;
        Ok(())
    }

    /// The declared category names (for messages).
    pub fn declared(&self) -> &'static [&'static str] {
        self.declared
    }

    /// Whether a message of this status and category would be sent.
    #[inline]
    pub fn wants(&self, status: Status, category: Category) -> bool {
        self.sink.is_some()
            && (matches!(status, Status::Error | Status::Fatal)
                || (self.logging_on && self.enabled & self.bit(category.name()) != 0))
    }

    /// Sends a message if its category is enabled (errors always). The check is inlined
    /// into every call site (each FMI call traces itself, mostly with logging off); the
    /// formatting and the callback are not.
    #[inline]
    pub fn log(&self, status: Status, category: Category, args: fmt::Arguments<'_>) {
        if self.wants(status, category) {
            self.send(status, category, args);
        }
    }

    #[cold]
    #[inline(never)]
    fn send(&self, status: Status, category: Category, args: fmt::Arguments<'_>) {
        if let Some(sink) = &self.sink {
            sink(status, category.name(), &fmt::format(args));
        }
    }

    /// Sends a message in the category of its status.
    pub fn status(&self, status: Status, args: fmt::Arguments<'_>) {
        self.log(status, Category::for_status(status), args);
    }
}

/// Formats a C array argument for the call trace: `[1, 2, 3]`, shortened past 16 elements.
pub struct List<'a, T>(pub &'a [T]);

impl<T: fmt::Debug> fmt::Display for List<'_, T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        const SHOWN: usize = 16;
        f.write_str("[")?;
        for (i, x) in self.0.iter().take(SHOWN).enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            write!(f, "{x:?}")?;
        }
        if self.0.len() > SHOWN {
            write!(f, ", … {} more", self.0.len() - SHOWN)?;
        }
        f.write_str("]")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::{Arc, Mutex};

    const DECLARED: &[&str] = &[
        "logEvents",
        "logStatusWarning",
        "logStatusDiscard",
        "logStatusError",
        "logStatusFatal",
        "logCalls",
        "logAll",
    ];

    fn logger(on: bool) -> (Logger, Arc<Mutex<Vec<String>>>) {
        let seen = Arc::new(Mutex::new(Vec::new()));
        let s = seen.clone();
        let sink: LogSink =
            Box::new(move |_, cat, text| s.lock().unwrap().push(format!("{cat}: {text}")));
        (Logger::new(Some(sink), DECLARED, on), seen)
    }

    #[test]
    fn logging_on_at_instantiation_leaves_the_call_trace_off() {
        let (l, seen) = logger(true);
        l.log(Status::Ok, Category::Calls, format_args!("call"));
        l.log(Status::Ok, Category::Events, format_args!("event"));
        l.status(Status::Warning, format_args!("warning"));
        assert_eq!(
            *seen.lock().unwrap(),
            ["logEvents: event", "logStatusWarning: warning"]
        );
    }

    #[test]
    fn categories_by_name_all_and_errors_always() {
        let (mut l, seen) = logger(false);
        l.status(Status::Warning, format_args!("dropped"));
        l.status(Status::Error, format_args!("error"));
        l.configure(true, &["logCalls"]).unwrap();
        l.log(Status::Ok, Category::Calls, format_args!("call"));
        l.status(Status::Warning, format_args!("dropped too"));
        l.configure(true, &[]).unwrap();
        l.status(Status::Discard, format_args!("discard"));
        assert_eq!(
            l.configure(true, &["logNoSuch"]),
            Err(UnknownCategory("logNoSuch".into()))
        );
        assert_eq!(
            *seen.lock().unwrap(),
            [
                "logStatusError: error",
                "logCalls: call",
                "logStatusDiscard: discard"
            ]
        );
    }

    #[test]
    fn list_shortens_long_arrays() {
        assert_eq!(List(&[1, 2]).to_string(), "[1, 2]");
        let long: Vec<u32> = (0..20).collect();
        assert!(List(&long).to_string().ends_with(", 15, … 4 more]"));
    }
}

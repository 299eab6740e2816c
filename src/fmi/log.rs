//! Logging through the importer's callback, filtered by `fmi2SetDebugLogging`.
//!
//! Errors and fatal errors are always reported; everything else only while debug logging is
//! on and its category is enabled. Nothing is formatted unless it will be sent.

use super::variables::LOG_CATEGORIES;
use super::Status;
use std::fmt;

/// Where messages go: the FFI layer wraps the importer's C callback in one of these.
/// Arguments: status, category (always one of [`LOG_CATEGORIES`]), message text.
pub type LogSink = Box<dyn Fn(Status, &'static str, &str) + Send>;

/// Log categories, as declared in the modelDescription.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    Events,
    StatusWarning,
    StatusDiscard,
    StatusError,
    StatusFatal,
    Calls,
}

impl Category {
    pub fn name(self) -> &'static str {
        match self {
            Category::Events => "logEvents",
            Category::StatusWarning => "logStatusWarning",
            Category::StatusDiscard => "logStatusDiscard",
            Category::StatusError => "logStatusError",
            Category::StatusFatal => "logStatusFatal",
            Category::Calls => "logCalls",
        }
    }

    /// The category a status-bearing message belongs to.
    pub fn for_status(status: Status) -> Category {
        match status {
            Status::Warning => Category::StatusWarning,
            Status::Discard => Category::StatusDiscard,
            Status::Error => Category::StatusError,
            Status::Fatal => Category::StatusFatal,
            Status::Ok | Status::Pending => Category::Events,
        }
    }

    fn index(self) -> usize {
        self as usize
    }

    const ALL: [Category; 6] = [
        Category::Events,
        Category::StatusWarning,
        Category::StatusDiscard,
        Category::StatusError,
        Category::StatusFatal,
        Category::Calls,
    ];
}

/// The instance's logger.
pub struct Logger {
    sink: Option<LogSink>,
    logging_on: bool,
    enabled: [bool; 6],
}

impl fmt::Debug for Logger {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Logger")
            .field("logging_on", &self.logging_on)
            .field("enabled", &self.enabled)
            .finish()
    }
}

/// Why `fmi2SetDebugLogging` refused a category list.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownCategory(pub String);

impl Logger {
    pub fn new(sink: Option<LogSink>, logging_on: bool) -> Logger {
        Logger {
            sink,
            logging_on,
            enabled: [true; 6],
        }
    }

    /// `fmi2SetDebugLogging`: no categories means all; `logAll` means all.
    pub fn configure(
        &mut self,
        logging_on: bool,
        categories: &[&str],
    ) -> Result<(), UnknownCategory> {
        let mut enabled = [categories.is_empty(); 6];
        for &name in categories {
            if name == "logAll" {
                enabled = [true; 6];
            } else if let Some(c) = Category::ALL.iter().find(|c| c.name() == name) {
                enabled[c.index()] = true;
            } else {
                return Err(UnknownCategory(name.to_string()));
            }
        }
        debug_assert!(LOG_CATEGORIES
            .iter()
            .all(|n| *n == "logAll" || Category::ALL.iter().any(|c| c.name() == *n)));
        self.logging_on = logging_on;
        self.enabled = enabled;
        Ok(())
    }

    /// Whether a message of this status and category would be sent.
    pub fn wants(&self, status: Status, category: Category) -> bool {
        self.sink.is_some()
            && (matches!(status, Status::Error | Status::Fatal)
                || (self.logging_on && self.enabled[category.index()]))
    }

    /// Sends a message if its category is enabled (errors always).
    pub fn log(&self, status: Status, category: Category, args: fmt::Arguments<'_>) {
        if !self.wants(status, category) {
            return;
        }
        if let Some(sink) = &self.sink {
            // '#' introduces a variable reference (#r12#) on the importer's side.
            let text = fmt::format(args).replace('#', "##");
            sink(status, category.name(), &text);
        }
    }

    /// Sends a message in the category of its status.
    pub fn status(&self, status: Status, args: fmt::Arguments<'_>) {
        self.log(status, Category::for_status(status), args);
    }
}

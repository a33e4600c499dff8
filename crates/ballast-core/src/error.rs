//! Errors about input data: they name the file, the line (1-based, header = line 1) and the field.

use std::fmt;
use std::path::PathBuf;

/// A problem with a data file or value, saying where it is.
#[derive(Debug, Clone, PartialEq)]
pub struct DataError {
    /// The file, when the data came from one.
    pub file: Option<PathBuf>,
    /// 1-based line number in that file (the header is line 1).
    pub line: Option<usize>,
    /// What is wrong, naming the field.
    pub message: String,
}

impl DataError {
    /// An error with no location yet.
    pub fn new(message: impl Into<String>) -> Self {
        Self {
            file: None,
            line: None,
            message: message.into(),
        }
    }
    /// An error located in `file`.
    pub fn in_file(file: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        Self {
            file: Some(file.into()),
            line: None,
            message: message.into(),
        }
    }
    /// An error located at `file:line`.
    pub fn at(file: impl Into<PathBuf>, line: usize, message: impl Into<String>) -> Self {
        Self {
            file: Some(file.into()),
            line: Some(line),
            message: message.into(),
        }
    }
    /// Attach a file name when none is set.
    pub fn with_file(mut self, file: impl Into<PathBuf>) -> Self {
        if self.file.is_none() {
            self.file = Some(file.into());
        }
        self
    }
}

impl fmt::Display for DataError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (&self.file, self.line) {
            (Some(p), Some(l)) => write!(f, "{}:{}: {}", p.display(), l, self.message),
            (Some(p), None) => write!(f, "{}: {}", p.display(), self.message),
            _ => write!(f, "{}", self.message),
        }
    }
}

impl std::error::Error for DataError {}

//! The error of the output writers (CSV, VTK, MCAP): it names the file and says what failed.

use std::fmt;
use std::path::{Path, PathBuf};

/// Writing an output file failed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutputError {
    /// The file (or directory) being written.
    pub path: PathBuf,
    /// What went wrong.
    pub message: String,
}

impl OutputError {
    /// An error about `path`.
    pub fn new(path: impl AsRef<Path>, message: impl fmt::Display) -> Self {
        Self {
            path: path.as_ref().to_path_buf(),
            message: message.to_string(),
        }
    }
}

impl fmt::Display for OutputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path.display(), self.message)
    }
}

impl std::error::Error for OutputError {}

/// Write `bytes` to `path` through a temporary file and a rename, so that a reader (or a run
/// killed half-way) never sees a half-written file.
pub(crate) fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = PathBuf::from(tmp);
    std::fs::write(&tmp, bytes).map_err(|e| OutputError::new(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| OutputError::new(path, e))
}

//! [`CsvSink`]: a CSV file written row by row and flushed after each batch, so that a run that
//! is killed leaves complete, readable rows behind (`trace.csv`, `walls.csv`, `energy.csv`,
//! `curve.csv`).

use std::fmt::Write as _;
use std::fs::File;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use crate::error::OutputError;

/// A value that can be a CSV field.
pub trait CsvField {
    /// Append the field's text to `out`.
    fn write_field(&self, out: &mut String);
}

/// Shortest text that reads back to the same `f64` bits: plain notation for moderate
/// magnitudes, scientific notation otherwise. Non-finite values are written `NaN`, `inf`, `-inf`.
pub fn format_f64(v: f64, out: &mut String) {
    let a = v.abs();
    if v == 0.0 || (1e-4..1e15).contains(&a) || !v.is_finite() {
        let _ = write!(out, "{v}");
    } else {
        let _ = write!(out, "{v:e}");
    }
}

impl CsvField for f64 {
    fn write_field(&self, out: &mut String) {
        format_f64(*self, out);
    }
}
impl CsvField for f32 {
    fn write_field(&self, out: &mut String) {
        format_f64(f64::from(*self), out);
    }
}
macro_rules! int_field {
    ($($t:ty),*) => {$(
        impl CsvField for $t {
            fn write_field(&self, out: &mut String) {
                let _ = write!(out, "{self}");
            }
        }
    )*};
}
int_field!(u8, u16, u32, u64, usize, i8, i16, i32, i64, isize, bool);

impl CsvField for str {
    fn write_field(&self, out: &mut String) {
        if self.contains([',', '"', '\n', '\r']) {
            out.push('"');
            out.push_str(&self.replace('"', "\"\""));
            out.push('"');
        } else {
            out.push_str(self);
        }
    }
}
impl CsvField for &str {
    fn write_field(&self, out: &mut String) {
        (**self).write_field(out);
    }
}
impl CsvField for String {
    fn write_field(&self, out: &mut String) {
        self.as_str().write_field(out);
    }
}
/// `None` is an empty field.
impl<T: CsvField> CsvField for Option<T> {
    fn write_field(&self, out: &mut String) {
        if let Some(v) = self {
            v.write_field(out);
        }
    }
}

/// A CSV file with a fixed header. Rows are buffered by [`CsvSink::row`] and written by
/// [`CsvSink::flush`] (call it after each output batch); dropping the sink flushes too.
pub struct CsvSink {
    path: PathBuf,
    file: File,
    columns: usize,
    buf: String,
    rows: u64,
}

impl CsvSink {
    /// Create (or truncate) `path` and write `header`.
    pub fn create(path: impl AsRef<Path>, header: &[&str]) -> Result<Self, OutputError> {
        let path = path.as_ref();
        let file = File::create(path).map_err(|e| OutputError::new(path, e))?;
        let mut sink = Self::with_file(path, file, header.len());
        for (k, h) in header.iter().enumerate() {
            if k > 0 {
                sink.buf.push(',');
            }
            h.write_field(&mut sink.buf);
        }
        sink.buf.push('\n');
        sink.flush()?;
        Ok(sink)
    }

    /// Open `path` to append rows, for a resumed run. The file's first line must be `header`;
    /// a missing or empty file is created with the header. A last line cut short by a kill is
    /// completed with a newline so new rows start on their own line.
    pub fn append(path: impl AsRef<Path>, header: &[&str]) -> Result<Self, OutputError> {
        let path = path.as_ref();
        let existing = match std::fs::read_to_string(path) {
            Ok(s) => s,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => String::new(),
            Err(e) => return Err(OutputError::new(path, e)),
        };
        if existing.is_empty() {
            return Self::create(path, header);
        }
        let first = existing.lines().next().unwrap_or("");
        let want = header.join(",");
        if first != want {
            return Err(OutputError::new(
                path,
                format!("cannot append: header is '{first}', expected '{want}'"),
            ));
        }
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(path)
            .map_err(|e| OutputError::new(path, e))?;
        let mut sink = Self::with_file(path, file, header.len());
        sink.rows = existing.lines().count().saturating_sub(1) as u64;
        if !existing.ends_with('\n') {
            sink.buf.push('\n');
        }
        Ok(sink)
    }

    fn with_file(path: &Path, file: File, columns: usize) -> Self {
        Self {
            path: path.to_path_buf(),
            file,
            columns,
            buf: String::new(),
            rows: 0,
        }
    }

    /// Buffer one row; it must have as many fields as the header.
    pub fn row(&mut self, fields: &[&dyn CsvField]) -> Result<(), OutputError> {
        if fields.len() != self.columns {
            return Err(OutputError::new(
                &self.path,
                format!(
                    "row has {} fields, the header has {}",
                    fields.len(),
                    self.columns
                ),
            ));
        }
        for (k, f) in fields.iter().enumerate() {
            if k > 0 {
                self.buf.push(',');
            }
            f.write_field(&mut self.buf);
        }
        self.buf.push('\n');
        self.rows += 1;
        Ok(())
    }

    /// Buffer one row of numbers.
    pub fn row_f64(&mut self, values: &[f64]) -> Result<(), OutputError> {
        if values.len() != self.columns {
            return Err(OutputError::new(
                &self.path,
                format!(
                    "row has {} fields, the header has {}",
                    values.len(),
                    self.columns
                ),
            ));
        }
        for (k, v) in values.iter().enumerate() {
            if k > 0 {
                self.buf.push(',');
            }
            format_f64(*v, &mut self.buf);
        }
        self.buf.push('\n');
        self.rows += 1;
        Ok(())
    }

    /// Write the buffered rows to the file and flush it.
    pub fn flush(&mut self) -> Result<(), OutputError> {
        if !self.buf.is_empty() {
            self.file
                .write_all(self.buf.as_bytes())
                .and_then(|_| self.file.flush())
                .map_err(|e| OutputError::new(&self.path, e))?;
            self.buf.clear();
        }
        Ok(())
    }

    /// Rows written so far (after the header, including rows of an appended file).
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for CsvSink {
    fn drop(&mut self) {
        let _ = self.flush();
    }
}

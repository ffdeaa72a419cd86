//! One error for every file wivi reads or writes (datasets, scenes, scenarios, models): one
//! sentence naming the file, the field and what is wrong, with the error underneath it (an
//! I/O, TOML, JSON or network error) kept as its [`std::error::Error::source`].

use std::error::Error;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A file that cannot be read, written or used, with the field at fault.
///
/// Its text is `FILE: FIELD: MESSAGE` (`FILE: MESSAGE` for the file as a whole). The message
/// describes the cause in words, so the sentence stands alone; the cause itself, when there
/// is one, is [`source`](Error::source) for code that needs it.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{}", self.sentence())]
pub struct FileError {
    /// The file at fault (or the directory, for a dataset as a whole; `<memory>` for a text
    /// parsed from a string).
    pub file: PathBuf,
    /// The field at fault, as a path into the file: `records[12].pose.x_m`,
    /// `walls[3].thickness_m`, `line 12`; empty for the file as a whole.
    pub field: String,
    /// What is wrong, as a phrase without a trailing full stop.
    pub message: String,
    /// The error underneath, when one caused this one.
    #[source]
    pub source: Option<Arc<dyn Error + Send + Sync + 'static>>,
}

impl FileError {
    /// An error at `field` of `file`.
    pub fn new(file: &Path, field: impl Into<String>, message: impl Into<String>) -> Self {
        FileError {
            file: file.to_path_buf(),
            field: field.into(),
            message: message.into(),
            source: None,
        }
    }

    /// An error about `file` as a whole (no field).
    pub fn about(file: &Path, message: impl Into<String>) -> Self {
        FileError::new(file, "", message)
    }

    /// This error, caused by `source`.
    pub fn with_source(mut self, source: impl Error + Send + Sync + 'static) -> Self {
        self.source = Some(Arc::new(source));
        self
    }

    /// The same error about another field (`field` of the caller's frame).
    pub fn at(mut self, field: impl Into<String>) -> Self {
        self.field = field.into();
        self
    }

    /// The sentence without its file: `field: message`, or the message alone when it is
    /// about the file as a whole (for a caller that names the place itself).
    pub fn without_file(&self) -> String {
        if self.field.is_empty() {
            self.message.clone()
        } else {
            format!("{}: {}", self.field, self.message)
        }
    }

    fn sentence(&self) -> String {
        format!("{}: {}", self.file.display(), self.without_file())
    }
}

/// Two errors are equal when they name the same file, field and message (the causes
/// underneath are not compared: I/O errors have no equality).
impl PartialEq for FileError {
    fn eq(&self, other: &Self) -> bool {
        (&self.file, &self.field, &self.message) == (&other.file, &other.field, &other.message)
    }
}

/// A dataset that cannot be read or written.
pub type DatasetError = FileError;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sentence_names_file_and_field_and_the_cause_is_kept() {
        let e = FileError::new(Path::new("d/records.json"), "records[2].cell", "is missing");
        assert_eq!(e.to_string(), "d/records.json: records[2].cell: is missing");
        assert_eq!(e.without_file(), "records[2].cell: is missing");
        assert!(e.source().is_none());
        let io = std::io::Error::new(std::io::ErrorKind::NotFound, "gone");
        let e = FileError::new(Path::new("m.json"), "", "cannot be read (gone)").with_source(io);
        assert_eq!(e.to_string(), "m.json: cannot be read (gone)");
        assert_eq!(e.without_file(), "cannot be read (gone)");
        assert_eq!(e.source().map(|s| s.to_string()).as_deref(), Some("gone"));
        assert_eq!(
            e,
            FileError::new(Path::new("m.json"), "", "cannot be read (gone)")
        );
    }
}

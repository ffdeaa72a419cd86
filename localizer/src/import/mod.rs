//! Importers of recorded data into the dataset format.

pub mod uji;

use std::path::Path;

/// Source data that cannot be imported: wivi's one file error ([`wivi_dataset::FileError`]),
/// its field the line at fault (`line 12`) or empty for the file as a whole.
pub type ImportError = wivi_dataset::FileError;

/// An error in `file` at `line` (1-based; `None` for the file as a whole).
pub fn import_error(file: &Path, line: Option<usize>, message: impl Into<String>) -> ImportError {
    let field = line.map(|l| format!("line {l}")).unwrap_or_default();
    ImportError::new(file, field, message)
}

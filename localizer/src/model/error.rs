//! Errors of model directories and of using a model on a dataset: wivi's one file error
//! ([`wivi_dataset::FileError`]), naming the model's `model.json` or weights, or a dataset's
//! file, the field and what is wrong.

use std::path::Path;

/// A model that cannot be read, written or used, with the file and field at fault.
pub type ModelError = wivi_dataset::FileError;

/// A failure of the network computation itself (candle) on `file`, with candle's error as
/// its cause.
pub fn net_failure(file: &Path, e: candle_core::Error) -> ModelError {
    ModelError::new(file, "", format!("network computation failed ({e})")).with_source(e)
}

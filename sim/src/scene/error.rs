//! Errors of scene files: wivi's one file error ([`wivi_dataset::FileError`]), naming the
//! file, the field and what is wrong; and the sentence for a TOML error, shared with
//! scenario files.

use std::path::Path;

/// A scene that cannot be used, with the file (`<memory>` for a scene parsed from a string)
/// and the field at fault, as a path into the file: `walls[3].thickness_m`; or `line 12`.
pub type SceneError = wivi_dataset::FileError;

/// A TOML error of `path` (whose text is `text`) as one sentence naming its line, with the
/// TOML error as its cause.
pub(crate) fn toml_error(path: &Path, text: &str, e: &toml::de::Error) -> SceneError {
    let field = match e.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            format!("line {}", before.matches('\n').count() + 1)
        }
        None => String::new(),
    };
    let message = e.message().trim().trim_end_matches('.').replace('\n', " ");
    SceneError::new(path, field, message).with_source(e.clone())
}

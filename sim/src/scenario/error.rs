//! Errors of scenario files: wivi's one file error ([`wivi_dataset::FileError`]), naming the
//! file, the field and what is wrong.

/// A scenario that cannot be used, with the file and the field at fault, as a path into the
/// file: `days[1].changes.aps[2].move.to`; or `line 12`.
pub type ScenarioError = wivi_dataset::FileError;

//! The localizer's output directories (models and evaluations) on top of the dataset crate's
//! rules of where a command may write ([`wivi_dataset::out_dir`], re-exported here; the
//! evaluation kind is [`crate::evaluation`]'s).

pub use crate::evaluation::EVALUATION;
pub use wivi_dataset::out_dir::*;

/// A model: `model.json` once trained, `.partial/plan.json` while training.
pub const MODEL: OutputKind = OutputKind {
    name: "model",
    is_own: |d| d.join("model.json").is_file() || d.join(".partial/plan.json").is_file(),
    writes: &[
        "model.json",
        "f_w.safetensors",
        "f_v.safetensors",
        "f_wv.safetensors",
        ".partial/plan.json",
    ],
};

#[cfg(test)]
mod tests {
    use super::*;
    use std::fs;

    #[test]
    fn model_and_evaluation_directories_are_recognised_by_their_marks() {
        let tmp = tempfile::tempdir().unwrap();
        let d = tmp.path();
        fs::create_dir_all(d.join("mine")).unwrap();
        fs::write(d.join("mine/notes.txt"), b"x").unwrap();
        let e = check_out_dir(&d.join("mine"), &MODEL).unwrap_err();
        assert!(
            e.contains("neither empty nor a wivi model (it holds notes.txt)"),
            "{e}"
        );
        // Wivi's own, with a mark.
        fs::write(d.join("mine/model.json"), b"{}").unwrap();
        assert_eq!(check_out_dir(&d.join("mine"), &MODEL), Ok(()));
        // A metrics.json that is not wivi's is not an evaluation of wivi's.
        fs::write(d.join("mine/metrics.json"), b"{\"accuracy\": 1}").unwrap();
        let e = check_out_dir(&d.join("mine"), &EVALUATION).unwrap_err();
        assert!(e.contains("would replace its metrics.json"), "{e}");
    }
}

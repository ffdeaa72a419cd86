//! Where a command may write: a directory that does not exist yet, one that is empty, or one
//! that already holds wivi's own output of the same kind (finished or interrupted, recognised
//! by the file wivi writes there first), and never one that overlaps the command's input. So
//! that `--out` pointed at a directory of the user's cannot replace a `records.json`, a
//! `metrics.json` or an `f_w.safetensors` that happens to bear wivi's name.
//!
//! "Empty" allows empty directories and the temporaries of [`crate::io::write_atomic`]: what
//! a run killed before its first mark leaves, so that such a run starts again.

use std::fs;
use std::path::{Component, Path, PathBuf};

/// A kind of output directory: how wivi recognises its own, and the files it writes there.
#[derive(Debug, Clone, Copy)]
pub struct OutputKind {
    /// What the directory holds, in words: `dataset`, `model`.
    pub name: &'static str,
    /// Whether a directory holds wivi's output of this kind (finished or interrupted).
    pub is_own: fn(&Path) -> bool,
    /// Files this kind writes, relative to the directory: a refusal names the first present.
    pub writes: &'static [&'static str],
}

/// A dataset: `manifest.json` once finished, `.partial/manifest.json` while being written
/// (both written by [`crate::DatasetWriter`] before anything else of theirs).
pub const DATASET: OutputKind = OutputKind {
    name: "dataset",
    is_own: |d| d.join("manifest.json").is_file() || d.join(".partial/manifest.json").is_file(),
    writes: &[
        "manifest.json",
        "records.json",
        "scenario.toml",
        "scene.toml",
        "rssi/000000.i16",
        "images/000000.png",
        ".partial/manifest.json",
    ],
};

/// Refuses `dir` as the output of `kind` unless it does not exist, is empty, or holds wivi's
/// own output of that kind. The error is a phrase to follow `DIR: `, naming the file that
/// writing there would replace (or the first foreign one).
pub fn check_out_dir(dir: &Path, kind: &OutputKind) -> Result<(), String> {
    let meta = match fs::metadata(dir) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(format!("cannot be examined ({e})")),
    };
    if !meta.is_dir() {
        return Err(format!(
            "is a file, not a directory; choose a new or empty directory for the {}",
            kind.name
        ));
    }
    if (kind.is_own)(dir) {
        return Ok(());
    }
    let Some(foreign) = first_file(dir) else {
        return Ok(());
    };
    match kind.writes.iter().find(|w| dir.join(w).exists()) {
        Some(w) => Err(format!(
            "is neither empty nor a wivi {}, and writing one there would replace its {w}; \
             choose a new or empty directory",
            kind.name
        )),
        None => Err(format!(
            "is neither empty nor a wivi {} (it holds {foreign}); choose a new or empty \
             directory",
            kind.name
        )),
    }
}

/// The first thing under `dir` (in name order, depth first) that is neither a directory nor
/// a temporary of [`crate::io::write_atomic`], relative to `dir`; `None` when it is empty.
pub fn first_file(dir: &Path) -> Option<String> {
    let mut entries: Vec<_> = fs::read_dir(dir).ok()?.flatten().collect();
    entries.sort_by_key(|e| e.file_name());
    for e in entries {
        let name = e.file_name().to_string_lossy().to_string();
        let is_dir = e.file_type().is_ok_and(|t| t.is_dir());
        if is_dir {
            if let Some(inner) = first_file(&e.path()) {
                return Some(format!("{name}/{inner}"));
            }
        } else if !crate::io::is_temporary(&name) {
            return Some(name);
        }
    }
    None
}

/// How `out` overlaps `input`: `"is"`, `"is inside"` or `"contains"`; `None` when they are
/// apart. Paths are compared made absolute, with links and `..` resolved as far as they exist.
pub fn overlap(out: &Path, input: &Path) -> Option<&'static str> {
    let (o, i) = (resolved(out), resolved(input));
    if o == i {
        Some("is")
    } else if o.starts_with(&i) {
        Some("is inside")
    } else if i.starts_with(&o) {
        Some("contains")
    } else {
        None
    }
}

/// Refuses an `out` that is, is inside or contains `input` (`what`: "the survey dataset"),
/// in one sentence naming both.
pub fn check_apart(out: &Path, input: &Path, what: &str) -> Result<(), String> {
    match overlap(out, input) {
        None => Ok(()),
        Some(how) => Err(format!(
            "--out {} {how} {what} {}: wivi does not write into its input; choose a directory \
             apart from it",
            out.display(),
            input.display()
        )),
    }
}

/// `p` made absolute and lexically normalised, then its longest existing ancestor
/// canonicalised (links resolved) with the rest appended.
fn resolved(p: &Path) -> PathBuf {
    let abs = if p.is_absolute() {
        p.to_path_buf()
    } else {
        std::env::current_dir().unwrap_or_default().join(p)
    };
    let mut norm = PathBuf::new();
    for c in abs.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                norm.pop();
            }
            other => norm.push(other),
        }
    }
    let mut head = norm.clone();
    let mut tail = Vec::new();
    loop {
        if let Ok(c) = fs::canonicalize(&head) {
            return tail.iter().rev().fold(c, |acc: PathBuf, n| acc.join(n));
        }
        match (head.file_name().map(|n| n.to_os_string()), head.parent()) {
            (Some(n), Some(parent)) => {
                tail.push(n);
                head = parent.to_path_buf();
            }
            _ => return norm,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn new_empty_and_own_directories_are_accepted_and_others_refused_naming_a_file() {
        let tmp = tempfile::tempdir().unwrap();
        let d = tmp.path();
        assert_eq!(check_out_dir(&d.join("new"), &DATASET), Ok(()));
        // What a run killed before its first mark leaves counts as empty.
        fs::create_dir_all(d.join("killed/.partial")).unwrap();
        fs::create_dir_all(d.join("killed/rssi")).unwrap();
        fs::write(d.join("killed/.partial/.manifest.json.tmp-12"), b"{").unwrap();
        assert_eq!(check_out_dir(&d.join("killed"), &DATASET), Ok(()));
        // The user's files bearing wivi's names.
        fs::create_dir_all(d.join("mine/rssi")).unwrap();
        fs::write(d.join("mine/rssi/000000.i16"), b"precious").unwrap();
        let e = check_out_dir(&d.join("mine"), &DATASET).unwrap_err();
        assert!(e.contains("would replace its rssi/000000.i16"), "{e}");
        fs::write(d.join("mine/notes.txt"), b"x").unwrap();
        fs::remove_file(d.join("mine/rssi/000000.i16")).unwrap();
        let e = check_out_dir(&d.join("mine"), &DATASET).unwrap_err();
        assert!(
            e.contains("neither empty nor a wivi dataset (it holds notes.txt)"),
            "{e}"
        );
        // Wivi's own, with a mark.
        fs::write(d.join("mine/manifest.json"), b"{}").unwrap();
        assert_eq!(check_out_dir(&d.join("mine"), &DATASET), Ok(()));
        fs::write(d.join("file"), b"x").unwrap();
        assert!(check_out_dir(&d.join("file"), &DATASET)
            .unwrap_err()
            .contains("is a file"));
    }

    #[test]
    fn an_output_equal_to_inside_or_around_its_input_is_refused() {
        let tmp = tempfile::tempdir().unwrap();
        let data = tmp.path().join("data");
        fs::create_dir_all(&data).unwrap();
        assert_eq!(overlap(&data, &data), Some("is"));
        assert_eq!(overlap(&data.join("../data/."), &data), Some("is"));
        assert_eq!(overlap(&data.join("model"), &data), Some("is inside"));
        assert_eq!(overlap(tmp.path(), &data), Some("contains"));
        assert_eq!(overlap(&tmp.path().join("dat"), &data), None);
        assert_eq!(overlap(&tmp.path().join("data2"), &data), None);
        let e = check_apart(&data, &data, "the survey dataset").unwrap_err();
        assert!(e.contains("is the survey dataset"), "{e}");
    }
}

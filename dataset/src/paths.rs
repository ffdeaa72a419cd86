//! Paths that a file names relative to its own directory (a dataset's `rssi_file`, a model's
//! weights `file`): they must stay inside that directory and name a regular file, so that a
//! hostile or careless file cannot make wivi read `/etc/passwd`, `/dev/zero` or a FIFO.

use std::fmt;
use std::fs;
use std::path::{Component, Path, PathBuf};

/// Why a relative path does not name a regular file inside its directory.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum NotInside {
    /// Empty, absolute, or with a `.`, `..`, root or drive component: it may leave the directory.
    Outside,
    /// Nothing of that name exists.
    Missing,
    /// A link that leads out of the directory.
    LinkOutside,
    /// Something other than a regular file: a directory, a FIFO, a device, a socket.
    NotRegular(&'static str),
    /// Its metadata cannot be read (the I/O error's text).
    Unreadable(String),
}

impl fmt::Display for NotInside {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NotInside::Outside => write!(f, "it is empty, absolute or steps out with \"..\""),
            NotInside::Missing => write!(f, "it does not exist"),
            NotInside::LinkOutside => write!(f, "it is a link that leads out of the directory"),
            NotInside::NotRegular(what) => write!(f, "it is {what}, not a regular file"),
            NotInside::Unreadable(e) => write!(f, "it cannot be examined: {e}"),
        }
    }
}

/// Whether `rel` is a relative path made only of plain names (`rssi/000012.i16`): not empty,
/// no root, drive, `.` or `..` component, so that joining it to a directory stays inside it.
pub fn stays_inside(rel: &str) -> bool {
    !rel.is_empty()
        && Path::new(rel)
            .components()
            .all(|c| matches!(c, Component::Normal(_)))
        // `components` drops a `.` in the middle (`a/./b`); refuse it anyway.
        && !rel.split('/').any(|part| part == "." || part == "..")
}

/// `dir/rel`, when `rel` [stays inside](stays_inside) `dir` and names a regular file there; a
/// link is followed and must end inside `dir` too. Examines metadata only, so that a FIFO or a
/// device is refused before anything opens it.
pub fn file_inside(dir: &Path, rel: &str) -> Result<PathBuf, NotInside> {
    if !stays_inside(rel) {
        return Err(NotInside::Outside);
    }
    let path = dir.join(rel);
    let link = fs::symlink_metadata(&path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => NotInside::Missing,
        _ => NotInside::Unreadable(e.to_string()),
    })?;
    if link.file_type().is_symlink() {
        let (Ok(target), Ok(root)) = (fs::canonicalize(&path), fs::canonicalize(dir)) else {
            return Err(NotInside::Missing);
        };
        if !target.starts_with(&root) {
            return Err(NotInside::LinkOutside);
        }
    }
    let meta = fs::metadata(&path).map_err(|e| NotInside::Unreadable(e.to_string()))?;
    if !meta.is_file() {
        return Err(NotInside::NotRegular(kind_of(&meta)));
    }
    Ok(path)
}

/// What a non-regular file is, in words.
pub fn kind_of(meta: &fs::Metadata) -> &'static str {
    if meta.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        let t = meta.file_type();
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_char_device() || t.is_block_device() {
            return "a device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "a special file"
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_plain_relative_names_stay_inside() {
        for ok in ["a.bin", "rssi/000012.i16", "images/x.png"] {
            assert!(stays_inside(ok), "{ok}");
        }
        for bad in [
            "",
            "/etc/passwd",
            "../x",
            "a/../../x",
            "./a",
            "a/./b",
            "a/..",
        ] {
            assert!(!stays_inside(bad), "{bad}");
        }
    }

    #[test]
    fn links_out_of_the_directory_and_special_files_are_refused() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("d");
        fs::create_dir_all(dir.join("sub")).unwrap();
        fs::write(dir.join("f"), b"x").unwrap();
        fs::write(tmp.path().join("secret"), b"x").unwrap();
        assert_eq!(file_inside(&dir, "f"), Ok(dir.join("f")));
        assert_eq!(file_inside(&dir, "g"), Err(NotInside::Missing));
        assert_eq!(
            file_inside(&dir, "sub"),
            Err(NotInside::NotRegular("a directory"))
        );
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(tmp.path().join("secret"), dir.join("out")).unwrap();
            std::os::unix::fs::symlink("f", dir.join("in")).unwrap();
            assert_eq!(file_inside(&dir, "out"), Err(NotInside::LinkOutside));
            assert_eq!(file_inside(&dir, "in"), Ok(dir.join("in")));
        }
    }
}

//! File writing that never leaves a half-written file behind.

use std::fs;
use std::io::Write;
use std::path::Path;

/// Writes `bytes` to `path` atomically: a temporary file beside it, synced, then renamed over.
/// A crash leaves either the old file or the new one, never a truncated one.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .ok_or_else(|| std::io::Error::other(format!("{} has no file name", path.display())))?;
    let tmp = dir.join(format!(
        ".{}.tmp-{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    {
        let mut f = fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
    }
    fs::rename(&tmp, path).inspect_err(|_| {
        let _ = fs::remove_file(&tmp);
    })
}

/// Whether `name` is a temporary file of [`write_atomic`] (`.NAME.tmp-PID`).
pub fn is_temporary(name: &str) -> bool {
    name.starts_with('.') && name.contains(".tmp-")
}

/// Removes the temporaries of [`write_atomic`] that a process killed mid-write left directly
/// in `dir`; what cannot be read or removed is left alone.
pub fn remove_stale_temporaries(dir: &Path) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        if is_temporary(&e.file_name().to_string_lossy()) {
            let _ = fs::remove_file(e.path());
        }
    }
}

/// Reads the text file `path` as [`std::fs::read_to_string`] does, but only a regular file
/// (after links) of at most `max_bytes`: `/dev/zero` would fill the memory and a FIFO hang,
/// so both are refused before they are opened. `Err` is the reason, to follow the path.
pub fn read_text(path: &Path, max_bytes: u64) -> Result<String, String> {
    use std::io::Read;
    let meta = fs::metadata(path).map_err(|e| format!("cannot read the file ({e})"))?;
    if !meta.is_file() {
        return Err(format!(
            "is {}, not a regular file",
            crate::paths::kind_of(&meta)
        ));
    }
    let mut text = String::new();
    fs::File::open(path)
        .and_then(|f| f.take(max_bytes + 1).read_to_string(&mut text))
        .map_err(|e| format!("cannot read the file ({e})"))?;
    if text.len() as u64 > max_bytes {
        return Err(format!(
            "is larger than {max_bytes} bytes, more than a file of its kind holds"
        ));
    }
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_replaces_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.json");
        write_atomic(&p, b"first").unwrap();
        write_atomic(&p, b"second").unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"second");
        let names: Vec<_> = fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
    }
}

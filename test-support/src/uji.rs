//! Where the tests find the UJI long-term WiFi data (`wivi_localizer::import::uji` reads
//! it): one setting, [`UJI_DIR_VAR`], or else its default place beside the repository,
//! `../shared/data/uji-longterm`. The data is not in the repository (it is the authors',
//! CC BY 4.0), so a clone without it skips these tests, saying so; a setting that names a
//! folder without the data fails them.

use std::ffi::OsString;
use std::io::Write;
use std::path::PathBuf;

/// The environment variable naming the UJI folder (the one holding `db/`).
pub const UJI_DIR_VAR: &str = "WIVI_UJI_DIR";

/// The setting's name before [`UJI_DIR_VAR`]: refused, so that it is not silently ignored.
const OLD_VAR: &str = "WIVI_UJI_ROOT";

/// The default UJI folder: `shared/data/uji-longterm` beside the repository root.
fn default_dir() -> PathBuf {
    let repo = crate::repo();
    repo.parent()
        .unwrap_or(&repo)
        .join("shared/data/uji-longterm")
}

/// The UJI folder: `$WIVI_UJI_DIR`, which must hold the data (a panic naming the setting
/// otherwise), or else the default folder where it holds the data, or `None`.
pub fn uji_dir() -> Option<PathBuf> {
    choose(
        std::env::var_os(UJI_DIR_VAR),
        std::env::var_os(OLD_VAR).is_some(),
        default_dir(),
    )
}

/// [`uji_dir`] given the setting, whether the old one is set, and the default folder.
fn choose(setting: Option<OsString>, old_set: bool, default: PathBuf) -> Option<PathBuf> {
    assert!(
        !old_set,
        "{OLD_VAR} is now called {UJI_DIR_VAR}: set that instead"
    );
    if let Some(dir) = setting {
        let dir = PathBuf::from(dir);
        assert!(
            dir.join("db").is_dir(),
            "{UJI_DIR_VAR} is {:?}, which holds no UJI long-term data (no db/ folder there)",
            dir.display().to_string()
        );
        return Some(dir);
    }
    default.join("db").is_dir().then_some(default)
}

/// [`uji_dir`], or `None` after a line on the process's standard error (not captured by the
/// test harness, so that a skip shows in every test log) naming `test`, the default folder
/// and the setting.
pub fn uji_dir_or_skip(test: &str) -> Option<PathBuf> {
    let dir = uji_dir();
    if dir.is_none() {
        let _ = writeln!(
            std::io::stderr(),
            "{test}: SKIPPED: no UJI long-term data at {} (set {UJI_DIR_VAR} to the folder \
             holding db/ to run it)",
            default_dir().display()
        );
    }
    dir
}

/// [`uji_dir`], which must be there: for the tests one runs by hand (`--ignored`), where a
/// skip would hide that nothing ran.
pub fn require_uji_dir() -> PathBuf {
    uji_dir().unwrap_or_else(|| {
        panic!(
            "no UJI long-term data at {}: set {UJI_DIR_VAR} to the folder holding db/",
            default_dir().display()
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::panic::catch_unwind;

    /// The panic message of `f`, which must panic.
    fn panic_of(f: impl FnOnce() -> Option<PathBuf> + std::panic::UnwindSafe) -> String {
        let e = catch_unwind(f).expect_err("no panic");
        e.downcast_ref::<String>().cloned().unwrap_or_default()
    }

    #[test]
    fn the_setting_must_hold_the_data_and_the_default_is_used_only_where_it_does() {
        let tmp = tempfile::tempdir().unwrap();
        let data = tmp.path().join("uji");
        std::fs::create_dir_all(data.join("db")).unwrap();
        let empty = tmp.path().join("empty");
        std::fs::create_dir(&empty).unwrap();
        let nowhere = tmp.path().join("nowhere");
        // Set: used when it holds db/, whatever the default.
        assert_eq!(
            choose(Some(data.clone().into()), false, nowhere.clone()),
            Some(data.clone())
        );
        // Set but without the data: a panic naming the setting and the folder.
        for bad in [&nowhere, &empty] {
            let (bad, default) = (bad.clone(), data.clone());
            let msg = panic_of(move || choose(Some(bad.into()), false, default));
            assert!(
                msg.starts_with("WIVI_UJI_DIR is \"") && msg.ends_with("no db/ folder there)"),
                "{msg}"
            );
        }
        // Not set: the default where it holds the data, else nothing.
        assert_eq!(choose(None, false, data.clone()), Some(data.clone()));
        assert_eq!(choose(None, false, empty.clone()), None);
        // The old name is refused, not ignored.
        let msg = panic_of(move || choose(None, true, data));
        assert_eq!(
            msg,
            "WIVI_UJI_ROOT is now called WIVI_UJI_DIR: set that instead"
        );
    }
}

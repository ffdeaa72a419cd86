//! Names that become directory names: a scenario's `name` (`runs/NAME-SEED`) and each day's
//! (`OUT/test/DAY`, `OUT/results/DAY`, a sweep's `DAY-…`). They must be plain file names, so
//! that no scenario makes wivi write outside the directory the user gave.

/// Longest name accepted, in characters.
pub const MAX_NAME_CHARS: usize = 100;

/// Whether `name` is a plain file name: 1 to [`MAX_NAME_CHARS`] ASCII letters, digits, `-`,
/// `_` and `.`, not starting with `.` (which also rules out `.` and `..`).
pub fn is_plain_name(name: &str) -> bool {
    !name.is_empty()
        && name.len() <= MAX_NAME_CHARS
        && !name.starts_with('.')
        && name
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || matches!(b, b'-' | b'_' | b'.'))
}

/// Why `name` cannot be a directory name, as a phrase for a [`super::ScenarioError`]; `None`
/// when it is a plain name.
pub fn name_problem(name: &str) -> Option<String> {
    if name.trim().is_empty() {
        return Some("must not be empty".into());
    }
    if is_plain_name(name) {
        return None;
    }
    if name.chars().count() > MAX_NAME_CHARS {
        return Some(format!(
            "is {} characters long, more than {MAX_NAME_CHARS} (it names a directory)",
            name.chars().count()
        ));
    }
    Some(format!(
        "{name:?} is not a plain name (letters, digits, \"-\", \"_\", \".\", not starting with \
         \".\"; it names a directory)"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_plain_file_names_pass() {
        for ok in [
            "quick",
            "day0-control",
            "three_months.v2",
            "D",
            &"a".repeat(100),
        ] {
            assert!(is_plain_name(ok), "{ok}");
        }
        let long = "a".repeat(101);
        for bad in [
            "", ".", "..", ".hidden", "../x", "/abs", "a/b", "a\\b", "a b", "é", "x\n", &long,
        ] {
            assert!(!is_plain_name(bad), "{bad:?}");
            assert!(name_problem(bad).is_some(), "{bad:?}");
        }
    }
}

//! What a run tells the person watching it, on stderr: one line per stage, progress bars.

use crate::progress::{RunBar, TrainBar};

/// Stage lines and progress bars, or silence.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Console {
    /// No lines and no bars.
    pub quiet: bool,
}

impl Console {
    /// One line about a stage.
    pub fn say(&self, line: impl AsRef<str>) {
        if !self.quiet {
            eprintln!("{}", line.as_ref());
        }
    }

    /// A bar over the records of a recording (`points`, `requests`).
    pub fn records(&self, what: &'static str) -> RunBar {
        RunBar::new(what, self.quiet)
    }

    /// Bars over the networks' epochs.
    pub fn training(&self) -> TrainBar {
        TrainBar::new(self.quiet)
    }
}

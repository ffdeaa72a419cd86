//! Progress bars for long runs (indicatif on stderr): records done, rate, time left; and the
//! line that sums up a finished run.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use wivi_sim::survey::{Progress, RunSummary};

/// A bar for a run of `what` (`points`, `requests`), drawn on stderr when it is a terminal.
pub struct RunBar {
    bar: ProgressBar,
    started: bool,
}

impl RunBar {
    /// A bar labelled `what`, hidden when `quiet`.
    pub fn new(what: &'static str, quiet: bool) -> RunBar {
        let bar = ProgressBar::with_draw_target(
            None,
            if quiet {
                ProgressDrawTarget::hidden()
            } else {
                ProgressDrawTarget::stderr()
            },
        );
        let style = ProgressStyle::with_template(&format!(
            "{{bar:40}} {{pos}}/{{len}} {what} · {{rate}} · {{eta}} left"
        ))
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .with_key(
            "rate",
            move |s: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                let _ = write!(w, "{:.1} {what}/s", s.per_sec());
            },
        );
        bar.set_style(style);
        RunBar {
            bar,
            started: false,
        }
    }

    /// Takes one progress report.
    pub fn update(&mut self, p: Progress) {
        if !self.started {
            self.bar.set_length(p.total as u64);
            // Records of an earlier run count as done but not into the rate.
            self.bar.set_position(p.resumed as u64);
            self.bar.reset_eta();
            self.started = true;
        }
        self.bar.set_position(p.done as u64);
    }

    /// Removes the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

/// A bar per network while the localizer trains: epochs done, the last validation accuracy.
pub struct TrainBar {
    bar: Option<ProgressBar>,
    quiet: bool,
}

impl TrainBar {
    /// A bar (none drawn when `quiet`).
    pub fn new(quiet: bool) -> TrainBar {
        TrainBar { bar: None, quiet }
    }

    /// Takes one training progress event.
    pub fn update(&mut self, p: &wivi_localizer::train::Progress) {
        use wivi_localizer::train::Progress as P;
        match p {
            P::Start { net, member, .. } => {
                let net = net.member_name(*member);
                let bar = ProgressBar::with_draw_target(
                    None,
                    if self.quiet {
                        ProgressDrawTarget::hidden()
                    } else {
                        ProgressDrawTarget::stderr()
                    },
                );
                let style = ProgressStyle::with_template(&format!(
                    "{net:<5} {{bar:40}} epoch {{pos}}/{{len}} · {{msg}} · {{elapsed}}"
                ))
                .unwrap_or_else(|_| ProgressStyle::default_bar());
                bar.set_style(style);
                self.bar = Some(bar);
            }
            P::Epoch(e) => {
                if let Some(bar) = &self.bar {
                    bar.set_length(e.epochs as u64);
                    bar.set_position(e.epoch as u64);
                    bar.set_message(match e.val_accuracy {
                        Some(a) => format!(
                            "val acc {:.1}% · {:.0} samples/s",
                            100.0 * a,
                            e.samples_per_s
                        ),
                        None => format!("{:.0} samples/s", e.samples_per_s),
                    });
                }
            }
            P::Done {
                net,
                member,
                result,
                resumed,
            } => {
                if let Some(bar) = self.bar.take() {
                    bar.finish_and_clear();
                }
                if !self.quiet {
                    let val = result
                        .val_accuracy
                        .map_or(String::new(), |a| format!(", val acc {:.1}%", 100.0 * a));
                    let how = if *resumed {
                        " (from the interrupted run)"
                    } else {
                        ""
                    };
                    eprintln!(
                        "  {}: kept {} of {}{val}{how}",
                        net.member_name(*member),
                        result.kept(),
                        result.epochs_run
                    );
                }
            }
        }
    }
}

/// One line about a finished run.
pub fn describe(out: &std::path::Path, s: &RunSummary) -> String {
    let resumed = if s.resumed > 0 {
        format!(" ({} resumed from an earlier run)", s.resumed)
    } else {
        String::new()
    };
    format!(
        "{}: {:?} dataset of day \"{}\", {} records{resumed}, K = {}; the robot drove {:.0} m in {:.2} h",
        out.display(),
        s.kind,
        s.day,
        s.records,
        s.k,
        s.driven_m,
        s.robot_time_s / 3600.0
    )
}

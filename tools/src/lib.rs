//! The library behind the `wivi` command: one module per subcommand, callable from tests.

pub mod aliasing;
pub mod bench;
pub mod cmd;
pub mod evaluate;
pub mod experiment;
pub mod explain;
pub mod plot;
pub mod progress;
pub mod report;
pub mod ros2;
pub mod sweep;
pub mod threads;
pub mod training_table;

/// Does what Unix tools do when the reader of their output goes away (`wivi dataset check D
/// | head -1`): end quietly, killed by SIGPIPE, instead of the Rust runtime's ignored signal
/// and a panic ("failed printing to stdout") on the next print. Call it first thing in
/// `main`, before any thread exists.
pub fn end_on_closed_stdout() {
    #[cfg(unix)]
    // SAFETY: SIG_DFL is a valid disposition, set before other threads could race on it.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

/// An error and its causes as one sentence: `outer: inner: innermost`, without repeats.
pub fn one_sentence(e: &anyhow::Error) -> String {
    let mut parts: Vec<String> = Vec::new();
    for cause in e.chain() {
        let s = cause.to_string();
        if !parts.iter().any(|p| p.contains(&s)) {
            parts.push(s);
        }
    }
    parts.join(": ")
}

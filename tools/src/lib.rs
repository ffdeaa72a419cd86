//! The library behind the `wivi` command: one module per subcommand, callable from tests.

pub mod aliasing;
pub mod bench;
pub mod cmd;
pub mod experiment;
pub mod plot;
pub mod progress;
pub mod report;
pub mod sweep;
pub mod threads;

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

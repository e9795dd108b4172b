//! Progress bars on stderr (indicatif), hidden with `--quiet` or when stderr is not a terminal.

use crate::Global;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;

/// A bar of `len` steps labelled `what`, showing rate and ETA; hidden when quiet or not a terminal.
pub fn bar(global: Global, len: u64, what: &str) -> ProgressBar {
    let pb = ProgressBar::new(len);
    if global.quiet || !std::io::stderr().is_terminal() {
        pb.set_draw_target(ProgressDrawTarget::hidden());
    }
    pb.set_style(
        ProgressStyle::with_template(
            "{msg} [{elapsed_precise}] {wide_bar} {pos}/{len} ({per_sec}, ETA {eta})",
        )
        .expect("static template"),
    );
    pb.set_message(what.to_string());
    pb
}

/// Progress of a job that is usually quick: nothing during its first second, then an indicatif
/// bar on a terminal, or a plain line `what: done/total` at most every 5 s on other stderr;
/// nothing at all with `--quiet`.
pub struct Delayed {
    global: Global,
    what: String,
    start: std::time::Instant,
    bar: Option<ProgressBar>,
    last_line: Option<std::time::Instant>,
}

impl Delayed {
    /// Starts the clock for a job labelled `what`.
    pub fn new(global: Global, what: &str) -> Self {
        Delayed {
            global,
            what: what.to_string(),
            start: std::time::Instant::now(),
            bar: None,
            last_line: None,
        }
    }

    /// Reports `done` of `total` steps.
    pub fn update(&mut self, done: usize, total: usize) {
        if self.global.quiet || self.start.elapsed().as_secs_f64() < 1.0 {
            return;
        }
        if std::io::stderr().is_terminal() {
            let pb = self
                .bar
                .get_or_insert_with(|| bar(self.global, total as u64, &self.what));
            pb.set_length(total as u64);
            pb.set_position(done as u64);
        } else if self
            .last_line
            .is_none_or(|t| t.elapsed().as_secs_f64() >= 5.0)
            || done == total
        {
            if self.last_line.is_some() || done < total {
                eprintln!("{}: {done}/{total}", self.what);
            }
            self.last_line = Some(std::time::Instant::now());
        }
    }
}

impl Drop for Delayed {
    fn drop(&mut self) {
        if let Some(pb) = &self.bar {
            pb.finish_and_clear();
        }
    }
}

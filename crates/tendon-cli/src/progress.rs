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

//! Ctrl-C (SIGINT) during a long command: the first one sets a flag that the command polls (it
//! stops at its next step and finishes its files); a second one exits at once with
//! [`EXIT_INTERRUPTED`], writing nothing more and removing the files in the making that it was
//! told of (a log streamed under a temporary name).
//!
//! The signal is watched with tokio's signal handling on a thread of its own: tokio (with its
//! `signal` feature) is already in the build as the Foxglove SDK's runtime, so this adds no crate.

use crate::failure::{CliError, EXIT_INTERRUPTED};
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// Starts watching for Ctrl-C and returns the flag the first one sets; a second one removes
/// `unfinished` (files that may be half written) and exits. The handler is in place when this
/// returns (from then on Ctrl-C no longer kills the process at once).
pub fn watch(unfinished: Vec<PathBuf>) -> Result<Arc<AtomicBool>, CliError> {
    let flag = Arc::new(AtomicBool::new(false));
    let seen = flag.clone();
    let (ready, installed) = std::sync::mpsc::sync_channel::<Result<(), String>>(1);
    std::thread::Builder::new()
        .name("tendon-sigint".into())
        .spawn(move || {
            let rt = match tokio::runtime::Builder::new_current_thread()
                .enable_io()
                .build()
            {
                Ok(rt) => rt,
                Err(e) => {
                    let _ = ready.send(Err(e.to_string()));
                    return;
                }
            };
            rt.block_on(async move {
                #[cfg(unix)]
                let signal =
                    tokio::signal::unix::signal(tokio::signal::unix::SignalKind::interrupt());
                #[cfg(windows)]
                let signal = tokio::signal::windows::ctrl_c();
                let mut signal = match signal {
                    Ok(s) => s,
                    Err(e) => {
                        let _ = ready.send(Err(e.to_string()));
                        return;
                    }
                };
                let _ = ready.send(Ok(()));
                while signal.recv().await.is_some() {
                    if seen.swap(true, Ordering::SeqCst) {
                        for p in &unfinished {
                            let _ = std::fs::remove_file(p);
                        }
                        eprintln!("tendon: interrupted twice: stopped without finishing the files");
                        std::process::exit(EXIT_INTERRUPTED);
                    }
                }
            });
        })
        .map_err(|e| CliError::input(format!("cannot watch for Ctrl-C: {e}")))?;
    match installed.recv() {
        Ok(Ok(())) => Ok(flag),
        Ok(Err(e)) => Err(CliError::input(format!("cannot watch for Ctrl-C: {e}"))),
        Err(_) => Err(CliError::input("cannot watch for Ctrl-C")),
    }
}

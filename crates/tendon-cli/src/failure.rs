//! Mapping of library errors to a one-line message and an exit code.

use tendon_core::TendonError;

/// Exit status of a command stopped by Ctrl-C: 128 + SIGINT, the shell's convention.
pub const EXIT_INTERRUPTED: i32 = 130;

/// A failed command: the message for stderr and the process exit code.
#[derive(Debug)]
pub struct CliError {
    /// One line, without the `tendon:` prefix.
    pub message: String,
    /// Exit code (2 for bad input or a failed task).
    pub code: i32,
}

impl CliError {
    /// A usage or input problem (exit code 2).
    pub fn input(message: impl Into<String>) -> Self {
        CliError {
            message: message.into(),
            code: 2,
        }
    }

    /// The command was stopped by Ctrl-C (exit code [`EXIT_INTERRUPTED`]).
    pub fn interrupted(message: impl Into<String>) -> Self {
        CliError {
            message: message.into(),
            code: EXIT_INTERRUPTED,
        }
    }
}

/// A command-line usage error of clap as one line: its first paragraph (the message and, for
/// missing arguments, their names) joined, without clap's `error: `, followed by `(see --help)`.
pub fn usage(e: &clap::Error) -> String {
    let text = e.render().to_string();
    let first: Vec<&str> = text
        .lines()
        .map(str::trim)
        .take_while(|l| !l.is_empty())
        .collect();
    let first = first.join(" ");
    let first = first.strip_prefix("error: ").unwrap_or(&first);
    format!("{first} (see --help)")
}

impl From<TendonError> for CliError {
    fn from(e: TendonError) -> Self {
        CliError::input(e.to_string())
    }
}

impl From<std::io::Error> for CliError {
    fn from(e: std::io::Error) -> Self {
        CliError::input(e.to_string())
    }
}

impl From<serde_json::Error> for CliError {
    fn from(e: serde_json::Error) -> Self {
        CliError::input(format!("JSON: {e}"))
    }
}

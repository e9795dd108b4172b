//! `tendon check` (not yet implemented in this commit).

use crate::Global;
use crate::failure::CliError;

/// Arguments of `tendon check`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `tendon check`.
pub fn run(_args: &Args, _global: Global) -> Result<(), CliError> {
    Err(CliError::input("'check' is not implemented yet"))
}

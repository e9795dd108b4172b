//! `tendon enumerate` (not yet implemented in this commit).

use crate::Global;
use crate::failure::CliError;

/// Arguments of `tendon enumerate`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `tendon enumerate`.
pub fn run(_args: &Args, _global: Global) -> Result<(), CliError> {
    Err(CliError::input("'enumerate' is not implemented yet"))
}

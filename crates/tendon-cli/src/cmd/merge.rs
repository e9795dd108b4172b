//! `tendon merge` (not yet implemented in this commit).

use crate::Global;
use crate::failure::CliError;

/// Arguments of `tendon merge`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `tendon merge`.
pub fn run(_args: &Args, _global: Global) -> Result<(), CliError> {
    Err(CliError::input("'merge' is not implemented yet"))
}

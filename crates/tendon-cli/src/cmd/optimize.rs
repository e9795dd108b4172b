//! `tendon optimize` (not yet implemented in this commit).

use crate::Global;
use crate::failure::CliError;

/// Arguments of `tendon optimize`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `tendon optimize`.
pub fn run(_args: &Args, _global: Global) -> Result<(), CliError> {
    Err(CliError::input("'optimize' is not implemented yet"))
}

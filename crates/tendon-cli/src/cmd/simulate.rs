//! `tendon simulate` (not yet implemented in this commit).

use crate::Global;
use crate::failure::CliError;

/// Arguments of `tendon simulate`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `tendon simulate`.
pub fn run(_args: &Args, _global: Global) -> Result<(), CliError> {
    Err(CliError::input("'simulate' is not implemented yet"))
}

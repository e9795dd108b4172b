//! `tendon distribute` (not yet implemented in this commit).

use crate::Global;
use crate::failure::CliError;

/// Arguments of `tendon distribute`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `tendon distribute`.
pub fn run(_args: &Args, _global: Global) -> Result<(), CliError> {
    Err(CliError::input("'distribute' is not implemented yet"))
}

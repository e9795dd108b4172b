//! `tendon canon` (not yet implemented in this commit).

use crate::Global;
use crate::failure::CliError;

/// Arguments of `tendon canon`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `tendon canon`.
pub fn run(_args: &Args, _global: Global) -> Result<(), CliError> {
    Err(CliError::input("'canon' is not implemented yet"))
}

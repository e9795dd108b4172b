//! `tendon info` (not yet implemented in this commit).

use crate::Global;
use crate::failure::CliError;

/// Arguments of `tendon info`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `tendon info`.
pub fn run(_args: &Args, _global: Global) -> Result<(), CliError> {
    Err(CliError::input("'info' is not implemented yet"))
}

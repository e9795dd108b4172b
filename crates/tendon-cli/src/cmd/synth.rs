//! `tendon synth` (not yet implemented in this commit).

use crate::Global;
use crate::failure::CliError;

/// Arguments of `tendon synth`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `tendon synth`.
pub fn run(_args: &Args, _global: Global) -> Result<(), CliError> {
    Err(CliError::input("'synth' is not implemented yet"))
}

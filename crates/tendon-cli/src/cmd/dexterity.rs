//! `tendon dexterity` (not yet implemented in this commit).

use crate::Global;
use crate::failure::CliError;

/// Arguments of `tendon dexterity`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `tendon dexterity`.
pub fn run(_args: &Args, _global: Global) -> Result<(), CliError> {
    Err(CliError::input("'dexterity' is not implemented yet"))
}

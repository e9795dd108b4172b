//! `tendon canon FILE`: the canonical form of a normalized structure matrix (Ludvig Algorithm 3).
//!
//! JSON keys (`--json`): `canonical` (the canonical matrix, rows = tendons), `codes` (base-3 row
//! codes of `C = Aᵀ`, one per joint), `permutation` (canonical row p = input row `permutation[p]`,
//! 0-based) and `flips` (+1/-1 per joint, the sign applied to the input column).

use crate::Global;
use crate::failure::CliError;
use crate::output::print_json;
use tendon_core::canonical;
use tendon_core::matrix::read_path;

/// Arguments of `tendon canon`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Structure matrix file (JSON or text form); `-` reads stdin.
    pub file: String,
    /// Print a JSON object instead of the readable form.
    #[arg(long)]
    pub json: bool,
}

/// Runs `tendon canon`.
pub fn run(args: &Args, _global: Global) -> Result<(), CliError> {
    let source = if args.file == "-" {
        "<stdin>"
    } else {
        args.file.as_str()
    };
    let a = read_path(&args.file)?.to_normalized_named(source)?;
    let c = canonical::canonical(&a)?;
    if args.json {
        return print_json(&c);
    }
    println!("canonical form (rows = tendons, columns = joints):");
    for row in c.canonical.to_rows() {
        let cells: Vec<String> = row.iter().map(|e| format!("{e:>2}")).collect();
        println!("  [{}]", cells.join(" "));
    }
    println!(
        "codes of C = A^T (base 3, joint 1 first): {}",
        c.codes.join(" ")
    );
    println!(
        "permutation (canonical row p = input row): {:?}",
        c.permutation
    );
    println!("joint flips: {:?}", c.flips);
    Ok(())
}

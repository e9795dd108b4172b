//! `tendon merge FILES...`: combines the outputs of `tendon enumerate --shard I/K` runs.
//!
//! Counts files (`--count --json` of every shard 0/K..K-1/K, each once) are added up and printed as
//! the counts of the whole job. JSON-lines files of classes are put back in the order of the
//! unsharded run (by work unit) and printed as JSON lines; a class found twice is an error.

use crate::Global;
use crate::failure::CliError;
use crate::output::print_json;
use std::io::{BufWriter, Write};
use tendon_synth::enumerate::{self, ClassRecord, Counts};

/// Arguments of `tendon merge`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Shard outputs: all counts (JSON) or all class streams (JSON lines).
    #[arg(required = true)]
    pub files: Vec<String>,
    /// Accepted like on every other command: the output is JSON (counts) or JSON lines (classes)
    /// in any case.
    #[arg(long)]
    pub json: bool,
}

fn read(path: &str) -> Result<String, CliError> {
    std::fs::read_to_string(path).map_err(|e| CliError::input(format!("{path}: {e}")))
}

/// Runs `tendon merge`.
pub fn run(args: &Args, _global: Global) -> Result<(), CliError> {
    let texts = args
        .files
        .iter()
        .map(|p| read(p).map(|t| (p, t)))
        .collect::<Result<Vec<_>, _>>()?;
    let counts: Vec<Option<Counts>> = texts
        .iter()
        .map(|(_, t)| serde_json::from_str::<Counts>(t).ok())
        .collect();
    if counts.iter().all(Option::is_some) {
        let counts: Vec<Counts> = counts.into_iter().flatten().collect();
        return print_json(&enumerate::merge_counts(&counts)?);
    }
    let mut parts = Vec::with_capacity(texts.len());
    for (path, text) in &texts {
        let mut records = Vec::new();
        for (k, line) in text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty())
        {
            let r: ClassRecord = serde_json::from_str(line).map_err(|e| {
                CliError::input(format!(
                    "{path}:{}: not a class record of `tendon enumerate` (JSON lines) nor a counts file: {e}",
                    k + 1
                ))
            })?;
            records.push(r);
        }
        parts.push(records);
    }
    let merged = enumerate::merge_records(parts)?;
    let mut out = BufWriter::new(std::io::stdout().lock());
    for r in &merged {
        serde_json::to_writer(&mut out, r)?;
        writeln!(out)?;
    }
    out.flush()?;
    Ok(())
}

//! `tendon info --dof N [FILE]`: the number analysis of Ludvig 5.3, and the pulley counts of a
//! structure when FILE is given.

use crate::Global;
use crate::failure::CliError;
use crate::output::print_json;
use serde::Serialize;
use tendon_core::number::{self, NumberAnalysis, PulleyCounts};

/// Arguments of `tendon info`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Number of joints n (defaults to the columns of FILE when a file is given).
    #[arg(long)]
    dof: Option<usize>,
    /// A structure matrix (JSON or text; `-` reads stdin) whose pulley counts to report.
    file: Option<String>,
    /// Print JSON: {"analysis": {...}, "pulleys": {...} or null}.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct Report {
    analysis: NumberAnalysis,
    pulleys: Option<PulleyCounts>,
}

/// Runs `tendon info`.
pub fn run(args: &Args, _global: Global) -> Result<(), CliError> {
    let matrix = args
        .file
        .as_deref()
        .map(tendon_core::matrix::read_path)
        .transpose()?;
    let n = match (args.dof, &matrix) {
        (Some(n), Some(a)) if n != a.n() => {
            return Err(CliError::input(format!(
                "--dof {n} disagrees with the matrix, which has {} joints",
                a.n()
            )));
        }
        (Some(n), _) => n,
        (None, Some(a)) => a.n(),
        (None, None) => return Err(CliError::input("give --dof N or a matrix FILE")),
    };
    let report = Report {
        analysis: number::analyze(n)?,
        pulleys: matrix.as_ref().map(number::pulley_counts),
    };
    if args.json {
        return print_json(&report);
    }
    let a = &report.analysis;
    println!("Number analysis for n = {n} joints (Ludvig 5.3)");
    println!(
        "  tendons   m_min = n + 1 = {} (eq 33)   m_max = 3^n - 1 = {} (eq 36)",
        a.m_min, a.m_max
    );
    println!(
        "  pulleys   t_min = {} with degenerate pulleys (eq 37), {} without (eq 39)",
        a.pulleys_min, a.pulleys_min_nondegenerate
    );
    println!(
        "            t_max = {} with degenerate distal pulleys dropped (eq 40), {} without any (eq 41)",
        a.pulleys_max, a.pulleys_max_nondegenerate
    );
    println!("  candidate structures C(3^n - 1, m):");
    for (m, c) in &a.subsets {
        println!("    m = {m:>2}: {c}");
    }
    if let Some(p) = &report.pulleys {
        println!("Pulleys of the given structure (joint 1 = base):");
        println!(
            "  per joint            {:?}  total {}",
            p.per_joint, p.total
        );
        println!(
            "  per joint, no degen. {:?}  total {}",
            p.per_joint_nondegenerate, p.total_nondegenerate
        );
    }
    Ok(())
}

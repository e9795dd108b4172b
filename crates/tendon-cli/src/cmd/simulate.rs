//! `tendon simulate`: the three-finger hand of section VI (Gabiccini et al.), written as an MCAP
//! log for Foxglove, SVG plots and a JSON summary.
//!
//! JSON summary keys (see `tendon_sim::Summary`): `duration`, `control_steps`,
//! `dynamics_steps`, `tracking_rms_m` (after the first 0.5 s), `tracking_max_m` (same window),
//! `tracking_max_all_m`, `min_tension`, `max_sigma` (largest Table I value of the actual contact
//! forces and Table II value of the commanded tensions; negative when all hold),
//! `max_sigma_commanded`, `real_time_factor`, `wall_time_s`, `control_time_mean_us`,
//! `control_time_max_us`, `iterations_mean`, `converged_steps`, `iteration_cap_steps`,
//! `infeasible_steps`, `free_parameters`, `flexor_mean` (tendons 1, 3 of the last finger),
//! `antagonist_mean` (its tendons 2, 4, 6, 7, 8), `tendon5_mean`,
//! `max_penetration_m`, `reference_residual`, plus `out` and `plots` (the files written).
//! Wall-clock figures appear only here, never in the MCAP file, which is byte-identical for
//! identical inputs.

use crate::Global;
use crate::failure::CliError;
use crate::output::{print_json, write_file};
use crate::progress;
use std::path::PathBuf;
use tendon_sim::{self as sim, Hand, HandSpec, LogOptions, SimOptions};

/// Arguments of `tendon simulate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Hand description (TOML); the bundled default hand when absent.
    #[arg(long)]
    pub hand: Option<PathBuf>,
    /// Reference trajectory of the object (only `ellipse`).
    #[arg(long, default_value = "ellipse")]
    pub trajectory: String,
    /// Simulated time (s).
    #[arg(long, default_value_t = 3.0)]
    pub duration: f64,
    /// Output MCAP file.
    #[arg(long)]
    pub out: PathBuf,
    /// Directory for the SVG plots (created if missing).
    #[arg(long)]
    pub plots: Option<PathBuf>,
    /// Write `/tf` every N control steps.
    #[arg(long, default_value_t = 10)]
    pub viz_every: usize,
    /// Print the JSON summary on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Runs `tendon simulate`.
pub fn run(args: &Args, global: Global) -> Result<(), CliError> {
    if args.trajectory != "ellipse" {
        return Err(CliError::input(format!(
            "unknown trajectory '{}' (available: ellipse)",
            args.trajectory
        )));
    }
    if args.viz_every == 0 {
        return Err(CliError::input("--viz-every must be at least 1"));
    }
    let spec = match &args.hand {
        Some(p) => {
            let text = std::fs::read_to_string(p)
                .map_err(|e| CliError::input(format!("{}: {e}", p.display())))?;
            HandSpec::from_toml(&text, &p.display().to_string())?
        }
        None => HandSpec::default_hand(),
    };
    let hand = Hand::build(&spec)?;
    let steps = (args.duration * spec.control.rate_hz).round().max(0.0) as u64;
    let bar = progress::bar(global, steps, "control steps");
    let opts = SimOptions {
        duration: args.duration,
        ..SimOptions::default()
    };
    let res = sim::simulate_with_progress(&hand, &opts, &mut |done, _| {
        if done % 50 == 0 {
            bar.set_position(done as u64);
        }
    })?;
    bar.finish_and_clear();
    let bytes = sim::mcap_bytes(
        &res,
        &LogOptions {
            viz_every: args.viz_every,
        },
    )?;
    write_file(&args.out, &bytes)?;
    let mut written = Vec::new();
    if let Some(dir) = &args.plots {
        std::fs::create_dir_all(dir)
            .map_err(|e| CliError::input(format!("{}: {e}", dir.display())))?;
        for (name, svg) in sim::plot::plots(&res) {
            let path = dir.join(name);
            write_file(&path, svg.as_bytes())?;
            written.push(path.display().to_string());
        }
    }
    let s = &res.summary;
    if args.json {
        let mut v = serde_json::to_value(s)?;
        v["out"] = serde_json::json!(args.out.display().to_string());
        v["plots"] = serde_json::json!(written);
        print_json(&v)?;
    } else {
        println!(
            "{} control steps, tracking RMS {:.3} mm (after 0.5 s), max {:.3} mm, min tension {:.3} N, max sigma {:.3} N, real-time factor {:.1}; wrote {}",
            s.control_steps,
            1e3 * s.tracking_rms_m,
            1e3 * s.tracking_max_m,
            s.min_tension,
            s.max_sigma,
            s.real_time_factor,
            args.out.display()
        );
    }
    Ok(())
}

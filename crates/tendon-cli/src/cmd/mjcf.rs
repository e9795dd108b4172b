//! `tendon mjcf REPORT.json --design ID --out FILE.xml [--fixed]`: one design of a synthesis
//! report as a MuJoCo model (MJCF): the finger's bodies and hinge joints, one cylinder per
//! pulley, `<spatial>` tendons wrapping them (or `<fixed>` tendons with `coef = −a_ij` with
//! `--fixed`), one pull-only motor per tendon (`gear = −1`: a control f ≥ 0 pulls with f N) and
//! `tendonpos` / `actuatorfrc` sensors. With MuJoCo's tendon length L, `dL/dq = −A`, so
//! `τ = Aᵀ f` as everywhere in `tendon`. The file is written whole or not at all.

use crate::Global;
use crate::failure::CliError;
use crate::output::write_file;
use std::path::PathBuf;
use tendon_synth::mjcf::{MjcfDesign, TendonKind};

/// Arguments of `tendon mjcf`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The synthesis report (report.json of `tendon synth`).
    pub report: PathBuf,
    /// Id of the design to export (e.g. 3x4-1, the `id` column of report.md).
    #[arg(long)]
    pub design: String,
    /// Output MJCF file.
    #[arg(long)]
    pub out: PathBuf,
    /// Write `<fixed>` tendons (coef = −a_ij) instead of spatial tendons wrapping pulleys.
    #[arg(long)]
    pub fixed: bool,
}

/// Runs `tendon mjcf`.
pub fn run(args: &Args, global: Global) -> Result<(), CliError> {
    let source = args.report.display().to_string();
    let text = std::fs::read_to_string(&args.report)
        .map_err(|e| CliError::input(format!("{source}: {e}")))?;
    let design = MjcfDesign::from_report(&text, &source, &args.design)?;
    let kind = if args.fixed {
        TendonKind::Fixed
    } else {
        TendonKind::Spatial
    };
    let xml = design.to_xml(kind)?;
    write_file(&args.out, xml.as_bytes())?;
    if !global.quiet {
        eprintln!(
            "wrote {} ({}: {} {} tendons over {} joints)",
            args.out.display(),
            design.id,
            design.m(),
            if args.fixed { "fixed" } else { "spatial" },
            design.n()
        );
    }
    Ok(())
}

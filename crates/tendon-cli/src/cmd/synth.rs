//! `tendon synth [--config design.toml] [--out DIR] [--top K] [--json] [--mjcf [--fixed]]`:
//! Ludvig's Algorithm 4 on a design configuration (the bundled TUB-PC-like finger without
//! `--config`). Writes `report.json`, `report.md` and one SVG per top design into DIR (with
//! `--mjcf` also `design-K-ID.xml`, the MuJoCo model, beside each SVG), and prints a one-screen
//! summary (or, with `--json`, `{"out", "candidates", "filters", "designs": [top designs],
//! "files"}`).
//!
//! Before Step 5 (the radius optimization, the long part) one line on stderr estimates its work:
//! admissible structures × radius evaluations, configurations, the measured time of one evaluation
//! and the expected time; a synthesis estimated past 10 minutes is refused (exit 2) unless
//! `--force`. Progress: a bar on a terminal, otherwise a plain line at most every 10 s; nothing
//! with `--quiet`.

use crate::Global;
use crate::failure::CliError;
use crate::output::print_json;
use crate::progress::bar;
use indicatif::ProgressBar;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::Mutex;
use std::time::{Duration, Instant};
use tendon_synth::design::{DesignConfig, Progress, SynthReport, plan, report};
use tendon_synth::mjcf::{self, TendonKind};

/// Least time between two plain progress lines (stderr not a terminal).
const PLAIN_INTERVAL: Duration = Duration::from_secs(10);

/// Arguments of `tendon synth`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Design configuration (TOML, keys documented in examples/design.toml); default: the bundled
    /// three-joint finger with a 10 N fingertip-force task.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Output directory of report.json, report.md and the SVG schematics.
    #[arg(long, default_value = "synth-report")]
    pub out: PathBuf,
    /// Number of top designs drawn and listed, at least 1 (default: rank.top of the configuration).
    #[arg(long, value_parser = crate::values::at_least_one)]
    pub top: Option<u64>,
    /// Print the summary as JSON on stdout.
    #[arg(long)]
    pub json: bool,
    /// Also write each drawn design as a MuJoCo model, `design-K-ID.xml` beside its SVG (see
    /// `tendon mjcf`).
    #[arg(long)]
    pub mjcf: bool,
    /// With `--mjcf`: `<fixed>` tendons (coef = −a_ij) instead of spatial tendons.
    #[arg(long, requires = "mjcf")]
    pub fixed: bool,
    /// Print the bundled default configuration and exit.
    #[arg(long)]
    pub print_default: bool,
    /// Run even when the synthesis is estimated to take more than 10 minutes.
    #[arg(long)]
    pub force: bool,
}

/// Progress of a synthesis: an indicatif bar on a terminal, plain lines otherwise.
enum Bar {
    /// Not shown (`--quiet`).
    Hidden,
    /// A bar per stage (stderr is a terminal).
    Terminal(Global, Mutex<Option<ProgressBar>>),
    /// Plain lines on stderr, at most one per interval.
    Plain(Mutex<PlainLines<std::io::Stderr>>),
}

impl Bar {
    fn new(global: Global) -> Self {
        if global.quiet {
            Bar::Hidden
        } else if std::io::stderr().is_terminal() {
            Bar::Terminal(global, Mutex::new(None))
        } else {
            Bar::Plain(Mutex::new(PlainLines::new(
                std::io::stderr(),
                PLAIN_INTERVAL,
            )))
        }
    }

    fn finish(&self) {
        if let Bar::Terminal(_, b) = self
            && let Some(b) = b.lock().expect("progress lock").take()
        {
            b.finish_and_clear();
        }
    }
}

impl Progress for Bar {
    fn start(&self, stage: &str, total: u64) {
        match self {
            Bar::Hidden => {}
            Bar::Terminal(global, b) => {
                let mut b = b.lock().expect("progress lock");
                if let Some(old) = b.take() {
                    old.finish_and_clear();
                }
                *b = Some(bar(*global, total, stage));
            }
            Bar::Plain(p) => p.lock().expect("progress lock").start(stage, total),
        }
    }
    fn advance(&self, steps: u64) {
        match self {
            Bar::Hidden => {}
            Bar::Terminal(_, b) => {
                if let Some(b) = b.lock().expect("progress lock").as_ref() {
                    b.inc(steps);
                }
            }
            Bar::Plain(p) => p.lock().expect("progress lock").advance(steps),
        }
    }
}

/// Plain progress lines `synth: geometry 40/120 (33%), 12 s, about 24 s left` written to `out`,
/// at most one per `interval` (the first after one interval).
struct PlainLines<W: std::io::Write> {
    out: W,
    interval: Duration,
    stage: String,
    total: u64,
    done: u64,
    started: Instant,
    last: Instant,
}

impl<W: std::io::Write> PlainLines<W> {
    fn new(out: W, interval: Duration) -> Self {
        let now = Instant::now();
        PlainLines {
            out,
            interval,
            stage: String::new(),
            total: 0,
            done: 0,
            started: now,
            last: now,
        }
    }

    fn start(&mut self, stage: &str, total: u64) {
        self.stage = stage.to_string();
        self.total = total;
        self.done = 0;
        self.started = Instant::now();
    }

    fn advance(&mut self, steps: u64) {
        self.done += steps;
        if self.last.elapsed() < self.interval {
            return;
        }
        self.last = Instant::now();
        let elapsed = self.started.elapsed().as_secs_f64();
        let left = if self.done > 0 {
            format!(
                ", about {:.0} s left",
                elapsed * (self.total.saturating_sub(self.done)) as f64 / self.done as f64
            )
        } else {
            String::new()
        };
        // A failed write to stderr is no reason to stop the synthesis.
        let _ = writeln!(
            self.out,
            "synth: {} {}/{} ({:.0}%), {elapsed:.0} s{left}",
            self.stage,
            self.done,
            self.total,
            100.0 * self.done as f64 / self.total.max(1) as f64
        );
    }
}

/// Runs `tendon synth`.
pub fn run(args: &Args, global: Global) -> Result<(), CliError> {
    if args.print_default {
        print!("{}", tendon_synth::design::config::DEFAULT_TOML);
        return Ok(());
    }
    let cfg = match &args.config {
        Some(p) => DesignConfig::read_path(&p.display().to_string())?,
        None => DesignConfig::bundled(),
    };
    let top = args.top.map_or(cfg.rank.top, |t| t as usize);
    let kind = if args.fixed {
        TendonKind::Fixed
    } else {
        TendonKind::Spatial
    };
    if args.mjcf {
        mjcf::check_config(&cfg, kind)?;
    }
    let progress = Bar::new(global);
    let plan = plan(&cfg, &progress)?;
    progress.finish();
    if !global.quiet {
        eprintln!("tendon: {}", plan.estimate().summary());
    }
    plan.estimate().check(args.force)?;
    let mut result = plan.run(&progress)?;
    progress.finish();
    report::name_schematics(&mut result, top);
    let models = if args.mjcf {
        mjcf::drawn_designs(&result, kind)?
    } else {
        Vec::new()
    };
    let files = report::write(&mut result, &args.out, top, &models)?;
    if args.json {
        print_json(&serde_json::json!({
            "out": args.out.display().to_string(),
            "candidates": result.candidates,
            "filters": result.filters,
            "designs": result.designs.iter().take(top).collect::<Vec<_>>(),
            "files": files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>(),
        }))
    } else {
        print!("{}", summary(&result, top, &args.out));
        Ok(())
    }
}

/// The one-screen summary: counts after each filter and the top designs.
fn summary(r: &SynthReport, top: usize, out: &std::path::Path) -> String {
    let n = r.config.n();
    let mut s = format!(
        "Algorithm 4, n = {n}: {} candidate structures\n",
        r.candidates
    );
    for st in &r.filters {
        let per: Vec<String> = st
            .passed_by_tendons
            .iter()
            .map(|(m, c)| format!("{n}x{m}: {c}"))
            .collect();
        s += &format!(
            "  {:<16} {:>6}  {}{}\n",
            st.name,
            st.passed,
            per.join(", "),
            if st.enabled { "" } else { "  (off)" }
        );
    }
    s += &format!(
        "{} admissible designs; top {}:\n  rank id        peak N  sum N  modul.  radii pulleys  radii (mm per tendon)\n",
        r.designs.len(),
        top.min(r.designs.len())
    );
    for d in r.designs.iter().take(top) {
        let radii: Vec<String> = d
            .radii
            .iter()
            .map(|row| {
                row.iter()
                    .map(|x| format!("{}", (x * 1e4).round() / 10.0))
                    .collect::<Vec<_>>()
                    .join("/")
            })
            .collect();
        s += &format!(
            "  {:>4} {:<9} {:>6.1} {:>6.1}  {:>5.2}  {:>5} {:>7}  {}{}\n",
            d.rank,
            d.id,
            d.peak_force,
            d.total_force,
            d.modularity,
            d.distinct_radii,
            d.pulleys,
            radii.join(" "),
            if d.within_limit {
                ""
            } else {
                "  (over the force limit)"
            }
        );
    }
    s += &format!("report: {}\n", out.join("report.md").display());
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_lines_are_throttled_and_say_the_stage() {
        let mut quiet = PlainLines::new(Vec::new(), Duration::from_secs(3600));
        quiet.start("geometry", 10);
        for _ in 0..10 {
            quiet.advance(1);
        }
        assert!(quiet.out.is_empty(), "no line within the interval");
        let mut every = PlainLines::new(Vec::new(), Duration::ZERO);
        every.start("geometry", 4);
        every.advance(1);
        every.advance(1);
        let text = String::from_utf8(every.out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 2, "{text}");
        assert!(lines[1].starts_with("synth: geometry 2/4 (50%)"), "{text}");
    }
}

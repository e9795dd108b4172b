//! The workspace job of `tendon workspace` (and the heat maps of `tendon.workspace`): a batch of
//! poses read from JSON lines ([`tendon_core::workspace::lines`]), analysed
//! ([`tendon_core::workspace::analyze_batch`]), its summary and heat maps written whole or not at
//! all. Every option (plot joints, metrics, the output directory) is checked by
//! [`WorkspaceJob::new`] before the analysis starts. The heat maps are the binned means of
//! [`tendon_core::workspace::bin_means`] drawn with [`crate::heatmap::HeatMap`].

use crate::atomic::{check_writable, write_atomic};
use crate::heatmap::HeatMap;
use std::path::{Path, PathBuf};
use tendon_core::error::{Result, TendonError};
use tendon_core::progress::Progress;
use tendon_core::workspace::{
    BatchFile, BatchReport, BinGrid, Metric, PlotSpec, analyze_batch, bin_means, resolve_joint,
};

/// The SVG heat map of `grid`: one cell per bin, a colour bar as legend; the title names the
/// metric. Empty bins take the colour of the smallest value.
pub fn heatmap_svg(grid: &BinGrid, title: &str, x_label: &str, y_label: &str) -> String {
    HeatMap {
        title: title.into(),
        x_label: x_label.into(),
        y_label: y_label.into(),
        x: grid.x_centres(),
        y: grid.y_centres(),
        values: grid.mean.clone(),
        log: false,
        marks: Vec::new(),
    }
    .to_svg()
}

/// The file name of a heat map, `heatmap_<metric>_<x>_<y>.svg` (`metric` as
/// [`Metric::label`] writes it); characters other than ASCII letters, digits and `._+-` become
/// `_`. Python's `python -m tendon.mujoco workspace` names its maps the same way.
pub fn heatmap_file_name(metric: &str, x: &str, y: &str) -> String {
    format!("heatmap_{metric}_{x}_{y}.svg")
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "._+-".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// The heat maps of a batch: `(file name, SVG)` per spec. `q` holds the poses' coordinates
/// (`q_dim` each, row-major), `names` the coordinates' names (labels and file names; `q[k]`
/// without), `joint_names` the joints' (for capacity labels), `bins` per axis.
pub fn heatmaps(
    report: &BatchReport,
    (q, q_dim): (&[f64], usize),
    names: Option<&[String]>,
    joint_names: Option<&[String]>,
    specs: &[PlotSpec],
    bins: (usize, usize),
) -> Result<Vec<(String, String)>> {
    let label = |c: usize| names.map_or(format!("q[{c}]"), |n| n[c].clone());
    specs
        .iter()
        .map(|s| {
            let values: Vec<f64> = report.poses.iter().map(|r| s.metric.value(r)).collect();
            let grid = bin_means(q, q_dim, &values, (s.x, s.y), bins, None)?;
            let metric = s.metric.label(joint_names);
            let (xl, yl) = (label(s.x), label(s.y));
            let title = format!(
                "{} over {xl}, {yl} (mean per bin, {} poses)",
                s.metric.title(joint_names),
                report.poses.len()
            );
            Ok((
                heatmap_file_name(&metric, &xl, &yl),
                heatmap_svg(&grid, &title, &xl, &yl),
            ))
        })
        .collect()
}

/// `tendon workspace`: a parsed batch, the heat maps to draw and where to write them.
#[derive(Debug)]
pub struct WorkspaceJob {
    file: BatchFile,
    specs: Vec<PlotSpec>,
    bins: (usize, usize),
    out: Option<PathBuf>,
    threads: Option<usize>,
}

impl WorkspaceJob {
    /// Checks a job before any work: `plots` are pairs of coordinates of "q" (names of
    /// `joint_names` when there is one per coordinate, or 0-based indices), `metrics` the
    /// [`Metric::parse`] texts drawn for each pair, `bins` per axis (≥ 1), `out` the directory
    /// of `summary.json` and the maps (needed with plots; made when the job succeeds),
    /// `threads` the workers (`None`: all cores). `source` names the input in messages.
    pub fn new(
        file: BatchFile,
        source: &str,
        plots: &[(String, String)],
        metrics: &[String],
        bins: usize,
        out: Option<&Path>,
        threads: Option<usize>,
    ) -> Result<WorkspaceJob> {
        let bad = |m: String| TendonError::InvalidArgument(m);
        if bins == 0 {
            return Err(bad("bins must be at least 1".into()));
        }
        if threads == Some(0) {
            return Err(bad("threads must be at least 1".into()));
        }
        let mut specs = Vec::new();
        if !plots.is_empty() {
            if out.is_none() {
                return Err(bad("plots are SVG files: give an output directory".into()));
            }
            if file.q.is_none() {
                return Err(bad(format!(
                    "{source}: plots need each pose's coordinates: the lines have no \"q\""
                )));
            }
            let names = file.joint_names.as_deref();
            let parsed = metrics
                .iter()
                .map(|m| Metric::parse(m, names, file.stack.n()))
                .collect::<Result<Vec<_>>>()?;
            if file.bounds.is_none()
                && let Some(m) = metrics.iter().find(|m| m.starts_with("capacity:"))
            {
                return Err(bad(format!(
                    "{source}: metric {m:?} needs force bounds: the lines have no \"f_max\""
                )));
            }
            let coordinates = file.coordinate_names();
            for (x, y) in plots {
                let x = resolve_joint(x.trim(), coordinates, file.q_dim)?;
                let y = resolve_joint(y.trim(), coordinates, file.q_dim)?;
                for &metric in &parsed {
                    specs.push(PlotSpec { x, y, metric });
                }
            }
        }
        if let Some(dir) = out {
            check_writable(dir, true)?;
        }
        Ok(WorkspaceJob {
            file,
            specs,
            bins: (bins, bins),
            out: out.map(Path::to_path_buf),
            threads,
        })
    }

    /// Analyses the batch (`progress`: one stage "poses"), then, with an output directory, makes
    /// it if absent and writes `summary.json` and the heat maps, each file whole. Returns the
    /// report.
    pub fn run(&self, progress: &dyn Progress) -> Result<BatchReport> {
        let options = self.file.options(self.threads);
        let report = analyze_batch(&self.file.stack, &options, progress)?;
        let maps = match &self.file.q {
            Some(q) => heatmaps(
                &report,
                (q, self.file.q_dim),
                self.file.coordinate_names(),
                self.file.joint_names.as_deref(),
                &self.specs,
                self.bins,
            )?,
            None => Vec::new(),
        };
        if let Some(dir) = &self.out {
            std::fs::create_dir_all(dir).map_err(|e| TendonError::Io {
                path: dir.display().to_string(),
                message: e.to_string(),
            })?;
            let summary = serde_json::to_string_pretty(&report.summary)
                .map_err(|e| TendonError::InvalidArgument(e.to_string()))?
                + "\n";
            write_atomic(&dir.join("summary.json"), summary.as_bytes())?;
            for (name, svg) in &maps {
                write_atomic(&dir.join(name), svg.as_bytes())?;
            }
        }
        Ok(report)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tendon_core::workspace::bin_means;

    #[test]
    fn one_cell_per_bin_and_a_legend() {
        let q: Vec<f64> = (0..12).flat_map(|k| [k as f64, (k % 3) as f64]).collect();
        let v: Vec<f64> = (0..12).map(f64::from).collect();
        let g = bin_means(&q, 2, &v, (0, 1), (4, 3), None).unwrap();
        let svg = heatmap_svg(&g, "t", "x", "y");
        // Background, 4 × 3 cells, the 50-step colour bar.
        assert_eq!(svg.matches("<rect").count(), 1 + 12 + 50);
        assert_eq!(
            heatmap_file_name("capacity+pip", "q 1", "q/2"),
            "heatmap_capacity+pip_q_1_q_2.svg"
        );
    }
}

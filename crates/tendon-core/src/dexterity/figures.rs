//! The dexterity figures: UF₁ and σ of the tendon crank against the crank angle (Fig. 2) and
//! `UD_g`, `UF_g` of the spherical mechanism over (l_b, l_p) on a log grid 0.1..10 (Figs. 5, 6).

use super::crank::crank_curve;
use super::global::{so3_samples, spherical_global};
use super::plot::HeatMap;
use super::spherical::Spherical;
use crate::error::Result;
use crate::plot::{LinePlot, Series};

/// Fig. 2: UF₁ (solid) and the singular value (dashed) of the crank over [−180°, 180°).
pub fn crank_svg(count: usize) -> Result<String> {
    let curve = crank_curve(count)?;
    Ok(LinePlot {
        title: "Tendon crank: UF1 and singular value vs crank angle".into(),
        x_label: "crank angle θ (deg)".into(),
        y_label: "UF1, σ".into(),
        series: vec![
            Series {
                name: "UF1".into(),
                points: curve.iter().map(|c| (c.theta_deg, c.uf1)).collect(),
                dashed: false,
            },
            Series {
                name: "σ".into(),
                points: curve.iter().map(|c| (c.theta_deg, c.sigma)).collect(),
                dashed: true,
            },
        ],
        from_zero: true,
        equal_axes: false,
    }
    .to_svg())
}

/// Values over a square grid, one row per l_p.
pub type Grid = Vec<Vec<f64>>;

/// `UD_g` and `UF_g` of the spherical mechanism over a log grid of (l_b, l_p) (Figs. 5, 6).
#[derive(Debug, Clone, PartialEq)]
pub struct GlobalGrid {
    /// The grid values of l_b (columns) and of l_p (rows), dimensionless link ratios.
    pub axis: Vec<f64>,
    /// `UD_g`, one row per l_p.
    pub ud: Grid,
    /// `UF_g`, one row per l_p.
    pub uf: Grid,
}

/// `UD_g` and `UF_g` on a `grid`×`grid` log grid of (l_b, l_p) in [0.1, 10], `drawn` rotations.
pub fn global_grid(grid: usize, drawn: usize) -> Result<GlobalGrid> {
    let rotations = so3_samples(drawn);
    let axis: Vec<f64> = (0..grid)
        .map(|k| 10f64.powf(-1.0 + 2.0 * k as f64 / (grid - 1).max(1) as f64))
        .collect();
    let mut ud = vec![vec![0.0; grid]; grid];
    let mut uf = vec![vec![0.0; grid]; grid];
    for (iy, &lp) in axis.iter().enumerate() {
        for (ix, &lb) in axis.iter().enumerate() {
            let g = spherical_global(&Spherical::new(lb, lp)?, &rotations, false)?;
            ud[iy][ix] = g.ud_g;
            uf[iy][ix] = g.uf_g;
        }
    }
    Ok(GlobalGrid { axis, ud, uf })
}

/// Figs. 5 and 6 as SVG heat maps, with the designs `marks` (l_b, l_p, label) circled.
pub fn global_svgs(
    axis: &[f64],
    ud: &[Vec<f64>],
    uf: &[Vec<f64>],
    marks: &[(f64, f64, String)],
) -> (String, String) {
    let map = |title: &str, values: &[Vec<f64>]| {
        HeatMap {
            title: title.into(),
            x_label: "l_b".into(),
            y_label: "l_p".into(),
            x: axis.to_vec(),
            y: axis.to_vec(),
            values: values.to_vec(),
            log: true,
            marks: marks.to_vec(),
        }
        .to_svg()
    };
    (
        map("Global unilateral dexterity UD_g (Fig. 5)", ud),
        map("Global unilateral force amplification UF_g (Fig. 6)", uf),
    )
}

//! Reproduction of Kurtz & Hayward Tables 1-3: Powell optimization of the spherical mechanism
//! for `UD_g` (two maxima A, B) and `UF_g` (maximum C), and `GUD_g` of the three designs.

use super::global::{GlobalMeasures, so3_samples, spherical_global};
use super::powell::powell;
use super::spherical::Spherical;
use crate::error::Result;
use nalgebra::Matrix3;
use serde::Serialize;

/// One optimized design with its measures, beside the paper's values.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignRow {
    /// Label: A, B (Table 1), C (Table 2).
    pub label: &'static str,
    /// Our `l_b`.
    pub lb: f64,
    /// Our `l_p`.
    pub lp: f64,
    /// Our measures at (l_b, l_p), with `GUD_g` (Table 3).
    pub measures: GlobalMeasures,
    /// The paper's (l_b, l_p, value of the optimized measure, GUD_g).
    pub paper: [f64; 4],
    /// Our measures at the paper's (l_b, l_p).
    pub at_paper: GlobalMeasures,
    /// Objective evaluations of Powell's method.
    pub evaluations: usize,
}

/// Tables 1-3.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Tables {
    /// Designs A, B (max UD_g) and C (max UF_g).
    pub rows: Vec<DesignRow>,
    /// Rotations drawn on SO(3) per evaluation.
    pub drawn: usize,
    /// `|UD_g(A) − UD_g(A inverted)|`: zero up to rounding by the inversion symmetry.
    pub inversion_residual: f64,
}

/// The paper's rows: (l_b, l_p, optimized value, GUD_g).
pub const PAPER: [(&str, [f64; 4]); 3] = [
    ("A", [1.024091, 1.100127, 0.284555, 29.740265]),
    ("B", [0.453248, 0.486915, 0.284555, 28.983616]),
    ("C", [1.163289, 1.297686, 0.368784, 27.327013]),
];

/// Maximizes `UD_g` (`uf = false`) or `UF_g` with Powell from `start`, over the log scale
/// `s = ln √(l_b l_p)` and log ratio `r = ln √(l_p/l_b)` (`l_b = e^(s−r)`, `l_p = e^(s+r)`): the
/// ratio fixes the workspace box (ψ limit) and the ridge of Fig. 5 runs along the scale, so
/// these initial directions let Powell follow the (non-smooth) ridge.
pub fn optimize(
    rotations: &[Matrix3<f64>],
    start: (f64, f64),
    uf: bool,
) -> Result<(Spherical, usize)> {
    let mut failure = None;
    let res = powell(
        |x| {
            let mech = Spherical {
                lb: (x[0] - x[1]).exp(),
                lp: (x[0] + x[1]).exp(),
            };
            match spherical_global(&mech, rotations, false) {
                Ok(g) => -(if uf { g.uf_g } else { g.ud_g }),
                Err(e) => {
                    failure = Some(e);
                    f64::INFINITY
                }
            }
        },
        &[
            0.5 * (start.0 * start.1).ln(),
            0.5 * (start.1 / start.0).ln(),
        ],
        0.2,
        1e-9,
        60,
    );
    if let Some(e) = failure {
        return Err(e);
    }
    Ok((
        Spherical::new((res.x[0] - res.x[1]).exp(), (res.x[0] + res.x[1]).exp())?,
        res.evaluations,
    ))
}

/// Reproduces Tables 1-3 with `drawn` super-Fibonacci rotations per evaluation.
pub fn tables(drawn: usize) -> Result<Tables> {
    let rotations = so3_samples(drawn);
    let (a, ea) = optimize(&rotations, (1.0, 1.0), false)?;
    let (b, eb) = optimize(&rotations, (0.5, 0.5), false)?;
    let (c, ec) = optimize(&rotations, (1.2, 1.2), true)?;
    let mut rows = Vec::new();
    for ((label, paper), (mech, evaluations)) in PAPER.iter().zip([(a, ea), (b, eb), (c, ec)]) {
        let paper_mech = Spherical::new(paper[0], paper[1])?;
        rows.push(DesignRow {
            label,
            lb: mech.lb,
            lp: mech.lp,
            measures: spherical_global(&mech, &rotations, true)?,
            paper: *paper,
            at_paper: spherical_global(&paper_mech, &rotations, true)?,
            evaluations,
        });
    }
    let inv = spherical_global(&a.inverted(), &rotations, false)?;
    Ok(Tables {
        inversion_residual: (inv.ud_g - rows[0].measures.ud_g).abs(),
        rows,
        drawn,
    })
}

/// The tables as markdown: ours beside the paper's, with residuals.
pub fn markdown(t: &Tables) -> String {
    let mut s = format!(
        "Spherical mechanism, {} rotations drawn on SO(3) (super-Fibonacci), l_d = 1.\n\n",
        t.drawn
    );
    s += "| design | l_b (ours) | l_p (ours) | l_b (paper) | l_p (paper) | measure | ours | paper | ours at paper's design | residual |\n";
    s += "|---|---|---|---|---|---|---|---|---|---|\n";
    for r in &t.rows {
        let (name, ours, at_paper) = if r.label == "C" {
            ("UF_g", r.measures.uf_g, r.at_paper.uf_g)
        } else {
            ("UD_g", r.measures.ud_g, r.at_paper.ud_g)
        };
        s += &format!(
            "| {} | {:.6} | {:.6} | {:.6} | {:.6} | {} | {:.6} | {:.6} | {:.6} | {:+.6} |\n",
            r.label,
            r.lb,
            r.lp,
            r.paper[0],
            r.paper[1],
            name,
            ours,
            r.paper[2],
            at_paper,
            ours - r.paper[2]
        );
    }
    s += "\n| design | GUD_g (ours, at our design) | GUD_g (ours, at paper's design) | GUD_g (paper) |\n|---|---|---|---|\n";
    for r in &t.rows {
        s += &format!(
            "| {} | {:.6} | {:.6} | {:.6} |\n",
            r.label,
            r.measures.gud_g.unwrap_or(f64::NAN),
            r.at_paper.gud_g.unwrap_or(f64::NAN),
            r.paper[3]
        );
    }
    s += &format!(
        "\nInversion check |UD_g(A) − UD_g(A/(l_b²+l_p²))| = {:.3e}\n",
        t.inversion_residual
    );
    s
}

//! MJCF export of a synthesized design: the finger as a MuJoCo model whose tendons reproduce the
//! design's structure matrix `A` (signed pulley radii, m×n, `τ = Aᵀ f`, Ludvig eq 10).
//!
//! The model: a fixed `base` body (rotated so that the finger moves in the vertical x-z plane and
//! gravity acts in it), one body per link with a `hinge` joint about its local z axis and the
//! configured range, a capsule per link, one cylinder per pulley on its joint axis with the
//! pulley's radius, and per tendon either
//!
//! * a `<spatial>` tendon (default) from an anchor site on the base to its distal link: at every
//!   joint it crosses with a pulley it passes a site on the parent link, wraps the pulley on the
//!   side given by the sign of `a_ij` (a `sidesite`) and passes a site on the child link; at a
//!   degenerate pulley (`a_ij = 0` before the tendon's last joint) it passes a site on the joint
//!   axis. While a tendon stays wrapped its moment arm is exactly the radius, so MuJoCo's
//!   `dL/dq = −A` at every configuration inside the joint ranges; or
//! * a `<fixed>` tendon with `coef = −a_ij` (`L = Σ coef_i q_i`), for simulators that only take
//!   fixed tendons.
//!
//! The wrap sites of joint i lie at distance `d` from its axis, collinear with it at the middle
//! of the range `q_mid`; a tendon then stays on its pulley for `|q − q_mid| ≤ h` (h the half range)
//! when `r < d < r / sin(h/2)` (the chord between the sites meets the pulley), and `d` is taken
//! in that band.
//!
//! Actuation: one `motor` per tendon with `gear = −1` (its length is `−L`), so a control `f ≥ 0`
//! pulls the tendon with `f` newtons and gives joint torques `Aᵀ f`; `ctrlrange` and `forcerange`
//! are `[0, tendons.max_force]`. Sensors: `tendonpos` (`{tendon}_length`, m) and `actuatorfrc`
//! (`{tendon}_force`, N, positive when pulling). Names are the design's joint and tendon names.

mod model;
mod report;
mod xml;

pub use report::{drawn_designs, file_name};

use crate::design::mechanism::{DhRow, Kinematics};
use crate::design::{Design, DesignConfig};
use tendon_core::{Result, TendonError};

/// Which MuJoCo tendon element carries the routing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TendonKind {
    /// `<spatial>` tendons wrapping one cylinder per pulley (the routing itself).
    Spatial,
    /// `<fixed>` tendons with `coef = −a_ij` (the matrix only).
    Fixed,
}

/// Everything the export needs of one design: the chain, the ranges, the matrix and the names.
#[derive(Debug, Clone, PartialEq)]
pub struct MjcfDesign {
    /// The design id (`"{n}x{m}-{k}"`), the model name.
    pub id: String,
    /// The chain as standard D-H rows (a planar chain of lengths `l_i` is `a_i = l_i`).
    pub chain: Vec<DhRow>,
    /// Joint ranges `[min, max]` (rad).
    pub joint_ranges: Vec<[f64; 2]>,
    /// The structure matrix `A` (m×n, signed radii in m).
    pub matrix: Vec<Vec<f64>>,
    /// Joint names, n of them.
    pub joint_names: Vec<String>,
    /// Tendon names, m of them.
    pub tendon_names: Vec<String>,
    /// Largest tendon force (N): the actuators' control and force limit.
    pub max_force: f64,
}

/// Checks that a configuration can be exported: `tendons.max_force` is set (the actuators'
/// limit) and, for spatial tendons, every joint range is narrower than 2π (a wider range cannot
/// keep a tendon wrapped on its pulley).
pub fn check_config(cfg: &DesignConfig, kind: TendonKind) -> Result<()> {
    max_force(cfg)?;
    if kind == TendonKind::Spatial {
        for (i, r) in cfg.mechanism.joint_ranges.iter().enumerate() {
            wrap_ratio(i, r)?;
        }
    }
    Ok(())
}

fn max_force(cfg: &DesignConfig) -> Result<f64> {
    cfg.tendons.max_force.ok_or_else(|| {
        TendonError::InvalidArgument(
            "tendons.max_force: required for the MJCF export (the actuators' force limit)".into(),
        )
    })
}

/// `r / sin(h/2)` over `r` for the half range h of joint `i` (0-based): the upper end of the
/// band of wrap-site distances, infinite for a zero range.
fn wrap_ratio(i: usize, range: &[f64; 2]) -> Result<f64> {
    let half = 0.5 * (range[1] - range[0]);
    let ratio = 1.0 / (0.5 * half).sin();
    if half >= std::f64::consts::PI || ratio < 1.0 + 1e-6 {
        return Err(TendonError::InvalidArgument(format!(
            "mechanism.joint_ranges: joint {}: [{}, {}] is too wide for a tendon to stay wrapped on its pulley (export with fixed tendons instead)",
            i + 1,
            range[0],
            range[1]
        )));
    }
    Ok(ratio)
}

impl MjcfDesign {
    /// The export data of design `d` of a synthesis with configuration `cfg`.
    pub fn new(cfg: &DesignConfig, d: &Design) -> Result<Self> {
        Self::from_parts(cfg, &d.id, &d.matrix, &d.joint_names, &d.tendon_names)
    }

    /// The export data of a design given by its id, matrix `A` (m×n) and names (defaults `q1`…
    /// and `t1`… when a list is empty).
    pub fn from_parts(
        cfg: &DesignConfig,
        id: &str,
        matrix: &[Vec<f64>],
        joint_names: &[String],
        tendon_names: &[String],
    ) -> Result<Self> {
        let chain = match cfg.kinematics() {
            Kinematics::Planar(l) => l
                .iter()
                .map(|&a| DhRow {
                    a,
                    alpha: 0.0,
                    d: 0.0,
                    theta: 0.0,
                })
                .collect(),
            Kinematics::Dh(rows) => rows,
        };
        let (m, n) = (matrix.len(), cfg.n());
        let names = |given: &[String], prefix: &str, count: usize| {
            if given.len() == count {
                given.to_vec()
            } else {
                (1..=count).map(|k| format!("{prefix}{k}")).collect()
            }
        };
        let out = MjcfDesign {
            id: id.to_string(),
            chain,
            joint_ranges: cfg.mechanism.joint_ranges.clone(),
            matrix: matrix.to_vec(),
            joint_names: names(joint_names, "q", n),
            tendon_names: names(tendon_names, "t", m),
            max_force: max_force(cfg)?,
        };
        if let Some(j) = out.matrix.iter().position(|row| row.len() != n) {
            return Err(TendonError::Dimension {
                what: format!("entries of tendon {} of design {id}", j + 1),
                expected: n,
                found: out.matrix[j].len(),
            });
        }
        Ok(out)
    }

    /// Joints n.
    pub fn n(&self) -> usize {
        self.joint_ranges.len()
    }

    /// Tendons m.
    pub fn m(&self) -> usize {
        self.matrix.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tendon_core::matrix::parse_mjcf;

    const CONFIG: &str = "[structures]\nmatrices = [[[1, 1], [-1, 1], [0, -1]]]\n[mechanism]\nlink_lengths = [0.04, 0.03]\njoint_ranges = [[0.0, 1.5], [-0.5, 1.2]]\n[task]\nkind = \"fingertip_force\"\nforce = 5.0\n[tendons]\nmax_force = 300.0\n";

    fn design() -> (DesignConfig, Vec<Vec<f64>>) {
        let cfg = DesignConfig::from_toml_str(CONFIG, "c.toml").unwrap();
        (
            cfg,
            vec![vec![0.008, 0.006], vec![-0.005, 0.004], vec![0.0, -0.006]],
        )
    }

    #[test]
    fn fixed_export_reads_back_as_the_matrix_with_names() {
        let (cfg, a) = design();
        let d = MjcfDesign::from_parts(&cfg, "2x3-1", &a, &[], &[]).unwrap();
        let xml = d.to_xml(TendonKind::Fixed).unwrap();
        let back = parse_mjcf(&xml, "x.xml").unwrap();
        assert_eq!(back.to_rows(), a);
        assert_eq!(back.joint_names, Some(vec!["q1".into(), "q2".into()]));
        assert_eq!(
            back.tendon_names,
            Some(vec!["t1".into(), "t2".into(), "t3".into()])
        );
        assert_eq!(xml, d.to_xml(TendonKind::Fixed).unwrap(), "deterministic");
    }

    #[test]
    fn spatial_export_wraps_one_pulley_per_nonzero_entry_on_its_side() {
        let (cfg, a) = design();
        let d = MjcfDesign::from_parts(&cfg, "2x3-1", &a, &[], &[]).unwrap();
        let xml = d.to_xml(TendonKind::Spatial).unwrap();
        assert_eq!(xml.matches("_pulley\" class=\"pulley\"").count(), 5);
        assert!(xml.contains(
            "name=\"t1_q1_pulley\" class=\"pulley\" pos=\"0 0 -0.0025\" size=\"0.008 0.001\""
        ));
        // t3 crosses joint 1 on its axis (a degenerate pulley) and wraps joint 2.
        assert!(xml.contains("<site site=\"t3_q1_axis\"/>"));
        assert!(xml.contains("<geom geom=\"t3_q2_pulley\" sidesite=\"t3_q2_side\"/>"));
        // Sites inside the band r < d < r / sin(h/2) of each joint.
        for (j, i) in [(0usize, 0usize), (1, 1), (2, 1)] {
            let ratio = wrap_ratio(i, &cfg.mechanism.joint_ranges[i]).unwrap();
            let r = a[j][i].abs();
            let dist = d.site_distance(j, i, ratio);
            assert!(r < dist && dist < r * ratio, "tendon {j} joint {i}");
        }
        // A spatial model is refused by the matrix reader with a pointer to from_mujoco.
        let e = parse_mjcf(&xml, "s.xml").unwrap_err().to_string();
        assert!(e.contains("from_mujoco"), "{e}");
    }

    #[test]
    fn exports_that_cannot_work_are_refused() {
        let (cfg, a) = design();
        let mut no_limit = cfg.clone();
        no_limit.tendons.max_force = None;
        let e = MjcfDesign::from_parts(&no_limit, "x", &a, &[], &[]).unwrap_err();
        assert!(e.to_string().contains("tendons.max_force"), "{e}");
        assert!(check_config(&no_limit, TendonKind::Fixed).is_err());
        let mut wide = cfg.clone();
        wide.mechanism.joint_ranges[1] = [-3.2, 3.2];
        let e = check_config(&wide, TendonKind::Spatial)
            .unwrap_err()
            .to_string();
        assert!(e.contains("joint 2") && e.contains("fixed tendons"), "{e}");
        assert!(check_config(&wide, TendonKind::Fixed).is_ok());
        let report = serde_json::json!({
            "config": cfg,
            "designs": [{"id": "2x3-1", "matrix": a}],
        })
        .to_string();
        assert!(MjcfDesign::from_report(&report, "r.json", "2x3-1").is_ok());
        let e = MjcfDesign::from_report(&report, "r.json", "2x3-7")
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "r.json: design \"2x3-7\" is not in the report (its designs: 2x3-1)"
        );
        // The same report through a deserializer (as the Python dict crosses) gives the same model.
        let value: serde_json::Value = serde_json::from_str(&report).unwrap();
        let from_value = MjcfDesign::from_report_deserializer(&value, "<dict>", "2x3-1").unwrap();
        let from_text = MjcfDesign::from_report(&report, "r.json", "2x3-1").unwrap();
        assert_eq!(
            from_value.to_xml(TendonKind::Fixed).unwrap(),
            from_text.to_xml(TendonKind::Fixed).unwrap()
        );
        let e =
            MjcfDesign::from_report_deserializer(serde_json::json!({"designs": []}), "<dict>", "x")
                .unwrap_err()
                .to_string();
        assert!(
            e.starts_with("<dict>: not a synthesis report") && e.contains("config"),
            "{e}"
        );
    }
}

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

use crate::design::mechanism::{DhRow, Kinematics};
use crate::design::{Design, DesignConfig, SynthReport};
use quick_xml::Writer;
use quick_xml::events::{BytesEnd, BytesStart, Event};
use serde::Deserialize;
use std::f64::consts::FRAC_PI_2;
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

/// Half width of a tendon's lane along the joint axes (m): tendons run in parallel planes.
const LANE: f64 = 0.0025;
/// Length of the base link behind joint 1, where the tendons are anchored (m).
const BASE_LENGTH: f64 = 0.02;
/// Radius of the link capsules (m).
const LINK_RADIUS: f64 = 0.004;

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

    /// Design `id` of a synthesis report (`report.json` text; `source_name` names it in errors).
    pub fn from_report(text: &str, source_name: &str, id: &str) -> Result<Self> {
        let report: ReportDoc = serde_json::from_str(text).map_err(|e| {
            report_error(
                source_name,
                format!("not a synthesis report (report.json): {e}"),
            )
        })?;
        Self::from_report_doc(&report, source_name, id)
    }

    /// Design `id` of a synthesis report read from any serde deserializer with the shape of
    /// `report.json` (e.g. the dict of Python's `synthesize_report` through `pythonize`).
    pub fn from_report_deserializer<'de, D: serde::Deserializer<'de>>(
        deserializer: D,
        source_name: &str,
        id: &str,
    ) -> Result<Self> {
        let report = ReportDoc::deserialize(deserializer).map_err(|e| {
            report_error(
                source_name,
                format!("not a synthesis report (report.json): {e}"),
            )
        })?;
        Self::from_report_doc(&report, source_name, id)
    }

    /// Design `id` of a parsed report.
    fn from_report_doc(report: &ReportDoc, source_name: &str, id: &str) -> Result<Self> {
        let parse = |message: String| report_error(source_name, message);
        report
            .config
            .validate()
            .map_err(|e| parse(format!("config: {e}")))?;
        let Some(d) = report.designs.iter().find(|d| d.id == id) else {
            let ids: Vec<&str> = report.designs.iter().map(|d| d.id.as_str()).collect();
            return Err(parse(format!(
                "design \"{id}\" is not in the report (its designs: {})",
                ids.join(", ")
            )));
        };
        Self::from_parts(
            &report.config,
            &d.id,
            &d.matrix,
            &d.joint_names,
            &d.tendon_names,
        )
    }

    /// Joints n.
    pub fn n(&self) -> usize {
        self.joint_ranges.len()
    }

    /// Tendons m.
    pub fn m(&self) -> usize {
        self.matrix.len()
    }

    /// The MJCF text (deterministic: the same design gives the same bytes).
    pub fn to_xml(&self, kind: TendonKind) -> Result<String> {
        let ratios = (0..self.n())
            .map(|i| match kind {
                TendonKind::Spatial => wrap_ratio(i, &self.joint_ranges[i]),
                TendonKind::Fixed => Ok(2.0),
            })
            .collect::<Result<Vec<f64>>>()?;
        let mut x = Xml::new();
        x.open("mujoco", &[("model", format!("tendon design {}", self.id))]);
        x.empty(
            "compiler",
            &[("angle", "radian".into()), ("autolimits", "true".into())],
        );
        self.defaults(&mut x);
        x.open("worldbody", &[]);
        x.empty(
            "light",
            &[
                ("pos", "0 -0.4 0.4".into()),
                ("dir", "0 1 -1".into()),
                ("directional", "true".into()),
            ],
        );
        let c = std::f64::consts::FRAC_1_SQRT_2;
        x.open(
            "body",
            &[("name", "base".into()), ("quat", vec3([c, c, 0.0]) + " 0")],
        );
        x.empty(
            "geom",
            &[
                ("name", "base".into()),
                ("class", "link".into()),
                ("fromto", format!("{} 0 0 0 0 0", num(-BASE_LENGTH))),
            ],
        );
        if kind == TendonKind::Spatial {
            for j in 0..self.m() {
                x.empty(
                    "site",
                    &[
                        ("name", format!("{}_anchor", self.tendon_names[j])),
                        ("pos", vec3([-BASE_LENGTH, 0.0, lane(j, self.m())])),
                    ],
                );
            }
        }
        for (i, &ratio) in ratios.iter().enumerate() {
            if kind == TendonKind::Spatial {
                self.parent_sites(&mut x, i, ratio);
            }
            self.link(&mut x, i, kind, ratio);
        }
        for _ in 0..=self.n() {
            x.close("body");
        }
        x.close("worldbody");
        x.open("tendon", &[]);
        for j in 0..self.m() {
            match kind {
                TendonKind::Spatial => self.spatial(&mut x, j),
                TendonKind::Fixed => self.fixed(&mut x, j),
            }
        }
        x.close("tendon");
        x.open("actuator", &[]);
        let limit = format!("0 {}", num(self.max_force));
        for t in &self.tendon_names {
            x.empty(
                "motor",
                &[
                    ("name", t.clone()),
                    ("tendon", t.clone()),
                    ("gear", "-1".into()),
                    ("ctrlrange", limit.clone()),
                    ("forcerange", limit.clone()),
                ],
            );
        }
        x.close("actuator");
        x.open("sensor", &[]);
        for t in &self.tendon_names {
            x.empty(
                "tendonpos",
                &[("name", format!("{t}_length")), ("tendon", t.clone())],
            );
        }
        for t in &self.tendon_names {
            x.empty(
                "actuatorfrc",
                &[("name", format!("{t}_force")), ("actuator", t.clone())],
            );
        }
        x.close("sensor");
        x.close("mujoco");
        Ok(x.finish())
    }

    fn defaults(&self, x: &mut Xml) {
        x.open("default", &[]);
        x.empty(
            "geom",
            &[("contype", "0".into()), ("conaffinity", "0".into())],
        );
        x.empty("site", &[("size", "0.0008".into())]);
        x.empty(
            "tendon",
            &[("width", "0.0006".into()), ("rgba", "0.9 0.2 0.2 1".into())],
        );
        x.open("default", &[("class", "link".into())]);
        x.empty(
            "geom",
            &[
                ("type", "capsule".into()),
                ("size", num(LINK_RADIUS)),
                ("rgba", "0.8 0.7 0.5 1".into()),
            ],
        );
        x.close("default");
        x.open("default", &[("class", "pulley".into())]);
        x.empty(
            "geom",
            &[
                ("type", "cylinder".into()),
                ("density", "0".into()),
                ("rgba", "0.3 0.5 0.9 0.5".into()),
            ],
        );
        x.close("default");
        x.close("default");
    }

    /// The pose of joint i's body in its parent: translation and rotation `Rx(α_{i−1}) Rz(θ_i)`.
    fn joint_pose(&self, i: usize) -> ([f64; 3], Rot) {
        let theta = self.chain[i].theta;
        if i == 0 {
            ([0.0; 3], Rot::new(0.0, theta))
        } else {
            let p = &self.chain[i - 1];
            ([p.a, 0.0, p.d], Rot::new(p.alpha, theta))
        }
    }

    /// Wrap-site distance of tendon j at joint i (m): inside `(r, r / sin(h/2))`.
    fn site_distance(&self, j: usize, i: usize, ratio: f64) -> f64 {
        self.matrix[j][i].abs() * (0.5 * (1.0 + ratio)).min(2.0)
    }

    /// Last joint (0-based) tendon j acts on.
    fn last_joint(&self, j: usize) -> usize {
        self.matrix[j].iter().rposition(|&a| a != 0.0).unwrap_or(0)
    }

    /// Sites of joint i held by its parent: per tendon with a pulley there, the site before the
    /// pulley and the side site.
    fn parent_sites(&self, x: &mut Xml, i: usize, ratio: f64) {
        let (p, rot) = self.joint_pose(i);
        let mid = 0.5 * (self.joint_ranges[i][0] + self.joint_ranges[i][1]);
        for j in 0..self.m() {
            let a = self.matrix[j][i];
            if a == 0.0 || i > self.last_joint(j) {
                continue;
            }
            let (d, z) = (self.site_distance(j, i, ratio), lane(j, self.m()));
            let side = mid + a.signum() * FRAC_PI_2;
            let name = format!("{}_{}", self.tendon_names[j], self.joint_names[i]);
            for (suffix, local) in [
                ("in", [-d * mid.cos(), -d * mid.sin(), z]),
                ("side", [d * side.cos(), d * side.sin(), z]),
            ] {
                x.empty(
                    "site",
                    &[
                        ("name", format!("{name}_{suffix}")),
                        ("pos", vec3(add(p, rot.apply(local)))),
                    ],
                );
            }
        }
    }

    /// Opens link i's body: its joint, capsule, pulleys and (spatial) the sites after the pulleys
    /// and on the axis.
    fn link(&self, x: &mut Xml, i: usize, kind: TendonKind, ratio: f64) {
        let (p, rot) = self.joint_pose(i);
        let mut attrs = vec![("name", format!("link{}", i + 1))];
        if p != [0.0; 3] {
            attrs.push(("pos", vec3(p)));
        }
        if !rot.is_identity() {
            attrs.push(("quat", rot.quat()));
        }
        x.open("body", &attrs);
        let r = self.joint_ranges[i];
        x.empty(
            "joint",
            &[
                ("name", self.joint_names[i].clone()),
                ("type", "hinge".into()),
                ("axis", "0 0 1".into()),
                ("range", format!("{} {}", num(r[0]), num(r[1]))),
            ],
        );
        let row = &self.chain[i];
        let end = [row.a, 0.0, row.d];
        if end == [0.0; 3] {
            x.empty(
                "geom",
                &[
                    ("name", format!("link{}", i + 1)),
                    ("type", "sphere".into()),
                    ("size", num(LINK_RADIUS)),
                ],
            );
        } else {
            x.empty(
                "geom",
                &[
                    ("name", format!("link{}", i + 1)),
                    ("class", "link".into()),
                    ("fromto", format!("0 0 0 {}", vec3(end))),
                ],
            );
        }
        for j in 0..self.m() {
            let a = self.matrix[j][i];
            if i > self.last_joint(j) {
                continue;
            }
            let name = format!("{}_{}", self.tendon_names[j], self.joint_names[i]);
            let z = lane(j, self.m());
            if a != 0.0 {
                x.empty(
                    "geom",
                    &[
                        ("name", format!("{name}_pulley")),
                        ("class", "pulley".into()),
                        ("pos", vec3([0.0, 0.0, z])),
                        ("size", format!("{} {}", num(a.abs()), num(0.4 * LANE))),
                    ],
                );
            }
            if kind == TendonKind::Spatial {
                let (suffix, pos) = if a != 0.0 {
                    ("out", [self.site_distance(j, i, ratio), 0.0, z])
                } else {
                    ("axis", [0.0, 0.0, z])
                };
                x.empty(
                    "site",
                    &[("name", format!("{name}_{suffix}")), ("pos", vec3(pos))],
                );
            }
        }
        if i + 1 == self.n() {
            x.empty("site", &[("name", "fingertip".into()), ("pos", vec3(end))]);
        }
    }

    fn spatial(&self, x: &mut Xml, j: usize) {
        let t = &self.tendon_names[j];
        x.open("spatial", &[("name", t.clone())]);
        x.empty("site", &[("site", format!("{t}_anchor"))]);
        for i in 0..=self.last_joint(j) {
            let name = format!("{t}_{}", self.joint_names[i]);
            if self.matrix[j][i] == 0.0 {
                x.empty("site", &[("site", format!("{name}_axis"))]);
            } else {
                x.empty("site", &[("site", format!("{name}_in"))]);
                x.empty(
                    "geom",
                    &[
                        ("geom", format!("{name}_pulley")),
                        ("sidesite", format!("{name}_side")),
                    ],
                );
                x.empty("site", &[("site", format!("{name}_out"))]);
            }
        }
        x.close("spatial");
    }

    fn fixed(&self, x: &mut Xml, j: usize) {
        x.open("fixed", &[("name", self.tendon_names[j].clone())]);
        for (i, &a) in self.matrix[j].iter().enumerate() {
            if a != 0.0 {
                x.empty(
                    "joint",
                    &[("joint", self.joint_names[i].clone()), ("coef", num(-a))],
                );
            }
        }
        x.close("fixed");
    }
}

/// The file name of a drawn design's MJCF: its SVG's name with `.xml`.
pub fn file_name(d: &Design) -> Option<String> {
    d.svg
        .as_ref()
        .map(|s| format!("{}.xml", s.trim_end_matches(".svg")))
}

/// The MJCF of every drawn design of `report` (those with an SVG, after
/// [`report::write`](crate::design::report::write) or `name_schematics`): (file name, text).
pub fn drawn_designs(report: &SynthReport, kind: TendonKind) -> Result<Vec<(String, String)>> {
    report
        .designs
        .iter()
        .filter_map(|d| file_name(d).map(|f| (f, d)))
        .map(|(f, d)| Ok((f, MjcfDesign::new(&report.config, d)?.to_xml(kind)?)))
        .collect()
}

/// A parse error of a synthesis report named `source_name`.
fn report_error(source_name: &str, message: String) -> TendonError {
    TendonError::Parse {
        source_name: source_name.into(),
        line: 0,
        message,
    }
}

/// The part of `report.json` the export reads.
#[derive(Deserialize)]
struct ReportDoc {
    config: DesignConfig,
    designs: Vec<ReportDesign>,
}

/// The part of a design entry of `report.json` the export reads.
#[derive(Deserialize)]
struct ReportDesign {
    id: String,
    matrix: Vec<Vec<f64>>,
    #[serde(default)]
    joint_names: Vec<String>,
    #[serde(default)]
    tendon_names: Vec<String>,
}

/// Offset of tendon j's lane along the joint axes (m), the lanes centred on the links.
fn lane(j: usize, m: usize) -> f64 {
    (j as f64 - 0.5 * (m as f64 - 1.0)) * LANE
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// A number as MJCF text: the shortest decimal that reads back to the same `f64`, no `-0`.
fn num(v: f64) -> String {
    if v == 0.0 { "0".into() } else { format!("{v}") }
}

fn vec3(v: [f64; 3]) -> String {
    format!("{} {} {}", num(v[0]), num(v[1]), num(v[2]))
}

/// The rotation `Rx(α) Rz(θ)`.
#[derive(Debug, Clone, Copy)]
struct Rot {
    alpha: f64,
    theta: f64,
}

impl Rot {
    fn new(alpha: f64, theta: f64) -> Self {
        Rot { alpha, theta }
    }

    fn is_identity(&self) -> bool {
        self.alpha == 0.0 && self.theta == 0.0
    }

    fn apply(&self, v: [f64; 3]) -> [f64; 3] {
        let (st, ct) = self.theta.sin_cos();
        let (sa, ca) = self.alpha.sin_cos();
        let (x, y, z) = (ct * v[0] - st * v[1], st * v[0] + ct * v[1], v[2]);
        [x, ca * y - sa * z, sa * y + ca * z]
    }

    /// MuJoCo's `quat` (w x y z) of `Rx(α) Rz(θ)`: `(cos α/2, sin α/2, 0, 0) ⊗ (cos θ/2, 0, 0, sin θ/2)`.
    fn quat(&self) -> String {
        let (sa, ca) = (0.5 * self.alpha).sin_cos();
        let (st, ct) = (0.5 * self.theta).sin_cos();
        format!("{} {}", vec3([ca * ct, sa * ct, -sa * st]), num(ca * st))
    }
}

/// A small indenting XML writer over quick-xml (attributes escaped by quick-xml).
struct Xml {
    w: Writer<Vec<u8>>,
}

impl Xml {
    fn new() -> Self {
        Xml {
            w: Writer::new_with_indent(Vec::new(), b' ', 2),
        }
    }

    fn start<'a>(tag: &'a str, attrs: &'a [(&'a str, String)]) -> BytesStart<'a> {
        BytesStart::new(tag).with_attributes(attrs.iter().map(|(k, v)| (*k, v.as_str())))
    }

    fn open(&mut self, tag: &str, attrs: &[(&str, String)]) {
        self.w
            .write_event(Event::Start(Self::start(tag, attrs)))
            .expect("writing to memory");
    }

    fn empty(&mut self, tag: &str, attrs: &[(&str, String)]) {
        self.w
            .write_event(Event::Empty(Self::start(tag, attrs)))
            .expect("writing to memory");
    }

    fn close(&mut self, tag: &str) {
        self.w
            .write_event(Event::End(BytesEnd::new(tag)))
            .expect("writing to memory");
    }

    fn finish(self) -> String {
        let mut s = String::from_utf8(self.w.into_inner()).expect("quick-xml writes UTF-8");
        s.push('\n');
        s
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

//! The design configuration (TOML): which structures, the Step 4 filters, the mechanism, the task,
//! force limits, the pulley catalogue, the optimizer and the ranking weights. Every key is
//! documented in `examples/design.toml`; the bundled default is [`DEFAULT_TOML`].
//!
//! Errors name the key: TOML syntax and type errors become [`TendonError::Parse`] with the line and
//! the dotted key (`task.force`), semantic errors [`TendonError::InvalidArgument`] starting with it.

use super::mechanism::{DhRow, Kinematics};
use serde::{Deserialize, Serialize};
use tendon_core::{NormalizedMatrix, Result, TendonError};

/// The bundled default: a three-joint finger like the TUB-PC finger with a fingertip-force task.
pub const DEFAULT_TOML: &str = include_str!("default.toml");

/// A whole design problem (Ludvig Algorithm 4, Steps 1-6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignConfig {
    /// Steps 1-3: the candidate structures.
    #[serde(default)]
    pub structures: Structures,
    /// Step 4: admissibility filters, each off by default.
    #[serde(default)]
    pub filters: Filters,
    /// The mechanism (n revolute joints).
    pub mechanism: Mechanism,
    /// The task the tendons must serve.
    pub task: Task,
    /// Tendon force limits.
    #[serde(default)]
    pub tendons: Tendons,
    /// The pulley catalogue.
    #[serde(default)]
    pub pulleys: Pulleys,
    /// The radius optimizer (Step 5).
    #[serde(default)]
    pub optimizer: Optimizer,
    /// The ranking (Step 5) and report (Step 6).
    #[serde(default)]
    pub rank: Rank,
}

/// Candidate structures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Structures {
    /// Numbers of tendons m to enumerate (each ≥ n + 1).
    #[serde(default = "default_tendons")]
    pub tendons: Vec<usize>,
    /// Explicit normalized structures (m×n rows) to use instead of the enumeration.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub matrices: Option<Vec<NormalizedMatrix>>,
}

fn default_tendons() -> Vec<usize> {
    vec![4, 5, 6]
}

impl Default for Structures {
    fn default() -> Self {
        Structures {
            tendons: default_tendons(),
            matrices: None,
        }
    }
}

/// Step 4 heuristic filters (Ludvig section 7), each off unless set.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Filters {
    /// Cost constraint: at most this many pulleys in total.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_pulleys: Option<usize>,
    /// At most this many pulleys at any joint.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_pulleys_per_joint: Option<usize>,
    /// At most this many degenerate pulleys (a tendon crossing a joint axis) in total.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_degenerate_pulleys: Option<usize>,
    /// Count degenerate pulleys (a tendon crossing a joint axis) in every pulley count.
    #[serde(default)]
    pub count_degenerate: bool,
    /// Proportionality: pulleys per joint non-increasing toward the fingertip.
    #[serde(default)]
    pub proportional: bool,
    /// Proportionality profile: at most `profile[i]` pulleys at joint i + 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profile: Option<Vec<usize>>,
    /// Symmetry: `F*(τ)/F*(−τ) ≤ ratio` for every sign vector τ ∈ {−1,0,1}ⁿ (unit radii).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub symmetry_ratio: Option<f64>,
    /// Exclude structures with a passive tendon (one whose removal leaves the structure feasible).
    #[serde(default)]
    pub exclude_passive: bool,
}

/// The mechanism.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mechanism {
    /// Planar chain: link lengths (m), joint 1 (base) first.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub link_lengths: Option<Vec<f64>>,
    /// Spatial chain: standard D-H rows.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dh: Option<Vec<DhRow>>,
    /// Joint ranges `[min, max]` (rad).
    pub joint_ranges: Vec<[f64; 2]>,
    /// Configurations sampled per joint (a grid of `samples_per_joint`ⁿ).
    #[serde(default = "default_samples")]
    pub samples_per_joint: usize,
    /// Largest pulley radius that fits at each joint (m); unlimited when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_radius: Option<Vec<f64>>,
}

fn default_samples() -> usize {
    3
}

/// Kinds of task.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TaskKind {
    /// Fingertip forces of magnitude `force` in every direction, over the sampled configurations.
    FingertipForce,
    /// Joint torques in the box `torque_min ≤ τ ≤ torque_max`.
    TorqueBox,
}

/// How a fingertip-force task is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ForceMethod {
    /// Exact worst case over the force ball at each sampled configuration.
    #[default]
    Ball,
    /// The box bounding all mapped torques `|τᵢ| ≤ F₀ maxₖ |J_i(q_k)|`: conservative, cheaper.
    Box,
}

/// The task.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Task {
    /// `fingertip_force` or `torque_box`.
    pub kind: TaskKind,
    /// Fingertip force magnitude (N), for `fingertip_force`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force: Option<f64>,
    /// `ball` (exact per configuration) or `box` (bounding box), for `fingertip_force`.
    #[serde(default)]
    pub method: ForceMethod,
    /// Lower torque bounds (N·m), for `torque_box`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque_min: Option<Vec<f64>>,
    /// Upper torque bounds (N·m), for `torque_box`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque_max: Option<Vec<f64>>,
}

/// Tendon force limits.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tendons {
    /// Largest admissible tendon force (N); designs above it are flagged and ranked last.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_force: Option<f64>,
}

/// How radii are shared.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Sharing {
    /// Every pulley (non-zero entry of A) has its own radius.
    #[default]
    Pulley,
    /// All pulleys of a joint share one radius.
    Joint,
}

/// The pulley catalogue.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pulleys {
    /// Available radii (m).
    #[serde(default = "default_radii")]
    pub radii: Vec<f64>,
    /// `pulley` (each its own radius) or `joint` (one radius per joint).
    #[serde(default)]
    pub sharing: Sharing,
}

fn default_radii() -> Vec<f64> {
    vec![0.004, 0.005, 0.006, 0.008, 0.010]
}

impl Default for Pulleys {
    fn default() -> Self {
        Pulleys {
            radii: default_radii(),
            sharing: Sharing::default(),
        }
    }
}

/// The radius optimizer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Optimizer {
    /// Exhaustive search when the number of radius assignments is at most this.
    #[serde(default = "default_exact_limit")]
    pub exact_limit: u64,
    /// Random restarts of coordinate descent (besides the all-largest start).
    #[serde(default = "default_restarts")]
    pub restarts: usize,
    /// Seed of the restarts.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Force directions sampled per configuration for the per-tendon peak forces (planar: circle).
    #[serde(default = "default_directions")]
    pub directions: usize,
}

fn default_exact_limit() -> u64 {
    4096
}
fn default_restarts() -> usize {
    4
}
fn default_seed() -> u64 {
    1
}
fn default_directions() -> usize {
    16
}

impl Default for Optimizer {
    fn default() -> Self {
        Optimizer {
            exact_limit: default_exact_limit(),
            restarts: default_restarts(),
            seed: default_seed(),
            directions: default_directions(),
        }
    }
}

/// Ranking weights (lower score is better) and the number of designs drawn.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rank {
    /// Designs drawn as SVG and listed first.
    #[serde(default = "default_top")]
    pub top: usize,
    /// Weight of the worst-case largest tendon force (relative to the best design's).
    #[serde(default = "one")]
    pub peak_force: f64,
    /// Weight of the sum of per-tendon peak forces (motor mass proxy, relative to the best).
    #[serde(default = "one")]
    pub total_force: f64,
    /// Weight of the modularity spread `(max − min)/max` of per-tendon peak forces, in [0, 1].
    #[serde(default = "quarter")]
    pub modularity: f64,
    /// Weight of the number of distinct radii (relative to the fewest).
    #[serde(default = "tenth")]
    pub distinct_radii: f64,
    /// Weight of the pulley count (relative to the fewest).
    #[serde(default = "tenth")]
    pub pulleys: f64,
    /// Weight of `1 − UD1` (m = n + 1 designs only).
    #[serde(default)]
    pub ud1: f64,
}

fn default_top() -> usize {
    5
}
fn one() -> f64 {
    1.0
}
fn quarter() -> f64 {
    0.25
}
fn tenth() -> f64 {
    0.1
}

impl Default for Rank {
    fn default() -> Self {
        Rank {
            top: default_top(),
            peak_force: 1.0,
            total_force: 1.0,
            modularity: 0.25,
            distinct_radii: 0.1,
            pulleys: 0.1,
            ud1: 0.0,
        }
    }
}

impl DesignConfig {
    /// The bundled default (see [`DEFAULT_TOML`]).
    pub fn bundled() -> Self {
        Self::from_toml_str(DEFAULT_TOML, "<default>").expect("the bundled default is valid")
    }

    /// Parses and validates TOML text; `source_name` names it in errors.
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<Self> {
        let cfg: DesignConfig =
            toml::from_str(text).map_err(|e| toml_error(text, source_name, &e))?;
        cfg.validate()?;
        Ok(cfg)
    }

    /// Parses and validates a JSON document of the same keys (e.g. a Python dict): it is converted
    /// to TOML first, so errors name the key as for a TOML file.
    pub fn from_json_str(text: &str, source_name: &str) -> Result<Self> {
        let parse = |message: String| TendonError::Parse {
            source_name: source_name.into(),
            line: 0,
            message,
        };
        let value: toml::Value =
            serde_json::from_str(text).map_err(|e| parse(format!("invalid JSON: {e}")))?;
        Self::from_table(value, source_name)
    }

    /// Parses and validates a configuration read by any serde deserializer (e.g. a Python dict
    /// through pythonize): as [`DesignConfig::from_json_str`], errors name the key as for TOML.
    pub fn from_deserializer<'de, D: serde::Deserializer<'de>>(
        deserializer: D,
        source_name: &str,
    ) -> Result<Self> {
        let value = toml::Value::deserialize(deserializer).map_err(|e| TendonError::Parse {
            source_name: source_name.into(),
            line: 0,
            message: e.to_string(),
        })?;
        Self::from_table(value, source_name)
    }

    /// A table of the configuration's keys, converted to TOML text and parsed as a TOML file (so
    /// that errors name the key).
    fn from_table(value: toml::Value, source_name: &str) -> Result<Self> {
        let parse = |message: String| TendonError::Parse {
            source_name: source_name.into(),
            line: 0,
            message,
        };
        if !value.is_table() {
            return Err(parse("the configuration must be a table (dict)".into()));
        }
        let toml_text = toml::to_string(&value).map_err(|e| parse(format!("{e}")))?;
        Self::from_toml_str(&toml_text, source_name)
    }

    /// Reads, parses and validates a TOML file.
    pub fn read_path(path: &str) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| TendonError::Io {
            path: path.into(),
            message: e.to_string(),
        })?;
        Self::from_toml_str(&text, path)
    }

    /// Number of joints n.
    pub fn n(&self) -> usize {
        self.mechanism.joint_ranges.len()
    }

    /// The kinematic model (after validation exactly one of `link_lengths`, `dh` is set).
    pub fn kinematics(&self) -> Kinematics {
        match (&self.mechanism.link_lengths, &self.mechanism.dh) {
            (Some(l), _) => Kinematics::Planar(l.clone()),
            (None, Some(dh)) => Kinematics::Dh(dh.clone()),
            (None, None) => unreachable!("validated"),
        }
    }

    /// Allowed catalogue radii at joint `i` (0-based), ascending.
    pub fn radii_at(&self, i: usize) -> Vec<f64> {
        let cap = self
            .mechanism
            .max_radius
            .as_ref()
            .map_or(f64::INFINITY, |v| v[i]);
        let mut r: Vec<f64> = self
            .pulleys
            .radii
            .iter()
            .copied()
            .filter(|&r| r <= cap * (1.0 + 1e-12))
            .collect();
        r.sort_by(f64::total_cmp);
        r.dedup();
        r
    }

    /// Checks every semantic constraint; the message starts with the key at fault.
    pub fn validate(&self) -> Result<()> {
        let mech = &self.mechanism;
        let n = self.n();
        if n == 0 {
            return bad(
                "mechanism.joint_ranges",
                "at least one joint is required".into(),
            );
        }
        match (&mech.link_lengths, &mech.dh) {
            (Some(_), Some(_)) => {
                return bad(
                    "mechanism",
                    "give either link_lengths or dh, not both".into(),
                );
            }
            (None, None) => return bad("mechanism", "give link_lengths or dh".into()),
            (Some(l), None) => {
                if l.len() != n {
                    return bad(
                        "mechanism.link_lengths",
                        format!("{} lengths for {n} joint ranges", l.len()),
                    );
                }
                if let Some(v) = l.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
                    return bad(
                        "mechanism.link_lengths",
                        format!("{v} is not a positive length"),
                    );
                }
            }
            (None, Some(dh)) => {
                if dh.len() != n {
                    return bad(
                        "mechanism.dh",
                        format!("{} rows for {n} joint ranges", dh.len()),
                    );
                }
                if dh
                    .iter()
                    .any(|r| ![r.a, r.alpha, r.d, r.theta].iter().all(|v| v.is_finite()))
                {
                    return bad("mechanism.dh", "entries must be finite".into());
                }
            }
        }
        for (i, r) in mech.joint_ranges.iter().enumerate() {
            if !(r[0].is_finite() && r[1].is_finite() && r[0] <= r[1]) {
                return bad(
                    "mechanism.joint_ranges",
                    format!("joint {}: [{}, {}] is not a range", i + 1, r[0], r[1]),
                );
            }
        }
        if mech.samples_per_joint == 0 {
            return bad("mechanism.samples_per_joint", "must be at least 1".into());
        }
        if (mech.samples_per_joint as f64).powi(n as i32) > 1e6 {
            return bad(
                "mechanism.samples_per_joint",
                format!("{}^{n} configurations is too many", mech.samples_per_joint),
            );
        }
        if let Some(cap) = mech.max_radius.as_ref().filter(|c| c.len() != n) {
            return bad(
                "mechanism.max_radius",
                format!("{} radii for {n} joints", cap.len()),
            );
        }
        let p = &self.pulleys;
        if p.radii.is_empty() {
            return bad("pulleys.radii", "the catalogue is empty".into());
        }
        if let Some(r) = p.radii.iter().find(|r| !(r.is_finite() && **r > 0.0)) {
            return bad("pulleys.radii", format!("{r} is not a positive radius"));
        }
        for i in 0..n {
            if self.radii_at(i).is_empty() {
                return bad(
                    "mechanism.max_radius",
                    format!("no catalogue radius fits joint {}", i + 1),
                );
            }
        }
        self.validate_task(n)?;
        if let Some(f) = self
            .tendons
            .max_force
            .filter(|f| !(f.is_finite() && *f > 0.0))
        {
            return bad("tendons.max_force", format!("{f} is not a positive force"));
        }
        let s = &self.structures;
        match &s.matrices {
            Some(list) => {
                if list.is_empty() {
                    return bad("structures.matrices", "the list is empty".into());
                }
                for (k, a) in list.iter().enumerate() {
                    if a.n() != n {
                        return bad(
                            "structures.matrices",
                            format!(
                                "structure {} has {} joints, the mechanism {n}",
                                k + 1,
                                a.n()
                            ),
                        );
                    }
                }
            }
            None => {
                if s.tendons.is_empty() {
                    return bad(
                        "structures.tendons",
                        "give at least one number of tendons".into(),
                    );
                }
                if let Some(m) = s.tendons.iter().find(|&&m| m < n + 1) {
                    return bad(
                        "structures.tendons",
                        format!(
                            "{m} tendons cannot drive {n} joints (at least n + 1 = {}, Lemma 8)",
                            n + 1
                        ),
                    );
                }
            }
        }
        let f = &self.filters;
        if let Some(profile) = f.profile.as_ref().filter(|p| p.len() != n) {
            return bad(
                "filters.profile",
                format!("{} entries for {n} joints", profile.len()),
            );
        }
        if let Some(r) = f.symmetry_ratio.filter(|r| r.is_nan() || *r < 1.0) {
            return bad("filters.symmetry_ratio", format!("{r} is below 1"));
        }
        if self.optimizer.directions < 3 {
            return bad("optimizer.directions", "must be at least 3".into());
        }
        let w = &self.rank;
        for (key, v) in [
            ("rank.peak_force", w.peak_force),
            ("rank.total_force", w.total_force),
            ("rank.modularity", w.modularity),
            ("rank.distinct_radii", w.distinct_radii),
            ("rank.pulleys", w.pulleys),
            ("rank.ud1", w.ud1),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(key, format!("weight {v} must be finite and non-negative"));
            }
        }
        Ok(())
    }

    fn validate_task(&self, n: usize) -> Result<()> {
        let t = &self.task;
        match t.kind {
            TaskKind::FingertipForce => match t.force {
                None => bad(
                    "task.force",
                    "required when task.kind = \"fingertip_force\"".into(),
                ),
                Some(f) if !(f.is_finite() && f > 0.0) => {
                    bad("task.force", format!("{f} is not a positive force"))
                }
                Some(_) => Ok(()),
            },
            TaskKind::TorqueBox => {
                let (Some(lo), Some(hi)) = (&t.torque_min, &t.torque_max) else {
                    return bad(
                        "task.torque_min",
                        "torque_min and torque_max are required when task.kind = \"torque_box\""
                            .into(),
                    );
                };
                for (key, v) in [("task.torque_min", lo), ("task.torque_max", hi)] {
                    if v.len() != n {
                        return bad(key, format!("{} entries for {n} joints", v.len()));
                    }
                    if v.iter().any(|x| !x.is_finite()) {
                        return bad(key, "entries must be finite".into());
                    }
                }
                if let Some(i) = (0..n).find(|&i| lo[i] > hi[i]) {
                    return bad(
                        "task.torque_max",
                        format!("joint {}: {} is below torque_min {}", i + 1, hi[i], lo[i]),
                    );
                }
                if lo.iter().chain(hi).all(|&x| x == 0.0) {
                    return bad(
                        "task.torque_max",
                        "the box is a single point at zero".into(),
                    );
                }
                Ok(())
            }
        }
    }
}

/// A semantic error naming the key at fault.
fn bad(key: &str, msg: String) -> Result<()> {
    Err(TendonError::InvalidArgument(format!("{key}: {msg}")))
}

/// A TOML error as one line naming the source, line and dotted key.
fn toml_error(text: &str, source_name: &str, e: &toml::de::Error) -> TendonError {
    let message = e.message().trim().replace('\n', " ");
    let Some(span) = e.span() else {
        return TendonError::Parse {
            source_name: source_name.into(),
            line: 0,
            message,
        };
    };
    let start = span.start.min(text.len());
    let line = text[..start].matches('\n').count() + 1;
    let key = key_at(text, start);
    TendonError::Parse {
        source_name: source_name.into(),
        line,
        message: match key {
            Some(k) => format!("key `{k}`: {message}"),
            None => message,
        },
    }
}

/// The dotted key of the line holding byte `pos`: the enclosing `[table]` plus the key before `=`.
fn key_at(text: &str, pos: usize) -> Option<String> {
    let line_start = text[..pos].rfind('\n').map_or(0, |k| k + 1);
    let line = text[line_start..].lines().next().unwrap_or("");
    let table = text[..line_start]
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('['))
        .map(|l| l.trim_matches(|c| c == '[' || c == ']').trim().to_string());
    let own = line.trim();
    if own.starts_with('[') {
        return Some(
            own.trim_matches(|c| c == '[' || c == ']')
                .trim()
                .to_string(),
        );
    }
    let key = own
        .split('=')
        .next()
        .map(str::trim)
        .filter(|k| !k.is_empty() && own.contains('='));
    match (table, key) {
        (Some(t), Some(k)) => Some(format!("{t}.{k}")),
        (None, Some(k)) => Some(k.to_string()),
        (Some(t), None) => Some(t),
        (None, None) => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bundled_default_is_valid() {
        let c = DesignConfig::bundled();
        assert_eq!(c.n(), 3);
        assert_eq!(c.task.kind, TaskKind::FingertipForce);
    }

    fn err(text: &str) -> String {
        DesignConfig::from_toml_str(text, "d.toml")
            .unwrap_err()
            .to_string()
    }

    const MINIMAL: &str = "[mechanism]\nlink_lengths = [0.04, 0.03]\njoint_ranges = [[0, 1], [0, 1]]\n[task]\nkind = \"fingertip_force\"\nforce = 5.0\n";

    #[test]
    fn errors_name_the_key() {
        assert!(DesignConfig::from_toml_str(MINIMAL, "d.toml").is_ok());
        let e = err(&MINIMAL.replace("force = 5.0", "force = \"five\""));
        assert!(e.contains("task.force") && e.contains("d.toml:6"), "{e}");
        let e = err(&MINIMAL.replace("force = 5.0", "force = 5.0\nforse = 1"));
        assert!(
            e.contains("task.forse") && e.contains("unknown field"),
            "{e}"
        );
        let e = err(&MINIMAL.replace("force = 5.0", "force = -1.0"));
        assert!(e.starts_with("invalid argument: task.force:"), "{e}");
        let e = err(&MINIMAL.replace("[0.04, 0.03]", "[0.04]"));
        assert!(e.contains("mechanism.link_lengths"), "{e}");
        let e = err(&format!("{MINIMAL}[filters]\nsymmetry_ratio = 0.5\n"));
        assert!(e.contains("filters.symmetry_ratio"), "{e}");
        let e = err(&format!("{MINIMAL}[structures]\ntendons = [2]\n"));
        assert!(e.contains("structures.tendons"), "{e}");
        let e = err(&format!("{MINIMAL}[pulleys]\nradii = [0.004, -1]\n"));
        assert!(e.contains("pulleys.radii"), "{e}");
        let e = err(&MINIMAL.replace("force = 5.0\n", ""));
        assert!(e.contains("task.force"), "{e}");
    }
}

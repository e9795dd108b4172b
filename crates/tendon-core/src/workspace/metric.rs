//! What a workspace heat map shows: a per-pose [`Metric`] (feasible, margin, UD₁ or one joint
//! direction's capacity) to be binned over two coordinates of the poses ([`super::bins`]), the
//! coordinates named by joint name or index ([`resolve_joint`]); [`PlotSpec`] names one map.

use super::batch::PoseResult;
use crate::error::{Result, TendonError};

/// A per-pose quantity to draw.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Metric {
    /// 1 when feasible, else 0 (a bin's mean is its feasible fraction).
    Feasible,
    /// The margin of Lemma 3.
    Margin,
    /// UD₁ (eq 26).
    Ud1,
    /// The capacity (N·m) of joint `joint` in direction `sign` (±1).
    Capacity {
        /// 0-based joint.
        joint: usize,
        /// +1 or −1.
        sign: i8,
    },
}

impl Metric {
    /// Parses `feasible`, `margin`, `ud1`, `capacity:+J` or `capacity:-J` with J a joint name
    /// of `joint_names` or a 0-based joint index below `n` (the metrics of Python's
    /// `WorkspaceReport.plot`).
    pub fn parse(text: &str, joint_names: Option<&[String]>, n: usize) -> Result<Metric> {
        match text {
            "feasible" => return Ok(Metric::Feasible),
            "margin" => return Ok(Metric::Margin),
            "ud1" => return Ok(Metric::Ud1),
            _ => {}
        }
        let bad = || {
            TendonError::InvalidArgument(format!(
                "unknown metric {text:?}: one of feasible, margin, ud1, capacity:+J, capacity:-J (J a joint name or index)"
            ))
        };
        let spec = text.strip_prefix("capacity:").ok_or_else(bad)?;
        let (name, sign) = if let Some(j) = spec.strip_prefix('+') {
            (j, 1)
        } else if let Some(j) = spec.strip_prefix('-') {
            (j, -1)
        } else {
            return Err(bad());
        };
        let joint = resolve_joint(name, joint_names, n)?;
        Ok(Metric::Capacity { joint, sign })
    }

    /// The metric's value at one pose (NaN for a capacity without bounds).
    pub fn value(&self, r: &PoseResult) -> f64 {
        match *self {
            Metric::Feasible => f64::from(u8::from(r.feasible)),
            Metric::Margin => r.margin,
            Metric::Ud1 => r.ud1,
            Metric::Capacity { joint, sign } => r
                .capacity
                .as_ref()
                .map_or(f64::NAN, |c| c[joint][usize::from(sign < 0)]),
        }
    }

    /// The quantity as a heat map's title and legend name it: `feasible fraction` (a bin's
    /// mean of [`Metric::Feasible`]), `margin`, `UD1`, `capacity +pip (N·m)`.
    pub fn title(&self, joint_names: Option<&[String]>) -> String {
        match self.direction(joint_names) {
            Some(d) => format!("capacity {d} (N·m)"),
            None => self.name(&["feasible fraction", "margin", "UD1"]),
        }
    }

    /// A name for file names (`capacity+pip`, `capacity-2` for joint index 2
    /// without names).
    pub fn label(&self, joint_names: Option<&[String]>) -> String {
        match self.direction(joint_names) {
            Some(d) => format!("capacity{d}"),
            None => self.name(&["feasible", "margin", "ud1"]),
        }
    }

    /// `+pip` / `-2` (the joint's name, or its index without names) for a capacity.
    fn direction(&self, joint_names: Option<&[String]>) -> Option<String> {
        match *self {
            Metric::Capacity { joint, sign } => Some(format!(
                "{}{}",
                if sign > 0 { '+' } else { '-' },
                joint_names.map_or(joint.to_string(), |n| n[joint].clone())
            )),
            _ => None,
        }
    }

    /// The one of `[feasible, margin, ud1]` names of the other metrics.
    fn name(&self, names: &[&str; 3]) -> String {
        match self {
            Metric::Feasible => names[0],
            Metric::Margin => names[1],
            _ => names[2],
        }
        .into()
    }
}

/// A joint by name (in `joint_names`) or by 0-based index (below `count`).
pub fn resolve_joint(name: &str, joint_names: Option<&[String]>, count: usize) -> Result<usize> {
    if let Some(k) = joint_names.and_then(|names| names.iter().position(|x| x == name)) {
        return Ok(k);
    }
    if let Ok(k) = name.parse::<usize>()
        && k < count
    {
        return Ok(k);
    }
    let known = match joint_names {
        Some(names) => format!("joints {}", names.join(", ")),
        None => format!("joint indices 0..{}", count.saturating_sub(1)),
    };
    Err(TendonError::InvalidArgument(format!(
        "no joint named '{name}' (there are {known})"
    )))
}

/// One heat map to draw: axes (coordinate indices of q) and the metric.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotSpec {
    /// Coordinate index along x.
    pub x: usize,
    /// Coordinate index along y.
    pub y: usize,
    /// What is drawn.
    pub metric: Metric,
}

//! Reading a design back from a synthesis report (`report.json`), and the MJCF files of a report's
//! drawn designs.

use super::{MjcfDesign, TendonKind};
use crate::design::{Design, DesignConfig, SynthReport};
use serde::Deserialize;
use tendon_core::{Result, TendonError};

impl MjcfDesign {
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

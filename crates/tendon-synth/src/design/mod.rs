//! Ludvig's Algorithm 4 (section 7), Steps 4-6, on top of the enumeration of Steps 1-3:
//!
//! * Step 4, [`filters`]: admissible structures by pulley budget, proportionality, symmetry and
//!   passive tendons, with the count after each filter;
//! * Step 5, [`geometry`] and [`rank`]: catalogue pulley radii minimizing the worst-case largest
//!   tendon force over the task (min-max criterion, eq 43, evaluated exactly by [`force`] and
//!   [`task`]), the figures of [`figures`] and a weighted score;
//! * Step 6, [`report`]: `report.json`, `report.md` and one SVG schematic per top design ([`svg`]).
//!
//! [`synthesize`] runs everything from a [`DesignConfig`]; [`synthesize_structures`] takes the
//! candidate structures (feasible, pairwise non-isomorphic normalized matrices) from the caller.

pub mod config;
pub mod figures;
pub mod filters;
pub mod force;
pub mod geometry;
pub mod mechanism;
pub mod rank;
pub mod report;
pub mod svg;
pub mod task;

pub use config::DesignConfig;
pub use figures::Design;
pub use filters::{Admissible, FilterStage, admissible};

use geometry::GeometryProblem;
use rayon::prelude::*;
use serde::Serialize;
use task::TaskModel;
use tendon_core::{NormalizedMatrix, Result, TendonError};

/// Receives progress of a long synthesis (e.g. a progress bar); must be shareable across threads.
pub trait Progress: Sync {
    /// A stage of `total` steps starts.
    fn start(&self, stage: &str, total: u64);
    /// One step of the current stage is done.
    fn step(&self);
}

/// Progress that is not shown.
pub struct NoProgress;

impl Progress for NoProgress {
    fn start(&self, _stage: &str, _total: u64) {}
    fn step(&self) {}
}

/// The outcome of a synthesis: the configuration, the filter counts and the ranked designs.
#[derive(Debug, Clone, Serialize)]
pub struct SynthReport {
    /// The configuration used.
    pub config: DesignConfig,
    /// Candidate structures per number of tendons (Steps 1-3).
    pub candidates: usize,
    /// Survivors after each Step 4 filter.
    pub filters: Vec<FilterStage>,
    /// Every admissible design, best first.
    pub designs: Vec<Design>,
}

/// Steps 1-3: the candidate structures of `cfg` (its explicit `structures.matrices`, or the
/// enumeration of every non-isomorphic feasible structure for each m of `structures.tendons`).
pub fn candidates(cfg: &DesignConfig) -> Result<Vec<NormalizedMatrix>> {
    if let Some(list) = &cfg.structures.matrices {
        return Ok(list.clone());
    }
    Err(TendonError::InvalidArgument(
        "structures: enumeration is not available yet; give structures.matrices".into(),
    ))
}

/// Runs Algorithm 4 on the configuration.
pub fn synthesize(cfg: &DesignConfig, progress: &dyn Progress) -> Result<SynthReport> {
    synthesize_structures(cfg, candidates(cfg)?, progress)
}

/// Steps 4-5 on given candidate structures (each n = the mechanism's joints).
pub fn synthesize_structures(
    cfg: &DesignConfig,
    structures: Vec<NormalizedMatrix>,
    progress: &dyn Progress,
) -> Result<SynthReport> {
    cfg.validate()?;
    let n = cfg.n();
    if let Some(k) = structures.iter().position(|a| a.n() != n) {
        return Err(TendonError::Dimension {
            what: format!("joints of candidate structure {}", k + 1),
            expected: n,
            found: structures[k].n(),
        });
    }
    let candidates = structures.len();
    let adm = admissible(structures, &cfg.filters)?;
    let task = TaskModel::from_config(cfg);
    let mut index_by_m = std::collections::BTreeMap::new();
    let indexed: Vec<(usize, &NormalizedMatrix)> = adm
        .structures
        .iter()
        .map(|a| {
            let k = index_by_m.entry(a.m()).or_insert(0);
            *k += 1;
            (*k - 1, a)
        })
        .collect();
    progress.start("geometry", indexed.len() as u64);
    let mut designs = indexed
        .par_iter()
        .map(|&(k, a)| {
            let problem = GeometryProblem::new(a, cfg, &task);
            let geometry = problem.optimize(&cfg.optimizer)?;
            let d = figures::figures(a, k, &geometry, &task, cfg);
            progress.step();
            d
        })
        .collect::<Result<Vec<_>>>()?;
    rank::rank(&mut designs, &cfg.rank);
    Ok(SynthReport {
        config: cfg.clone(),
        candidates,
        filters: adm.stages,
        designs,
    })
}

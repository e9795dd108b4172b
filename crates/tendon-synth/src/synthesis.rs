//! The one synthesis job (Ludvig Algorithm 4, Steps 1-6) behind `tendon synth`,
//! `tendon.synthesize` and `tendon.SynthJob`: plan → estimate → check against the limit → run →
//! write the report.
//!
//! The structure space of a configuration is split into [`Unit`]s (the enumeration's own work
//! units dealt to `K` parts, [`crate::enumerate::Shard`]; an explicit `structures.matrices` list
//! dealt round robin). Each unit runs Steps 1-5 on its part ([`Unit::run`]) and returns a
//! [`UnitResult`]: its candidates, filter counts, estimate and unranked designs, each with its
//! place in the enumeration order. [`merge`] puts the designs of all parts back in that order,
//! names them and ranks them (Step 5's score needs every design), so that the merged report equals
//! the one-part run's: a local synthesis is the merge of its single unit. Units and results
//! serialize to JSON (part files of `tendon synth --shard`, pickled units on a Dask cluster).
//!
//! With a checkpoint ([`SynthRun::checkpoint`], [`crate::checkpoint`]) each design of Step 5 is
//! recorded as it is done (unit `k` = the `k`-th admissible structure of the part); a run killed
//! and started again with the same arguments redoes Steps 1-4 (deterministic), takes the recorded
//! designs and optimizes the others, so its report is byte for byte an uninterrupted run's.
//!
//! [`SynthRun`] is the whole job of the CLI and of Python: it checks the outputs before any work,
//! runs Steps 1-3 as enumeration jobs (each printing its own measured estimate first and refused
//! past the limit unless forced) and Step 4, refuses a hopeless Step 5 on one timed evaluation per m ([`WorkEstimate`]),
//! calibrates the estimate of Step 5 on a sample of its own designs ([`Plan::calibrate`]),
//! prints that one [`Cost`] line through [`Progress::note`], refuses a job past
//! [`crate::cost::LIMIT_SECONDS`] unless forced, runs, and writes the report (or the part file).

use crate::checkpoint::{Checkpoint, fnv1a, fnv1a_from};
use crate::cost::{Cost, LIMIT_SECONDS};
use crate::design::config::DesignConfig;
use crate::design::estimate::{WorkEstimate, evaluations_of};
use crate::design::figures::{self, Design};
use crate::design::filters::{Admissible, FilterStage, admissible};
use crate::design::geometry::GeometryProblem;
use crate::design::task::TaskModel;
use crate::design::{SynthReport, Timing, rank, report};
use crate::enumerate::job::Output;
use crate::enumerate::{EnumerationJob, EnumerationSpec, Shard};
use crate::mjcf::{self, TendonKind};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;
use tendon_core::progress::Progress;
use tendon_core::{Result, TendonError};
use tendon_io::atomic::{check_writable, write_atomic};

/// The `format` of a part file ([`UnitResult`] as JSON).
pub const PART_FORMAT: &str = "tendon-synth-part/1";

/// The calibration sample of Step 5 stops once it has run this long (s, wall; see
/// [`Plan::calibrate`]).
pub const SAMPLE_SECONDS: f64 = 1.0;

/// What a refused synthesis can change besides splitting it or forcing it.
const ADVICE: &str = "tighten [filters] (the bundled default sets max_pulleys = 13, max_degenerate_pulleys = 0, symmetry_ratio = 1.5), lower optimizer.exact_limit or optimizer.restarts";

/// The place of a candidate structure in the one-part enumeration order: the position of its m
/// in `structures.tendons`, the enumeration work unit (or the index in `structures.matrices`)
/// and its position among that unit's classes.
pub type Place = [usize; 3];

/// A synthesis of one configuration, to be split into units.
#[derive(Debug, Clone)]
pub struct SynthJob {
    config: DesignConfig,
}

impl SynthJob {
    /// Validates the configuration.
    pub fn new(config: DesignConfig) -> Result<Self> {
        config.validate()?;
        Ok(SynthJob { config })
    }

    /// The configuration.
    pub fn config(&self) -> &DesignConfig {
        &self.config
    }

    /// The job split into `k ≥ 1` units (some may hold no structure when `k` exceeds the
    /// enumeration's work units).
    pub fn units(&self, k: usize) -> Result<Vec<Unit>> {
        Shard::new(0, k)?;
        (0..k).map(|i| self.unit(Shard::new(i, k)?)).collect()
    }

    /// Part `part` of the job.
    pub fn unit(&self, part: Shard) -> Result<Unit> {
        Shard::new(part.index, part.count)?;
        Ok(Unit {
            config: self.config.clone(),
            part,
        })
    }

    /// The report of the results of all `units(k)` (in any order); see [`merge`]. Results of
    /// another configuration are refused.
    pub fn merge(&self, parts: Vec<UnitResult>) -> Result<SynthReport> {
        if let Some(p) = parts.iter().find(|p| p.config != self.config) {
            return Err(TendonError::InvalidArgument(format!(
                "synthesis part {} is of another configuration",
                p.part
            )));
        }
        merge(parts)
    }
}

/// One part of a synthesis: Steps 1-5 on the part `part` of the structure space.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Unit {
    /// The configuration of the whole job.
    pub config: DesignConfig,
    /// Which part (`index` of `count`).
    pub part: Shard,
}

/// The outcome of one unit: what [`merge`] needs (a part file of `tendon synth --shard`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UnitResult {
    /// [`PART_FORMAT`].
    pub format: String,
    /// The configuration of the whole job.
    pub config: DesignConfig,
    /// Which part.
    pub part: Shard,
    /// Candidate structures of the part (Steps 1-3).
    pub candidates: usize,
    /// Survivors of the part after each Step 4 filter.
    pub filters: Vec<FilterStage>,
    /// The part's Step 5 counts.
    pub estimate: WorkEstimate,
    /// The part's designs, unranked, each with its place in the enumeration order.
    pub designs: Vec<PlacedDesign>,
    /// Measured times of the part.
    pub timing: Timing,
}

/// A design of a part and its place in the one-part order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlacedDesign {
    /// See [`Place`].
    pub place: Place,
    /// The design (its `id`, `rank` and `score` are set by [`merge`]).
    pub design: Design,
}

/// Steps 1-4 of a unit done and Step 5 estimated.
pub struct Plan {
    unit: Unit,
    candidates: usize,
    places: Vec<Place>,
    admissible: Admissible,
    task: TaskModel,
    estimate: WorkEstimate,
    /// Radius evaluations expected for each admissible structure ([`evaluations_of`]).
    evaluations: Vec<f64>,
    /// Designs of the calibration sample, by admissible index, and the sample's wall time (s).
    sampled: BTreeMap<usize, PlacedDesign>,
    sample_seconds: f64,
    /// Wall time of Steps 1-4 (s).
    planned_seconds: f64,
    started: Instant,
}

impl Unit {
    fn specs(&self) -> Vec<(usize, EnumerationSpec)> {
        if self.config.structures.matrices.is_some() {
            return Vec::new();
        }
        let n = self.config.n();
        self.config
            .structures
            .tendons
            .iter()
            .enumerate()
            .map(|(k, &m)| {
                let mut spec = EnumerationSpec::new(n, m);
                spec.shard = self.part;
                (k, spec)
            })
            .collect()
    }

    /// Steps 1-3 (this part's candidate structures and their places), then Step 4 and the
    /// first estimate of Step 5. Each enumeration is the one enumeration job
    /// ([`EnumerationJob`]): its estimate, measured on a sample of its own work units, is a note
    /// of `progress` before it runs, and it is refused past the limit unless `force`.
    pub fn plan(&self, force: bool, progress: &dyn Progress) -> Result<Plan> {
        let started = Instant::now();
        self.config.validate()?;
        let cfg = &self.config;
        let (mut structures, mut places) = (Vec::new(), Vec::new());
        if let Some(list) = &cfg.structures.matrices {
            for (j, a) in list.iter().enumerate() {
                if j % self.part.count == self.part.index {
                    structures.push(a.clone());
                    places.push([0, j, 0]);
                }
            }
        }
        for (k, spec) in self.specs() {
            let mut last = (usize::MAX, 0);
            let budgets = crate::design::filters::row_budgets(cfg);
            let job = if budgets.is_empty() {
                EnumerationJob::new(spec, Output::Records)?
            } else {
                EnumerationJob::within(spec, &budgets)?
            };
            job.classes(force, progress, |r| {
                last = if last.0 == r.task {
                    (r.task, last.1 + 1)
                } else {
                    (r.task, 0)
                };
                places.push([k, r.task, last.1]);
                structures.push(r.matrix);
            })?;
        }
        let n = cfg.n();
        if let Some(k) = structures.iter().position(|a| a.n() != n) {
            return Err(TendonError::Dimension {
                what: format!("joints of candidate structure {}", k + 1),
                expected: n,
                found: structures[k].n(),
            });
        }
        let candidates = structures.len();
        let admissible = admissible(structures, &cfg.filters)?;
        let places = admissible.kept.iter().map(|&i| places[i]).collect();
        let task = TaskModel::from_config(cfg);
        let estimate = WorkEstimate::new(cfg, &task, &admissible.structures);
        let evaluations = admissible
            .structures
            .iter()
            .map(|a| evaluations_of(&GeometryProblem::new(a, cfg, &task), cfg))
            .collect();
        Ok(Plan {
            unit: self.clone(),
            candidates,
            places,
            admissible,
            task,
            estimate,
            evaluations,
            sampled: BTreeMap::new(),
            sample_seconds: 0.0,
            planned_seconds: started.elapsed().as_secs_f64(),
            started,
        })
    }

    /// Steps 1-5 of this part (no size check: a cluster is the remedy for a long job).
    pub fn run(&self, progress: &dyn Progress) -> Result<UnitResult> {
        self.plan(true, progress)?.run(progress)
    }

    /// The unit as JSON (a picklable state).
    pub fn to_json(&self) -> Result<String> {
        serde_json::to_string(self).map_err(|e| TendonError::InvalidArgument(format!("unit: {e}")))
    }

    /// A unit from [`Unit::to_json`]'s text (its configuration validated again).
    pub fn from_json(text: &str) -> Result<Self> {
        let unit: Unit = serde_json::from_str(text)
            .map_err(|e| TendonError::InvalidArgument(format!("synthesis unit: {e}")))?;
        unit.config.validate()?;
        Shard::new(unit.part.index, unit.part.count)?;
        Ok(unit)
    }
}

/// The cost of `unit` with `seconds`, the work in words and the basis of the time.
fn cost(unit: &Unit, seconds: f64, work: String, basis: String) -> Cost {
    let cfg = &unit.config;
    let structures = match &cfg.structures.matrices {
        Some(list) => format!("{} given structures", list.len()),
        None => format!("tendons {:?}", cfg.structures.tendons),
    };
    let part = if unit.part.count > 1 {
        format!(", part {}", unit.part)
    } else {
        String::new()
    };
    let whole = seconds * unit.part.count as f64;
    let shards = (whole / (LIMIT_SECONDS / 10.0)).ceil();
    Cost {
        job: format!("synthesis of n = {}, {structures}{part}", cfg.n()),
        work,
        seconds,
        threads: rayon::current_num_threads().max(1),
        basis,
        shards_hint: (shards >= 2.0 && cfg.structures.matrices.is_none())
            .then_some(shards as usize),
    }
}

impl Plan {
    /// The estimate of Step 5.
    pub fn estimate(&self) -> &WorkEstimate {
        &self.estimate
    }

    /// The one cost of what is left of the part, Step 5: its expected evaluations at the time
    /// per evaluation of the calibration sample ([`Plan::calibrate`]), or before it, of one
    /// evaluation per m ([`WorkEstimate::new`]); the basis says which, and how long Steps 1-4 took.
    pub fn cost(&self) -> Cost {
        let e = &self.estimate;
        let work = format!("{} candidate structures; {}", self.candidates, e.summary());
        let steps = crate::cost::human_time(self.planned_seconds);
        let basis = if self.sampled.is_empty() {
            format!("one evaluation timed per m; Steps 1-4 took {steps}")
        } else {
            format!(
                "measured on {} of the designs in {}; Steps 1-4 took {steps}",
                self.sampled.len(),
                crate::cost::human_time(self.sample_seconds)
            )
        };
        cost(&self.unit, e.seconds, work, basis)
    }

    /// Admissible structures of the part (the work units of Step 5 and of a checkpoint).
    pub fn admissible(&self) -> usize {
        self.admissible.structures.len()
    }

    /// What identifies this part's Step 5 in a checkpoint: the configuration, the part, and a
    /// hash of the admissible structures and their places (unit `k` of the checkpoint is the
    /// `k`-th of them).
    pub fn fingerprint(&self) -> impl Serialize + '_ {
        #[derive(Serialize)]
        struct Fingerprint<'a> {
            job: &'static str,
            tendon: &'static str,
            part: String,
            admissible: usize,
            structures: String,
            config: &'a DesignConfig,
        }
        let mut h = fnv1a(b"");
        for (a, place) in self.admissible.structures.iter().zip(&self.places) {
            for p in place {
                h = fnv1a_from(h, &(*p as u64).to_le_bytes());
            }
            let entries: Vec<u8> = a.entries().iter().map(|&e| e as u8).collect();
            h = fnv1a_from(h, &entries);
        }
        Fingerprint {
            job: "synth",
            tendon: env!("CARGO_PKG_VERSION"),
            part: self.unit.part.to_string(),
            admissible: self.admissible(),
            structures: format!("{h:016x}"),
            config: &self.unit.config,
        }
    }

    /// Step 5: optimizes the radii of every admissible structure of the part.
    pub fn run(self, progress: &dyn Progress) -> Result<UnitResult> {
        self.run_with(None, progress)
    }

    /// The design of admissible structure `k`: its radii optimized and its figures.
    fn design(&self, k: usize) -> Result<PlacedDesign> {
        let (a, cfg) = (&self.admissible.structures[k], &self.unit.config);
        let geometry = GeometryProblem::new(a, cfg, &self.task).optimize(&cfg.optimizer)?;
        Ok(PlacedDesign {
            place: self.places[k],
            design: figures::figures(a, 0, &geometry, &self.task, cfg)?,
        })
    }

    /// Calibrates the estimate of Step 5 on a sample of its own work: admissible structures
    /// spread evenly over the part (golden-ratio order), skipping those `done` already, are
    /// optimized in rounds of one per thread, each timed, until the sample has run
    /// [`SAMPLE_SECONDS`] or every structure is done. The time of the others is the sample's time
    /// per expected evaluation times their expected evaluations, over the threads (a ratio
    /// estimator: structures of more radius assignments take longer). The sampled designs are
    /// the first results of [`Plan::run_with`].
    pub fn calibrate(&mut self, done: &dyn Fn(usize) -> bool) -> Result<()> {
        let started = Instant::now();
        let mut order: Vec<usize> = (0..self.admissible()).filter(|&k| !done(k)).collect();
        let phi = (5f64.sqrt() - 1.0) / 2.0;
        order.sort_by(|&a, &b| {
            let (x, y) = ((a as f64 * phi).fract(), (b as f64 * phi).fract());
            x.total_cmp(&y).then(a.cmp(&b))
        });
        let threads = rayon::current_num_threads().max(1);
        let (mut seconds, mut evaluations) = (0.0, 0.0);
        let mut rounds = order.chunks(threads);
        while started.elapsed().as_secs_f64() < SAMPLE_SECONDS {
            let Some(round) = rounds.next() else { break };
            let timed = round
                .par_iter()
                .map(|&k| {
                    let t = Instant::now();
                    self.design(k).map(|d| (k, d, t.elapsed().as_secs_f64()))
                })
                .collect::<Result<Vec<_>>>()?;
            for (k, d, t) in timed {
                seconds += t;
                evaluations += self.evaluations[k];
                self.sampled.insert(k, d);
            }
        }
        let left: Vec<usize> = order
            .into_iter()
            .filter(|k| !self.sampled.contains_key(k))
            .collect();
        let rate = if evaluations > 0.0 {
            seconds / evaluations
        } else {
            self.estimate.seconds_per_evaluation
        };
        let parallel = threads.min(left.len()).max(1) as f64;
        let e = &mut self.estimate;
        e.seconds_per_evaluation = rate;
        e.seconds = rate * left.iter().map(|&k| self.evaluations[k]).sum::<f64>() / parallel;
        self.sample_seconds = started.elapsed().as_secs_f64();
        Ok(())
    }

    /// [`Plan::run`] that takes the designs a `checkpoint` (opened with [`Plan::fingerprint`])
    /// holds, and records each other one in it as it is done (the sampled ones first).
    pub fn run_with(
        self,
        checkpoint: Option<&Checkpoint>,
        progress: &dyn Progress,
    ) -> Result<UnitResult> {
        let optimizing = Instant::now();
        let done = checkpoint.map_or(0, |c| c.done_count());
        let all = self.admissible();
        progress.start(
            "geometry",
            all.saturating_sub(done + self.sampled.len()) as u64,
        );
        let designs = (0..all)
            .into_par_iter()
            .map(|k| {
                if let Some(c) = checkpoint
                    && let Some(d) = c.get::<PlacedDesign>(k)?
                {
                    if d.place != self.places[k] {
                        return Err(TendonError::InvalidArgument(format!(
                            "checkpoint {}: design {k} is of another structure; delete it to start again",
                            c.path().display()
                        )));
                    }
                    return Ok(d);
                }
                let design = match self.sampled.get(&k) {
                    Some(d) => d.clone(),
                    None => {
                        let d = self.design(k)?;
                        progress.advance(1);
                        d
                    }
                };
                if let Some(c) = checkpoint {
                    c.record_json(k, &design)?;
                }
                Ok(design)
            })
            .collect::<Result<Vec<_>>>()?;
        if let Some(c) = checkpoint {
            c.sync()?;
        }
        let Plan {
            unit,
            candidates,
            admissible: adm,
            estimate,
            sample_seconds,
            started,
            ..
        } = self;
        let timing = Timing {
            threads: estimate.threads,
            seconds_per_evaluation: estimate.seconds_per_evaluation,
            sample_seconds,
            estimated_seconds: estimate.seconds,
            optimize_seconds: optimizing.elapsed().as_secs_f64(),
            elapsed_seconds: started.elapsed().as_secs_f64(),
        };
        Ok(UnitResult {
            format: PART_FORMAT.into(),
            config: unit.config,
            part: unit.part,
            candidates,
            filters: adm.stages,
            estimate,
            designs,
            timing,
        })
    }
}

impl UnitResult {
    /// The part as JSON text (a part file).
    pub fn to_json(&self) -> Result<String> {
        serde_json::to_string(self)
            .map(|s| s + "\n")
            .map_err(|e| TendonError::InvalidArgument(format!("synthesis part: {e}")))
    }

    /// A part from its JSON text; `source_name` names it in errors.
    pub fn from_json(text: &str, source_name: &str) -> Result<Self> {
        let part: UnitResult = serde_json::from_str(text).map_err(|e| TendonError::Parse {
            source_name: source_name.into(),
            line: e.line(),
            message: format!("not a synthesis part file of tendon synth --shard: {e}"),
        })?;
        if part.format != PART_FORMAT {
            return Err(TendonError::InvalidArgument(format!(
                "{source_name}: format '{}' is not {PART_FORMAT}",
                part.format
            )));
        }
        part.config
            .validate()
            .map_err(|e| TendonError::InvalidArgument(format!("{source_name}: {e}")))?;
        Ok(part)
    }
}

/// Merges the results of every part `0..K` of one job (in any order) into its report: the
/// counts added, the designs in the one-part enumeration order, named `{n}x{m}-{k}` and ranked.
/// Parts of different configurations, of different `K`, missing or repeated are refused.
pub fn merge(mut parts: Vec<UnitResult>) -> Result<SynthReport> {
    let bad = |m: String| TendonError::InvalidArgument(format!("synthesis parts: {m}"));
    let Some(first) = parts.first() else {
        return Err(bad("none given".into()));
    };
    let (config, count) = (first.config.clone(), first.part.count);
    for p in &parts {
        if p.config != config {
            return Err(bad(format!(
                "part {} is of another configuration than part {}",
                p.part, first.part
            )));
        }
        if p.part.count != count {
            return Err(bad(format!(
                "part {} and part {} split the job differently",
                p.part, first.part
            )));
        }
    }
    parts.sort_by_key(|p| p.part.index);
    for (i, p) in parts.iter().enumerate() {
        if p.part.index != i {
            let what = if p.part.index < i {
                "given twice"
            } else {
                "missing"
            };
            let k = if p.part.index < i { p.part.index } else { i };
            return Err(bad(format!("part {k}/{count} {what}")));
        }
    }
    if parts.len() != count {
        return Err(bad(format!("part {}/{count} missing", parts.len())));
    }
    let n = config.n();
    let candidates = parts.iter().map(|p| p.candidates).sum();
    let mut filters = parts[0].filters.clone();
    for st in &mut filters {
        st.passed = 0;
        st.passed_by_tendons.clear();
    }
    for p in &parts {
        if p.filters.len() != filters.len() {
            return Err(bad(format!("part {} has other filters", p.part)));
        }
        for (acc, st) in filters.iter_mut().zip(&p.filters) {
            acc.passed += st.passed;
            for (m, c) in &st.passed_by_tendons {
                *acc.passed_by_tendons.entry(*m).or_insert(0) += c;
            }
        }
    }
    let configurations = parts[0].estimate.configurations;
    let mut estimate = WorkEstimate::sum(parts.iter().map(|p| &p.estimate), configurations);
    let mut timing = Timing::default();
    let mut cpu = 0.0;
    for p in &parts {
        timing.threads = timing.threads.max(p.timing.threads);
        timing.estimated_seconds += p.timing.estimated_seconds;
        timing.optimize_seconds += p.timing.optimize_seconds;
        timing.sample_seconds += p.timing.sample_seconds;
        timing.elapsed_seconds += p.timing.elapsed_seconds;
        cpu += p.timing.seconds_per_evaluation * p.estimate.evaluations;
    }
    if estimate.evaluations > 0.0 {
        timing.seconds_per_evaluation = cpu / estimate.evaluations;
    }
    estimate.seconds = timing.estimated_seconds;
    estimate.seconds_per_evaluation = timing.seconds_per_evaluation;
    estimate.threads = timing.threads;
    let mut placed: Vec<PlacedDesign> = parts.into_iter().flat_map(|p| p.designs).collect();
    placed.sort_by_key(|d| d.place);
    let mut index_by_m: BTreeMap<usize, usize> = BTreeMap::new();
    let mut designs: Vec<Design> = placed
        .into_iter()
        .map(|p| {
            let mut d = p.design;
            let k = index_by_m.entry(d.tendons).or_insert(0);
            *k += 1;
            d.id = figures::design_id(n, d.tendons, *k - 1);
            d
        })
        .collect();
    rank::rank(&mut designs, &config.rank);
    Ok(SynthReport {
        config,
        candidates,
        filters,
        estimate,
        designs,
        timing,
    })
}

/// A whole synthesis as the CLI and Python run it: the configuration and what to write.
#[derive(Debug, Clone)]
pub struct SynthRun {
    /// The configuration.
    pub config: DesignConfig,
    /// Top designs drawn and listed (default `rank.top`), at least 1.
    pub top: Option<usize>,
    /// Report directory (or, with `shard`, the part file); nothing is written without it.
    pub out: Option<PathBuf>,
    /// Also write each drawn design as a MuJoCo model.
    pub mjcf: Option<TendonKind>,
    /// Run even past [`LIMIT_SECONDS`].
    pub force: bool,
    /// Only this part of the job, written as a part file to `out`.
    pub shard: Option<Shard>,
    /// Checkpoint file of Step 5: designs recorded as they are done, taken from it on a rerun.
    pub checkpoint: Option<PathBuf>,
}

/// What a [`SynthRun`] produced.
#[derive(Debug, Clone)]
pub enum Outcome {
    /// The report, the number of top designs and the files written (report.json last).
    Report {
        /// The report, schematics named.
        report: SynthReport,
        /// Top designs drawn and listed.
        top: usize,
        /// Files written.
        files: Vec<PathBuf>,
    },
    /// A part of a sharded run and the part file written.
    Part {
        /// The part.
        part: UnitResult,
        /// The part file.
        file: PathBuf,
    },
}

impl SynthRun {
    /// A run of `config` that writes nothing, with the defaults.
    pub fn new(config: DesignConfig) -> Self {
        SynthRun {
            config,
            top: None,
            out: None,
            mjcf: None,
            force: false,
            shard: None,
            checkpoint: None,
        }
    }

    /// Checks everything that can be checked before the work: the configuration, `top`, the MuJoCo
    /// export's needs and that the outputs can be written. Returns the number of top designs.
    pub fn check(&self) -> Result<usize> {
        self.config.validate()?;
        let top = self.top.unwrap_or(self.config.rank.top);
        if top == 0 {
            return Err(TendonError::InvalidArgument(
                "top must be at least 1, got 0".into(),
            ));
        }
        if let Some(kind) = self.mjcf {
            mjcf::check_config(&self.config, kind)?;
        }
        if let Some(s) = self.shard {
            Shard::new(s.index, s.count)?;
        }
        if let Some(c) = &self.checkpoint {
            check_writable(c, false)?;
        }
        match (&self.out, self.shard) {
            (Some(out), Some(_)) => check_writable(out, false)?,
            (Some(out), None) => check_writable(out, true)?,
            (None, Some(s)) => {
                return Err(TendonError::InvalidArgument(format!(
                    "shard {s}: a part needs an output file for its part"
                )));
            }
            (None, None) => {}
        }
        Ok(top)
    }

    /// The whole job: checks, Steps 1-4, one estimate (`progress.note`), the limit, Step 5, and
    /// the report (or the part file) written whole.
    pub fn run(&self, progress: &dyn Progress) -> Result<Outcome> {
        self.check()?;
        let unit = SynthJob::new(self.config.clone())?.unit(self.shard.unwrap_or(Shard::WHOLE))?;
        let mut plan = unit.plan(self.force, progress)?;
        // An existing checkpoint is opened (and checked) before the estimate, which counts only
        // the designs it lacks; a new one is created only once the job is accepted.
        let mut checkpoint = match &self.checkpoint {
            Some(path) if path.exists() => Some(Checkpoint::open(path, &plan.fingerprint())?),
            _ => None,
        };
        let in_checkpoint = |cost: &mut Cost, c: &Option<Checkpoint>| {
            if let Some(c) = c {
                cost.work += &format!(
                    "; {} of the designs in checkpoint {}",
                    c.done_count(),
                    c.path().display()
                );
            }
        };
        // A first bound from one timed evaluation per m refuses a hopeless job before the
        // sample (one design of it alone may take longer than a sample should).
        let mut first = plan.cost();
        if let Some(c) = &checkpoint {
            let all = plan.admissible().max(1);
            first.seconds *= (all - c.done_count().min(all)) as f64 / all as f64;
        }
        in_checkpoint(&mut first, &checkpoint);
        if first.seconds > LIMIT_SECONDS {
            first.check(self.force, ADVICE)?;
        }
        plan.calibrate(&|k| checkpoint.as_ref().is_some_and(|c| c.is_done(k)))?;
        let mut cost = plan.cost();
        in_checkpoint(&mut cost, &checkpoint);
        progress.note(&cost.summary());
        cost.check(self.force, ADVICE)?;
        if let (None, Some(path)) = (&checkpoint, &self.checkpoint) {
            checkpoint = Some(Checkpoint::open(path, &plan.fingerprint())?);
        }
        let part = plan.run_with(checkpoint.as_ref(), progress)?;
        match (self.shard, &self.out) {
            (Some(_), Some(file)) => {
                write_atomic(file, part.to_json()?.as_bytes())?;
                Ok(Outcome::Part {
                    part,
                    file: file.clone(),
                })
            }
            _ => self.finish(vec![part]),
        }
    }

    /// The report of the job's parts (computed elsewhere: a cluster, part files): merged, its
    /// schematics named, and written to `out` with the MuJoCo models when asked.
    pub fn finish(&self, parts: Vec<UnitResult>) -> Result<Outcome> {
        let top = self.check()?;
        let mut report = SynthJob::new(self.config.clone())?.merge(parts)?;
        self.write(&mut report, top)
    }

    /// `tendon synth --merge`: the report of the part files `paths` (their configuration is the
    /// run's: `self.config` is replaced by theirs), written like [`SynthRun::finish`].
    pub fn merge_files(mut self, paths: &[PathBuf]) -> Result<Outcome> {
        let mut parts = Vec::with_capacity(paths.len());
        for p in paths {
            let text = std::fs::read_to_string(p).map_err(|e| TendonError::Io {
                path: p.display().to_string(),
                message: e.to_string(),
            })?;
            parts.push(UnitResult::from_json(&text, &p.display().to_string())?);
        }
        if let Some(first) = parts.first() {
            self.config = first.config.clone();
        }
        self.shard = None;
        let top = self.check()?;
        let mut report = merge(parts)?;
        self.write(&mut report, top)
    }

    fn write(&self, report: &mut SynthReport, top: usize) -> Result<Outcome> {
        report::name_schematics(report, top);
        let files = match &self.out {
            Some(dir) => {
                let models = match self.mjcf {
                    Some(kind) => mjcf::drawn_designs(report, kind)?,
                    None => Vec::new(),
                };
                report::write(report, dir, top, &models)?
            }
            None => Vec::new(),
        };
        Ok(Outcome::Report {
            report: report.clone(),
            top,
            files,
        })
    }
}

/// The report of a configuration computed here in one part, without size check or files.
pub fn synthesize_here(cfg: &DesignConfig, progress: &dyn Progress) -> Result<SynthReport> {
    let unit = SynthJob::new(cfg.clone())?.unit(Shard::WHOLE)?;
    merge(vec![unit.run(progress)?])
}

/// Runs Algorithm 4 on the configuration here, in one part (no size check and no files: see
/// [`SynthRun`]).
pub fn synthesize(cfg: &DesignConfig, progress: &dyn Progress) -> Result<SynthReport> {
    synthesize_here(cfg, progress)
}

/// Steps 4-5 on given candidate structures (each n = the mechanism's joints): [`synthesize`] of
/// `cfg` with `structures.matrices` set to them.
pub fn synthesize_structures(
    cfg: &DesignConfig,
    structures: Vec<tendon_core::NormalizedMatrix>,
    progress: &dyn Progress,
) -> Result<SynthReport> {
    let mut cfg = cfg.clone();
    cfg.structures.matrices = Some(structures);
    synthesize(&cfg, progress)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::NoProgress;
    use tendon_core::NormalizedMatrix;

    /// A two-joint finger with 3 or 4 tendons (16 candidates): quick in a debug build.
    const SMALL: &str = include_str!("../tests/data/finger_2dof.toml");

    fn small() -> DesignConfig {
        DesignConfig::from_toml_str(SMALL, "small").unwrap()
    }

    /// Everything of a report but its measured times.
    fn untimed(r: &SynthReport) -> (usize, Vec<FilterStage>, usize, u64, Vec<Design>) {
        (
            r.candidates,
            r.filters.clone(),
            r.estimate.structures,
            r.estimate.evaluations.to_bits(),
            r.designs.clone(),
        )
    }

    fn merged(job: &SynthJob, k: usize) -> SynthReport {
        let mut results: Vec<UnitResult> = job
            .units(k)
            .unwrap()
            .iter()
            .map(|u| u.run(&NoProgress).unwrap())
            .collect();
        results.reverse();
        job.merge(results).unwrap()
    }

    #[test]
    fn units_merged_in_any_order_give_the_one_part_report() {
        let job = SynthJob::new(small()).unwrap();
        let local = synthesize_here(job.config(), &NoProgress).unwrap();
        assert_eq!(local.candidates, 16);
        assert!(local.designs.len() > 2, "{}", local.designs.len());
        for k in [2, 5, 64] {
            assert_eq!(untimed(&merged(&job, k)), untimed(&local), "k = {k}");
        }
    }

    #[test]
    fn given_structures_are_dealt_round_robin() {
        let mut cfg = small();
        let all = synthesize_here(&cfg, &NoProgress).unwrap();
        cfg.structures.matrices = Some(
            all.designs
                .iter()
                .map(|d| NormalizedMatrix::from_rows(&d.structure).unwrap())
                .collect(),
        );
        let job = SynthJob::new(cfg).unwrap();
        let local = synthesize_here(job.config(), &NoProgress).unwrap();
        assert_eq!(local.candidates, all.designs.len());
        for k in [3, 100] {
            assert_eq!(untimed(&merged(&job, k)), untimed(&local), "k = {k}");
        }
    }

    #[test]
    fn units_and_results_cross_json_exactly() {
        let job = SynthJob::new(small()).unwrap();
        let unit = &job.units(3).unwrap()[1];
        assert_eq!(&Unit::from_json(&unit.to_json().unwrap()).unwrap(), unit);
        let r = unit.run(&NoProgress).unwrap();
        assert!(!r.designs.is_empty());
        let mut back = UnitResult::from_json(&r.to_json().unwrap(), "part").unwrap();
        // The estimate's times are not in the part file; its `timing` holds them.
        assert_eq!(
            back.estimate.evaluations.to_bits(),
            r.estimate.evaluations.to_bits()
        );
        assert_eq!(back.estimate.seconds, 0.0);
        back.estimate = r.estimate.clone();
        assert_eq!(back, r);
        let e = UnitResult::from_json("{}", "part-1")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("part-1") && e.contains("not a synthesis part file"),
            "{e}"
        );
    }

    #[test]
    fn missing_repeated_and_foreign_parts_are_refused() {
        let job = SynthJob::new(small()).unwrap();
        let parts: Vec<UnitResult> = job
            .units(3)
            .unwrap()
            .iter()
            .map(|u| u.run(&NoProgress).unwrap())
            .collect();
        let msg = |p: Vec<UnitResult>| job.merge(p).unwrap_err().to_string();
        assert!(msg(parts[..2].to_vec()).contains("part 2/3 missing"));
        let twice = vec![parts[0].clone(), parts[0].clone(), parts[2].clone()];
        assert!(msg(twice).contains("part 0/3 given twice"));
        assert!(msg(Vec::new()).contains("none given"));
        let mut other = small();
        other.rank.top = 3;
        let foreign = SynthJob::new(other).unwrap().units(3).unwrap()[0]
            .run(&NoProgress)
            .unwrap();
        let mixed = vec![foreign, parts[1].clone(), parts[2].clone()];
        assert!(msg(mixed).contains("another configuration"));
    }

    #[test]
    fn outputs_are_checked_first() {
        let mut run = SynthRun::new(small());
        run.out = Some("/proc/x".into());
        let e = run.run(&NoProgress).unwrap_err().to_string();
        assert!(e.starts_with("/proc/x: cannot write in /proc"), "{e}");
        run.out = None;
        run.top = Some(0);
        let e = run.check().unwrap_err().to_string();
        assert!(e.contains("top must be at least 1, got 0"), "{e}");
    }
}

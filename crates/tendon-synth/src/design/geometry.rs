//! Step 5: choose catalogue pulley radii for one admissible structure.
//!
//! Each non-zero entry `s_ji` of the normalized structure becomes `s_ji · r_ji` (eq 9 with real
//! radii). With [`Sharing::Pulley`] every pulley has its own radius, with [`Sharing::Joint`] all
//! pulleys of a joint share one; a joint's choices are the catalogue radii up to the joint's
//! `max_radius`. The objective is Ludvig's min-max criterion (eq 43) in the worst case over the task,
//! `max_{τ∈T} F*(τ)`, evaluated exactly by [`TaskModel::worst_case`]; ties are broken by the mean of
//! the local worst cases, so that descent can move on plateaus of the max.
//!
//! Method: when the number of assignments `Π_k |choices_k|` is at most `optimizer.exact_limit`,
//! every assignment is evaluated (exact optimum over the catalogue). Otherwise coordinate descent:
//! from the all-largest assignment and from `optimizer.restarts` seeded random ones, repeatedly set
//! each variable to its best value given the others until a full sweep improves nothing; the best
//! local optimum is kept. The integration tests check it against 1000 random assignments.

use super::config::{DesignConfig, Optimizer, Sharing};
use super::force::MinMaxDual;
use super::task::{TaskModel, WorstCase};
use nalgebra::DMatrix;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use tendon_core::{NormalizedMatrix, Result, TendonError};

/// The radius-choice problem of one structure.
#[derive(Debug, Clone)]
pub struct GeometryProblem<'a> {
    signs: &'a NormalizedMatrix,
    task: &'a TaskModel,
    /// For every pulley (j, i) with a non-zero sign, the index of its variable.
    pulley_var: Vec<Option<usize>>,
    /// Allowed radii of each variable (m), ascending.
    choices: Vec<Vec<f64>>,
}

/// Value of one assignment: the worst case (∞ when the radii make the structure infeasible).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Objective {
    /// Worst-case largest tendon force (N).
    pub peak_force: f64,
    /// Tie-break: mean local worst case (N).
    pub mean_force: f64,
}

impl Objective {
    fn better_than(&self, other: &Objective) -> bool {
        let tol = 1e-9 * other.peak_force.abs().max(1e-300);
        self.peak_force < other.peak_force - tol
            || (self.peak_force <= other.peak_force + tol
                && self.mean_force < other.mean_force * (1.0 - 1e-12))
    }
}

/// The optimized geometry of one structure.
#[derive(Debug, Clone)]
pub struct Geometry {
    /// Chosen radius index of each variable.
    pub pick: Vec<usize>,
    /// Real structure matrix (m×n), signed radii in m.
    pub matrix: DMatrix<f64>,
    /// The worst case over the task.
    pub worst: WorstCase,
    /// Assignments evaluated.
    pub evaluations: u64,
    /// True when every assignment was evaluated (the optimum over the catalogue).
    pub exhaustive: bool,
}

impl<'a> GeometryProblem<'a> {
    /// Sets up the variables of `signs` under the catalogue and sharing rule of `cfg`.
    pub fn new(signs: &'a NormalizedMatrix, cfg: &DesignConfig, task: &'a TaskModel) -> Self {
        let (m, n) = (signs.m(), signs.n());
        let mut pulley_var = vec![None; m * n];
        let mut choices = Vec::new();
        let mut joint_var = vec![None; n];
        for j in 0..m {
            for i in 0..n {
                if signs.get(j, i) == 0 {
                    continue;
                }
                let var = match cfg.pulleys.sharing {
                    Sharing::Joint => *joint_var[i].get_or_insert_with(|| {
                        choices.push(cfg.radii_at(i));
                        choices.len() - 1
                    }),
                    Sharing::Pulley => {
                        choices.push(cfg.radii_at(i));
                        choices.len() - 1
                    }
                };
                pulley_var[j * n + i] = Some(var);
            }
        }
        GeometryProblem {
            signs,
            task,
            pulley_var,
            choices,
        }
    }

    /// Allowed radii of each variable.
    pub fn choices(&self) -> &[Vec<f64>] {
        &self.choices
    }

    /// Number of assignments `Π_k |choices_k|` (saturating).
    pub fn assignments(&self) -> u64 {
        self.choices
            .iter()
            .fold(1u64, |acc, c| acc.saturating_mul(c.len() as u64))
    }

    /// The real structure matrix of an assignment (radius index per variable).
    pub fn matrix(&self, pick: &[usize]) -> DMatrix<f64> {
        let (m, n) = (self.signs.m(), self.signs.n());
        DMatrix::from_fn(m, n, |j, i| match self.pulley_var[j * n + i] {
            Some(v) => f64::from(self.signs.get(j, i)) * self.choices[v][pick[v]],
            None => 0.0,
        })
    }

    /// Evaluates an assignment exactly.
    pub fn evaluate(&self, pick: &[usize]) -> Objective {
        match MinMaxDual::new(&self.matrix(pick)) {
            Ok(d) => {
                let w = self.task.worst_case(&d);
                Objective {
                    peak_force: w.peak_force,
                    mean_force: w.mean_force,
                }
            }
            Err(_) => Objective {
                peak_force: f64::INFINITY,
                mean_force: f64::INFINITY,
            },
        }
    }

    /// Optimizes the radii (exhaustive or coordinate descent, see the module docs).
    pub fn optimize(&self, opt: &Optimizer) -> Result<Geometry> {
        let total = self.assignments();
        let (pick, evaluations, exhaustive) = if total <= opt.exact_limit {
            let (p, _) = self.exhaustive();
            (p, total, true)
        } else {
            let mut rng = StdRng::seed_from_u64(opt.seed);
            let mut starts = vec![self.choices.iter().map(|c| c.len() - 1).collect::<Vec<_>>()];
            for _ in 0..opt.restarts {
                starts.push(
                    self.choices
                        .iter()
                        .map(|c| rng.random_range(0..c.len()))
                        .collect(),
                );
            }
            let mut best: Option<(Vec<usize>, Objective)> = None;
            let mut evals = 0;
            for start in starts {
                let (p, o, e) = self.descend(start);
                evals += e;
                if best.as_ref().is_none_or(|(_, b)| o.better_than(b)) {
                    best = Some((p, o));
                }
            }
            (best.expect("at least one start").0, evals, false)
        };
        let matrix = self.matrix(&pick);
        let dual = MinMaxDual::new(&matrix).map_err(|_| {
            TendonError::Infeasible(format!(
                "no catalogue radii make structure {:?} feasible",
                self.signs.to_rows()
            ))
        })?;
        Ok(Geometry {
            worst: self.task.worst_case(&dual),
            pick,
            matrix,
            evaluations,
            exhaustive,
        })
    }

    fn exhaustive(&self) -> (Vec<usize>, Objective) {
        let k = self.choices.len();
        let mut pick = vec![0; k];
        let mut best = (pick.clone(), self.evaluate(&pick));
        loop {
            let mut p = 0;
            loop {
                if p == k {
                    return best;
                }
                pick[p] += 1;
                if pick[p] < self.choices[p].len() {
                    break;
                }
                pick[p] = 0;
                p += 1;
            }
            let o = self.evaluate(&pick);
            if o.better_than(&best.1) {
                best = (pick.clone(), o);
            }
        }
    }

    fn descend(&self, mut pick: Vec<usize>) -> (Vec<usize>, Objective, u64) {
        let mut cur = self.evaluate(&pick);
        let mut evals = 1;
        loop {
            let mut improved = false;
            for v in 0..pick.len() {
                let keep = pick[v];
                let mut best = (keep, cur);
                for c in 0..self.choices[v].len() {
                    if c == keep {
                        continue;
                    }
                    pick[v] = c;
                    let o = self.evaluate(&pick);
                    evals += 1;
                    if o.better_than(&best.1) {
                        best = (c, o);
                    }
                }
                pick[v] = best.0;
                if best.0 != keep {
                    cur = best.1;
                    improved = true;
                }
            }
            if !improved {
                return (pick, cur, evals);
            }
        }
    }
}

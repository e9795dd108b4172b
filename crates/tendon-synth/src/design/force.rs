//! The min-max inverse torque task (Ludvig eq 43) and its worst case over a task.
//!
//! For a real structure `A` (m×n, signed pulley radii in metres) and joint torques `τ`, the
//! min-max tendon force is the LP
//!
//! ```text
//! F*(τ) = min t  s.t.  Aᵀ f = τ,  0 ≤ f ≤ t            (eq 12 with criterion 43)
//! ```
//!
//! [`min_max_lp`] solves it with clarabel (`tendon_core::inverse::distribute`); this is the reference.
//!
//! The fast path is exact too. LP duality gives `F*(τ) = max { τ·y : Σⱼ (aⱼ·y)⁺ ≤ 1 }`: the dual
//! feasible set `D` is a polytope (for a feasible `A`) and the function `g(y) = Σⱼ (aⱼ·y)⁺` is
//! linear on each cell of the central hyperplane arrangement `{aⱼ·y = 0}`. A vertex of `D` cannot
//! lie inside a cell of dimension ≥ 2 (there `{g = 1}` is flat), so every vertex lies on a ray of the
//! arrangement: the null direction `d` of some n−1 linearly independent rows, scaled to `g(d) = 1`.
//! [`MinMaxDual`] keeps these `2·C(m, n−1)` candidate points; then
//!
//! * `F*(τ) = max_v τ·v` (one dot product per candidate),
//! * over a box of torques, `max_τ F*(τ) = max_v Σᵢ max(loᵢ vᵢ, hiᵢ vᵢ)` (the worst case sits at a vertex
//!   of the box, as `F*` is convex),
//! * over fingertip forces `|F| ≤ F₀` mapped by `τ = Jᵀ F`, `max F*(Jᵀ F) = F₀ · max_v |J v|`: exact
//!   over the whole force ball, no sampling of directions.
//!
//! A ray with `g(d) = 0` (or no ray at all) means `D` is unbounded: some torque cannot be produced
//! with `f ≥ 0` and the structure is not feasible (Ludvig Lemma 4).

use nalgebra::DMatrix;
use tendon_core::inverse::{Criterion, Distribution, Options, distribute};
use tendon_core::{Result, StructureMatrix, TendonError};

/// Candidate dual vertices of the min-max task of one structure (see the module docs).
#[derive(Debug, Clone)]
pub struct MinMaxDual {
    n: usize,
    /// Candidates, `n` entries each, flattened.
    points: Vec<f64>,
}

impl MinMaxDual {
    /// Builds the candidates of `a` (m×n). Fails with [`TendonError::Infeasible`] when some joint
    /// torque cannot be produced by non-negative tendon forces.
    pub fn new(a: &DMatrix<f64>) -> Result<Self> {
        let (m, n) = a.shape();
        let scale = a.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        if scale == 0.0 {
            return Err(TendonError::Infeasible(
                "every pulley radius is zero".into(),
            ));
        }
        let mut points = Vec::new();
        let mut subset: Vec<usize> = (0..n - 1).collect();
        let mut d = vec![0.0; n];
        loop {
            if null_direction(a, &subset, &mut d, scale) {
                for sign in [1.0, -1.0] {
                    let g: f64 = (0..m).map(|j| (sign * dot_row(a, j, &d)).max(0.0)).sum();
                    let dn = d.iter().map(|x| x * x).sum::<f64>().sqrt();
                    if g <= 1e-12 * scale * dn {
                        return Err(TendonError::Infeasible(format!(
                            "no tendon pulls against joint-torque direction {:?}",
                            d.iter().map(|x| sign * x / dn).collect::<Vec<_>>()
                        )));
                    }
                    points.extend(d.iter().map(|x| sign * x / g));
                }
            }
            if !next_subset(&mut subset, m) {
                break;
            }
        }
        if points.is_empty() {
            return Err(TendonError::Infeasible(format!(
                "rank of the structure is below {n} (synergetic joints)"
            )));
        }
        Ok(MinMaxDual { n, points })
    }

    /// Number of joints.
    pub fn n(&self) -> usize {
        self.n
    }

    fn iter(&self) -> impl Iterator<Item = &[f64]> {
        self.points.chunks_exact(self.n)
    }

    /// `F*(τ)`, the least possible largest tendon force for joint torques `tau` (eq 43), in N when
    /// `tau` is in N·m and `A` in m.
    pub fn peak(&self, tau: &[f64]) -> f64 {
        self.iter()
            .map(|v| v.iter().zip(tau).map(|(a, b)| a * b).sum::<f64>())
            .fold(0.0, f64::max)
    }

    /// Worst case of `F*` over the torque box `lo ≤ τ ≤ hi` (exact).
    pub fn peak_box(&self, lo: &[f64], hi: &[f64]) -> f64 {
        self.iter()
            .map(|v| {
                v.iter()
                    .zip(lo.iter().zip(hi))
                    .map(|(&vi, (&l, &h))| (vi * l).max(vi * h))
                    .sum::<f64>()
            })
            .fold(0.0, f64::max)
    }

    /// Worst case of `F*(Jᵀ F)` over fingertip forces `|F| ≤ force` (exact), with the force `F`
    /// that attains it. `jac` is the d×n fingertip Jacobian (d = 2 planar, 3 spatial).
    pub fn peak_ball(&self, jac: &DMatrix<f64>, force: f64) -> (f64, Vec<f64>) {
        let mut best = (0.0, vec![0.0; jac.nrows()]);
        for v in self.iter() {
            let jv: Vec<f64> = (0..jac.nrows())
                .map(|r| (0..self.n).map(|c| jac[(r, c)] * v[c]).sum())
                .collect();
            let norm = jv.iter().map(|x| x * x).sum::<f64>().sqrt();
            if force * norm > best.0 {
                best = (force * norm, jv.iter().map(|x| force * x / norm).collect());
            }
        }
        best
    }
}

fn dot_row(a: &DMatrix<f64>, j: usize, d: &[f64]) -> f64 {
    (0..a.ncols()).map(|i| a[(j, i)] * d[i]).sum()
}

/// Next (n−1)-subset of `0..m` in lexicographic order; false after the last.
fn next_subset(s: &mut [usize], m: usize) -> bool {
    let k = s.len();
    for p in (0..k).rev() {
        if s[p] < m - k + p {
            s[p] += 1;
            for q in p + 1..k {
                s[q] = s[q - 1] + 1;
            }
            return true;
        }
    }
    false
}

/// The null direction of the rows `subset` (n−1 of them) of `a` by the generalized cross product
/// `dᵢ = (−1)ⁱ det(M without column i)`; false when the rows are dependent.
fn null_direction(a: &DMatrix<f64>, subset: &[usize], d: &mut [f64], scale: f64) -> bool {
    let n = a.ncols();
    let k = n - 1;
    let mut minor = DMatrix::<f64>::zeros(k, k);
    let mut norm = 0.0;
    for (i, di) in d.iter_mut().enumerate() {
        for (r, &row) in subset.iter().enumerate() {
            for (c, col) in (0..n).filter(|&c| c != i).enumerate() {
                minor[(r, c)] = a[(row, col)];
            }
        }
        let det = if k == 0 { 1.0 } else { minor.determinant() };
        *di = if i % 2 == 0 { det } else { -det };
        norm += *di * *di;
    }
    norm.sqrt() > 1e-9 * scale.powi(k as i32)
}

/// The min-max LP (eq 43) at `tau` through `tendon_core::inverse::distribute` (clarabel, no
/// closed form): the reference for [`MinMaxDual`], and the per-tendon forces of a design.
pub fn min_max_lp(a: &DMatrix<f64>, tau: &[f64]) -> Result<Distribution> {
    let opts = Options {
        criterion: Criterion::Max,
        solver_only: true,
        ..Options::default()
    };
    distribute(&StructureMatrix::from_dmatrix(a)?, tau, &opts)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn radii_matrix(signs: &[i8], radii: &[f64], n: usize) -> DMatrix<f64> {
        let m = signs.len() / n;
        DMatrix::from_fn(m, n, |j, i| f64::from(signs[j * n + i]) * radii[j * n + i])
    }

    #[test]
    fn one_joint_two_tendons_closed_form() {
        // A = [r1; -r2]: F*(τ) = τ/r1 for τ > 0, -τ/r2 for τ < 0 (eq 5-6 with radii).
        let a = DMatrix::from_row_slice(2, 1, &[0.01, -0.005]);
        let d = MinMaxDual::new(&a).unwrap();
        assert!((d.peak(&[1.0]) - 100.0).abs() < 1e-9);
        assert!((d.peak(&[-1.0]) - 200.0).abs() < 1e-9);
        assert!((d.peak_box(&[-0.5], &[2.0]) - 200.0).abs() < 1e-9);
    }

    #[test]
    fn infeasible_structures_are_refused() {
        // Both tendons pull the same way on joint 2.
        let a = DMatrix::from_row_slice(3, 2, &[1.0, 1.0, -1.0, 1.0, 0.0, 1.0]);
        assert!(matches!(
            MinMaxDual::new(&a),
            Err(TendonError::Infeasible(_))
        ));
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]
        /// The dual-vertex evaluation equals the clarabel LP on random feasible structures.
        #[test]
        fn dual_vertices_match_the_lp(
            n in 1usize..=4,
            extra in 1usize..=3,
            seed in proptest::collection::vec(-1i8..=1, 28),
            radii in proptest::collection::vec(0.003f64..0.012, 28),
            tau in proptest::collection::vec(-1.0f64..1.0, 4),
        ) {
            let m = n + extra;
            let signs = &seed[..m * n];
            let a = radii_matrix(signs, &radii[..m * n], n);
            let tau = &tau[..n];
            match MinMaxDual::new(&a) {
                Ok(d) => {
                    let lp = min_max_lp(&a, tau).unwrap();
                    let fast = d.peak(tau);
                    prop_assert!((fast - lp.objective).abs() <= 1e-5 * (1.0 + lp.objective),
                        "fast {fast} lp {}", lp.objective);
                }
                Err(_) => {
                    // Infeasible: some ±e_i has no non-negative solution.
                    let refused = (0..n).any(|i| [1.0, -1.0].iter().any(|&s| {
                        let mut t = vec![0.0; n];
                        t[i] = s;
                        min_max_lp(&a, &t).is_err()
                    }));
                    prop_assert!(refused);
                }
            }
        }
    }

    #[test]
    fn ball_worst_case_dominates_sampled_directions() {
        let a = DMatrix::from_row_slice(
            4,
            3,
            &[
                0.01, 0.008, 0.006, -0.01, -0.008, 0.006, 0.0, 0.008, -0.006, 0.0, -0.008, -0.006,
            ],
        );
        let d = MinMaxDual::new(&a).unwrap();
        let jac = DMatrix::from_row_slice(2, 3, &[-0.05, -0.03, -0.01, 0.06, 0.03, 0.02]);
        let (peak, f) = d.peak_ball(&jac, 10.0);
        let mut sampled: f64 = 0.0;
        for k in 0..720 {
            let th = k as f64 * std::f64::consts::TAU / 720.0;
            let force = [10.0 * th.cos(), 10.0 * th.sin()];
            let tau: Vec<f64> = (0..3)
                .map(|i| jac[(0, i)] * force[0] + jac[(1, i)] * force[1])
                .collect();
            sampled = sampled.max(min_max_lp(&a, &tau).unwrap().objective);
        }
        assert!(sampled <= peak * (1.0 + 1e-6));
        assert!(sampled >= peak * (1.0 - 1e-3), "{sampled} vs {peak}");
        let tau: Vec<f64> = (0..3)
            .map(|i| jac[(0, i)] * f[0] + jac[(1, i)] * f[1])
            .collect();
        assert!((d.peak(&tau) - peak).abs() < 1e-9 * peak);
    }
}

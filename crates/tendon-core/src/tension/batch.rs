//! Batches of tension solves: a sequence of particular solutions f̄_p,k (or of wrenches F^B_k,
//! mapped by Ḡ_K̄^R of (21)) solved one after the other by one [`TensionOptimizer`], each solve
//! warm-started from the one before (a trajectory sampled at the control rate of section V).
//!
//! These allocate their results (one [`TensionSolution`] per solve); a real-time loop calls
//! [`TensionOptimizer::solve`] itself.

use super::optimizer::{TensionOptimizer, TensionSolution};
use crate::error::{Result, TendonError};
use crate::model::system::particular_into;
use nalgebra::{DMatrix, DMatrixView};

/// The basis E of a batch: one shared by every solve, or one per solve.
#[derive(Debug, Clone, Copy)]
pub enum Bases<'a> {
    /// The same E ((s + r) × e) for every solve.
    Shared(DMatrixView<'a, f64>),
    /// E_k for solve k (one per particular solution or wrench, each (s + r) × e).
    Each(&'a [DMatrix<f64>]),
}

impl<'a> Bases<'a> {
    /// E of solve `k`.
    fn get(&self, k: usize) -> DMatrixView<'a, f64> {
        match *self {
            Bases::Shared(e) => e,
            Bases::Each(es) => es[k].as_view(),
        }
    }

    /// Checks that there is one basis per solve (always true for a shared one).
    fn check(&self, solves: usize) -> Result<()> {
        match *self {
            Bases::Each(es) if es.len() != solves => Err(TendonError::Dimension {
                what: "bases E_k of the batch (one per solve)".into(),
                expected: solves,
                found: es.len(),
            }),
            _ => Ok(()),
        }
    }
}

impl TensionOptimizer {
    /// Solves f̄ = f̄_p,k + E_k y for every particular solution f̄_p,k (length s + r) in order,
    /// each with [`TensionOptimizer::solve`]. With `warm_start`, solve k > 0 starts from solve
    /// k − 1; the first solve of the batch is cold. Returns one solution per particular
    /// solution; stops at the first bad input (the error names it).
    pub fn solve_batch<P: AsRef<[f64]>>(
        &mut self,
        particulars: &[P],
        bases: Bases<'_>,
        warm_start: bool,
    ) -> Result<Vec<TensionSolution>> {
        bases.check(particulars.len())?;
        let mut out = Vec::with_capacity(particulars.len());
        for (k, p) in particulars.iter().enumerate() {
            let sol = self.solve(p.as_ref(), bases.get(k), warm_start && k > 0)?;
            out.push(sol.clone());
        }
        Ok(out)
    }

    /// [`TensionOptimizer::solve_batch`] for wrenches: each F^B_k (6n) is mapped to its
    /// particular solution f̄_p,k = Ḡ_K̄^R F^B_k (21) by `right_inverse` ((s + r) × 6n, e.g.
    /// [`crate::model::ForceDistribution::right_inverse`]) first.
    pub fn solve_wrenches<W: AsRef<[f64]>>(
        &mut self,
        wrenches: &[W],
        right_inverse: DMatrixView<'_, f64>,
        bases: Bases<'_>,
        warm_start: bool,
    ) -> Result<Vec<TensionSolution>> {
        let dim = self.layout().dim;
        if right_inverse.nrows() != dim {
            return Err(TendonError::Dimension {
                what: "rows of the right inverse Ḡ_K̄^R (length s + r of f̄)".into(),
                expected: dim,
                found: right_inverse.nrows(),
            });
        }
        let particulars = wrenches
            .iter()
            .enumerate()
            .map(|(k, w)| {
                let w = w.as_ref();
                if w.len() != right_inverse.ncols() {
                    return Err(TendonError::InvalidArgument(format!(
                        "wrench {} has {} entries but right_inverse has {} columns",
                        k + 1,
                        w.len(),
                        right_inverse.ncols()
                    )));
                }
                let mut p = vec![0.0; dim];
                particular_into(right_inverse, w, &mut p)?;
                Ok(p)
            })
            .collect::<Result<Vec<_>>>()?;
        self.solve_batch(&particulars, bases, warm_start)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tension::Settings;
    use crate::tension::synthetic::{Shape, Stream, instance};

    /// Particular solutions near `p`: a trajectory of `k` small random steps.
    fn trajectory(p: &[f64], k: usize, seed: u64) -> Vec<Vec<f64>> {
        let mut rng = Stream::new(seed);
        let mut cur = p.to_vec();
        (0..k)
            .map(|_| {
                for v in cur.iter_mut() {
                    *v += 0.05 * (rng.uniform() - 0.5);
                }
                cur.clone()
            })
            .collect()
    }

    /// The loop the Python layer ran before the batch moved here: one `solve` per row,
    /// warm-started from the previous row except the first.
    fn per_call(
        opt: &mut TensionOptimizer,
        ps: &[Vec<f64>],
        es: &[DMatrix<f64>],
        warm: bool,
    ) -> Vec<TensionSolution> {
        ps.iter()
            .enumerate()
            .map(|(k, p)| {
                let e = &es[if es.len() == 1 { 0 } else { k }];
                opt.solve(p, e.as_view(), warm && k > 0).unwrap().clone()
            })
            .collect()
    }

    #[test]
    fn batch_equals_the_per_call_loop() {
        for seed in 0..4 {
            let (layout, p, e) = instance(&Shape::hand(), seed);
            let ps = trajectory(&p, 6, seed + 10);
            for warm in [false, true] {
                let mut a = TensionOptimizer::new(&layout, Settings::default()).unwrap();
                let mut b = TensionOptimizer::new(&layout, Settings::default()).unwrap();
                // A previous solve must not leak into the batch's cold first solve.
                a.solve(&p, e.as_view(), false).unwrap();
                let batch = a
                    .solve_batch(&ps, Bases::Shared(e.as_view()), warm)
                    .unwrap();
                let reference = per_call(&mut b, &ps, std::slice::from_ref(&e), warm);
                assert_eq!(batch, reference, "seed {seed}, warm {warm}");
                assert_eq!(batch.len(), ps.len());
            }
        }
    }

    #[test]
    fn batch_with_one_basis_per_solve_equals_the_loop() {
        let (layout, p, e) = instance(&Shape::hand(), 3);
        let ps = trajectory(&p, 5, 77);
        let mut rng = Stream::new(5);
        let es: Vec<DMatrix<f64>> = (0..ps.len())
            .map(|_| e.map(|v| v * (1.0 + 0.01 * (rng.uniform() - 0.5))))
            .collect();
        let mut a = TensionOptimizer::new(&layout, Settings::default()).unwrap();
        let mut b = TensionOptimizer::new(&layout, Settings::default()).unwrap();
        let batch = a.solve_batch(&ps, Bases::Each(&es), true).unwrap();
        assert_eq!(batch, per_call(&mut b, &ps, &es, true));
        // Different bases give different solutions: the per-solve basis was used.
        let shared = a
            .solve_batch(&ps, Bases::Shared(e.as_view()), true)
            .unwrap();
        assert_ne!(batch[1].y, shared[1].y);
        let err = a.solve_batch(&ps, Bases::Each(&es[..2]), true).unwrap_err();
        assert!(err.to_string().contains("one per solve"), "{err}");
    }

    #[test]
    fn wrenches_map_through_the_right_inverse() {
        let (layout, p, e) = instance(&Shape::hand(), 1);
        let n = layout.dim;
        let mut rng = Stream::new(9);
        // Column 0 of Ḡ_K̄^R is the instance's feasible f̄_p and w_0 = 1, so every mapped
        // particular solution is that one plus a small random part.
        let r = DMatrix::from_fn(n, 7, |i, j| if j == 0 { p[i] } else { rng.uniform() - 0.5 });
        let wrenches: Vec<Vec<f64>> = (0..4)
            .map(|_| {
                let mut w = vec![1.0];
                w.extend((0..6).map(|_| 0.1 * (rng.uniform() - 0.5)));
                w
            })
            .collect();
        // The mapping the Python layer did before, written out: p_k[i] = Σ_j R[i, j] w_k[j].
        let ps: Vec<Vec<f64>> = wrenches
            .iter()
            .map(|w| {
                (0..n)
                    .map(|i| (0..7).map(|j| r[(i, j)] * w[j]).sum::<f64>())
                    .collect()
            })
            .collect();
        let mut a = TensionOptimizer::new(&layout, Settings::default()).unwrap();
        let mut b = TensionOptimizer::new(&layout, Settings::default()).unwrap();
        let mapped = a
            .solve_wrenches(&wrenches, r.as_view(), Bases::Shared(e.as_view()), true)
            .unwrap();
        let direct = per_call(&mut b, &ps, std::slice::from_ref(&e), true);
        assert_eq!(mapped, direct);
        // Each wrench gave its own particular solution.
        assert!(mapped.windows(2).all(|w| w[0].fbar != w[1].fbar));
        let short = vec![vec![0.0; 5]];
        let err = a
            .solve_wrenches(&short, r.as_view(), Bases::Shared(e.as_view()), true)
            .unwrap_err();
        assert_eq!(
            err.to_string(),
            "invalid argument: wrench 1 has 5 entries but right_inverse has 7 columns"
        );
    }
}

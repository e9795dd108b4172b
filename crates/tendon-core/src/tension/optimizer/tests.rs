use super::*;
use crate::tension::layout::{ConstraintKind, ContactSpec, TendonSpec};
use crate::tension::synthetic::{Shape, instance};

fn small_shape() -> Shape {
    Shape {
        soft_finger: 2,
        point: 2,
        unconstrained: 1,
        tendons: 4,
        free: 5,
        disturbance: 0.0,
    }
}

/// Cost at f̄_p + E y through the line-search path.
fn cost_at(opt: &mut TensionOptimizer, y: &[f64]) -> f64 {
    let (n, e) = (opt.layout.dim, opt.layout.free);
    for i in 0..n {
        opt.solution.fbar[i] =
            opt.particular[i] + (0..e).map(|j| opt.et[(j, i)] * y[j]).sum::<f64>();
    }
    opt.dir.fill(0.0);
    opt.phi(0.0).0
}

fn grad_hess_at(opt: &mut TensionOptimizer, y: &[f64]) -> (f64, Vec<f64>, DMatrix<f64>) {
    let (n, e) = (opt.layout.dim, opt.layout.free);
    for i in 0..n {
        opt.solution.fbar[i] =
            opt.particular[i] + (0..e).map(|j| opt.et[(j, i)] * y[j]).sum::<f64>();
    }
    let v = opt.assemble(true);
    let mut h = opt.hess.clone();
    for i in 0..e {
        for j in i + 1..e {
            h[(i, j)] = h[(j, i)];
        }
    }
    (v, opt.grad.clone(), h)
}

#[test]
fn gradient_and_hessian_match_finite_differences() {
    for seed in 0..20u64 {
        let mut shape = small_shape();
        shape.disturbance = 1.0;
        let (layout, p, basis) = instance(&shape, seed);
        let mut opt = TensionOptimizer::new(&layout, Settings::default()).unwrap();
        opt.particular.copy_from_slice(&p);
        opt.et.tr_copy_from(&basis);
        let e = layout.free;
        let mut rng = crate::tension::synthetic::Stream::new(seed + 100);
        // Points both inside and outside Ω (interior and quadratic branches).
        let y: Vec<f64> = (0..e).map(|_| rng.range(-1.5, 2.5)).collect();
        let (v, g, h) = grad_hess_at(&mut opt, &y);
        assert!((v - cost_at(&mut opt, &y)).abs() <= 1e-12 * v.abs().max(1.0));
        let step = 1e-5;
        for j in 0..e {
            let mut yp = y.clone();
            let mut ym = y.clone();
            yp[j] += step;
            ym[j] -= step;
            let fd = (cost_at(&mut opt, &yp) - cost_at(&mut opt, &ym)) / (2.0 * step);
            assert!(
                (fd - g[j]).abs() <= 1e-6 * (1.0 + g[j].abs()),
                "seed {seed}: gradient {j}: analytic {} vs fd {fd}",
                g[j]
            );
            let (_, gp, _) = grad_hess_at(&mut opt, &yp);
            let (_, gm, _) = grad_hess_at(&mut opt, &ym);
            for i in 0..e {
                let fd2 = (gp[i] - gm[i]) / (2.0 * step);
                assert!(
                    (fd2 - h[(i, j)]).abs() <= 1e-5 * (1.0 + h[(i, j)].abs()),
                    "seed {seed}: hessian ({i},{j}): analytic {} vs fd {fd2}",
                    h[(i, j)]
                );
            }
        }
    }
}

/// A frictionless contact on component 0 (f_z) with f_min ≤ f_z ≤ f_max.
fn normal_contact(f_min: f64, f_max: f64) -> ContactSpec {
    ContactSpec {
        index: vec![0],
        mu: 0.0,
        f_min,
        f_max: Some(f_max),
        torsion: None,
        weights: None,
    }
}

/// A tendon on component `index` with t_min ≤ t ≤ t_max.
fn tendon_at(index: usize, t_min: f64, t_max: f64) -> TendonSpec {
    TendonSpec {
        index,
        t_min,
        t_max: Some(t_max),
        weights: None,
    }
}

fn one_contact_layout(f_min: f64, f_max: f64, kappa: f64) -> ProblemLayout {
    ProblemLayout::new(1, 1, kappa, vec![normal_contact(f_min, f_max)], vec![])
}

#[test]
fn symmetric_bounds_give_the_midpoint() {
    // f_z = y, 1 ≤ f_z ≤ 3: the barrier 1/(2(y−3)²) + 1/(2(1−y)²) is least at y = 2.
    let layout = one_contact_layout(1.0, 3.0, 0.1);
    let settings = Settings {
        smoothing: 1e-9,
        tolerance: 1e-14,
        ..Settings::default()
    };
    let mut opt = TensionOptimizer::new(&layout, settings).unwrap();
    let basis = DMatrix::from_element(1, 1, 1.0);
    for start in [0.0, -5.0, 10.0] {
        let sol = opt.solve(&[start], basis.as_view(), false).unwrap();
        assert_eq!(sol.status, Status::Converged);
        assert!((sol.fbar[0] - 2.0).abs() < 1e-6, "f_z = {}", sol.fbar[0]);
        assert!((sol.y[0] - (2.0 - start)).abs() < 1e-6);
        assert!((sol.max_sigma + 1.0).abs() < 1e-6);
        assert!(sol.violations.is_empty());
    }
}

#[test]
fn contradictory_contact_and_tendon_are_infeasible() {
    // f_z = −y must be ≥ 1 and t = y must be ≥ 1: no y does both.
    let layout = ProblemLayout::new(
        2,
        1,
        0.1,
        vec![normal_contact(1.0, 5.0)],
        vec![tendon_at(1, 1.0, 5.0)],
    );
    let mut opt = TensionOptimizer::new(&layout, Settings::default()).unwrap();
    let basis = DMatrix::from_row_slice(2, 1, &[-1.0, 1.0]);
    let sol = opt.solve(&[0.0, 0.0], basis.as_view(), false).unwrap();
    assert_eq!(sol.status, Status::Infeasible);
    assert!(sol.max_sigma > 0.0);
    // By symmetry y* = 0: both minimum constraints are violated by 1.
    assert!(sol.y[0].abs() < 1e-7);
    let kinds: Vec<_> = sol.violations.iter().map(|v| v.which.kind).collect();
    assert_eq!(
        kinds,
        vec![ConstraintKind::MinNormal, ConstraintKind::MinTension]
    );
    assert!((sol.violations[0].sigma - 1.0).abs() < 1e-7);
    let c = sol.violations[1].constraint;
    assert_eq!(opt.constraints()[c].item, 0);
}

#[test]
fn warm_start_reuses_the_previous_minimizer() {
    let mut shape = Shape::hand();
    shape.free = 8;
    let (layout, p, basis) = instance(&shape, 7);
    let mut opt = TensionOptimizer::new(&layout, Settings::default()).unwrap();
    let cold = opt.solve(&p, basis.as_view(), false).unwrap().clone();
    assert_eq!(cold.status, Status::Converged);
    assert!(cold.iterations > 2);
    // Same problem, warm: at most one step.
    let warm = opt.solve(&p, basis.as_view(), true).unwrap();
    assert!(warm.iterations <= 1, "{} iterations", warm.iterations);
    assert!((warm.cost - cold.cost).abs() <= 1e-9 * cold.cost);
    // Slightly perturbed particular solution: few steps, same answer as cold.
    let p2: Vec<f64> = p.iter().map(|v| v * 1.001).collect();
    let warm_iters = opt.solve(&p2, basis.as_view(), true).unwrap().iterations;
    let warm_y = opt.solution().y.clone();
    let cold2 = opt.solve(&p2, basis.as_view(), false).unwrap();
    assert!(warm_iters < cold2.iterations);
    for (a, b) in warm_y.iter().zip(&cold2.y) {
        assert!((a - b).abs() < 1e-6);
    }
    // A rotated basis with the forces mode: the projection lands on the previous forces.
    let settings = Settings {
        warm_start_mode: WarmStartMode::Forces,
        ..Settings::default()
    };
    let mut opt = TensionOptimizer::new(&layout, settings).unwrap();
    let first = opt.solve(&p, basis.as_view(), false).unwrap().clone();
    let flipped = -basis.clone();
    let again = opt.solve(&p, flipped.as_view(), true).unwrap();
    assert!(again.iterations <= 1);
    for (a, b) in again.y.iter().zip(&first.y) {
        assert!((a + b).abs() < 1e-6);
    }
}

#[test]
fn iteration_cap_is_reported() {
    let (layout, p, basis) = instance(&Shape::hand(), 3);
    let settings = Settings {
        max_iterations: 1,
        ..Settings::default()
    };
    let mut opt = TensionOptimizer::new(&layout, settings).unwrap();
    let sol = opt.solve(&p, basis.as_view(), false).unwrap();
    assert_eq!(sol.status, Status::IterationCap);
    assert_eq!(sol.iterations, 1);
}

#[test]
fn bad_dimensions_are_errors() {
    let layout = one_contact_layout(1.0, 3.0, 0.1);
    let mut opt = TensionOptimizer::new(&layout, Settings::default()).unwrap();
    let basis = DMatrix::from_element(2, 1, 1.0);
    let err = opt.solve(&[0.0], basis.as_view(), false).unwrap_err();
    assert!(err.to_string().contains("rows of the basis E"), "{err}");
    let ok = DMatrix::from_element(1, 1, 1.0);
    assert!(opt.solve(&[f64::NAN], ok.as_view(), false).is_err());
    let mut bad = layout.clone();
    bad.kappa = -1.0;
    assert!(TensionOptimizer::new(&bad, Settings::default()).is_err());
}

#[test]
fn cold_start_saves_newton_steps_and_finds_the_same_minimizer() {
    // The least-squares phase-1 point against y = 0 (given as a warm start) on hand-sized
    // instances: the same minimizer, in well under two thirds of the Newton steps.
    let (mut central, mut zero) = (0, 0);
    for seed in 0..12u64 {
        let (layout, p, basis) = instance(&Shape::hand(), seed);
        let mut opt = TensionOptimizer::new(&layout, Settings::default()).unwrap();
        let cold = opt.solve(&p, basis.as_view(), false).unwrap().clone();
        assert_eq!(cold.status, Status::Converged, "seed {seed}");
        opt.reset();
        opt.set_warm_start(&vec![0.0; layout.free]).unwrap();
        let from_zero = opt.solve(&p, basis.as_view(), true).unwrap();
        assert_eq!(from_zero.status, Status::Converged, "seed {seed}");
        assert!(
            (cold.cost - from_zero.cost).abs() <= 1e-9 * cold.cost,
            "seed {seed}"
        );
        central += cold.iterations;
        zero += from_zero.iterations;
    }
    assert!(
        3 * central < 2 * zero,
        "cold start took {central} Newton steps, y = 0 took {zero}"
    );
}

#[test]
fn row_major_basis_and_both_kernel_paths_agree() {
    for seed in 0..10u64 {
        let (layout, p, basis) = instance(&Shape::hand(), seed);
        let (n, e) = (layout.dim, layout.free);
        let mut by_cols = TensionOptimizer::new(&layout, Settings::default()).unwrap();
        let reference = by_cols.solve(&p, basis.as_view(), false).unwrap().clone();
        // The same E row by row.
        let rows: Vec<f64> = (0..n)
            .flat_map(|i| (0..e).map(move |j| (i, j)))
            .map(|(i, j)| basis[(i, j)])
            .collect();
        let mut by_rows = TensionOptimizer::new(&layout, Settings::default()).unwrap();
        let r = by_rows.solve_rows(&p, &rows, false).unwrap();
        assert_eq!(r.fbar, reference.fbar, "seed {seed}: solve_rows differs");
        // Written into the optimizer's own buffer.
        let mut in_place = TensionOptimizer::new(&layout, Settings::default()).unwrap();
        in_place.basis_rows_mut().copy_from_slice(&rows);
        let r = in_place.solve_in_place(&p, false).unwrap();
        assert_eq!(
            r.fbar, reference.fbar,
            "seed {seed}: solve_in_place differs"
        );
        // The kernels with products and sums instead of fused multiply-adds: the same
        // minimizer to rounding.
        let mut plain = TensionOptimizer::new(&layout, Settings::default()).unwrap();
        plain.simd = false;
        let q = plain.solve(&p, basis.as_view(), false).unwrap();
        assert_eq!(q.status, reference.status);
        let scale = reference.fbar.iter().fold(1.0f64, |a, v| a.max(v.abs()));
        for (a, b) in q.fbar.iter().zip(&reference.fbar) {
            assert!((a - b).abs() <= 1e-7 * scale, "seed {seed}: {a} vs {b}");
        }
    }
    let (layout, p, _) = instance(&Shape::hand(), 0);
    let mut opt = TensionOptimizer::new(&layout, Settings::default()).unwrap();
    let short = vec![0.0; layout.dim * layout.free - 1];
    assert!(matches!(
        opt.solve_rows(&p, &short, false),
        Err(TendonError::Dimension { .. })
    ));
    let mut nan = vec![0.0; layout.dim * layout.free];
    nan[3] = f64::NAN;
    assert!(opt.solve_rows(&p, &nan, false).is_err());
    opt.basis_rows_mut()[5] = f64::INFINITY;
    assert!(opt.solve_in_place(&p, false).is_err());
}

/// f̄ = [f_z, t] = [0.5 + y, 1.5 + y] with f_z ∈ [`f_min`, `f_max`] and t ∈ [0.1, `t_max`].
fn one_free(f_min: f64, f_max: f64, t_max: f64, settings: Settings) -> TensionOptimizer {
    let layout = ProblemLayout::new(
        2,
        1,
        0.05,
        vec![normal_contact(f_min, f_max)],
        vec![tendon_at(1, 0.1, t_max)],
    );
    TensionOptimizer::new(&layout, settings).unwrap()
}

/// A margin of 2 mN (f_z ∈ [0.998, 1.002] and t ≤ 2.002 hold by 2 mN at y = 0.5), far inside
/// κ = 50 mN, with two upper bounds against one lower bound: the single minimization of (30)
/// ends outside (its exterior branch starts at −κ, and the two upper bounds outweigh the lower
/// one), the refinement rounds bring it inside, and the reported cost is the layout's.
#[test]
fn a_thin_margin_converges_after_refinement() {
    let basis = DMatrix::from_row_slice(2, 1, &[1.0, 1.0]);
    let p = [0.5, 1.5];
    let mut single = one_free(
        0.998,
        1.002,
        2.002,
        Settings {
            refinements: 0,
            ..Settings::default()
        },
    );
    let s = single.solve(&p, basis.as_view(), false).unwrap().clone();
    assert_eq!(s.status, Status::Infeasible);
    let mut opt = one_free(0.998, 1.002, 2.002, Settings::default());
    let sol = opt.solve(&p, basis.as_view(), false).unwrap().clone();
    assert_eq!(sol.status, Status::Converged, "{sol:?}");
    assert!(sol.refinements > 0 && sol.refinements <= 6);
    assert!(sol.max_sigma < 0.0 && sol.max_sigma >= -0.002 - 1e-12);
    // The reported cost is V of (30) with the layout's κ at the returned point.
    let check = cost_at(&mut opt, &sol.y);
    assert!(
        (sol.cost - check).abs() <= 1e-12 * check.abs(),
        "{} {check}",
        sol.cost
    );
    // A warm start after a refined solve starts from a fresh factor and converges again.
    let again = opt.solve(&p, basis.as_view(), true).unwrap();
    assert_eq!(again.status, Status::Converged);
}

/// An infeasible problem (f_z ≥ 3 needs t ≥ 4 > t_max = 1) runs every refinement round and stays
/// infeasible, with the violations on the exact constraints.
#[test]
fn an_infeasible_problem_stays_infeasible_after_every_round() {
    let basis = DMatrix::from_row_slice(2, 1, &[1.0, 1.0]);
    let mut opt = one_free(3.0, 5.0, 1.0, Settings::default());
    let sol = opt.solve(&[0.5, 1.5], basis.as_view(), false).unwrap();
    assert_eq!(sol.status, Status::Infeasible);
    assert_eq!(sol.refinements, 6);
    assert!(sol.max_sigma > 0.0 && !sol.violations.is_empty());
}

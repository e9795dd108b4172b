//! Cross-checks of the workspace analysis (issue 26): the batch against one-at-a-time `check`
//! and `dexterity`, thread-count independence, the exact margin paths and the bounded LPs
//! against clarabel.

use proptest::prelude::*;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use tendon_core::StructureMatrix;
use tendon_core::dexterity::dexterity;
use tendon_core::feasibility::lp::{self, margin, margin_clarabel};
use tendon_core::feasibility::{Reason, ReasonKind, check};
use tendon_core::progress::NoProgress;
use tendon_core::workspace::capacity::{
    blocked_directions, capacities, capacities_clarabel, reachable_bounded,
    reachable_bounded_clarabel,
};
use tendon_core::workspace::{BatchOptions, ForceBounds, PoseStack, analyze_batch};

/// A random real m × n matrix: entries N(0, 1)-like, each row and column rescaled by
/// 10^U(-2, 2), a few exact zeros.
fn random_pose(rng: &mut StdRng, m: usize, n: usize) -> Vec<f64> {
    let rows: Vec<f64> = (0..m)
        .map(|_| 10f64.powf(rng.random_range(-2.0..2.0)))
        .collect();
    let cols: Vec<f64> = (0..n)
        .map(|_| 10f64.powf(rng.random_range(-2.0..2.0)))
        .collect();
    let mut out = Vec::with_capacity(m * n);
    for r in &rows {
        for c in &cols {
            let v = if rng.random_bool(0.08) {
                0.0
            } else {
                rng.random_range(-1.0..1.0)
            };
            out.push(v * r * c);
        }
    }
    out
}

/// The m × n matrix of row-major `data`.
fn matrix(m: usize, n: usize, data: &[f64]) -> StructureMatrix {
    assert_eq!(data.len(), m * n);
    let rows: Vec<Vec<f64>> = data.chunks(n).map(<[f64]>::to_vec).collect();
    StructureMatrix::from_rows(&rows).unwrap()
}

fn kind(r: &Reason) -> ReasonKind {
    match r {
        Reason::TooFewTendons { .. } => ReasonKind::TooFewTendons,
        Reason::OneWayJoint { .. } => ReasonKind::OneWayJoint,
        Reason::Synergetic { .. } => ReasonKind::Synergetic,
        Reason::Limited { .. } => ReasonKind::Limited,
    }
}

/// Per pose the batch equals `check` (verdict, rank, reason kind identical; margin to 1e-9)
/// and `dexterity` (UD1 to 1e-9, σ_min), on 10^4 random real poses of several shapes, and the
/// results on 1 and 2 threads are identical bit for bit.
#[test]
fn batch_equals_check_and_dexterity_one_at_a_time() {
    let mut rng = StdRng::seed_from_u64(26);
    let mut feasible_seen = 0;
    for (m, n, poses) in [
        (5, 4, 6000),
        (4, 3, 2000),
        (6, 3, 1000),
        (3, 3, 500),
        (2, 3, 500),
    ] {
        let data: Vec<f64> = (0..poses)
            .flat_map(|_| random_pose(&mut rng, m, n))
            .collect();
        let stack = PoseStack::new(m, n, data).unwrap();
        let run = |threads| {
            let options = BatchOptions {
                threads: Some(threads),
                ..BatchOptions::default()
            };
            analyze_batch(&stack, &options, &NoProgress).unwrap()
        };
        let (one, two) = (run(1), run(2));
        assert_eq!(one.poses, two.poses, "{m} x {n}: thread counts differ");
        assert_eq!(two.summary.threads, 2);
        for (p, r) in one.poses.iter().enumerate() {
            let a = stack.matrix(p);
            let c = check(&a).unwrap();
            assert_eq!(r.feasible, c.feasible, "pose {p} of {m} x {n}: {a:?}");
            assert_eq!(r.rank, c.rank, "pose {p}");
            assert!((r.margin - c.margin).abs() <= 1e-9, "pose {p}");
            assert_eq!(
                r.reason,
                c.reason.as_ref().map(|i| kind(&i.reason)),
                "pose {p}"
            );
            assert_eq!(
                r.feasible,
                r.blocked.is_empty(),
                "pose {p}: {:?}",
                r.blocked
            );
            feasible_seen += usize::from(r.feasible);
            if m > n {
                let d = dexterity(&a.to_dmatrix()).unwrap();
                assert!((r.ud1 - d.ud1).abs() <= 1e-9, "pose {p}");
                assert!(
                    (r.sigma_min - d.singular_values[n - 1]).abs() <= 1e-12,
                    "{m}x{n} {} vs {} {:?}",
                    r.sigma_min,
                    d.singular_values[n - 1],
                    a.as_slice()
                );
            } else {
                assert_eq!(r.ud1, 0.0);
            }
        }
    }
    assert!(feasible_seen > 300, "only {feasible_seen} feasible poses");
}

/// The blocked directions are those Algorithm 2 by clarabel finds unreachable.
#[test]
fn blocked_directions_match_clarabel() {
    let mut rng = StdRng::seed_from_u64(7);
    for (m, n) in [(5, 4), (4, 3), (7, 4), (3, 3)] {
        for _ in 0..150 {
            let a = matrix(m, n, &random_pose(&mut rng, m, n));
            let hat = tendon_core::feasibility::scaled::Scaled::new(&a).hat;
            let blocked = blocked_directions(&hat).unwrap();
            for i in 0..n {
                for s in [1i8, -1] {
                    let mut tau = vec![0.0; n];
                    tau[i] = f64::from(s);
                    let reach = lp::reachable(&hat, &tau).unwrap();
                    assert_eq!(
                        !reach,
                        blocked.contains(&(i, s)),
                        "{a:?} joint {i} sign {s}"
                    );
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]
    /// The exact margin (closed form for m = n + 1, simplex otherwise) equals clarabel's to
    /// 1e-7 on equilibrated random matrices of full rank, and its null vector is one.
    #[test]
    fn exact_margin_matches_clarabel(n in 1usize..=6, extra in 1usize..=5, seed in any::<u64>()) {
        let mut rng = StdRng::seed_from_u64(seed);
        let m = n + extra;
        let a = matrix(m, n, &random_pose(&mut rng, m, n));
        let hat = tendon_core::feasibility::scaled::Scaled::new(&a).hat;
        prop_assume!(lp::numerical_rank(&hat) == n);
        let fast = margin(&hat).unwrap();
        let slow = margin_clarabel(&hat).unwrap();
        prop_assert!((fast.margin - slow.margin).abs() <= 1e-7, "{} vs {} for {:?}", fast.margin, slow.margin, hat);
        let h = &fast.null_vector;
        for i in 0..n {
            let s: f64 = (0..m).map(|j| hat.get(j, i) * h[j]).sum();
            prop_assert!(s.abs() <= 1e-9);
        }
        // to the simplex's feasibility tolerance (a vertex at margin 0 may carry round-off of
        // a few 1e-12 in h, as at n = 6, m = 10 in the regressions file)
        prop_assert!(
            h.iter().all(|&x| x >= fast.margin - 1e-9 && x <= 1.0 + 1e-9),
            "h = {:?}, margin {}",
            h,
            fast.margin
        );
    }

    /// Capacities and bounded reachability by the simplex equal clarabel's (1e-6 relative to the
    /// pose's torque scale, max_i Σ_j |a_ji| f_max_j: clarabel accepts its own "almost solved"
    /// answers, off by up to ~1e-6 on the worst-scaled instances, where scipy's HiGHS agrees
    /// with the simplex to 1e-12; tests/python/test_workspace.py holds the 1e-7 comparison with
    /// HiGHS), with lower bounds that leave some directions unreachable
    /// (Python's tests compare with scipy's HiGHS as well).
    #[test]
    fn capacities_and_reachability_match_clarabel(n in 1usize..=5, extra in 0usize..=5, seed in any::<u64>()) {
        let mut rng = StdRng::seed_from_u64(seed);
        let m = n + extra;
        let a = matrix(m, n, &random_pose(&mut rng, m, n));
        let f_max: Vec<f64> = (0..m).map(|_| rng.random_range(1.0..1000.0)).collect();
        let f_min: Vec<f64> = f_max
            .iter()
            .map(|&hi| if rng.random_bool(0.3) { hi * rng.random_range(0.0..0.5) } else { 0.0 })
            .collect();
        let b = ForceBounds::new(f_min.clone(), f_max.clone(), m).unwrap();
        let fast = capacities(&a, &b).unwrap();
        // The reference itself may stall on the worst-scaled instances (row and column scales
        // of 10^±2): those cannot be compared and are drawn again.
        let slow = capacities_clarabel(&a, &b);
        prop_assume!(slow.is_ok(), "clarabel did not converge");
        let slow = slow.unwrap();
        // Relative to the pose's torque scale: the largest |τ_i| any force in the box can give.
        let scale = (0..n)
            .map(|i| (0..m).map(|j| a.get(j, i).abs() * f_max[j]).sum::<f64>())
            .fold(0.0f64, f64::max);
        for (x, y) in fast.iter().flatten().zip(slow.iter().flatten()) {
            // (plus 1e-12 N·m for a zero matrix, whose scale is 0 and clarabel's answer ~1e-15)
            prop_assert!(
                (x - y).abs() <= 1e-6 * scale + 1e-12,
                "{:?} vs {:?} for A = {:?}, f_min = {:?}, f_max = {:?}",
                fast,
                slow,
                a.to_rows(),
                f_min,
                f_max
            );
        }
        // Required torques: produced by forces inside the box (reachable), and pushed out of it.
        for k in 0..4 {
            let f: Vec<f64> = (0..m).map(|j| rng.random_range(f_min[j]..=f_max[j])).collect();
            let stretch = [1.0, 1.0, 2.5, -1.0][k];
            let tau: Vec<f64> = (0..n)
                .map(|i| stretch * (0..m).map(|j| a.get(j, i) * f[j]).sum::<f64>())
                .collect();
            let x = reachable_bounded(&a, &b, &tau).unwrap();
            if stretch == 1.0 {
                prop_assert!(x, "a torque made of in-box forces is reachable");
            }
            if let Ok(y) = reachable_bounded_clarabel(&a, &b, &tau) {
                prop_assert_eq!(x, y, "{:?} {:?}", tau, a);
            }
        }
    }
}

/// The seeds of the fuzz target `batch_lines` (fuzz/seeds/batch_lines).
const BATCH_SEEDS: [&str; 3] = [
    include_str!("../../../fuzz/seeds/batch_lines/enumerate_line"),
    include_str!("../../../fuzz/seeds/batch_lines/ragged"),
    include_str!("../../../fuzz/seeds/batch_lines/workspace_lines"),
];

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]
    /// The property of the fuzz target `batch_lines`, on byte edits of its seeds: the JSON-lines
    /// reader either refuses with an error naming a line or returns a consistent batch (one
    /// shape, finite entries, a line number per pose, coordinates for every pose or none, bounds
    /// that pass their own check); it never panics.
    #[test]
    fn batch_lines_reader_refuses_or_returns_a_consistent_batch(
        seed in 0usize..3,
        edits in proptest::collection::vec((any::<prop::sample::Index>(), 0usize..3, any::<u8>()), 0..6),
    ) {
        let mut bytes = BATCH_SEEDS[seed].as_bytes().to_vec();
        let tokens: [&[u8]; 8] = [b"NaN", b"-Infinity", b"[", b"]", b",", b"\n", b"1e999", b"null"];
        for (at, kind, byte) in edits {
            let k = at.index(bytes.len() + 1);
            match kind {
                0 => bytes.insert(k, byte),
                1 if k < bytes.len() => { bytes.remove(k); }
                _ => bytes.splice(k..k, tokens[usize::from(byte) % tokens.len()].iter().copied()).for_each(drop),
            }
        }
        let Ok(text) = std::str::from_utf8(&bytes) else { return Ok(()); };
        match tendon_core::workspace::parse_batch_lines(text, "<edit>") {
            Err(e) => prop_assert!(!e.to_string().contains('\n'), "one line: {e}"),
            Ok(b) => {
                let (m, n, p) = (b.stack.m(), b.stack.n(), b.stack.len());
                prop_assert!(m > 0 && n > 0 && p > 0);
                prop_assert_eq!(b.line_numbers.len(), p);
                prop_assert!((0..p).all(|k| b.stack.pose(k).iter().all(|x| x.is_finite())));
                if let Some(q) = &b.q {
                    prop_assert_eq!(q.len(), p * b.q_dim);
                }
                if let Some(bounds) = &b.bounds {
                    prop_assert!(ForceBounds::new(bounds.f_min.clone(), bounds.f_max.clone(), m).is_ok());
                }
                prop_assert!(b.required.iter().all(|t| t.len() == n));
            }
        }
    }
}

/// With force bounds of `f_min = 0` the batch skips Algorithm 2's LP for directions of clearly
/// positive capacity: its blocked directions equal those of the batch without bounds (every
/// LP solved), on poses with blocked directions (one-way joints) and without.
#[test]
fn blocked_directions_with_capacities_equal_those_without() {
    let mut rng = StdRng::seed_from_u64(31);
    for (m, n) in [(7, 4), (9, 5), (6, 3)] {
        let poses = 300;
        let mut data = Vec::with_capacity(poses * m * n);
        for p in 0..poses {
            let mut pose = random_pose(&mut rng, m, n);
            if p % 3 == 0 {
                // joint p % n pulled one way only: its other direction is blocked
                let i = p % n;
                for j in 0..m {
                    pose[j * n + i] = pose[j * n + i].abs();
                }
            }
            data.extend(pose);
        }
        let stack = PoseStack::new(m, n, data).unwrap();
        let f_max: Vec<f64> = (0..m).map(|_| rng.random_range(1.0..1000.0)).collect();
        let bounded = BatchOptions {
            bounds: Some(ForceBounds::new(vec![0.0; m], f_max, m).unwrap()),
            ..BatchOptions::default()
        };
        let with = analyze_batch(&stack, &bounded, &NoProgress).unwrap();
        let without = analyze_batch(&stack, &BatchOptions::default(), &NoProgress).unwrap();
        let mut blocked = 0;
        for (p, (x, y)) in with.poses.iter().zip(&without.poses).enumerate() {
            assert_eq!(x.blocked, y.blocked, "{m} x {n}, pose {p}");
            blocked += x.blocked.len();
        }
        assert!(
            blocked > poses / 3,
            "{m} x {n}: only {blocked} blocked directions"
        );
    }
}

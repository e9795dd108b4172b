//! The tension optimizer (Gabiccini et al. 2011, section IV) against the max-margin SOCP solved by
//! clarabel, on random instances of a small size (for the count) and of the size of the
//! three-finger hand of section VI.

use tendon_core::tension::synthetic::{Shape, instance};
use tendon_core::tension::{Settings, Status, TensionOptimizer, max_margin};

#[derive(Default, Debug)]
struct Tally {
    wide: usize,
    thin: usize,
    infeasible: usize,
}

fn cross_check(shape: &Shape, seeds: std::ops::Range<u64>) -> Tally {
    let mut tally = Tally::default();
    for seed in seeds {
        let (layout, p, basis) = instance(shape, seed);
        let margin = max_margin(&layout, &p, basis.as_view()).unwrap().margin;
        let mut opt = TensionOptimizer::new(&layout, Settings::default()).unwrap();
        let sol = opt.solve(&p, basis.as_view(), false).unwrap();
        assert_ne!(sol.status, Status::IterationCap, "seed {seed}");
        if margin > layout.kappa {
            // Clarabel's margin exceeds κ: the barrier solution satisfies every constraint.
            assert_eq!(
                sol.status,
                Status::Converged,
                "seed {seed}, margin {margin}"
            );
            assert!(sol.max_sigma < 0.0 && sol.violations.is_empty());
            tally.wide += 1;
        } else if margin < 0.0 {
            // No y satisfies every constraint: the optimizer reports infeasible, with reasons.
            assert_eq!(
                sol.status,
                Status::Infeasible,
                "seed {seed}, margin {margin}"
            );
            assert!(!sol.violations.is_empty());
            // Its worst violation is at least clarabel's (−margin), up to solver tolerance.
            assert!(sol.max_sigma >= -margin - 1e-6, "seed {seed}");
            tally.infeasible += 1;
        } else {
            tally.thin += 1;
        }
        // A barrier verdict "feasible" is a certificate (the smoothing is conservative).
        if sol.status == Status::Converged {
            assert!(
                margin >= -1e-7,
                "seed {seed}: converged but margin {margin}"
            );
            assert!(-sol.max_sigma <= margin + 1e-6, "seed {seed}");
        }
    }
    tally
}

#[test]
fn barrier_agrees_with_clarabel_on_1000_small_instances() {
    let shape = Shape {
        soft_finger: 1,
        point: 1,
        unconstrained: 1,
        tendons: 3,
        free: 3,
        disturbance: 1.2,
    };
    let t = cross_check(&shape, 0..1000);
    assert!(t.wide >= 100 && t.infeasible >= 100, "{t:?}");
}

#[test]
fn barrier_agrees_with_clarabel_on_hand_sized_instances() {
    let shape = Shape {
        disturbance: 1.5,
        ..Shape::hand()
    };
    let t = cross_check(&shape, 0..12);
    assert!(t.wide >= 3 && t.infeasible >= 3, "{t:?}");
}

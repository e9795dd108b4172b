//! Feasibility (Ludvig 5.1): the exact table path, the general exact path and the LP paths agree
//! on random normalized matrices and on the paper's examples.

use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use tendon_core::NormalizedMatrix;
use tendon_core::feasibility::{DirectionTable, exact, is_feasible_exact, vector_index};

/// A random m×n matrix with entries uniform in {-1, 0, 1} (zero and equal rows allowed).
fn random_normalized(rng: &mut StdRng, m: usize, n: usize) -> NormalizedMatrix {
    let entries = (0..m * n).map(|_| rng.random_range(-1i8..=1)).collect();
    NormalizedMatrix::new(m, n, entries).unwrap()
}

/// Ludvig eq (34): Aᵀ has row i = (1, …, 1, −1, 0, …, 0) with i ones; A is (n+1)×n.
fn family34(n: usize) -> NormalizedMatrix {
    let rows: Vec<Vec<i8>> = (0..=n)
        .map(|k| {
            (0..n)
                .map(|i| match k.cmp(&(i + 1)) {
                    std::cmp::Ordering::Less => 1,
                    std::cmp::Ordering::Equal => -1,
                    std::cmp::Ordering::Greater => 0,
                })
                .collect()
        })
        .collect();
    NormalizedMatrix::from_rows(&rows).unwrap()
}

/// Table path vs general exact path (no table) on 100000 random normalized matrices, n ≤ 5,
/// with m from 1 to 2n + 2, plus the certificate property A d ≥ 0 of every infeasible verdict.
#[test]
fn table_agrees_with_general_exact_path() {
    let mut rng = StdRng::seed_from_u64(2);
    let counts = [
        (1usize, 10_000usize),
        (2, 25_000),
        (3, 30_000),
        (4, 30_000),
        (5, 5_000),
    ];
    let mut feasible = [0usize; 6];
    for (n, count) in counts {
        let table = DirectionTable::get(n).unwrap();
        for _ in 0..count {
            let m = rng.random_range(1..=2 * n + 2);
            let a = random_normalized(&mut rng, m, n);
            let fast = is_feasible_exact(&a).unwrap();
            let general = exact::exact_certificate(&a).unwrap();
            assert_eq!(fast, general.is_none(), "{a:?}");
            if let Some(d) = table.certificate(&a) {
                let d: Vec<i64> = d.iter().map(|&x| i64::from(x)).collect();
                assert!(exact::mul(&a, &d).iter().all(|&x| x >= 0), "{a:?} {d:?}");
            }
            if let Some(c) = general {
                assert!(c.iter().any(|&x| x != 0));
                assert!(exact::mul(&a, &c).iter().all(|&x| x >= 0), "{a:?} {c:?}");
            }
            feasible[n] += usize::from(fast);
        }
    }
    // Both verdicts occur in bulk for every n (the test would be vacuous otherwise).
    for (n, count) in counts {
        assert!(
            feasible[n] > count / 20 && feasible[n] < count * 19 / 20,
            "n={n}: {feasible:?}"
        );
    }
    assert_eq!(DirectionTable::get(5).unwrap().len(), 274_402);
}

#[test]
fn index_and_hits_are_consistent() {
    let table = DirectionTable::get(3).unwrap();
    let row = [1i8, -1, 0];
    let hits = table.hits(vector_index(&row));
    for k in 0..table.len() {
        let d = table.direction(k);
        let dot: i32 = row
            .iter()
            .zip(d)
            .map(|(&a, &b)| i32::from(a) * i32::from(b))
            .sum();
        assert_eq!(hits[k / 64] >> (k % 64) & 1 == 1, dot < 0);
    }
    assert!(
        table.hits(0).iter().all(|&w| w == 0),
        "the zero row hits nothing"
    );
    let mut acc = vec![0u64; table.words()];
    for r in [[1i8, 1, 1], [-1, 0, 0], [0, -1, 0], [0, 0, -1]] {
        for (x, h) in acc.iter_mut().zip(table.hits(vector_index(&r))) {
            *x |= h;
        }
    }
    assert!(table.covers(&acc), "eq (38), n = 3, is feasible");
}

#[test]
fn paper_examples_exact() {
    let nm = |rows: &[&[i8]]| {
        NormalizedMatrix::from_rows(&rows.iter().map(|r| r.to_vec()).collect::<Vec<_>>()).unwrap()
    };
    assert!(!is_feasible_exact(&nm(&[&[-1]])).unwrap(), "Fig. 1");
    assert!(is_feasible_exact(&nm(&[&[1], &[-1]])).unwrap(), "eq (1)");
    assert!(
        is_feasible_exact(&nm(&[&[1, 1], &[-1, 1], &[0, -1]])).unwrap(),
        "eq (7)"
    );
    assert!(
        is_feasible_exact(&nm(&[&[1, 0], &[-1, 0], &[0, 1], &[0, -1]])).unwrap(),
        "eq (8)"
    );
    for n in 1..=7 {
        let a = family34(n);
        assert!(is_feasible_exact(&a).unwrap(), "eq (34), n = {n}");
        // Removing any tendon of an (n+1)-tendon structure breaks it (Lemma 8).
        for skip in 0..=n {
            let rows: Vec<Vec<i8>> = (0..=n)
                .filter(|&k| k != skip)
                .map(|k| a.row(k).to_vec())
                .collect();
            assert!(!is_feasible_exact(&NormalizedMatrix::from_rows(&rows).unwrap()).unwrap());
        }
    }
}

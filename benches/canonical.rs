//! Canonical forms (Ludvig Algorithm 3) per second for n ≤ 4, m ≤ 2n, with the reusable
//! allocation-free workspace (`Canonicalizer`) and with the allocating public `canonical()`.
//! Target: at least 5 million per second per core.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rand::{Rng, SeedableRng, rngs::StdRng};
use std::hint::black_box;
use tendon_core::NormalizedMatrix;
use tendon_core::canonical::{Canonicalizer, canonical};

const BATCH: usize = 1000;

fn random_matrices(n: usize, m: usize) -> Vec<NormalizedMatrix> {
    let mut rng = StdRng::seed_from_u64(42 + (n * 16 + m) as u64);
    (0..BATCH)
        .map(|_| {
            let entries = (0..m * n).map(|_| rng.random_range(-1i8..=1)).collect();
            NormalizedMatrix::new(m, n, entries).unwrap()
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("canonical");
    group.throughput(Throughput::Elements(BATCH as u64));
    for (n, m) in [(3usize, 4usize), (3, 6), (4, 5), (4, 8)] {
        let mats = random_matrices(n, m);
        let mut work = Canonicalizer::new();
        group.bench_function(format!("workspace n={n} m={m}"), |b| {
            b.iter(|| {
                for a in &mats {
                    work.canonicalize(m, n, black_box(a.entries())).unwrap();
                    black_box(work.flips());
                }
            })
        });
        group.bench_function(format!("canonical() n={n} m={m}"), |b| {
            b.iter(|| {
                for a in &mats {
                    black_box(canonical(black_box(a)).unwrap());
                }
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

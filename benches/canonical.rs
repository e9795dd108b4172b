//! Canonical forms (Ludvig Algorithm 3) per second for n ≤ 4, m ≤ 2n, on 1000 random normalized
//! matrices per size (entries uniform in {-1, 0, 1}, zero and repeated rows included), with the
//! reusable allocation-free workspace (`Canonicalizer`: each item yields the canonical matrix, the
//! tendon permutation and the joint flips) and with the allocating public `canonical()` (which adds
//! the code strings). Target: at least 5 million per second per core. `general` is the same
//! workspace forced onto its general path (used above 8 tendons or 5 joints), the baseline of the
//! fast path in the same run.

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
        let mut out = vec![0i8; m * n];
        type Run = fn(&mut Canonicalizer, usize, usize, &[i8]) -> tendon_core::Result<()>;
        let paths: [(&str, Run); 2] = [
            ("workspace", Canonicalizer::canonicalize),
            ("general", Canonicalizer::canonicalize_general),
        ];
        for (name, run) in paths {
            group.bench_function(format!("{name} n={n} m={m}"), |b| {
                b.iter(|| {
                    for a in &mats {
                        let entries = black_box(a.entries());
                        run(&mut work, m, n, entries).unwrap();
                        work.write_canonical(entries, &mut out);
                        black_box((&out, work.permutation(), work.flips()));
                    }
                })
            });
        }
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

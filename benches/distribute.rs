//! `distribute`: the allocation-free real-time path (pseudo torque, Ludvig eqs 52-58) against
//! the LP (clarabel) on the same n×(n+1) structures and torques, n = 3 and 6.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use tendon_core::inverse::{self, Options, RealtimeDistributor};
use tendon_core::{NormalizedMatrix, StructureMatrix};

fn bench(c: &mut Criterion) {
    for n in [3usize, 6] {
        let a = StructureMatrix::from(&NormalizedMatrix::family_34(n).expect("n >= 1"));
        let tau: Vec<f64> = (0..n).map(|i| 0.3 - 0.17 * i as f64).collect();
        let mut rt = RealtimeDistributor::new(&a, 0.1, None).expect("feasible");
        let mut out = vec![0.0; n + 1];
        c.bench_function(&format!("distribute/realtime/n={n}"), |b| {
            b.iter(|| rt.distribute(black_box(&tau), &mut out).expect("ok"))
        });
        let opts = Options {
            f_min: 0.1,
            solver_only: true,
            ..Options::default()
        };
        c.bench_function(&format!("distribute/lp/n={n}"), |b| {
            b.iter(|| inverse::distribute(&a, black_box(&tau), &opts).expect("ok"))
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);

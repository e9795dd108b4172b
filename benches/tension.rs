//! Criterion bench `tension`: the TensionOptimizer on instances the size of the three-finger hand
//! of Gabiccini et al. section VI (12 connections, 24 tendons, e = 20, s + r = 75), warm-started
//! along a slowly varying sequence of particular solutions (a 1 kHz control loop), cold, and the
//! clarabel max-margin SOCP on the same instances as the baseline.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use tendon_core::tension::synthetic::{Shape, instance};
use tendon_core::tension::{Settings, Status, TensionOptimizer, max_margin};

const INSTANCES: u64 = 8;
const STEPS: usize = 200;

fn bench(c: &mut Criterion) {
    let shape = Shape::hand();
    let family: Vec<_> = (0..INSTANCES).map(|seed| instance(&shape, seed)).collect();
    let mut group = c.benchmark_group("tension");

    // Warm: each call solves the next step of a smooth trajectory of f̄_p (amplitude 0.2 N,
    // period STEPS), starting from the previous step's y.
    let trajectories: Vec<Vec<Vec<f64>>> = family
        .iter()
        .map(|(_, p, basis)| {
            let dir: Vec<f64> = (0..p.len())
                .map(|i| basis[(i, 0)] * 0.5 + ((i % 7) as f64 - 3.0) * 0.02)
                .collect();
            (0..STEPS)
                .map(|k| {
                    let s = (std::f64::consts::TAU * k as f64 / STEPS as f64).sin();
                    p.iter().zip(&dir).map(|(v, d)| v + 0.2 * s * d).collect()
                })
                .collect()
        })
        .collect();
    group.bench_function("warm_hand", |b| {
        let mut opts: Vec<_> = family
            .iter()
            .map(|(layout, p, basis)| {
                let mut o = TensionOptimizer::new(layout, Settings::default()).unwrap();
                o.solve(p, basis.as_view(), false).unwrap();
                o
            })
            .collect();
        let mut k = 0usize;
        b.iter(|| {
            let i = k % INSTANCES as usize;
            let step = (k / INSTANCES as usize) % STEPS;
            k += 1;
            let sol = opts[i]
                .solve(&trajectories[i][step], family[i].2.as_view(), true)
                .unwrap();
            black_box(sol.cost)
        })
    });
    group.bench_function("cold_hand", |b| {
        let mut opts: Vec<_> = family
            .iter()
            .map(|(layout, _, _)| TensionOptimizer::new(layout, Settings::default()).unwrap())
            .collect();
        let mut k = 0usize;
        b.iter(|| {
            let i = k % INSTANCES as usize;
            k += 1;
            let (_, p, basis) = &family[i];
            let sol = opts[i].solve(p, basis.as_view(), false).unwrap();
            debug_assert_eq!(sol.status, Status::Converged);
            black_box(sol.cost)
        })
    });
    group.bench_function("clarabel_max_margin_hand", |b| {
        let mut k = 0usize;
        b.iter(|| {
            let i = k % INSTANCES as usize;
            k += 1;
            let (layout, p, basis) = &family[i];
            black_box(max_margin(layout, p, basis.as_view()).unwrap().margin)
        })
    });
    group.finish();

    // Iteration counts (printed once, for the report).
    let mut warm_iters = Vec::new();
    let mut cold_iters = Vec::new();
    for (i, (layout, p, basis)) in family.iter().enumerate() {
        let mut o = TensionOptimizer::new(layout, Settings::default()).unwrap();
        cold_iters.push(o.solve(p, basis.as_view(), false).unwrap().iterations);
        for step in &trajectories[i] {
            warm_iters.push(o.solve(step, basis.as_view(), true).unwrap().iterations);
        }
    }
    let mean = |v: &[usize]| v.iter().sum::<usize>() as f64 / v.len() as f64;
    eprintln!(
        "tension: Newton iterations: cold mean {:.1} (max {}), warm mean {:.2} (max {})",
        mean(&cold_iters),
        cold_iters.iter().max().unwrap(),
        mean(&warm_iters),
        warm_iters.iter().max().unwrap()
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! Criterion bench `feasibility`: the exact table path (Ludvig Def. 1 by the direction table)
//! against the LP path of Algorithm 2 (2n clarabel LPs, Lemma 4) on the same 1000 random
//! normalized matrices, n ≤ 4 and n + 1 ≤ m ≤ 2n (entries uniform in {-1, 0, 1}). After the
//! criterion groups it prints checks per second of both paths and their ratio, measured in the
//! same run. Run: `cargo bench -p tendon-benches --bench feasibility`.

use criterion::{Criterion, Throughput, criterion_group};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use std::hint::black_box;
use std::time::Instant;
use tendon_core::feasibility::{DirectionTable, is_feasible_exact, lp, vector_index};
use tendon_core::{NormalizedMatrix, StructureMatrix};

const COUNT: usize = 1000;

struct Case {
    table: &'static DirectionTable,
    indices: Vec<usize>,
    normalized: NormalizedMatrix,
    general: StructureMatrix,
}

fn cases() -> Vec<Case> {
    let mut rng = StdRng::seed_from_u64(7);
    (0..COUNT)
        .map(|_| {
            let n = rng.random_range(1..=4usize);
            let m = rng.random_range(n + 1..=(2 * n).max(n + 1));
            let entries: Vec<i8> = (0..m * n).map(|_| rng.random_range(-1i8..=1)).collect();
            let normalized = NormalizedMatrix::new(m, n, entries).unwrap();
            Case {
                table: DirectionTable::get(n).unwrap(),
                indices: (0..m).map(|j| vector_index(normalized.row(j))).collect(),
                general: StructureMatrix::from(&normalized),
                normalized,
            }
        })
        .collect()
}

fn table_pass(cases: &[Case]) -> usize {
    cases
        .iter()
        .filter(|c| c.table.is_feasible_indices(black_box(&c.indices)))
        .count()
}

fn lp_pass(cases: &[Case]) -> usize {
    cases
        .iter()
        .filter(|c| lp::is_feasible_algorithm2(black_box(&c.general)).unwrap())
        .count()
}

fn bench(c: &mut Criterion) {
    let cases = cases();
    assert_eq!(table_pass(&cases), lp_pass(&cases), "paths disagree");
    let mut g = c.benchmark_group("feasibility");
    g.throughput(Throughput::Elements(COUNT as u64));
    g.bench_function("exact_table_indices", |b| b.iter(|| table_pass(&cases)));
    g.bench_function("exact_normalized_matrix", |b| {
        b.iter(|| {
            cases
                .iter()
                .filter(|c| is_feasible_exact(black_box(&c.normalized)).unwrap())
                .count()
        })
    });
    g.sample_size(10);
    g.bench_function("lp_algorithm2", |b| b.iter(|| lp_pass(&cases)));
    g.finish();
}

/// Checks per second of both paths on the same matrices, and the ratio.
fn summary() {
    let cases = cases();
    let feasible = table_pass(&cases);
    let reps = 2000;
    let t = Instant::now();
    for _ in 0..reps {
        black_box(table_pass(&cases));
    }
    let table_rate = (reps * COUNT) as f64 / t.elapsed().as_secs_f64();
    let t = Instant::now();
    black_box(lp_pass(&cases));
    let lp_rate = COUNT as f64 / t.elapsed().as_secs_f64();
    println!(
        "feasibility summary: {COUNT} matrices (n <= 4, m <= 2n, {feasible} feasible): \
         table {table_rate:.3e} checks/s, Algorithm 2 LP {lp_rate:.3e} checks/s, ratio {:.0}x",
        table_rate / lp_rate
    );
}

criterion_group!(benches, bench);

fn main() {
    benches();
    summary();
    Criterion::default().configure_from_args().final_summary();
}

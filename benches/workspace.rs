//! Criterion bench `workspace`: the workspace analysis of issue 26. Groups: the per-LP cost of the
//! dense simplex against clarabel cold (a fresh interior-point setup per LP) on the capacity
//! programs of random poses at 5 × 4 and at the size of MyoSuite's hand, 39 tendons × 23 joints;
//! the margin of Lemma 3 (closed form, simplex, clarabel); one pose of the batch against one
//! `check`. After the groups it prints, measured in the same run on the same poses, the batch
//! throughput at 5 × 4 on 1 and 2 threads against a loop of `check`, the same right after the
//! caller was busy (against the same work on rayon's pool, see `tendon_core::parallel`), and
//! the time of a 39 × 23 stack of 10^4 poses with capacities. Run: `cargo bench -p tendon-benches --bench workspace`.
//!
//! The 39 × 23 poses are synthetic moment-arm matrices of that size (each tendon crosses 1 to 6
//! consecutive joints with arms of 2-20 mm of either sign, as muscles of a hand do), unless the
//! environment variable `WORKSPACE_POSES` names a JSON-lines file with bounds (such as
//! `WorkspaceReport.write_jsonl` writes for MyoSuite's hand, docs/workspace.md): then its poses
//! and force bounds replace them.

use criterion::{Criterion, criterion_group};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use std::hint::black_box;
use std::time::Instant;
use tendon_core::StructureMatrix;
use tendon_core::feasibility::{check, lp, scaled::Scaled};
use tendon_core::linalg::singular_values_jacobi;
use tendon_core::progress::NoProgress;
use tendon_core::workspace::capacity::{capacities, capacities_clarabel};
use tendon_core::workspace::{
    BatchOptions, ForceBounds, PoseStack, analyze_batch, analyze_pose, read_batch_path,
};

/// The large stack: `poses` synthetic hand-like poses with random bounds, or the poses and
/// bounds of the file `WORKSPACE_POSES` (see the module docs). Returns (stack, bounds, origin).
fn large_stack(rng: &mut StdRng, poses: usize) -> (PoseStack, ForceBounds, String) {
    if let Ok(path) = std::env::var("WORKSPACE_POSES") {
        let file = read_batch_path(&path).unwrap_or_else(|e| panic!("WORKSPACE_POSES: {e}"));
        let bounds = file
            .bounds
            .unwrap_or_else(|| panic!("WORKSPACE_POSES {path}: the lines have no f_max"));
        return (file.stack, bounds, path);
    }
    let data: Vec<f64> = (0..poses).flat_map(|_| hand_pose(rng)).collect();
    let stack = PoseStack::new(39, 23, data).unwrap();
    let b = bounds(rng, 39);
    (stack, b, "synthetic".into())
}

/// A random real m × n pose: entries uniform in (−1, 1) times 10 mm.
fn small_pose(rng: &mut StdRng, m: usize, n: usize) -> Vec<f64> {
    (0..m * n)
        .map(|_| 0.01 * rng.random_range(-1.0..1.0))
        .collect()
}

/// A hand-like 39 × 23 pose (see the module docs).
fn hand_pose(rng: &mut StdRng) -> Vec<f64> {
    let (m, n) = (39, 23);
    let mut a = vec![0.0; m * n];
    for j in 0..m {
        let first = rng.random_range(0..n);
        let span = rng.random_range(1..=6usize);
        for i in first..(first + span).min(n) {
            let arm = rng.random_range(0.002..0.02);
            a[j * n + i] = if rng.random_bool(0.5) { arm } else { -arm };
        }
    }
    a
}

fn matrix(data: &[f64], n: usize) -> StructureMatrix {
    let rows: Vec<Vec<f64>> = data.chunks(n).map(<[f64]>::to_vec).collect();
    StructureMatrix::from_rows(&rows).unwrap()
}

fn bounds(rng: &mut StdRng, m: usize) -> ForceBounds {
    let f_max = (0..m).map(|_| rng.random_range(50.0..1500.0)).collect();
    ForceBounds::new(vec![0.0; m], f_max, m).unwrap()
}

fn bench(c: &mut Criterion) {
    let mut rng = StdRng::seed_from_u64(26);
    let small: Vec<StructureMatrix> = (0..64)
        .map(|_| matrix(&small_pose(&mut rng, 5, 4), 4))
        .collect();
    let b5 = bounds(&mut rng, 5);
    let (large, b39, _) = large_stack(&mut rng, 4);
    let hand: Vec<StructureMatrix> = (0..4.min(large.len())).map(|p| large.matrix(p)).collect();
    let (m, n) = (large.m(), large.n());
    // Capacity LPs: 2n per pose. Criterion's time per iteration / (2n) is the per-LP cost.
    let mut g = c.benchmark_group("workspace/capacity_lp");
    g.bench_function("simplex 5x4 (8 LPs)", |b| {
        b.iter(|| capacities(black_box(&small[0]), &b5).unwrap())
    });
    g.bench_function("clarabel 5x4 (8 LPs)", |b| {
        b.iter(|| capacities_clarabel(black_box(&small[0]), &b5).unwrap())
    });
    g.sample_size(10);
    g.bench_function(format!("simplex {m}x{n} ({} LPs)", 2 * n), |b| {
        b.iter(|| capacities(black_box(&hand[0]), &b39).unwrap())
    });
    g.bench_function(format!("clarabel {m}x{n} ({} LPs)", 2 * n), |b| {
        b.iter(|| capacities_clarabel(black_box(&hand[0]), &b39).unwrap())
    });
    g.finish();
    let hats: Vec<StructureMatrix> = small.iter().map(|a| Scaled::new(a).hat).collect();
    let mut g = c.benchmark_group("workspace/margin");
    g.bench_function("closed form 5x4 (64 poses)", |b| {
        b.iter(|| {
            hats.iter()
                .map(|h| lp::margin(black_box(h)).unwrap().margin)
                .sum::<f64>()
        })
    });
    g.bench_function("clarabel 5x4 (64 poses)", |b| {
        b.iter(|| {
            hats.iter()
                .map(|h| lp::margin_clarabel(black_box(h)).unwrap().margin)
                .sum::<f64>()
        })
    });
    g.finish();
    // σ_min of a pose: one-sided Jacobi (the batch's and dexterity's) against nalgebra's SVD
    // with U (the previous path) and without (inaccurate to 1e-9 relative).
    let mut g = c.benchmark_group("workspace/sigma_min");
    g.bench_function("jacobi 5x4 (64 poses)", |b| {
        b.iter(|| {
            small
                .iter()
                .map(|a| singular_values_jacobi(black_box(a.as_slice()), 5, 4).unwrap()[3])
                .sum::<f64>()
        })
    });
    g.bench_function("nalgebra svd with U 5x4 (64 poses)", |b| {
        b.iter(|| {
            small
                .iter()
                .map(|a| black_box(a).to_dmatrix().svd(true, false).singular_values[3])
                .sum::<f64>()
        })
    });
    g.bench_function("nalgebra values only 5x4 (64 poses)", |b| {
        b.iter(|| {
            small
                .iter()
                .map(|a| black_box(a).to_dmatrix().singular_values()[3])
                .sum::<f64>()
        })
    });
    g.finish();
    let mut g = c.benchmark_group("workspace/pose");
    g.bench_function("analyze_pose 5x4 (64 poses)", |b| {
        b.iter(|| {
            small
                .iter()
                .filter(|a| analyze_pose(black_box(a), None, &[]).unwrap().feasible)
                .count()
        })
    });
    g.bench_function("check 5x4 (64 poses)", |b| {
        b.iter(|| {
            small
                .iter()
                .filter(|a| check(black_box(a)).unwrap().feasible)
                .count()
        })
    });
    g.finish();
}

/// CPU time of this process (user + system), seconds.
fn cpu_seconds() -> f64 {
    let mut usage = std::mem::MaybeUninit::<libc::rusage>::uninit();
    // SAFETY: getrusage fills the struct it is given.
    let usage = unsafe {
        libc::getrusage(libc::RUSAGE_SELF, usage.as_mut_ptr());
        usage.assume_init()
    };
    let t = |v: libc::timeval| v.tv_sec as f64 + v.tv_usec as f64 * 1e-6;
    t(usage.ru_utime) + t(usage.ru_stime)
}

/// The 1-minute load average (`/proc/loadavg`), printed beside each figure: the machine may be
/// shared.
fn load() -> String {
    let text = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    format!("[load {}]", text.split_whitespace().next().unwrap_or("?"))
}

/// Side-by-side throughputs (see the module docs).
fn summary() {
    let mut rng = StdRng::seed_from_u64(5);
    let poses = 100_000;
    let data: Vec<f64> = (0..poses)
        .flat_map(|_| small_pose(&mut rng, 5, 4))
        .collect();
    let stack = PoseStack::new(5, 4, data).unwrap();
    let loop_count = 10_000;
    let t = Instant::now();
    let feasible = (0..loop_count)
        .filter(|&p| check(&stack.matrix(p)).unwrap().feasible)
        .count();
    let loop_rate = loop_count as f64 / t.elapsed().as_secs_f64();
    let mut rates = Vec::new();
    for threads in [1, 2] {
        let options = BatchOptions {
            threads: Some(threads),
            ..BatchOptions::default()
        };
        let (t, cpu) = (Instant::now(), cpu_seconds());
        let report = analyze_batch(&stack, &options, &NoProgress).unwrap();
        let wall = t.elapsed().as_secs_f64();
        let busy = (cpu_seconds() - cpu) / wall;
        black_box(report.summary.feasible_fraction);
        rates.push((threads, poses as f64 / wall, busy));
    }
    println!(
        "workspace summary: 5 x 4, {poses} poses: check loop {loop_rate:.3e} poses/s ({feasible} of {loop_count} feasible); {}",
        rates
            .iter()
            .map(|(t, r, busy)| format!(
                "batch on {t} thread(s) {r:.3e} poses/s ({:.1}x the loop, CPU/wall {busy:.2})",
                r / loop_rate
            ))
            .collect::<Vec<_>>()
            .join("; ")
    );
    println!("{}", load());
    after_a_busy_caller(&stack, loop_rate);
    let mut rng = StdRng::seed_from_u64(23);
    let (stack, b, origin) = large_stack(&mut rng, 10_000);
    let (m, n, poses) = (stack.m(), stack.n(), stack.len());
    let options = BatchOptions {
        bounds: Some(b.clone()),
        ..BatchOptions::default()
    };
    let (t, cpu) = (Instant::now(), cpu_seconds());
    let report = analyze_batch(&stack, &options, &NoProgress).unwrap();
    let wall = t.elapsed().as_secs_f64();
    println!(
        "workspace summary: {m} x {n} ({origin}) with capacities, {poses} poses on {} threads: {wall:.2} s wall, CPU/wall {:.2}, feasible fraction {:.3}, {:.1} us per capacity LP (wall x threads / LPs)",
        report.summary.threads,
        (cpu_seconds() - cpu) / wall,
        report.summary.feasible_fraction,
        wall * report.summary.threads as f64 * 1e6 / (poses * 2 * n) as f64
    );
    println!("{}", load());
    // Clarabel cold on the same capacity programs, a sample of poses on one thread.
    let sample = poses.min(50);
    let t = Instant::now();
    for p in 0..sample {
        black_box(capacities_clarabel(&stack.matrix(p), &b).unwrap());
    }
    let clarabel = t.elapsed().as_secs_f64() / (sample * 2 * n) as f64;
    let t = Instant::now();
    for p in 0..sample {
        black_box(capacities(&stack.matrix(p), &b).unwrap());
    }
    let simplex = t.elapsed().as_secs_f64() / (sample * 2 * n) as f64;
    println!(
        "workspace summary: capacity LP of {m} x {n} ({origin}), first {sample} poses, one thread: simplex {:.1} us, clarabel cold {:.1} us per LP ({:.1}x)",
        simplex * 1e6,
        clarabel * 1e6,
        clarabel / simplex
    );
    println!("{}", load());
}

/// The batch of 5000 poses right after the calling thread was busy for 200 ms (as after a
/// Python loop), rounds alternating between the batch (scoped threads, the caller working too)
/// and the same poses on rayon's global pool (`par_iter` over `analyze_pose`, whose workers
/// slept meanwhile): wall time per pose, CPU/wall, and the batch's ratio to the loop of `check`.
fn after_a_busy_caller(stack: &PoseStack, loop_rate: f64) {
    use rayon::prelude::*;
    let poses = 5000;
    let part = PoseStack::new(
        5,
        4,
        (0..poses).flat_map(|p| stack.pose(p).to_vec()).collect(),
    )
    .unwrap();
    let busy = || {
        let end = Instant::now() + std::time::Duration::from_millis(200);
        while Instant::now() < end {
            std::hint::spin_loop();
        }
    };
    let timed = |f: &dyn Fn()| {
        busy();
        let (t, cpu) = (Instant::now(), cpu_seconds());
        f();
        let wall = t.elapsed().as_secs_f64();
        (wall * 1e6 / poses as f64, (cpu_seconds() - cpu) / wall)
    };
    let (mut ours, mut pool) = (Vec::new(), Vec::new());
    for _ in 0..7 {
        ours.push(timed(&|| {
            black_box(analyze_batch(&part, &BatchOptions::default(), &NoProgress).unwrap());
        }));
        pool.push(timed(&|| {
            let r: Vec<_> = (0..poses)
                .into_par_iter()
                .with_min_len(64)
                .map(|p| analyze_pose(&part.matrix(p), None, &[]).unwrap())
                .collect();
            black_box(r);
        }));
    }
    let show = |v: &[(f64, f64)]| {
        v.iter()
            .map(|(us, busy)| format!("{us:.2} us/pose (CPU/wall {busy:.2})"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut rates: Vec<f64> = ours.iter().map(|(us, _)| 1e6 / us / loop_rate).collect();
    rates.sort_by(f64::total_cmp);
    println!(
        "workspace summary: 5 x 4, {poses} poses after the caller was busy 200 ms: batch {}; rayon's pool {}; batch median {:.1}x the loop",
        show(&ours),
        show(&pool),
        rates[rates.len() / 2]
    );
    println!("{}", load());
}

criterion_group!(benches, bench);

fn main() {
    benches();
    summary();
    Criterion::default().configure_from_args().final_summary();
}

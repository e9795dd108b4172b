//! Criterion bench `tension`: the TensionOptimizer on instances the size of the three-finger hand
//! of Gabiccini et al. section VI (12 connections, 24 tendons, e = 20, s + r = 75), warm-started
//! along a slowly varying sequence of particular solutions (a 1 kHz control loop), cold, and the
//! clarabel max-margin SOCP on the same instances as the baseline.
//!
//! `cold_hand` calls `solve(.., warm_start = false)`: nothing is carried over from earlier calls
//! (the optimizer computes its phase-1 least-squares start from the call's f̄_p and E, and the
//! Hessian factor is rebuilt), so each call is a full solve from scratch, like each clarabel call,
//! which builds and solves the SOCP of `max_margin` (margin.rs) from the same f̄_p and E. The
//! optimizers are built once per instance (`TensionOptimizer::new` is the setup of a real-time
//! component, done once per hand), as is the instance data for both sides.
//!
//! Two groups measure the same functions: `tension` in wall-clock time (criterion's default) and
//! `tension_cpu` in the CPU time of the benchmarking thread (`clock_gettime(CLOCK_THREAD_CPUTIME_ID)`),
//! which is what a solve costs when the machine is shared by other jobs.

use criterion::measurement::{Measurement, ValueFormatter};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::DMatrix;
use std::hint::black_box;
use tendon_core::tension::synthetic::{Shape, instance};
use tendon_core::tension::{ProblemLayout, Settings, Status, TensionOptimizer, max_margin};

const INSTANCES: u64 = 8;
const STEPS: usize = 200;

/// CPU time of the calling thread, in nanoseconds (Linux).
struct ThreadCpu;

fn thread_cpu_ns() -> u64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes one timespec through a valid pointer.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64
}

impl Measurement for ThreadCpu {
    type Intermediate = u64;
    type Value = u64;
    fn start(&self) -> u64 {
        thread_cpu_ns()
    }
    fn end(&self, start: u64) -> u64 {
        thread_cpu_ns().saturating_sub(start)
    }
    fn add(&self, a: &u64, b: &u64) -> u64 {
        a + b
    }
    fn zero(&self) -> u64 {
        0
    }
    fn to_f64(&self, v: &u64) -> f64 {
        *v as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        &CpuFormatter
    }
}

struct CpuFormatter;

impl ValueFormatter for CpuFormatter {
    fn scale_values(&self, typical: f64, values: &mut [f64]) -> &'static str {
        let (factor, unit) = if typical < 1e3 {
            (1.0, "ns cpu")
        } else if typical < 1e6 {
            (1e-3, "µs cpu")
        } else {
            (1e-6, "ms cpu")
        };
        values.iter_mut().for_each(|v| *v *= factor);
        unit
    }
    fn scale_throughputs(&self, _: f64, _: &Throughput, values: &mut [f64]) -> &'static str {
        values.iter_mut().for_each(|v| *v = 0.0);
        "n/a"
    }
    fn scale_for_machines(&self, _: &mut [f64]) -> &'static str {
        "ns"
    }
}

fn wall(c: &mut Criterion) {
    bench(c, "tension");
    report_iterations();
}

fn cpu(c: &mut Criterion<ThreadCpu>) {
    bench(c, "tension_cpu");
}

type Instance = (ProblemLayout, Vec<f64>, DMatrix<f64>);

/// The instances and, per instance, a smooth trajectory of particular solutions (amplitude 0.2 N,
/// period STEPS control steps): consecutive steps differ by about 6 mN, as at 1 kHz.
fn setup() -> (Vec<Instance>, Vec<Vec<Vec<f64>>>) {
    let shape = Shape::hand();
    let family: Vec<_> = (0..INSTANCES).map(|seed| instance(&shape, seed)).collect();
    let trajectories = family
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
    (family, trajectories)
}

fn bench<M: Measurement + 'static>(c: &mut Criterion<M>, name: &str) {
    let (family, trajectories) = setup();
    let mut group = c.benchmark_group(name);
    // Warm: each call solves the next step of its instance's trajectory from the previous y.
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
}

/// Newton iteration and Hessian counts of the benched solves (printed once, for the report).
/// A cold solve also factors one e × e matrix for its least-squares start (not counted).
fn report_iterations() {
    let (family, trajectories) = setup();
    let (mut warm_iters, mut warm_hess) = (Vec::new(), Vec::new());
    let (mut cold_iters, mut cold_hess) = (Vec::new(), Vec::new());
    for (i, (layout, p, basis)) in family.iter().enumerate() {
        let mut o = TensionOptimizer::new(layout, Settings::default()).unwrap();
        let sol = o.solve(p, basis.as_view(), false).unwrap();
        cold_iters.push(sol.iterations);
        cold_hess.push(sol.hessians);
        for step in &trajectories[i] {
            let sol = o.solve(step, basis.as_view(), true).unwrap();
            warm_iters.push(sol.iterations);
            warm_hess.push(sol.hessians);
        }
    }
    let mean = |v: &[usize]| v.iter().sum::<usize>() as f64 / v.len() as f64;
    eprintln!(
        "tension: Newton iterations: cold mean {:.1} (max {}), warm mean {:.2} (max {}); \
         Hessians: cold mean {:.1}, warm mean {:.2}",
        mean(&cold_iters),
        cold_iters.iter().max().unwrap(),
        mean(&warm_iters),
        warm_iters.iter().max().unwrap(),
        mean(&cold_hess),
        mean(&warm_hess)
    );
}

criterion_group!(wall_group, wall);
criterion_group! {
    name = cpu_group;
    config = Criterion::default().with_measurement(ThreadCpu);
    targets = cpu
}
criterion_main!(wall_group, cpu_group);

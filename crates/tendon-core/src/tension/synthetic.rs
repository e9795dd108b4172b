//! Reproducible synthetic problems of a given size for tests and benches (no `rand` dependency:
//! a SplitMix64 stream). An instance is built around a force distribution f̄* that satisfies every
//! constraint; f̄_p = f̄* − E y₀ + d, where the disturbance d (of random size, up to `disturbance`
//! times the force scale) may make the instance infeasible, so a family mixes both verdicts.

use super::layout::{ContactSpec, ProblemLayout, TendonSpec};
use nalgebra::DMatrix;

/// Sizes of a synthetic instance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shape {
    /// Soft-finger contacts `[ix, iy, iz, im]`.
    pub soft_finger: usize,
    /// Point contacts with friction `[ix, iy, iz]`.
    pub point: usize,
    /// Unconstrained components of f̄ (e.g. hinge reactions).
    pub unconstrained: usize,
    /// Tendons.
    pub tendons: usize,
    /// Free parameters e.
    pub free: usize,
    /// Largest disturbance, relative to the force scale (0 gives feasible instances).
    pub disturbance: f64,
}

impl Shape {
    /// The size of the three-finger hand of section VI: 3 fingertips (soft finger), 3 saddle
    /// joints (point contacts), 6 rolling joints (line contacts: 4 constrained components and one
    /// unconstrained tilt moment each), 24 tendons, e = 20.
    pub fn hand() -> Self {
        Shape {
            soft_finger: 9,
            point: 3,
            unconstrained: 6,
            tendons: 24,
            free: 20,
            disturbance: 0.0,
        }
    }
}

/// SplitMix64 (Steele, Lea & Flood 2014).
#[derive(Debug, Clone)]
pub struct Stream(u64);

impl Stream {
    /// A stream from a seed.
    pub fn new(seed: u64) -> Self {
        Stream(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0xD1B5_4A32_D192_ED03)
    }

    /// Next uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }
}

/// A synthetic instance: layout (κ = 0.05 N), particular solution and basis.
pub fn instance(shape: &Shape, seed: u64) -> (ProblemLayout, Vec<f64>, DMatrix<f64>) {
    let mut rng = Stream::new(seed);
    let mut fstar = Vec::new();
    let mut contacts = Vec::new();
    for c in 0..shape.soft_finger + shape.point {
        let torsional = c < shape.soft_finger;
        let mu = rng.range(0.3, 1.2);
        let f_min = rng.range(0.05, 0.5);
        let fz = rng.range(1.5, 4.0);
        let f_max = rng.range(8.0, 15.0);
        let ang = rng.range(0.0, std::f64::consts::TAU);
        let ft = mu * fz * rng.range(0.0, 0.4);
        let base = fstar.len();
        fstar.extend([ft * ang.cos(), ft * ang.sin(), fz]);
        let mut index = vec![base, base + 1, base + 2];
        if torsional {
            fstar.push(rng.range(-0.2, 0.2) * mu * fz);
            index.push(base + 3);
        }
        contacts.push(ContactSpec {
            index,
            mu,
            f_min,
            f_max: Some(f_max),
            torsion: None,
            weights: None,
        });
    }
    for _ in 0..shape.unconstrained {
        fstar.push(rng.range(-1.0, 1.0));
    }
    let mut tendons = Vec::new();
    for _ in 0..shape.tendons {
        let t_min = rng.range(0.05, 0.2);
        let t_max = rng.range(20.0, 40.0);
        tendons.push(TendonSpec {
            index: fstar.len(),
            t_min,
            t_max: Some(t_max),
            weights: None,
        });
        fstar.push(rng.range(1.0, 8.0));
    }
    let n = fstar.len();
    let e = shape.free;
    let basis = DMatrix::from_fn(n, e, |_, _| rng.range(-1.0, 1.0));
    let scale = rng.range(0.0, shape.disturbance);
    let particular: Vec<f64> = (0..n)
        .map(|i| {
            let ey0: f64 = (0..e).map(|j| basis[(i, j)] * 0.5).sum();
            fstar[i] - ey0 + scale * rng.range(-3.0, 3.0)
        })
        .collect();
    let layout = ProblemLayout::new(n, e, 0.05, contacts, tendons);
    (layout, particular, basis)
}

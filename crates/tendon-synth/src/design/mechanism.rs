//! Serial mechanisms of revolute joints: fingertip position, fingertip Jacobian and a grid of
//! sampled configurations over the joint ranges.
//!
//! A *planar* chain has parallel joint axes and link lengths `l_k`; its fingertip is
//! `p = Σ_k l_k (cos θ_k, sin θ_k)` with `θ_k = q_1 + … + q_k`. A *D-H* chain uses standard
//! Denavit-Hartenberg rows `T_i = Rz(θ_i + q_i) Tz(d_i) Tx(a_i) Rx(α_i)` (Ludvig section 3 uses the same
//! parameters). In both cases the Jacobian maps joint rates to fingertip velocity, and its transpose
//! maps a fingertip force to joint torques, `τ = Jᵀ F`.

use nalgebra::{DMatrix, Matrix4, Vector3};
use serde::{Deserialize, Serialize};

/// One standard D-H row (lengths in m, angles in rad); `theta` is the joint-angle offset.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DhRow {
    /// Link length `a_i` (m).
    pub a: f64,
    /// Link twist `α_i` (rad).
    #[serde(default)]
    pub alpha: f64,
    /// Link offset `d_i` (m).
    #[serde(default)]
    pub d: f64,
    /// Joint-angle offset `θ_i` (rad), added to `q_i`.
    #[serde(default)]
    pub theta: f64,
}

/// The kinematic model of the chain.
#[derive(Debug, Clone, PartialEq)]
pub enum Kinematics {
    /// Parallel axes, link lengths in m.
    Planar(Vec<f64>),
    /// Standard D-H table.
    Dh(Vec<DhRow>),
}

impl Kinematics {
    /// Number of joints.
    pub fn n(&self) -> usize {
        match self {
            Kinematics::Planar(l) => l.len(),
            Kinematics::Dh(rows) => rows.len(),
        }
    }

    /// Joint (axis) positions and the fingertip, projected on the drawing plane (x, y), at `q`:
    /// n + 1 points, joint 1 first.
    pub fn points(&self, q: &[f64]) -> Vec<[f64; 2]> {
        match self {
            Kinematics::Planar(l) => {
                let mut pts = vec![[0.0, 0.0]];
                let (mut x, mut y, mut th) = (0.0, 0.0, 0.0);
                for (lk, qk) in l.iter().zip(q) {
                    th += qk;
                    x += lk * th.cos();
                    y += lk * th.sin();
                    pts.push([x, y]);
                }
                pts
            }
            Kinematics::Dh(_) => self
                .frames(q)
                .iter()
                .map(|t| [t[(0, 3)], t[(1, 3)]])
                .collect(),
        }
    }

    /// Base frame and the frames after each D-H row (n + 1 transforms).
    fn frames(&self, q: &[f64]) -> Vec<Matrix4<f64>> {
        let Kinematics::Dh(rows) = self else {
            unreachable!("frames of a D-H chain only")
        };
        let mut t = Matrix4::identity();
        let mut out = vec![t];
        for (r, qi) in rows.iter().zip(q) {
            let (st, ct) = (r.theta + qi).sin_cos();
            let (sa, ca) = r.alpha.sin_cos();
            #[rustfmt::skip]
            let step = Matrix4::new(
                ct, -st * ca, st * sa, r.a * ct,
                st, ct * ca, -ct * sa, r.a * st,
                0.0, sa, ca, r.d,
                0.0, 0.0, 0.0, 1.0,
            );
            t *= step;
            out.push(t);
        }
        out
    }

    /// Fingertip Jacobian at `q`: 2×n for a planar chain, 3×n (linear velocity) for a D-H chain.
    pub fn jacobian(&self, q: &[f64]) -> DMatrix<f64> {
        let n = self.n();
        match self {
            Kinematics::Planar(l) => {
                let mut th = Vec::with_capacity(n);
                let mut acc = 0.0;
                for qk in q {
                    acc += qk;
                    th.push(acc);
                }
                DMatrix::from_fn(2, n, |r, i| {
                    (i..n)
                        .map(|k| {
                            if r == 0 {
                                -l[k] * th[k].sin()
                            } else {
                                l[k] * th[k].cos()
                            }
                        })
                        .sum()
                })
            }
            Kinematics::Dh(_) => {
                let frames = self.frames(q);
                let tip = frames[n].fixed_view::<3, 1>(0, 3).into_owned();
                let mut jac = DMatrix::zeros(3, n);
                for i in 0..n {
                    let f = &frames[i];
                    let z = Vector3::new(f[(0, 2)], f[(1, 2)], f[(2, 2)]);
                    let o = f.fixed_view::<3, 1>(0, 3).into_owned();
                    let c = z.cross(&(tip - o));
                    for r in 0..3 {
                        jac[(r, i)] = c[r];
                    }
                }
                jac
            }
        }
    }
}

/// A grid of `samples` values per joint over `ranges` (endpoints included; one sample takes the
/// middle), `samplesⁿ` configurations, the last joint varying fastest.
pub fn configurations(ranges: &[[f64; 2]], samples: usize) -> Vec<Vec<f64>> {
    let axis = |r: &[f64; 2]| -> Vec<f64> {
        if samples == 1 {
            vec![0.5 * (r[0] + r[1])]
        } else {
            (0..samples)
                .map(|k| r[0] + (r[1] - r[0]) * k as f64 / (samples - 1) as f64)
                .collect()
        }
    };
    let mut out = vec![Vec::new()];
    for r in ranges {
        let values = axis(r);
        out = out
            .into_iter()
            .flat_map(|prefix| {
                values.iter().map(move |&v| {
                    let mut q = prefix.clone();
                    q.push(v);
                    q
                })
            })
            .collect();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn planar_and_dh_agree_and_match_finite_differences() {
        let l = vec![0.045, 0.03, 0.025];
        let planar = Kinematics::Planar(l.clone());
        let dh = Kinematics::Dh(
            l.iter()
                .map(|&a| DhRow {
                    a,
                    alpha: 0.0,
                    d: 0.0,
                    theta: 0.0,
                })
                .collect(),
        );
        let q = [0.3, 0.7, -0.2];
        let jp = planar.jacobian(&q);
        let jd = dh.jacobian(&q);
        for r in 0..2 {
            for i in 0..3 {
                assert!((jp[(r, i)] - jd[(r, i)]).abs() < 1e-12);
            }
        }
        assert!(jd.row(2).iter().all(|v| v.abs() < 1e-12));
        let h = 1e-7;
        for i in 0..3 {
            let mut qp = q;
            qp[i] += h;
            let (a, b) = (planar.points(&qp)[3], planar.points(&q)[3]);
            for r in 0..2 {
                let fd = (a[r] - b[r]) / h;
                assert!((fd - jp[(r, i)]).abs() < 1e-6, "joint {i} row {r}");
            }
        }
    }

    #[test]
    fn configuration_grid() {
        let g = configurations(&[[0.0, 1.0], [-1.0, 1.0]], 3);
        assert_eq!(g.len(), 9);
        assert_eq!(g[0], vec![0.0, -1.0]);
        assert_eq!(g[5], vec![0.5, 1.0]);
        assert_eq!(configurations(&[[0.0, 2.0]], 1), vec![vec![1.0]]);
    }
}

//! The whole-system reference θ^r(t) by the differential inverse kinematics (33),
//! θ̇^r = B(t) θ̇_o^r: with A = Gᵀ the rigid-contact constraint Jacobian (the transpose of the
//! contact part of Ḡ in the same coordinates), the rows of finger f involve only its three
//! phalanges and the object, A_f θ̇_f + A_o θ̇_o = 0 with A_f square (18 × 18: 4 + 5 + 5 + 4
//! constraints on 3 free bodies). B stacks the kinetic-energy-weighted least-norm solution
//! −M_f^(-1/2) (A_f M_f^(-1/2))⁺ A_o per finger and the identity for the object.
//!
//! Two choices make (33) solvable along the ellipse on the bundled hand:
//! - the spin of each fingerpad is left free (its row of A_f is zeroed; the torsion spring of
//!   the pad is soft). With the spin held, every upright finger blocks one object motion: its
//!   ab/adduction axis lies along the pad normal, so a sideways fingertip move would twist the
//!   pad, and a translation across the finger's plane at constant orientation is unreachable
//!   (see [`super::hand::FingerLayout`]);
//! - the self-motion: the three flexion axes and the pad's rolling axis about the finger's
//!   lateral direction are parallel (a planar four-bar), so each finger keeps one motion that
//!   moves no contact: the 17 kept rows leave the 18 finger velocities a null space. The
//!   least-norm solution Aᵀ (A Aᵀ)⁻¹ b (Cholesky of A Aᵀ, block tridiagonal by connection:
//!   [`tendon_core::linalg::blocktri`]) has no component along it, and a
//!   posture task ([`POSTURE_GAIN`]) steers along it towards the initial posture.
//!
//! The reference is integrated at the control rate with a closed-loop correction (−λ times the
//! constraint residual, λ = 0.2/h) that keeps it on the contact manifold, the contact
//! coordinates rolled by Montana's equations (14); θ̈^r by central differences. A finger that
//! reaches a singular posture (dependent kept rows, [`SINGULAR_RATIO`]) makes the build return
//! an error naming the finger and the time.

use super::bodies::{self, BodyState, rotation_vector, world_inertia};
use super::contact;
use super::dynamics::{State, System};
use super::sparse::SparseGbar;
use super::trajectory::Ellipse;
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use std::sync::mpsc::{Receiver, sync_channel};
use std::thread::JoinHandle;
use tendon_core::error::{Result, TendonError};
use tendon_core::linalg::blocktri::BlockTridiagonal;
use tendon_core::linalg::kernels::{simd_available, with_simd};
use tendon_core::model::ConnectionKind;

/// A finger's kept constraint rows count as dependent (a singular posture) when the smallest
/// pivot of the Cholesky factor of A Aᵀ falls below this fraction of the largest (the ratio of
/// the extreme singular values of the kinetic-energy-weighted A).
pub const SINGULAR_RATIO: f64 = 1e-6;

/// Constraint rows of a finger the reference holds: 4 + 5 + 5 + 4 less the pad spin.
const KEPT: usize = 17;

/// Gain λ_n of the posture task in the self-motion of each finger (1/s).
pub const POSTURE_GAIN: f64 = 5.0;

/// The acceleration θ̈^r of one body: [linear (m/s²), angular (rad/s²)].
pub type BodyAcc = [Vector3<f64>; 2];

/// One step of (33) as [`Builder::step`] gives it: the body states at t_k and the largest
/// constraint residual met there (m or rad).
pub type Step = (Vec<BodyState>, f64);

/// Reference states (poses and twists) and accelerations at every control step.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// Control period (s).
    pub dt: f64,
    /// Body states θ^r, θ̇^r at t_k = k dt.
    pub states: Vec<Vec<BodyState>>,
    /// Accelerations θ̈^r (linear, angular) at t_k.
    pub acc: Vec<Vec<BodyAcc>>,
    /// Largest constraint residual met along the way (m or rad).
    pub max_residual: f64,
    /// Largest constraint residual at every step.
    pub residuals: Vec<f64>,
}

/// Residual of a connection of kind `kind` along the directions the reference holds rigid:
/// every constrained direction but the spin of a fingerpad (`pad`; see the module notes), which
/// reads 0.
fn residual(kind: ConnectionKind, pad: bool, g: &contact::ContactGeom, out: &mut Vec<f64>) {
    out.extend([g.disp.x, g.disp.y, g.disp.z]);
    for &a in kind.moment_axes() {
        out.push(if pad { 0.0 } else { g.rot[a] });
    }
}

/// Phalanges of a finger; its connections (saddle, two joints, pad) are one more, connection
/// j between phalanges j − 1 and j (the palm before the first, the object after the last).
const PHALANGES: usize = 3;

/// Connections of a finger: the blocks of A_f and of A Aᵀ.
const CONNS: usize = PHALANGES + 1;

/// Most kept rows of one connection (a line contact).
const ROWS: usize = 5;

/// The rows of one connection in A_f M^(-1/2): its 6-vector on phalanx j − 1 (`[0]`) and on
/// phalanx j (`[1]`), zero where it does not touch the phalanx.
type ConnRows = [[[f64; 6]; ROWS]; 2];

/// The constant factors of the kinetic-energy weighting of one phalanx.
struct Weights {
    /// m^(-1/2).
    inv_sqrt_mass: f64,
    /// m^(1/2).
    sqrt_mass: f64,
    /// I^(-1/2) along the body axes (principal).
    inv_sqrt_inertia: Vector3<f64>,
    /// I^(1/2) along the body axes (principal).
    sqrt_inertia: Vector3<f64>,
    /// Transpose of the initial rotation (the posture task's target).
    rot0_t: Matrix3<f64>,
}

/// aᵀb of two 6-vectors (one row of A_f on one phalanx; a plain sum, which the compiler
/// unrolls: `kernels::dot`'s four partial sums cost more at this length).
fn dot6(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Adds `a bᵀ` to `out` (the lower triangle only when `lower`), rows of a and b 6-vectors.
fn add_products(
    out: &mut [[f64; ROWS]; ROWS],
    a: &[[f64; 6]; ROWS],
    b: &[[f64; 6]; ROWS],
    lower: bool,
) {
    for (r, (o, ar)) in out.iter_mut().zip(a).enumerate() {
        for (c, (v, bc)) in o.iter_mut().zip(b).enumerate() {
            if !lower || c <= r {
                *v += dot6(ar, bc);
            }
        }
    }
}

/// Runs `f` by [`with_simd`] (compiled for AVX2 and FMA, no fused products: the same
/// rounding) when `simd`, else as it is.
#[inline(always)]
fn simd_if<R>(simd: bool, f: impl FnOnce() -> R) -> R {
    if simd { with_simd(f) } else { f() }
}

/// The integration of (33) one control step at a time: what [`build`] runs to the end, and
/// [`Ahead`] on a thread of its own.
pub struct Builder<'a> {
    sys: &'a System,
    traj: &'a Ellipse,
    dt: f64,
    /// The next step to integrate.
    k: usize,
    st: State,
    q0: UnitQuaternion<f64>,
    g: SparseGbar,
    geoms: Vec<contact::ContactGeom>,
    res: Vec<f64>,
    lambda: f64,
    weights: Vec<Weights>,
    /// A Aᵀ of a finger, reused: every block in use is overwritten at every finger-step.
    aat: BlockTridiagonal<CONNS, ROWS>,
    simd: bool,
}

impl<'a> Builder<'a> {
    /// Starts (33) at the initial state of `sys` on the trajectory `traj`, control period `dt` (s).
    pub fn new(sys: &'a System, traj: &'a Ellipse, dt: f64) -> Builder<'a> {
        let hand = &sys.hand;
        let nf = hand.spec.finger.count;
        let st = sys.initial_state();
        let q0 = st.bodies[hand.object].pose.rotation;
        let weights: Vec<Weights> = (0..3 * nf)
            .map(|j| {
                let body = &hand.bodies[j];
                Weights {
                    inv_sqrt_mass: 1.0 / body.mass.sqrt(),
                    sqrt_mass: body.mass.sqrt(),
                    inv_sqrt_inertia: body.inertia.map(|v| 1.0 / v.sqrt()),
                    sqrt_inertia: body.inertia.map(f64::sqrt),
                    rot0_t: hand.initial[j]
                        .rotation
                        .to_rotation_matrix()
                        .matrix()
                        .transpose(),
                }
            })
            .collect();
        Builder {
            sys,
            traj,
            dt,
            k: 0,
            st,
            q0,
            g: sys.empty_gbar(),
            geoms: Vec::new(),
            res: Vec::new(),
            lambda: 0.2 / dt,
            weights,
            aat: BlockTridiagonal::default(),
            simd: simd_available(),
        }
    }

    /// Integrates the next step k (from 0): the body states θ^r, θ̇^r at t_k = k dt and the
    /// largest constraint residual met there; an error at a singular posture.
    pub fn step(&mut self) -> Result<Step> {
        let Builder {
            sys,
            traj,
            dt,
            k,
            st,
            q0,
            g,
            geoms,
            res,
            lambda,
            weights,
            aat,
            simd,
        } = self;
        let (sys, traj, dt, k, q0, lambda, simd) = (*sys, *traj, *dt, *k, *q0, *lambda, *simd);
        let hand = &sys.hand;
        let nf = hand.spec.finger.count;
        let obj = hand.object;
        let mut step_residual: f64 = 0.0;
        let s = traj.sample(k as f64 * dt);
        st.bodies[obj] = BodyState {
            pose: Isometry3::from_parts(Translation3::from(s.p), q0),
            v: s.v,
            w: Vector3::zeros(),
        };
        sys.geometries(st, geoms);
        sys.gbar_connections(st, geoms, g);
        for f in 0..nf {
            let conns = 4 * f..4 * f + 4;
            let (c0, c1) = (
                sys.offsets[4 * f],
                sys.offsets[4 * f + 3] + hand.connections[4 * f + 3].kind.size(),
            );
            res.clear();
            for c in conns {
                let conn = &hand.connections[c];
                residual(conn.kind, conn.body_k == obj, &geoms[c], res);
            }
            step_residual = res.iter().fold(step_residual, |a, r| a.max(r.abs()));
            debug_assert_eq!(
                c1 - c0,
                KEPT + 1,
                "a finger has 4 + 5 + 5 + 4 constrained directions"
            );
            // Kinetic-energy weighting M^(-1/2) of each phalanx: m^(-1/2) (linear) and
            // I_w^(-1/2) (angular, world inertia). Posture task in the null space (the
            // self-motion): z −= λ_n (I − A⁺A) w with w = M^(1/2) e, e the pose error from
            // t = 0 — a gradient step towards the initial posture that moves no contact.
            let mut scales = [(0.0, Matrix3::zeros()); PHALANGES];
            let mut w = [[0.0; 6]; PHALANGES];
            for (b, (scale, wb)) in scales.iter_mut().zip(&mut w).enumerate() {
                let j = PHALANGES * f + b;
                let (c, body) = (&weights[j], &st.bodies[j]);
                let rot = body.rotation();
                let ep = (body.position() - hand.initial[j].translation.vector) * c.sqrt_mass;
                let er = rotation_vector(&(rot * c.rot0_t));
                let er = rot * c.sqrt_inertia.component_mul(&rot.tr_mul(&er));
                wb[..3].copy_from_slice(ep.as_slice());
                wb[3..].copy_from_slice(er.as_slice());
                *scale = (c.inv_sqrt_mass, world_inertia(&rot, &c.inv_sqrt_inertia));
            }
            // A_f by connection (block j: its rows on phalanges j − 1 and j), A_f being block
            // bidiagonal. The pad is the finger's last connection and its spin its last
            // component: leaving that row out lets the pad twist, so A_f keeps KEPT rows.
            // Right-hand sides of the two solves: b (the object's motion and the closed-loop
            // correction) and A w.
            let mut a: [ConnRows; CONNS] = [[[[0.0; 6]; ROWS]; 2]; CONNS];
            let mut touches = [[false; 2]; CONNS];
            let mut rhs = [[[0.0; 2]; ROWS]; CONNS];
            for (j, (aj, (tj, xj))) in a
                .iter_mut()
                .zip(touches.iter_mut().zip(&mut rhs))
                .enumerate()
            {
                let start = sys.offsets[4 * f + j] - c0;
                let n = hand.connections[4 * f + j].kind.size().min(KEPT - start);
                debug_assert!(n <= ROWS, "connection {j} of finger {f} keeps {n} rows");
                aat.size[j] = n;
                for (r, xr) in xj.iter_mut().enumerate().take(n) {
                    let col = &g.cols[c0 + start + r];
                    let mut ao = 0.0;
                    for (&b, v) in col.body[..col.len].iter().zip(&col.wrench) {
                        if b == obj {
                            ao = v[0] * s.v.x + v[1] * s.v.y + v[2] * s.v.z;
                            continue;
                        }
                        let p = b - PHALANGES * f;
                        debug_assert!(
                            p < PHALANGES && p + 1 >= j && p <= j,
                            "connection {j} of finger {f} moves body {b}"
                        );
                        let side = p + 1 - j;
                        let (sl, ref ia) = scales[p];
                        let ang = ia.tr_mul(&Vector3::new(v[3], v[4], v[5]));
                        let out = &mut aj[side][r];
                        for e in 0..3 {
                            out[e] = v[e] * sl;
                            out[3 + e] = ang[e];
                        }
                        tj[side] = true;
                    }
                    let aw: f64 = (0..2)
                        .filter(|&side| tj[side])
                        .map(|side| dot6(&aj[side][r], &w[j + side - 1]))
                        .sum();
                    *xr = [-ao - lambda * res[start + r], aw];
                }
            }
            // The kept rows are independent away from singular postures, so the least-norm
            // solution is z = Aᵀ (A Aᵀ)⁻¹ b. A Aᵀ is block tridiagonal: D_j the products of
            // connection j's rows, E_j those with connection j − 1 over their shared phalanx.
            for j in 0..CONNS {
                aat.diag[j] = [[0.0; ROWS]; ROWS];
                for side in 0..2 {
                    if touches[j][side] {
                        add_products(&mut aat.diag[j], &a[j][side], &a[j][side], true);
                    }
                }
                aat.sub[j] = [[0.0; ROWS]; ROWS];
                if j > 0 && touches[j][0] && touches[j - 1][1] {
                    add_products(&mut aat.sub[j], &a[j][0], &a[j - 1][1], false);
                }
            }
            let singular = || {
                TendonError::Infeasible(format!(
                    "finger {}: the differential inverse kinematics (33) is singular at t = {:.3} s (the finger reached a singular posture)",
                    f + 1,
                    k as f64 * dt
                ))
            };
            let (min, max) = simd_if(simd, || aat.factor()).ok_or_else(singular)?;
            if min <= SINGULAR_RATIO * max {
                return Err(singular());
            }
            // Both solves at once: y = (A Aᵀ)⁻¹ [b, A w], then z = Aᵀ y₀ − λ_n (w − Aᵀ y₁).
            simd_if(simd, || aat.solve(&mut rhs));
            let mut sol = [[[0.0; 2]; 6]; PHALANGES];
            for (j, (aj, yj)) in a.iter().zip(&rhs).enumerate() {
                for side in (0..2).filter(|&side| touches[j][side]) {
                    let sp = &mut sol[j + side - 1];
                    for (ar, y) in aj[side].iter().zip(yj) {
                        for (s, v) in sp.iter_mut().zip(ar) {
                            s[0] += v * y[0];
                            s[1] += v * y[1];
                        }
                    }
                }
            }
            // Back from the weighted coordinates: θ̇_f = M^(-1/2) z.
            for (b, ((sl, ia), (sp, wb))) in scales.iter().zip(sol.iter().zip(&w)).enumerate() {
                let z: [f64; 6] =
                    std::array::from_fn(|e| sp[e][0] - POSTURE_GAIN * (wb[e] - sp[e][1]));
                let body = &mut st.bodies[PHALANGES * f + b];
                body.v = Vector3::new(sl * z[0], sl * z[1], sl * z[2]);
                body.w = ia * Vector3::new(z[3], z[4], z[5]);
            }
        }
        let states = st.bodies.clone();
        // Roll the contacts (the geometry is that of this step, with the relative angular
        // velocity of the new twists) and move the phalanges over one period.
        for ((c, gm), co) in hand
            .connections
            .iter()
            .zip(geoms.iter_mut())
            .zip(st.coords.iter_mut())
        {
            let wi = c.body_i.map_or(Vector3::zeros(), |i| st.bodies[i].w);
            gm.omega = gm.frame.transpose() * (st.bodies[c.body_k].w - wi);
            contact::advance(c.kind, gm, co, dt);
        }
        for b in st.bodies.iter_mut().take(3 * nf) {
            bodies::advance_pose(b, dt);
        }
        self.k += 1;
        Ok((states, step_residual))
    }
}

/// θ̈^r at step k of `states` (steps 0..=`steps`, period `dt`) into `out`, one [linear, angular]
/// pair per body: central differences of the twists, one-sided at both ends; the object's
/// from the trajectory.
pub fn acceleration(
    traj: &Ellipse,
    obj: usize,
    states: &[Vec<BodyState>],
    k: usize,
    steps: usize,
    dt: f64,
    out: &mut Vec<BodyAcc>,
) {
    let (a, b) = (k.saturating_sub(1), (k + 1).min(steps));
    let span = (b - a) as f64 * dt;
    out.clear();
    out.extend((0..states[k].len()).map(|j| {
        if j == obj {
            [traj.sample(k as f64 * dt).a, Vector3::zeros()]
        } else {
            [
                (states[b][j].v - states[a][j].v) / span,
                (states[b][j].w - states[a][j].w) / span,
            ]
        }
    }));
}

/// Integrates (33) for `steps` control periods of length `dt` along the trajectory.
pub fn build(sys: &System, traj: &Ellipse, steps: usize, dt: f64) -> Result<Reference> {
    let mut builder = Builder::new(sys, traj, dt);
    let mut states = Vec::with_capacity(steps + 1);
    let mut residuals = Vec::with_capacity(steps + 1);
    let mut max_residual: f64 = 0.0;
    for _ in 0..=steps {
        let (s, r) = builder.step()?;
        states.push(s);
        residuals.push(r);
        max_residual = max_residual.max(r);
    }
    let obj = sys.hand.object;
    let acc = (0..=steps)
        .map(|k| {
            let mut out = Vec::new();
            acceleration(traj, obj, &states, k, steps, dt, &mut out);
            out
        })
        .collect();
    Ok(Reference {
        dt,
        states,
        acc,
        max_residual,
        residuals,
    })
}

/// The reference (33) integrated on a thread of its own while the loop runs: the loop waits
/// only for steps not yet integrated. The same numbers as [`build`].
pub struct Ahead {
    rx: Option<Receiver<Result<Step>>>,
    handle: Option<JoinHandle<()>>,
    traj: Ellipse,
    obj: usize,
    steps: usize,
    dt: f64,
    states: Vec<Vec<BodyState>>,
    acc: Vec<BodyAcc>,
    max_residual: f64,
}

impl Ahead {
    /// Starts integrating (33) for `steps` control periods of length `dt` (s) on a new thread.
    pub fn spawn(sys: &System, traj: &Ellipse, steps: usize, dt: f64) -> Result<Ahead> {
        // Never full: the thread runs ahead by at most the whole run.
        let (tx, rx) = sync_channel(steps + 1);
        let (sys_own, traj_own) = (sys.clone(), traj.clone());
        let handle = std::thread::Builder::new()
            .name("tendon-reference".into())
            .spawn(move || {
                let mut builder = Builder::new(&sys_own, &traj_own, dt);
                for _ in 0..=steps {
                    let step = builder.step();
                    let failed = step.is_err();
                    // A closed channel: the loop has stopped and needs no more steps.
                    if tx.send(step).is_err() || failed {
                        return;
                    }
                }
            })
            .map_err(|e| TendonError::Solver(format!("cannot start the reference thread: {e}")))?;
        Ok(Ahead {
            rx: Some(rx),
            handle: Some(handle),
            traj: traj.clone(),
            obj: sys.hand.object,
            steps,
            dt,
            states: Vec::with_capacity(steps + 1),
            acc: Vec::new(),
            max_residual: 0.0,
        })
    }

    /// Waits until step `k` is integrated.
    fn reach(&mut self, k: usize) -> Result<()> {
        while self.states.len() <= k {
            let next = self.rx.as_ref().map(|rx| rx.recv());
            match next {
                Some(Ok(Ok((s, r)))) => {
                    self.states.push(s);
                    self.max_residual = self.max_residual.max(r);
                }
                Some(Ok(Err(e))) => {
                    self.rx = None;
                    return Err(e);
                }
                _ => {
                    return Err(TendonError::Solver(format!(
                        "the reference (33) stopped before step {k}"
                    )));
                }
            }
        }
        Ok(())
    }

    /// The body states θ^r, θ̇^r at step `k` (waits for them).
    pub fn states(&mut self, k: usize) -> Result<&[BodyState]> {
        self.reach(k)?;
        Ok(&self.states[k])
    }

    /// The states and the accelerations θ̈^r at step `k` (waits for step k + 1, which the
    /// central difference needs).
    pub fn at(&mut self, k: usize) -> Result<(&[BodyState], &[BodyAcc])> {
        self.reach((k + 1).min(self.steps))?;
        acceleration(
            &self.traj,
            self.obj,
            &self.states,
            k,
            self.steps,
            self.dt,
            &mut self.acc,
        );
        Ok((&self.states[k], &self.acc))
    }

    /// The largest constraint residual of the steps integrated so far (m or rad).
    pub fn max_residual(&self) -> f64 {
        self.max_residual
    }
}

impl Drop for Ahead {
    fn drop(&mut self) {
        // Closing the channel stops the thread at its next step.
        self.rx = None;
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hand::Hand;

    #[test]
    fn reference_stays_on_the_contact_manifold() {
        let hand = Hand::default_hand();
        let sys = System::new(hand.clone());
        let st = sys.initial_state();
        let traj = Ellipse {
            spec: hand.spec.trajectory.clone(),
            start: st.bodies[hand.object].position(),
        };
        let r = build(&sys, &traj, 300, 1e-3).unwrap();
        assert!(
            r.states
                .iter()
                .flatten()
                .all(|b| b.v.iter().chain(b.w.iter()).all(|x| x.is_finite()))
        );
        assert!(r.max_residual < 1e-5, "{}", r.max_residual);
    }
}

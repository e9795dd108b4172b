//! The controller of section V: the computed-torque wrench (34) for every body, its
//! distribution (35) into contact forces and tendon tensions by the particular solution (21)
//! plus the active internal forces (23) chosen by the tension optimizer of section IV
//! ([`tendon_core::tension::TensionOptimizer`], warm-started from step to step), and τ = Γ t (36).
//!
//! At each control step, with Ḡ = [G T] at the measured state and K̄ its stiffness:
//! `W = Ḡ K̄ Ḡᵀ` (envelope Cholesky, [`super::sparse`]), `f̄_p = K̄ Ḡᵀ W⁻¹ F^B` (21) and the internal-force basis
//! `E = (I − Ḡ_K̄^R Ḡ) K̄ Γ̄ᵀ S` (23): with Γ = I the column of tendon j is what one newton of
//! tension in tendon j becomes once the springs have redistributed it, `e_{s+j} − K̄ Ḡᵀ W⁻¹ Ḡ e_{s+j}`
//! (the tendons' stiffness scales cancel). Its rank e is decided once at t = 0 by pivoted
//! Gram-Schmidt (a residual column norm at or below [`tendon_core::linalg::rank_tolerance`] of
//! the largest column norm counts as dependent) and the selection S of tendons kept: E then varies
//! continuously and the optimizer's warm start stays meaningful: each solve starts from the
//! line through the last two minimizers, 2 y_k − y_(k−1) (on the default hand 0.69 Newton
//! steps per control step, against 2.0 from y_k itself).

use super::bodies::{BodyState, rotation_vector, world_inertia};
use super::dynamics::{State, System};
use super::reference::{BodyAcc, Reference};
use super::sparse::{Envelope, SparseGbar};
use nalgebra::DVector;
use tendon_core::error::{Result, TendonError};
use tendon_core::linalg::rank_tolerance;
use tendon_core::model::{ConnectionLimits, problem_layout};
use tendon_core::tension::{ProblemLayout, Settings, TensionOptimizer, TensionSolution};

/// The control law (34)-(36) with its buffers.
#[derive(Debug, Clone)]
pub struct Controller {
    opt: TensionOptimizer,
    kbar: Vec<f64>,
    selection: Vec<usize>,
    w: Envelope,
    x: Vec<f64>,
    gx: Vec<f64>,
    fp: Vec<f64>,
    /// y of the solve before the last one, and the warm start extrapolated from both.
    y_prev: Vec<f64>,
    y_start: Vec<f64>,
    /// Solves so far (the extrapolation needs two).
    solves: usize,
}

impl Controller {
    /// Builds the controller at the state `st` (decides the rank e of the internal forces).
    pub fn new(sys: &System, st: &State) -> Result<Self> {
        let (n6, dim) = (6 * sys.bodies(), sys.s + sys.r);
        // The optimizer layout by the core's builder: every connection a contact of Table I on
        // its limited components (`[f_x, f_y, f_z, m_z]`; the tilt moment m_x of line contacts
        // is not limited by Table I), every tendon a tendon of Table II.
        let spec = &sys.hand.spec;
        let connections: Vec<ConnectionLimits> =
            sys.hand.connections.iter().map(|c| c.limits()).collect();
        let tendons = vec![(spec.tendons.t_min, Some(spec.tendons.t_max)); sys.r];
        let layout = |free| problem_layout(&connections, &tendons, spec.control.kappa, free);
        // First with every tendon's column (e = r): E is built in the optimizer's buffer.
        let mut c = Controller {
            opt: TensionOptimizer::new(&layout(sys.r), Settings::default())?,
            kbar: sys.kbar(),
            selection: (0..sys.r).collect(),
            w: sys.envelope(),
            x: vec![0.0; n6 * (1 + sys.r).next_multiple_of(4)],
            gx: vec![0.0; (1 + sys.r).next_multiple_of(4)],
            fp: vec![0.0; dim],
            y_prev: Vec::new(),
            y_start: Vec::new(),
            solves: 0,
        };
        let mut sc = sys.scratch();
        sys.prepare(st, &mut sc);
        c.distribute(sys, sc.geometry().1, &DVector::zeros(n6))?;
        // Pivoted Gram-Schmidt on the columns of the full E.
        let mut q: Vec<DVector<f64>> = Vec::new();
        let mut chosen = Vec::new();
        let full = c.opt.basis_rows_mut();
        let cols: Vec<DVector<f64>> = (0..sys.r)
            .map(|j| DVector::from_fn(dim, |i, _| full[i * sys.r + j]))
            .collect();
        let scale = cols.iter().map(|v| v.norm()).fold(0.0, f64::max);
        let tol = rank_tolerance(dim, sys.r, scale);
        loop {
            let mut best = (0.0, usize::MAX, DVector::zeros(dim));
            for (j, v) in cols.iter().enumerate() {
                if chosen.contains(&j) {
                    continue;
                }
                let mut r = v.clone();
                for b in &q {
                    r -= b * b.dot(&r);
                }
                let nr = r.norm();
                if nr > best.0 {
                    best = (nr, j, r);
                }
            }
            if best.1 == usize::MAX || best.0 <= tol {
                break;
            }
            chosen.push(best.1);
            q.push(best.2 / best.0);
        }
        if chosen.is_empty() {
            return Err(TendonError::Infeasible(
                "the tendons produce no internal forces".into(),
            ));
        }
        chosen.sort_unstable();
        let e = chosen.len();
        // The optimizer smooths ‖f‖ and |m| by ε = smoothing·κ in both newtons and newton-metres;
        // with torsion coefficients β of a few hundred m⁻¹ the default (0.1) would add β·ε ≈ 1 N
        // to every friction cone, so a much smaller smoothing is used.
        let settings = Settings {
            max_iterations: sys.hand.spec.control.max_iterations,
            smoothing: 1e-4,
            tolerance: sys.hand.spec.control.tolerance,
            ..Settings::default()
        };
        c.opt = TensionOptimizer::new(&layout(e), settings)?;
        c.selection = chosen;
        c.y_prev = vec![0.0; e];
        c.y_start = vec![0.0; e];
        Ok(c)
    }

    /// Number e of free parameters (columns of E).
    pub fn free(&self) -> usize {
        self.selection.len()
    }

    /// The tendons whose internal-force columns span E.
    pub fn selection(&self) -> &[usize] {
        &self.selection
    }

    /// The layout the optimizer was built for (its contacts in the order of the connections).
    pub fn layout(&self) -> &ProblemLayout {
        self.opt.layout()
    }

    /// The constraints of the optimizer, in the order of its σ values.
    pub fn constraints(&self) -> &[tendon_core::tension::ConstraintRef] {
        self.opt.constraints()
    }

    /// The particular solution f̄_p of the last step.
    pub fn particular(&self) -> &[f64] {
        &self.fp
    }

    /// f̄_p (21) and E (23) for the wrench `fb` at the state `st`, with W = Ḡ K̄ Ḡᵀ factored
    /// by the envelope Cholesky of [`super::sparse`].
    fn distribute(&mut self, sys: &System, gbar: &SparseGbar, fb: &DVector<f64>) -> Result<()> {
        self.w.clear();
        self.w.add_outers(&gbar.cols, &self.kbar);
        if !self.w.factor() {
            return Err(TendonError::Infeasible(
                "Ḡ K̄ Ḡᵀ is singular: the tendons and contacts cannot balance every wrench".into(),
            ));
        }
        // X = W⁻¹ [F^B, Ḡ e_{s+j} for the selected tendons j], row by row, padded with zero
        // columns to a multiple of 4 (whole SIMD lanes in the inner loops).
        let nsel = self.selection.len();
        let nrhs = (1 + nsel).next_multiple_of(4);
        self.x.fill(0.0);
        for (r, v) in fb.iter().enumerate() {
            self.x[r * nrhs] = *v;
        }
        for (c, &j) in self.selection.iter().enumerate() {
            let g = &gbar.cols[sys.s + j];
            for (b, w) in g.body[..g.len].iter().zip(&g.wrench) {
                for (a, v) in w.iter().enumerate() {
                    self.x[(6 * b + a) * nrhs + 1 + c] += v;
                }
            }
        }
        self.w.solve_many(&mut self.x, nrhs);
        // f̄_p = K̄ Ḡᵀ X₀ (21) and E = S − K̄ Ḡᵀ X_sel (23).
        let (fp, kbar) = (&mut self.fp, &self.kbar);
        let e = self.opt.basis_rows_mut();
        gbar.tmul_many(&self.x, nrhs, &mut self.gx, |row, p| {
            let k = kbar[row];
            fp[row] = k * p[0];
            for (d, v) in e[row * nsel..][..nsel].iter_mut().zip(&p[1..]) {
                *d = -k * v;
            }
        });
        let e = self.opt.basis_rows_mut();
        for (c, &j) in self.selection.iter().enumerate() {
            e[(sys.s + j) * nsel + c] += 1.0;
        }
        Ok(())
    }

    /// One control step: the wrench (34) from the measured state `st` and the reference at step
    /// `k`, its distribution (35) and the tensions (36) (Γ = I: τ = t). `gbar` is Ḡ at `st`
    /// ([`System::prepare`]).
    pub fn step(
        &mut self,
        sys: &System,
        st: &State,
        gbar: &SparseGbar,
        reference: &Reference,
        k: usize,
    ) -> Result<&TensionSolution> {
        self.step_towards(sys, st, gbar, &reference.states[k], &reference.acc[k])
    }

    /// [`Controller::step`] towards the reference states `states` (θ^r, θ̇^r) and accelerations
    /// `acc` (θ̈^r, [linear, angular] per body) of this step.
    pub fn step_towards(
        &mut self,
        sys: &System,
        st: &State,
        gbar: &SparseGbar,
        states: &[BodyState],
        acc: &[BodyAcc],
    ) -> Result<&TensionSolution> {
        let spec = &sys.hand.spec.control;
        let fb = computed_torque(sys, &st.bodies, states, acc, spec.kp, spec.kv);
        self.distribute(sys, gbar, &fb)?;
        // Warm start on the line through the last two minimizers, y_k + (y_k − y_(k−1)): E
        // and f̄_p move smoothly from step to step.
        let y = &self.opt.solution().y;
        let extrapolate = self.solves >= 2;
        for ((s, &a), p) in self.y_start.iter_mut().zip(y).zip(&mut self.y_prev) {
            *s = 2.0 * a - *p;
            *p = a;
        }
        if extrapolate {
            self.opt.set_warm_start(&self.y_start)?;
        }
        self.solves += 1;
        self.opt.solve_in_place(&self.fp, true)
    }
}

/// The computed-torque wrench (34) of every body, F = M(θ̈^r − K_v ė − K_p e) + C θ̇ + N, with
/// the pose error e = (p − p^r, log(R R^rᵀ)) and ė = θ̇ − θ̇^r (6n entries).
pub fn computed_torque(
    sys: &System,
    bodies: &[BodyState],
    reference: &[BodyState],
    acc: &[BodyAcc],
    kp: f64,
    kv: f64,
) -> DVector<f64> {
    let mut fb = DVector::zeros(6 * bodies.len());
    for (j, ((s, r), body)) in bodies
        .iter()
        .zip(reference)
        .zip(&sys.hand.bodies)
        .enumerate()
    {
        let ep = s.position() - r.position();
        let er = rotation_vector(&(s.rotation() * r.rotation().transpose()));
        let al = acc[j][0] - kv * (s.v - r.v) - kp * ep;
        let aa = acc[j][1] - kv * (s.w - r.w) - kp * er;
        let inertia = world_inertia(&s.rotation(), &body.inertia);
        let f = body.mass * (al - sys.gravity);
        let m = inertia * aa + s.w.cross(&(inertia * s.w));
        fb.fixed_rows_mut::<3>(6 * j).copy_from(&f);
        fb.fixed_rows_mut::<3>(6 * j + 3).copy_from(&m);
    }
    fb
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hand::Hand;
    use nalgebra::DMatrix;
    use tendon_core::linalg::null_space;
    use tendon_core::model::ForceDistribution;

    /// The controller's (21) and (23) by the envelope Cholesky of Ḡ K̄ Ḡᵀ equal the model's
    /// general path ([`ForceDistribution::from_parts`]: pseudo-inverse and null spaces by SVD)
    /// on the default hand's Ḡ at its initial state: the same f̄_p for a wrench, and an E that
    /// spans the same active internal forces (every body free, J^B = I; every tendon a motor).
    #[test]
    fn the_sparse_distribution_is_the_models() {
        let sys = System::new(Hand::default_hand());
        let st = sys.initial_state();
        let mut sc = sys.scratch();
        sys.prepare(&st, &mut sc);
        let mut ctl = Controller::new(&sys, &st).unwrap();
        let (n6, m) = (6 * sys.bodies(), sys.s + sys.r);
        // Any wrench: W = Ḡ K̄ Ḡᵀ is invertible, so every one is balanced.
        let fb = DVector::from_fn(n6, |i, _| ((i * 37) % 11) as f64 - 5.0);
        let gbar = sc.geometry().1;
        ctl.distribute(&sys, gbar, &fb).unwrap();

        let g = DMatrix::from_fn(n6, m, |i, j| gbar.get(i, j));
        let kbar = DVector::from_column_slice(&ctl.kbar);
        let mut inner = DMatrix::zeros(m, n6 + sys.r);
        inner.view_mut((0, 0), (m, n6)).copy_from(&g.transpose());
        for j in 0..sys.r {
            inner[(sys.s + j, n6 + j)] = -1.0;
        }
        let stiffness_map = DMatrix::from_diagonal(&kbar) * inner;
        let model = ForceDistribution::from_parts(g, kbar, stiffness_map);

        let fp = model.particular(fb.as_slice()).unwrap();
        let scale = fp.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        for (row, (a, b)) in ctl.fp.iter().zip(&fp).enumerate() {
            assert!((a - b).abs() <= 1e-9 * scale, "f̄_p[{row}]: {a} against {b}");
        }

        // (23): the active internal forces are the column space of M B, B = N(Ḡ M). Its rank by
        // the one rank rule, relative to ‖M B‖, is what the controller selects.
        let nsel = ctl.selection.len();
        let b = null_space(&(&model.gbar * &model.stiffness_map));
        let mb = (&model.stiffness_map * b).svd(true, false);
        let (u, sv) = (mb.u.unwrap(), &mb.singular_values);
        let tol = rank_tolerance(u.nrows(), sv.len(), sv.max());
        let kept: Vec<usize> = (0..sv.len()).filter(|&i| sv[i] > tol).collect();
        assert_eq!(kept.len(), nsel, "e of (23): {sv}");
        let span = u.select_columns(&kept);
        let e = DMatrix::from_row_slice(m, nsel, &ctl.opt.basis_rows_mut()[..m * nsel]);
        // E lies in that space and has full rank there.
        let inside = &span * (span.transpose() * &e);
        assert!((&e - &inside).amax() <= 1e-9 * e.amax());
        let coords = span.transpose() * &e;
        let esv = coords.svd(false, false).singular_values;
        assert!(esv.min() > 1e-9 * esv.max(), "E has rank {nsel}: {esv}");
        // The model's own basis (rank relative to ‖M B‖, too) has the same dimension and spans
        // the same space as E.
        assert_eq!(model.basis.ncols(), nsel, "the model's e");
        let q = e.svd(true, false).u.unwrap();
        let back = &q * (q.transpose() * &model.basis);
        // (The weakest direction of M B has σ ≈ 7e-9 ‖M‖, so round-off of order ε ‖M‖ / σ
        // tilts the SVD's vector for it by about 1e-7 (6e-7 seen): hence the looser bound; a
        // direction outside E's span would be off by order 1.)
        let off = (&model.basis - &back).amax();
        assert!(off <= 1e-5, "{off}");
    }
}

//! The simulation loop: reference (33), then per control period the controller (34)-(36)
//! followed by `control.substeps` dynamics steps (17) with the penalty contacts (8)-(10), the
//! elastic tendons (6)-(7) and the rolling contacts (14).
//!
//! Step and stability: the default hand runs its dynamics at the control rate (1 kHz, one
//! substep) with the linearly implicit step of [`super::system::System::step`]: the penalty
//! springs (up to 5e5 N/m on an 8 g phalanx, ω ≈ 1e4 rad/s) and the tendons are integrated
//! implicitly, which is unconditionally stable for them and damps their unresolved oscillation;
//! what remains explicit (geometric stiffness, gyroscopic terms, rolling) is slow at h = 1 ms.
//! The motors hold the tendon rest lengths between control steps.

use super::control::{Controller, table_one};
use super::hand::Hand;
use super::reference::{self, Reference};
use super::system::{State, System};
use super::trajectory::Ellipse;
use nalgebra::{UnitQuaternion, Vector3};
use serde::Serialize;
use std::time::Instant;
use tendon_core::error::{Result, TendonError};

/// Options of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimOptions {
    /// Simulated time (s).
    pub duration: f64,
    /// Tracking statistics ignore the first `settle` seconds (0.5 s).
    pub settle: f64,
    /// Before t = 0 the controller holds the initial pose this long (s, unlogged) so that the
    /// penalty springs and tendons start loaded (0.1 s).
    pub preload: f64,
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions {
            duration: 3.0,
            settle: 0.5,
            preload: 0.1,
        }
    }
}

/// What is recorded at every control step (after its dynamics steps: the state at t + dt).
#[derive(Debug, Clone, PartialEq)]
pub struct StepRecord {
    /// Time of the control step (s).
    pub t: f64,
    /// Reference barycentre of the object at `t` (m).
    pub reference: Vector3<f64>,
    /// Object barycentre at `t` (m).
    pub position: Vector3<f64>,
    /// Object orientation at `t`.
    pub orientation: UnitQuaternion<f64>,
    /// Object velocity at `t` (m/s).
    pub velocity: Vector3<f64>,
    /// Object angular velocity at `t` (rad/s, {P}).
    pub angular_velocity: Vector3<f64>,
    /// Commanded tensions t (36), all tendons (N).
    pub tensions: Vec<f64>,
    /// Mean actual tensions over the control period (N).
    pub actual_tensions: Vec<f64>,
    /// Commanded contact forces f of (35), s components.
    pub commanded: Vec<f64>,
    /// Mean actual penalty forces over the period, s components (in {C_i}).
    pub forces: Vec<f64>,
    /// Table I values of the mean actual forces, per connection.
    pub sigma: Vec<[f64; 3]>,
    /// Mean force on body k of every connection over the period ({P}).
    pub world_force: Vec<Vector3<f64>>,
    /// Mean moment on body k about its barycentre, every connection ({P}).
    pub world_moment: Vec<Vector3<f64>>,
    /// Optimizer status name.
    pub status: &'static str,
    /// Newton iterations.
    pub iterations: usize,
    /// Cost V (30).
    pub cost: f64,
    /// Largest σ/ν of the commanded solution.
    pub max_sigma_commanded: f64,
}

/// Body poses at a control step, for the 3-D view.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Time (s).
    pub t: f64,
    /// Poses of every body.
    pub poses: Vec<nalgebra::Isometry3<f64>>,
}

/// The JSON summary of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Simulated time (s).
    pub duration: f64,
    /// Control steps.
    pub control_steps: usize,
    /// Dynamics steps.
    pub dynamics_steps: usize,
    /// RMS distance of the object barycentre from the reference after `settle` s (m).
    pub tracking_rms_m: f64,
    /// Largest such distance after `settle` s (m).
    pub tracking_max_m: f64,
    /// Largest distance over the whole run (m).
    pub tracking_max_all_m: f64,
    /// Smallest commanded tension (N).
    pub min_tension: f64,
    /// Largest Table I value of the actual contact forces and Table II value of the commanded
    /// tensions over every step (negative: every constraint held).
    pub max_sigma: f64,
    /// Largest σ/ν reported by the optimizer for its commanded solution.
    pub max_sigma_commanded: f64,
    /// Simulated time over wall-clock time of the simulation (reference, control, dynamics).
    pub real_time_factor: f64,
    /// Wall-clock time of the simulation (s).
    pub wall_time_s: f64,
    /// Mean wall-clock time of a control step: distribution (21), (23) and optimizer (µs).
    pub control_time_mean_us: f64,
    /// Largest control step time (µs).
    pub control_time_max_us: f64,
    /// Mean Newton iterations per control step.
    pub iterations_mean: f64,
    /// Control steps by optimizer status.
    pub converged_steps: usize,
    /// Steps that hit the iteration cap.
    pub iteration_cap_steps: usize,
    /// Steps reported infeasible.
    pub infeasible_steps: usize,
    /// Number e of free parameters of the optimizer.
    pub free_parameters: usize,
    /// Mean commanded tension of the flexors 1 and 3 of the last finger (N).
    pub flexor_mean: f64,
    /// Mean commanded tension of its antagonists 2, 4, 6, 7, 8 (N).
    pub antagonist_mean: f64,
    /// Mean commanded tension of its proximal flexor 5 (N).
    pub tendon5_mean: f64,
    /// Deepest penetration of any contact (m).
    pub max_penetration_m: f64,
    /// Largest constraint residual of the reference (33) (m or rad).
    pub reference_residual: f64,
}

/// Everything a run produces.
#[derive(Debug, Clone)]
pub struct SimResult {
    /// The hand simulated.
    pub hand: Hand,
    /// Position in f̄ of the first force component of every connection.
    pub offsets: Vec<usize>,
    /// One record per control step.
    pub records: Vec<StepRecord>,
    /// Body poses at every control step (and at t = 0 first).
    pub frames: Vec<Frame>,
    /// Summary.
    pub summary: Summary,
}

/// Runs the simulation of `hand` for `opts.duration` seconds.
pub fn simulate(hand: &Hand, opts: &SimOptions) -> Result<SimResult> {
    simulate_with_progress(hand, opts, &mut |_, _| {})
}

/// [`simulate`], calling `progress(done, total)` after every control step.
pub fn simulate_with_progress(
    hand: &Hand,
    opts: &SimOptions,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<SimResult> {
    if !(opts.duration.is_finite() && opts.duration > 0.0 && opts.duration <= 600.0) {
        return Err(TendonError::InvalidArgument(format!(
            "duration must be in (0, 600] s, got {}",
            opts.duration
        )));
    }
    if !(opts.preload.is_finite() && opts.preload >= 0.0 && opts.settle.is_finite()) {
        return Err(TendonError::InvalidArgument(format!(
            "preload must be ≥ 0 s and settle finite, got {} and {}",
            opts.preload, opts.settle
        )));
    }
    let start = Instant::now();
    let sys = System::new(hand.clone());
    let spec = &hand.spec;
    let dt = 1.0 / spec.control.rate_hz;
    let sub = spec.control.substeps;
    let h = dt / sub as f64;
    let steps = (opts.duration / dt).round() as usize;
    let mut st: State = sys.initial_state();
    let k_t = spec.tendons.stiffness;
    let traj = Ellipse {
        spec: spec.trajectory.clone(),
        start: st.bodies[hand.object].position(),
    };
    let reference: Reference = reference::build(&sys, &traj, steps, dt)?;
    let mut ctl = Controller::new(&sys, &st)?;
    let mut sc = sys.scratch();
    // Load the springs first: hold the initial pose (zero reference velocity and acceleration)
    // for `opts.preload` seconds, unlogged, so that t = 0 starts from the loaded grasp.
    let hold = Reference {
        dt,
        states: vec![reference.states[0].clone()],
        acc: vec![vec![[Vector3::zeros(); 2]; sys.bodies()]],
        max_residual: 0.0,
        residuals: vec![0.0],
    };
    for _ in 0..(opts.preload / dt).round() as usize {
        sys.prepare(&st, &mut sc);
        let sol = ctl.step(&sys, &st, sc.geometry().1, &hold, 0)?;
        for (j, &t) in sol.tensions.iter().enumerate() {
            st.rest[j] = sc.tendon_lengths()[j] - t / k_t;
        }
        sys.step_prepared(&mut st, &mut sc, h);
        for _ in 1..sub {
            sys.step(&mut st, &mut sc, h);
        }
    }
    let mut records = Vec::with_capacity(steps);
    let mut frames = Vec::with_capacity(steps + 1);
    frames.push(Frame {
        t: 0.0,
        poses: st.bodies.iter().map(|b| b.pose).collect(),
    });
    let (mut solve_total, mut solve_max) = (0.0f64, 0.0f64);
    let mut max_pen: f64 = 0.0;
    let obj = hand.object;
    for k in 0..steps {
        let t0 = Instant::now();
        sys.prepare(&st, &mut sc);
        for g in sc.geometry().0 {
            max_pen = max_pen.max(-g.disp.z);
        }
        let sol = ctl.step(&sys, &st, sc.geometry().1, &reference, k)?;
        let el = t0.elapsed().as_secs_f64() * 1e6;
        solve_total += el;
        solve_max = solve_max.max(el);
        if sol.fbar.iter().any(|v| !v.is_finite()) {
            return Err(TendonError::Solver(format!(
                "non-finite tensions at t = {:.4} s",
                k as f64 * dt
            )));
        }
        let tensions = sol.tensions.clone();
        let commanded = sol.fbar[..sys.s].to_vec();
        let (status, iterations, cost, msc) =
            (sol.status.name(), sol.iterations, sol.cost, sol.max_sigma);
        for (j, &t) in tensions.iter().enumerate() {
            st.rest[j] = sc.tendon_lengths()[j] - t / k_t;
        }
        sc.acc.clear();
        sys.step_prepared(&mut st, &mut sc, h);
        for _ in 1..sub {
            sys.step(&mut st, &mut sc, h);
        }
        let n = sc.acc.steps as f64;
        let forces: Vec<f64> = sc.acc.components.iter().map(|v| v / n).collect();
        let sigma = hand
            .connections
            .iter()
            .zip(&sys.offsets)
            .map(|(c, &o)| table_one(c.kind, &c.params, &forces[o..o + c.kind.components()]))
            .collect();
        let ob = &st.bodies[obj];
        if !ob.position().iter().all(|v| v.is_finite()) {
            return Err(TendonError::Solver(format!(
                "the simulation diverged at t = {:.4} s",
                (k + 1) as f64 * dt
            )));
        }
        let t = (k + 1) as f64 * dt;
        records.push(StepRecord {
            t,
            reference: reference.states[k + 1][obj].position(),
            position: ob.position(),
            orientation: ob.pose.rotation,
            velocity: ob.v,
            angular_velocity: ob.w,
            tensions,
            actual_tensions: sc.acc.tensions.iter().map(|v| v / n).collect(),
            commanded,
            forces,
            sigma,
            world_force: sc.acc.force.iter().map(|v| v / n).collect(),
            world_moment: sc.acc.moment.iter().map(|v| v / n).collect(),
            status,
            iterations,
            cost,
            max_sigma_commanded: msc,
        });
        frames.push(Frame {
            t,
            poses: st.bodies.iter().map(|b| b.pose).collect(),
        });
        progress(k + 1, steps);
    }
    sys.prepare(&st, &mut sc);
    for g in sc.geometry().0 {
        max_pen = max_pen.max(-g.disp.z);
    }
    let wall = start.elapsed().as_secs_f64();
    let summary = summarize(
        hand,
        &records,
        opts,
        wall,
        solve_total,
        solve_max,
        ctl.free(),
        max_pen,
        &reference,
        sub,
    );
    Ok(SimResult {
        hand: hand.clone(),
        offsets: sys.offsets.clone(),
        records,
        frames,
        summary,
    })
}

#[allow(clippy::too_many_arguments)]
fn summarize(
    hand: &Hand,
    records: &[StepRecord],
    opts: &SimOptions,
    wall: f64,
    solve_total: f64,
    solve_max: f64,
    free: usize,
    max_pen: f64,
    reference: &Reference,
    sub: usize,
) -> Summary {
    let err: Vec<(f64, f64)> = records
        .iter()
        .map(|r| (r.t, (r.position - r.reference).norm()))
        .collect();
    let late: Vec<f64> = err
        .iter()
        .filter(|(t, _)| *t > opts.settle)
        .map(|e| e.1)
        .collect();
    let rms = if late.is_empty() {
        f64::NAN
    } else {
        (late.iter().map(|e| e * e).sum::<f64>() / late.len() as f64).sqrt()
    };
    let spec = &hand.spec.tendons;
    let mut max_sigma = f64::NEG_INFINITY;
    let mut min_tension = f64::INFINITY;
    for r in records {
        for s in &r.sigma {
            max_sigma = s.iter().fold(max_sigma, |a, &b| a.max(b));
        }
        for &t in &r.tensions {
            min_tension = min_tension.min(t);
            max_sigma = max_sigma.max(spec.t_min - t).max(t - spec.t_max);
        }
    }
    let last = 8 * (hand.spec.finger.count - 1);
    let mean = |idx: &[usize]| -> f64 {
        records
            .iter()
            .map(|r| idx.iter().map(|&j| r.tensions[last + j]).sum::<f64>() / idx.len() as f64)
            .sum::<f64>()
            / records.len() as f64
    };
    let count = |s: &str| records.iter().filter(|r| r.status == s).count();
    Summary {
        duration: records.len() as f64 / hand.spec.control.rate_hz,
        control_steps: records.len(),
        dynamics_steps: records.len() * sub,
        tracking_rms_m: rms,
        tracking_max_m: late.iter().cloned().fold(0.0, f64::max),
        tracking_max_all_m: err.iter().map(|e| e.1).fold(0.0, f64::max),
        min_tension,
        max_sigma,
        max_sigma_commanded: records
            .iter()
            .map(|r| r.max_sigma_commanded)
            .fold(f64::NEG_INFINITY, f64::max),
        real_time_factor: opts.duration / wall,
        wall_time_s: wall,
        control_time_mean_us: solve_total / records.len() as f64,
        control_time_max_us: solve_max,
        iterations_mean: records.iter().map(|r| r.iterations as f64).sum::<f64>()
            / records.len() as f64,
        converged_steps: count("converged"),
        iteration_cap_steps: count("iteration_cap"),
        infeasible_steps: count("infeasible"),
        free_parameters: free,
        flexor_mean: mean(&[0, 2]),
        antagonist_mean: mean(&[1, 3, 5, 6, 7]),
        tendon5_mean: mean(&[4]),
        max_penetration_m: max_pen,
        reference_residual: reference.max_residual,
    }
}

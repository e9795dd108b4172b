//! What a run produces: the record of every control step, the body poses for the log's scene,
//! the summary and the whole result ([`SimResult`]). The loop ([`super::run`]) fills them and
//! the log ([`super::log`]) writes them; both import them from here.

use super::hand::Hand;
use nalgebra::{UnitQuaternion, Vector3};
use serde::Serialize;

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
    /// Contact point of body k of every connection at the start of the period ({P}, m): where
    /// the scene draws the force arrows.
    pub contact_points: Vec<Vector3<f64>>,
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
    /// RMS distance of the object barycentre from the reference after `settle` s (m); `None`
    /// (JSON `null`) when the run is no longer than `settle`.
    pub tracking_rms_m: Option<f64>,
    /// Largest such distance after `settle` s (m); `None` likewise.
    pub tracking_max_m: Option<f64>,
    /// Largest distance over the whole run (m).
    pub tracking_max_all_m: f64,
    /// Smallest commanded tension (N).
    pub min_tension: f64,
    /// Largest Table I value of the actual contact forces and Table II value of the commanded
    /// tensions over every step (negative: every constraint held).
    pub max_sigma: f64,
    /// Largest σ/ν reported by the optimizer for its commanded solution.
    pub max_sigma_commanded: f64,
    /// Simulated time over the wall-clock time of the whole run ([`Summary::wall_time_s`]).
    pub real_time_factor: f64,
    /// Wall-clock time of the whole run (s): setup, loop and the end of the logging (the CLI
    /// measures from the start of the command to the last file written).
    pub wall_time_s: f64,
    /// Simulated time over the wall-clock time of the loop alone ([`Summary::loop_wall_s`]).
    pub loop_real_time_factor: f64,
    /// Wall-clock time of the control loop (s).
    pub loop_wall_s: f64,
    /// Wall-clock time of the setup: model, controller, preload (s); the reference (33) is
    /// integrated on a thread of its own meanwhile and during the loop, which waits only for
    /// steps not yet integrated (that wait counts in [`Summary::loop_wall_s`]).
    pub setup_wall_s: f64,
    /// Wall-clock time the logging thread spent encoding and writing (s; in parallel with the
    /// loop, 0 without a log).
    pub logging_wall_s: f64,
    /// The run was stopped before `duration` (Ctrl-C): every figure covers the steps simulated.
    pub interrupted: bool,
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
    /// Reference barycentre of the object at every control step from t = 0 (m, {P}).
    pub reference_path: Vec<Vector3<f64>>,
    /// Body poses at every control step (and at t = 0 first).
    pub frames: Vec<Frame>,
    /// Summary.
    pub summary: Summary,
}

//! Inverse tasks of tendon structures (Ludvig 1997/98, sections 4, 6 and 8).
//!
//! * [`distribute`](mod@distribute): the inverse torque task (eq 15) with the min-sum (42),
//!   min-max (43) and min-norm criteria, through clarabel or the closed forms.
//! * [`closed`]: symmetrical pairs (eqs 47-50) and the pseudo torque of n×(n+1) structures
//!   (eqs 52-58).
//! * [`realtime`]: the allocation-free pseudo-torque path for control loops.
//! * [`elastic`]: elastic tendons (eqs 60-61).
//! * [`position`]: inverse position/velocity task (eqs 13, 59) and consistency (14).

pub mod closed;
pub mod distribute;
pub mod elastic;
pub mod position;
pub mod realtime;

pub use closed::{PseudoTorque, SymmetricPairs};
pub use distribute::{Criterion, Distribution, Method, Options, distribute};
pub use elastic::{joint_positions, motor_positions};
pub use position::{
    PositionSolution, TendonDefect, TendonState, inverse_position, inverse_position_pseudo,
    pseudo_inverse,
};
pub use realtime::{RealtimeDistributor, RealtimeError};

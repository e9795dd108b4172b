//! Unilateral dexterity (Kurtz & Hayward, "Dexterity measures with unilateral actuation
//! constraints: the n+1 case", 1995).
//!
//! * [`measures`]: local measures `ĥ` (eq 12), `UD₁` (eq 26), `UF₁` (eq 28), the force-mapping
//!   radius `r_u` (eq 33) with its bounds (34)-(35), and the generalization for m > n+1.
//!
//! For a tendon structure the structure matrix `A` (m×n, rows = tendons) is the Jacobian, so
//! [`ud1`] and [`uf1`] rank m = n+1 structures directly.

pub mod measures;

pub use measures::{
    Dexterity, RadiusRange, dexterity, force_radius, force_radius_range, h_hat, ud1, uf1,
    unit_directions,
};

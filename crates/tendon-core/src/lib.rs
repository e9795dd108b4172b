//! # tendon-core
//!
//! The analysis core of `tendon`: structure matrices of open-ended tendon transmissions
//! (Ludvig 1997/98), their feasibility (LP and exact), canonical forms, number analysis,
//! inverse torque and position tasks, unilateral dexterity (Kurtz & Hayward 1995), the general
//! tendon/contact model and the dynamic tension optimizer (Gabiccini, Branchetti & Bicchi 2011).
//! The hand simulation built on them is the crate `tendon-sim`.
//!
//! Conventions: SI units; a structure matrix `A` is m×n (rows = tendons, columns = joints),
//! `φ̇ = A q̇`, `τ = Aᵀ f`, `f ≥ 0`.

pub mod canonical;
pub mod conic;
pub mod dexterity;
pub mod error;
pub mod exact_len;
pub mod feasibility;
#[cfg(any(test, feature = "fixtures"))]
pub mod fixtures;
pub mod inverse;
pub mod layout;
pub mod linalg;
pub mod lp;
pub mod matrix;
pub mod model;
pub mod number;
pub mod parallel;
pub mod progress;
pub mod tension;
pub mod workspace;

pub use error::{Result, TendonError};
pub use matrix::{NormalizedMatrix, StructureMatrix};

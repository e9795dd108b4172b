//! Feasibility of tendon structures (Ludvig 1997/98, section 5.1): can every joint torque τ be
//! produced with tendon forces `f ≥ 0`, `Aᵀf = τ` (Definition 1, eqs 16-17)?
//!
//! - [`directions`]: the exact fast path for normalized matrices with n ≤ 5 (a precomputed
//!   table of directions and bitsets, proof in its docs), used by the enumerator;
//! - [`exact`]: exact integer linear algebra and the exact test for any n (no table).

pub mod directions;
pub mod exact;

pub use directions::{DirectionTable, is_feasible_exact, vector_index};
pub use exact::{exact_certificate, is_feasible_general};

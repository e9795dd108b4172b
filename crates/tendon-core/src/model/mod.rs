//! The general model of tendon-driven structures with rolling contacts of Gabiccini, Branchetti &
//! Bicchi (ICRA 2011), sections II-III: rigid bodies with barycentric frames posed by the product
//! of exponentials (1), tendons with fixed points, sheaths and motors (2)-(7) and the appendix
//! rules (37)-(38), connections (joints and unilateral contacts) with wrench bases (8)-(13), the
//! overall model (16)-(20) and the force distribution (21)-(23).
//!
//! Conventions (Murray, Li & Sastry): twists (v, ω), wrenches (f, m); body i is 1-based with 0
//! the environment (palm frame {P}); SI units. A [`Model`] evaluated at a configuration θ gives a
//! [`ForceDistribution`]: f̄ = [f; t] = Ḡ_K̄^R F^B + E y (24), the input of
//! [`crate::tension::TensionOptimizer`] (whose layout comes from [`Model::layout`]).
//!
//! Sign note: (6)-(9) as printed give δC and δx_t with opposite signs relative to Ḡᵀ J^B δθ (Ḡᵀ
//! maps body twists to the relative motion of i with respect to k, and to tendon shortening). The
//! stiffness map M of (19) is implemented as printed; its overall sign does not change N(Ḡ M) or
//! R(M B), hence E.

pub mod connection;
pub mod frame;
pub mod rigid;
pub mod system;
pub mod tendon;

pub use connection::{Connection, ConnectionKind};
pub use rigid::{Body, adjoint, hat, twist_exp, wrench_transform};
pub use system::{ConnectionLimits, ForceDistribution, Model, problem_layout};
pub use tendon::{RoutePoint, Tendon};

//! The workspace's one home for generic linear algebra (as Clarabel.rs keeps `algebra/` apart
//! from `solver/`): rank decisions by SVD with the one rank-tolerance rule ([`mod@rank`]), the
//! equilibration of a matrix by row and column scaling ([`scaling`]), the dense Cholesky of
//! the tension optimizer's Newton step ([`cholesky`]), the envelope Cholesky of the
//! simulation's Ḡ K̄ Ḡᵀ ([`envelope`]), the block-tridiagonal Cholesky of its reference
//! ([`blocktri`]), the cofactor null vector of an (n + 1) × n matrix ([`cofactor`]), the
//! SVD of tall matrices by one-sided Jacobi ([`jacobi`]), and the small SIMD kernels with their AVX2/FMA dispatch that all of them
//! run on ([`kernels`]).

pub mod blocktri;
pub mod cholesky;
pub mod cofactor;
pub mod envelope;
pub mod jacobi;
pub mod kernels;
pub mod rank;
pub mod scaling;

pub use cofactor::{
    MAX_COFACTOR_JOINTS, cofactor_null_vector, cofactor_null_vector_flat,
    cofactors_prove_full_rank, unit_solutions,
};
pub use jacobi::{singular_values_jacobi, smallest_singular_value_jacobi, thin_svd_jacobi};
pub use rank::{
    RELATIVE, column_basis, null_space, pseudo_inverse, rank, rank_of_singular_values,
    rank_tolerance,
};
pub use scaling::{Equilibration, equilibrate};

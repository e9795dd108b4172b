//! Linear algebra shared by the analysis modules (as Clarabel.rs keeps `algebra/` apart from
//! `solver/`): rank decisions by SVD with the crate's one rank-tolerance rule ([`mod@rank`]) and the
//! equilibration of a matrix by row and column scaling ([`scaling`]).

pub mod rank;
pub mod scaling;

pub use rank::{
    RELATIVE, column_basis, null_space, pseudo_inverse, rank, rank_of_singular_values,
    rank_tolerance,
};
pub use scaling::{Equilibration, equilibrate};

//! # tendon-synth
//!
//! Synthesis of open-ended tendon routings by Ludvig's Algorithm 4: enumerate the non-isomorphic
//! feasible structure matrices, filter admissible ones, choose pulley radii, rank and report.

pub mod design;
pub mod enumerate;

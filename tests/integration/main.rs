//! Integration tests of tendon, one module per capability.
mod canonical;
mod enumerate;
mod feasibility;

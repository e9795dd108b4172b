//! Integration tests of tendon, one module per capability.
mod canonical;
mod design;
mod enumerate;
mod feasibility;
mod dexterity;
mod inverse;
mod tension;

//! Integration tests of tendon, one module per capability.
mod simulate;
mod tension;

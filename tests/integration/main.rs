//! Integration tests of tendon, one module per capability.
mod tension;

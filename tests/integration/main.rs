//! Integration tests of tendon, one module per capability.
mod design;
mod inverse;

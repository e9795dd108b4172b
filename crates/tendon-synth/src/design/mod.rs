//! (module of the design capability; filled in by its issue)

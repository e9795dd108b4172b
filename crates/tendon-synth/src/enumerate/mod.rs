//! (module of the enumerate capability; filled in by its issue)

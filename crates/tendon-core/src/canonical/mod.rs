//! (module of the canonical capability; filled in by its issue)

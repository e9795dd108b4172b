//! (module of the inverse capability; filled in by its issue)

//! (module of the number capability; filled in by its issue)

//! (module of the sim capability; filled in by its issue)

//! (module of the feasibility capability; filled in by its issue)

//! (module of the tension capability; filled in by its issue)

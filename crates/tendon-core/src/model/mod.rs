//! (module of the model capability; filled in by its issue)

//! (module of the dexterity capability; filled in by its issue)

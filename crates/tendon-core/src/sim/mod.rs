//! Simulation of the three-finger hand of section VI (Gabiccini, Branchetti & Bicchi, ICRA 2011).
pub mod montana;
pub mod surface;

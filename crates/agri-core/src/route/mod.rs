//! Routing: shortest obstacle-free transits, cell order.

pub mod cell_tour;
pub mod fleet;
pub mod order;
pub mod outside_transit;
pub mod sortie;
pub mod transit;

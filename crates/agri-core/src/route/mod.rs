//! Routing: shortest obstacle-free transits, cell order.

pub mod between;
pub mod fleet;
pub mod order;
pub mod sortie;
pub mod transit;

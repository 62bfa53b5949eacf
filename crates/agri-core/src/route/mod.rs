//! Routing: shortest obstacle-free transits, cell order.

pub mod order;
pub mod transit;

//! Routing: shortest obstacle-free transits, cell order.

pub mod transit;

//! Cell decomposition of the swept region.

pub mod exact;

pub use exact::{decompose, MonotoneCell};

//! # agri-core: coverage path planning for agricultural spraying drones
//!
//! The pipeline (Moon & Shim, KAIST, "Study on Path Planning Algorithms for Unmanned Agricultural
//! Helicopters in Complex Environment"):
//!
//! field (WGS84) → local frame (metres) → validate → sprayable region → headland passes →
//! exact cell decomposition → swaths per cell → route over cells → path with turns and transits
//! → mission.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod check;
pub mod error;
pub mod field;
pub mod io;
pub mod path;
pub mod route;

pub use error::{AgriError, Result};

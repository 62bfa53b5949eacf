//! bindings placeholder

//! Workspace test support.

//! Validation of a field in local metres.

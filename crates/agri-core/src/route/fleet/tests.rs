//! Tests of the fleet split on small fields.

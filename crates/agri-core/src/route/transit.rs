//! Shortest transits inside the field that keep clear of obstacles.

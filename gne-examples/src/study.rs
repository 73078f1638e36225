//! study (in progress).

//! track (in progress).

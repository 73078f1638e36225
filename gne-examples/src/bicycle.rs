//! bicycle (in progress).

//! The semismooth Newton solver for mixed complementarity problems.

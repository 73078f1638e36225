//! gne-macros

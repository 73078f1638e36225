//! gne-examples

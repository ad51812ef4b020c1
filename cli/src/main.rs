//! The `synergrasp` command line.
fn main() {}

//! synergrasp-tests: the cross-crate integration tests (`tests/tests/`) and what they share with
//! the fuzz targets.
//!
//! - [`fault_checks`]: the checks behind the fuzz targets (`fuzz/`), each of which calls one entry
//!   point of synergrasp with arbitrary input and panics only when an invariant breaks; the
//!   regression test `tests/tests/faults.rs` replays the recorded inputs through them.
pub mod fault_checks;

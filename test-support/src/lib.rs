//! synergrasp-test-support: what the tests and benchmarks of several crates share (dev-only,
//! never a dependency of a library).
//!
//! - [`counting`]: an allocator that counts allocations, for the "the hot path allocates
//!   nothing after reset" tests, and the test runner those binaries use instead of libtest;
//! - [`synthetic`]: data sets of the paper's size for timing the synergy models.
pub mod counting;
pub mod synthetic;

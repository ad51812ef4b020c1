//! synergrasp-tests: the cross-crate integration tests (`tests/tests/`) and what they share with
//! the fuzz targets.
//!
//! - [`fault_checks`]: the checks behind the fuzz targets (`fuzz/`), each of which calls one entry
//!   point of synergrasp with arbitrary input and panics only when an invariant breaks; the
//!   regression test `tests/tests/fuzz_regressions.rs` replays the recorded inputs through them.
pub mod fault_checks;

/// Runs the ignored test `name` of the calling test binary again in a child process whose address space is
/// limited to `mb` MiB (as in a memory-limited container); true when it passed.
pub fn passes_under_memory_limit(name: &str, mb: u64) -> bool {
    let exe = std::env::current_exe().unwrap();
    let status = std::process::Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {} && exec \"$0\" --exact {name} --ignored --test-threads 1", mb * 1024))
        .arg(&exe)
        .status()
        .unwrap();
    status.success()
}

//! The JSON problem parser of `synergrasp quality` and epsilon on what it accepts. See fuzz/src/check.rs.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    synergrasp_fuzz::check::quality_problem(data);
});

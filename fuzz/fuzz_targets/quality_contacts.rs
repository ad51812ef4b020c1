//! Arbitrary contact sets (degenerate, huge, subnormal, NaN) into the epsilon solver. See fuzz/src/check.rs.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    synergrasp_fuzz::check::quality_contacts(data);
});

//! `Dataset::load` on arbitrary bytes as an .npz file. See fuzz/src/check.rs.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    synergrasp_fuzz::check::dataset(data);
});

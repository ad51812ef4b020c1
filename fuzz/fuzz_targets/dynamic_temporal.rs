//! `DynamicTemporal::from_bytes`: raw bytes, or edits of the shipped model with the checksum repaired. See fuzz/src/check.rs.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let b = synergrasp_fuzz::mutate::model_input(synergrasp_fuzz::TEMPORAL_REF, data);
    synergrasp_fuzz::mutate::export("dynamic_temporal", &b);
    synergrasp_fuzz::check::dynamic_temporal(&b);
});

//! `Mlp::from_bytes` (the SB3 export): raw bytes, or edits of a small valid network. See fuzz/src/check.rs.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let b = synergrasp_fuzz::mutate::model_input(synergrasp_fuzz::mlp_ref(), data);
    synergrasp_fuzz::mutate::export("mlp", &b);
    synergrasp_fuzz::check::mlp(&b);
});

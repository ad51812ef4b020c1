//! `GraspEnv::step` with arbitrary action bytes (NaN, inf, huge, subnormal, wrong length). See fuzz/src/check.rs.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    synergrasp_fuzz::install_warning_hook();
    synergrasp_fuzz::check::env_steps(data);
});

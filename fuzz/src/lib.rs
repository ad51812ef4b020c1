//! synergrasp-fuzz: the checks of the fuzz targets ([`check`]) and the structure-aware inputs of the
//! model loaders ([`mutate`]). See `scripts/fuzz` and `docs/robustness.md`.
pub use synergrasp_tests::fault_checks as check;
pub mod mutate;

/// The shipped static model: the reference the `static_model` target edits.
pub const STATIC_REF: &[u8] = include_bytes!("../../env/assets/models/static.safetensors");
/// The shipped dynamic model.
pub const DYNAMIC_REF: &[u8] = include_bytes!("../../env/assets/models/dynamic.safetensors");
/// The shipped dynamic temporal model.
pub const TEMPORAL_REF: &[u8] = include_bytes!("../../env/assets/models/dynamic_temporal.safetensors");

/// The reference MLP file ([`mutate::reference_mlp`]), built once.
pub fn mlp_ref() -> &'static [u8] {
    static R: std::sync::OnceLock<Vec<u8>> = std::sync::OnceLock::new();
    R.get_or_init(mutate::reference_mlp)
}

unsafe extern "C" fn on_warning(_msg: *const std::ffi::c_char) {
    check::WARNINGS.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
}

/// Replaces MuJoCo's warning handler by a counter ([`check::WARNINGS`]), once.
pub fn install_warning_hook() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    // SAFETY: set once, before the first MuJoCo call of the target; the handler only counts
    ONCE.call_once(|| unsafe { mujoco_rs::mujoco_c::mju_user_warning = Some(on_warning) });
}

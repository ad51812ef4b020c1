//! Checks, before the shipped synergy models are embedded (`src/models.rs`), that each file in
//! `assets/models/` is of the kind its slot holds: a static model copied over the dynamic one
//! (as `evaluate --model` once did) is a build error naming the file, not a failure of every
//! command at run time. Only the header's `format` is read here; the full parse is tested
//! (`models::tests`).
use std::path::Path;

/// (file, the `format` of its header): the slots of `src/models.rs`. The formats are the
/// synergies crate's `STATIC_FORMAT`, `DYNAMIC_FORMAT` and `TEMPORAL_FORMAT`, which a test
/// compares with the values passed on here.
const SLOTS: [(&str, &str, &str); 3] = [
    ("assets/models/static.safetensors", "synergrasp-static-model", "SHIPPED_STATIC_FORMAT"),
    ("assets/models/dynamic.safetensors", "synergrasp-dynamic-model", "SHIPPED_DYNAMIC_FORMAT"),
    ("assets/models/dynamic_temporal.safetensors", "synergrasp-dynamic-temporal", "SHIPPED_TEMPORAL_FORMAT"),
];

/// The `format` field of a synergrasp safetensors file's header (`__metadata__.synergrasp`).
fn header_format(path: &Path) -> Result<String, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read it: {e}"))?;
    let len = bytes.get(..8).map(|b| u64::from_le_bytes(b.try_into().expect("8 bytes")) as usize).ok_or("shorter than a safetensors header")?;
    let header = bytes.get(8..8usize.saturating_add(len)).ok_or("its header length runs past the end of the file")?;
    let header: serde_json::Value = serde_json::from_slice(header).map_err(|e| format!("its header is not JSON: {e}"))?;
    let meta = header["__metadata__"]["synergrasp"].as_str().ok_or("its header has no __metadata__.synergrasp")?;
    let meta: serde_json::Value = serde_json::from_str(meta).map_err(|e| format!("its __metadata__.synergrasp is not JSON: {e}"))?;
    meta["format"].as_str().map(str::to_owned).ok_or_else(|| "its header names no format".to_owned())
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for (file, want, var) in SLOTS {
        let path = root.join(file);
        println!("cargo:rerun-if-changed={}", path.display());
        println!("cargo:rustc-env={var}={want}");
        match header_format(&path) {
            Ok(got) if got == want => {}
            Ok(got) => panic!("{}: a {got} file in the {want} slot; put the matching file back (git checkout env/assets/models) or copy the right one in (scripts/ship-models)", path.display()),
            Err(e) => panic!("{}: not a synergrasp model file: {e}", path.display()),
        }
    }
}

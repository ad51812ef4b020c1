//! Structure-aware inputs for the model loaders. A byte-level fuzzer rarely gets past a model
//! file's SHA-256 of its tensors, so the model targets take either raw bytes or a list of edits
//! applied to a valid reference file (set an element to NaN/inf/huge/0, flip bits, scale or
//! truncate a tensor, drop or rename a tensor, replace a value of the JSON header or of the
//! metadata), after which the checksum is recomputed (unless an edit says not to) and the file
//! re-serialised: the loader then has to find the bad value itself.

use std::collections::HashMap;

use safetensors::tensor::TensorView;
use safetensors::{Dtype, SafeTensors};
use serde_json::Value;

use crate::check::Bytes;

/// One tensor, owned.
#[derive(Clone, Debug)]
pub struct Tensor {
    pub name: String,
    pub dtype: Dtype,
    pub shape: Vec<usize>,
    pub data: Vec<u8>,
}

/// A parsed safetensors file.
#[derive(Clone, Debug)]
pub struct File {
    pub tensors: Vec<Tensor>,
    pub metadata: HashMap<String, String>,
}

impl File {
    pub fn parse(bytes: &[u8]) -> Option<File> {
        let (_, meta) = SafeTensors::read_metadata(bytes).ok()?;
        let metadata = meta.metadata().clone().unwrap_or_default();
        let st = SafeTensors::deserialize(bytes).ok()?;
        let mut tensors: Vec<Tensor> =
            st.tensors().into_iter().map(|(name, t)| Tensor { name, dtype: t.dtype(), shape: t.shape().to_vec(), data: t.data().to_vec() }).collect();
        tensors.sort_by(|a, b| a.name.cmp(&b.name));
        Some(File { tensors, metadata })
    }

    pub fn serialize(&self) -> Vec<u8> {
        let views: Vec<(String, TensorView<'_>)> = self
            .tensors
            .iter()
            .filter_map(|t| TensorView::new(t.dtype, t.shape.clone(), &t.data).ok().map(|v| (t.name.clone(), v)))
            .collect();
        safetensors::serialize(views, Some(self.metadata.clone())).unwrap_or_default()
    }

    /// Recomputes the `tensors_sha256` of the JSON header under the metadata key `synergrasp`
    /// (the synergy model files), as `synergrasp_synergies::model_io` computes it.
    pub fn fix_checksum(&mut self) {
        use sha2::{Digest, Sha256};
        let Some(h) = self.metadata.get("synergrasp") else { return };
        let Ok(mut v) = serde_json::from_str::<Value>(h) else { return };
        let mut items: Vec<&Tensor> = self.tensors.iter().collect();
        items.sort_by(|a, b| a.name.cmp(&b.name));
        let mut sha = Sha256::new();
        for t in items {
            sha.update(t.name.as_bytes());
            sha.update([0]);
            sha.update((t.data.len() as u64).to_le_bytes());
            sha.update(&t.data);
        }
        let hex: String = sha.finalize().iter().map(|b| format!("{b:02x}")).collect();
        if let Some(o) = v.as_object_mut() {
            o.insert("tensors_sha256".into(), Value::String(hex));
        }
        self.metadata.insert("synergrasp".into(), v.to_string());
    }
}

const SPECIAL: [f64; 16] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -0.0, -1.0, 1.0, 1e300, -1e300, 1e-300, 5e-324, 1e30, -1e30, 1e9, -1e-9, 3.4e38];

fn put_value(t: &mut Tensor, idx: usize, v: f64) {
    match t.dtype {
        Dtype::F64 if t.data.len() >= 8 => {
            let i = (idx % (t.data.len() / 8)) * 8;
            t.data[i..i + 8].copy_from_slice(&v.to_le_bytes());
        }
        Dtype::F32 if t.data.len() >= 4 => {
            let i = (idx % (t.data.len() / 4)) * 4;
            t.data[i..i + 4].copy_from_slice(&(v as f32).to_le_bytes());
        }
        _ => {
            if !t.data.is_empty() {
                let i = idx % t.data.len();
                t.data[i] = v as i64 as u8;
            }
        }
    }
}

fn scale_tensor(t: &mut Tensor, k: f64) {
    match t.dtype {
        Dtype::F64 => t.data.chunks_exact_mut(8).for_each(|c| {
            let v = f64::from_le_bytes(c.try_into().unwrap()) * k;
            c.copy_from_slice(&v.to_le_bytes());
        }),
        Dtype::F32 => t.data.chunks_exact_mut(4).for_each(|c| {
            let v = f32::from_le_bytes(c.try_into().unwrap()) * k as f32;
            c.copy_from_slice(&v.to_le_bytes());
        }),
        _ => {}
    }
}

fn leaves(v: &mut Value, out: &mut Vec<*mut Value>) {
    match v {
        Value::Object(o) => o.values_mut().for_each(|x| leaves(x, out)),
        Value::Array(a) if !a.is_empty() => a.iter_mut().for_each(|x| leaves(x, out)),
        _ => out.push(v as *mut Value),
    }
}

fn json_value(b: &mut Bytes<'_>) -> Value {
    use serde_json::json;
    match b.u8() % 20 {
        0 => json!(0),
        1 => json!(-1),
        2 => json!(1),
        3 => json!(u64::MAX),
        4 => json!(1e308),
        5 => json!(-1e308),
        6 => json!(19),
        7 => json!(4096),
        8 => json!(1_000_000_000u64),
        9 => json!("x"),
        10 => Value::Null,
        11 => json!(true),
        12 => json!([]),
        13 => json!({}),
        14 => json!(0.5),
        15 => json!(5e-324),
        16 => json!(b.u16() as u64),
        17 => json!(-(b.u16() as i64)),
        18 => json!(8),
        _ => json!(b.u8()),
    }
}

const META_STRINGS: [&str; 14] = ["NaN", "-1", "inf", "-inf", "0", "1e-45", "1e39", "tanh", "relu", "", "synergrasp-mlp-v1", "10.0", "1e-8", "-0"];

/// The reference file with the edits that `edits` describes, checksum repaired unless an edit
/// said not to.
pub fn edit(reference: &[u8], edits: &[u8]) -> Vec<u8> {
    let Some(mut f) = File::parse(reference) else { return reference.to_vec() };
    let mut b = Bytes::new(edits);
    let mut fix = true;
    let mut n = 0;
    while !b.is_empty() && n < 16 {
        n += 1;
        let op = b.u8() % 10;
        let nt = f.tensors.len().max(1);
        let ti = b.u8() as usize % nt;
        match op {
            0 | 1 => {
                let idx = b.u16() as usize;
                let v = SPECIAL[b.u8() as usize % SPECIAL.len()];
                if let Some(t) = f.tensors.get_mut(ti) {
                    put_value(t, idx, v);
                }
            }
            2 => {
                let (idx, bit) = (b.u16() as usize, b.u8() % 8);
                if let Some(t) = f.tensors.get_mut(ti).filter(|t| !t.data.is_empty()) {
                    let i = idx % t.data.len();
                    t.data[i] ^= 1 << bit;
                }
            }
            3 => {
                let k = [-1.0, 0.0, 1e10, 1e-10, 1e300, -3.0, 1e30][b.u8() as usize % 7];
                if let Some(t) = f.tensors.get_mut(ti) {
                    scale_tensor(t, k);
                }
            }
            4 => {
                // a shape that no longer fits: drop the first row, or add one
                if let Some(t) = f.tensors.get_mut(ti).filter(|t| !t.shape.is_empty()) {
                    let row = t.data.len() / t.shape[0].max(1);
                    if b.u8() % 2 == 0 && t.shape[0] > 0 {
                        t.shape[0] -= 1;
                        t.data.truncate(t.data.len() - row);
                    } else {
                        t.shape[0] += 1;
                        let extra = t.data[..row.min(t.data.len())].to_vec();
                        t.data.extend(extra);
                    }
                }
            }
            5 => {
                if ti < f.tensors.len() {
                    if b.u8() % 2 == 0 {
                        f.tensors.remove(ti);
                    } else {
                        f.tensors[ti].name.push('x');
                    }
                }
            }
            6 | 7 => {
                // a value of the JSON header
                if let Some(h) = f.metadata.get("synergrasp").cloned()
                    && let Ok(mut v) = serde_json::from_str::<Value>(&h)
                {
                    let mut ls = Vec::new();
                    leaves(&mut v, &mut ls);
                    if !ls.is_empty() {
                        let i = b.u16() as usize % ls.len();
                        let nv = json_value(&mut b);
                        // SAFETY: the pointers point into `v`, which is alive and not otherwise borrowed
                        unsafe { *ls[i] = nv };
                    }
                    f.metadata.insert("synergrasp".into(), v.to_string());
                } else {
                    // the MLP's flat metadata
                    let mut keys: Vec<String> = f.metadata.keys().cloned().collect();
                    keys.sort();
                    if !keys.is_empty() {
                        let k = &keys[b.u8() as usize % keys.len()];
                        let s = META_STRINGS[b.u8() as usize % META_STRINGS.len()];
                        f.metadata.insert(k.clone(), s.into());
                    }
                }
            }
            8 => {
                // a tensor's dtype changed, bytes kept (sizes permitting)
                if let Some(t) = f.tensors.get_mut(ti) {
                    t.dtype = match t.dtype {
                        Dtype::F64 if t.data.len() % 4 == 0 => {
                            t.shape.push(2);
                            Dtype::F32
                        }
                        Dtype::F32 if t.data.len() % 8 == 0 && t.shape.last().is_some_and(|d| d % 2 == 0) => {
                            let l = t.shape.len() - 1;
                            t.shape[l] /= 2;
                            Dtype::F64
                        }
                        d => d,
                    };
                }
            }
            _ => fix = false,
        }
    }
    if fix {
        f.fix_checksum();
    }
    f.serialize()
}

/// A small valid `synergrasp-mlp-v1` file (2 hidden tanh layers, observation normalisation): the
/// reference of the MLP target.
pub fn reference_mlp() -> Vec<u8> {
    let (n_in, h, n_out) = (12usize, 16usize, 8usize);
    let w = |rows: usize, cols: usize, s: f32| -> Vec<u8> { (0..rows * cols).flat_map(|i| (((i as f32) * 0.618).sin() * s).to_le_bytes()).collect() };
    let tensors = vec![
        Tensor { name: "mlp.0.weight".into(), dtype: Dtype::F32, shape: vec![h, n_in], data: w(h, n_in, 0.5) },
        Tensor { name: "mlp.0.bias".into(), dtype: Dtype::F32, shape: vec![h], data: w(h, 1, 0.1) },
        Tensor { name: "mlp.1.weight".into(), dtype: Dtype::F32, shape: vec![h, h], data: w(h, h, 0.3) },
        Tensor { name: "mlp.1.bias".into(), dtype: Dtype::F32, shape: vec![h], data: w(h, 1, 0.1) },
        Tensor { name: "action.weight".into(), dtype: Dtype::F32, shape: vec![n_out, h], data: w(n_out, h, 0.4) },
        Tensor { name: "action.bias".into(), dtype: Dtype::F32, shape: vec![n_out], data: w(n_out, 1, 0.05) },
        Tensor { name: "obs_rms.mean".into(), dtype: Dtype::F32, shape: vec![n_in], data: w(n_in, 1, 1.0) },
        Tensor { name: "obs_rms.var".into(), dtype: Dtype::F32, shape: vec![n_in], data: (0..n_in).flat_map(|i| (1.0 + i as f32 * 0.1).to_le_bytes()).collect() },
    ];
    let metadata = HashMap::from([
        ("format".to_string(), "synergrasp-mlp-v1".to_string()),
        ("activation".to_string(), "tanh".to_string()),
        ("obs_clip".to_string(), "10.0".to_string()),
        ("obs_epsilon".to_string(), "1e-8".to_string()),
    ]);
    File { tensors, metadata }.serialize()
}

/// The model targets' input: byte 0 even = the rest as raw file bytes, odd = the rest as edits of
/// the reference.
pub fn model_input(reference: &[u8], data: &[u8]) -> Vec<u8> {
    match data.split_first() {
        Some((m, rest)) if m % 2 == 1 => edit(reference, rest),
        Some((_, rest)) => rest.to_vec(),
        None => Vec::new(),
    }
}

/// When `SYNERGRASP_FUZZ_EXPORT` names a folder, writes the loader's final input there (to turn
/// a crash artifact into a regression file of `fuzz/regressions/<target>/`).
pub fn export(target: &str, bytes: &[u8]) {
    if let Some(dir) = std::env::var_os("SYNERGRASP_FUZZ_EXPORT") {
        let dir = std::path::Path::new(&dir).join(target);
        let _ = std::fs::create_dir_all(&dir);
        use sha2::{Digest, Sha256};
        let h: String = Sha256::digest(bytes).iter().take(8).map(|b| format!("{b:02x}")).collect();
        let _ = std::fs::write(dir.join(h), bytes);
    }
}

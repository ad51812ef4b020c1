//! Model files: the static model as safetensors with a JSON header.
//!
//! Tensors, all float64 little-endian:
//!
//! | name | shape | |
//! |---|---|---|
//! | `pca.mean` | `[18]` | mean frame |
//! | `pca.components` | `[18, 18]` | all components as rows, by decreasing variance (the first k are active) |
//! | `pca.variances` | `[18]` | variance along each component |
//! | `max_force_n` | `[1]` | newtons per 1.0 |
//! | `gmm.<feix>.weights` | `[K]` | per grasp type (Feix id) |
//! | `gmm.<feix>.means` | `[K, 1 + k]` | over (t, s) |
//! | `gmm.<feix>.covariances` | `[K, 1 + k, 1 + k]` | |
//!
//! The safetensors `__metadata__` holds one key, `synergrasp`, whose value is a JSON object
//! ([`StaticHeader`]): format, version, k, channel names, number of steps, max force, the data set's
//! hash, the number of frames of the PCA, the grasp types (Feix id, name, grasps) and the fit's
//! configuration. One key keeps the header's bytes deterministic, so save -> load -> save gives the
//! same file.

use std::collections::HashMap;
use std::path::Path;

use safetensors::tensor::TensorView;
use safetensors::{Dtype, SafeTensors};
use serde::{Deserialize, Serialize};

use crate::channels::{NUM_CHANNELS, channel_names};
use crate::dataset::NUM_STEPS;
use crate::error::{Result, SynergiesError};
use crate::gmm::Gmm;
use crate::pca::Pca;
use crate::static_model::{GraspTypeModel, StaticConfig, StaticModel};
use crate::taxonomy::grasp_by_feix_id;

/// The `format` of a static model file.
pub const STATIC_FORMAT: &str = "synergrasp-static-model";
/// The version written; files of other versions are refused.
pub const STATIC_VERSION: u32 = 1;
/// The metadata key that holds the JSON header.
pub const METADATA_KEY: &str = "synergrasp";

/// The JSON header of a static model file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StaticHeader {
    /// Always [`STATIC_FORMAT`].
    pub format: String,
    /// [`STATIC_VERSION`].
    pub version: u32,
    /// Number of synergies.
    pub k: usize,
    /// Channel names, in order.
    pub channels: Vec<String>,
    /// Time steps of a pattern.
    pub num_steps: usize,
    /// Newtons per 1.0 (also as the tensor `max_force_n`, which is authoritative).
    pub max_force_n: f64,
    /// [`crate::Dataset::content_hash`] of the data fitted.
    pub dataset_hash: String,
    /// Frames the PCA was fitted to.
    pub pca_num_frames: usize,
    /// The grasp types of the model.
    pub grasp_types: Vec<HeaderGraspType>,
    /// The fit's settings.
    pub config: StaticConfig,
    /// SHA-256 (hex) of the tensors' data, concatenated in name order: safetensors has no checksum
    /// of its own, and this makes a flipped bit anywhere in the file an error.
    pub tensors_sha256: String,
}

/// One grasp type in a [`StaticHeader`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeaderGraspType {
    /// Feix id.
    pub feix_id: u8,
    /// Name in the taxonomy.
    pub name: String,
    /// Grasps fitted.
    pub num_grasps: usize,
    /// Gaussians of its GMM.
    pub num_components: usize,
}

/// SHA-256 (hex) over (name, data) pairs, sorted by name.
pub(crate) fn tensors_sha256<'a>(items: impl Iterator<Item = (&'a str, &'a [u8])>) -> String {
    use sha2::{Digest, Sha256};
    let mut v: Vec<(&str, &[u8])> = items.collect();
    v.sort_by(|a, b| a.0.cmp(b.0));
    let mut h = Sha256::new();
    for (n, b) in v {
        h.update(n.as_bytes());
        h.update([0]);
        h.update((b.len() as u64).to_le_bytes());
        h.update(b);
    }
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

/// Serialises named little-endian tensors of one dtype with `header_json` under
/// [`METADATA_KEY`] (the static and the dynamic model files share this).
pub(crate) fn serialize_model(owned: &[(String, Vec<usize>, Vec<u8>)], dtype: Dtype, header_json: String) -> Result<Vec<u8>> {
    let views: Vec<(String, TensorView<'_>)> = owned
        .iter()
        .map(|(n, s, b)| Ok((n.clone(), TensorView::new(dtype, s.clone(), b).map_err(|e| SynergiesError::invalid(n.clone(), e.to_string()))?)))
        .collect::<Result<_>>()?;
    let meta = HashMap::from([(METADATA_KEY.to_string(), header_json)]);
    safetensors::serialize(views, Some(meta)).map_err(|e| SynergiesError::invalid("model", e.to_string()))
}

/// Writes model bytes to `path`.
pub(crate) fn save_model_bytes(path: &Path, bytes: Vec<u8>) -> Result<()> {
    std::fs::write(path, bytes).map_err(|e| SynergiesError::io(path, e))
}

/// Reads a model file and parses it with `from_bytes`, putting the path into every error.
pub(crate) fn load_model_file<T>(path: &Path, from_bytes: impl FnOnce(&[u8]) -> Result<T>) -> Result<T> {
    let b = std::fs::read(path).map_err(|e| SynergiesError::io(path, e))?;
    from_bytes(&b).map_err(|e| match e {
        SynergiesError::Format { message, .. } => SynergiesError::format(path, message),
        SynergiesError::Array { array, message, .. } => SynergiesError::Array { path: path.to_path_buf(), array, message },
        other => SynergiesError::format(path, other.to_string()),
    })
}

/// Opens safetensors bytes and parses the JSON header under [`METADATA_KEY`] (errors name the
/// file as `<bytes>`; [`load_model_file`] puts the path in).
pub(crate) fn read_model_header<H: serde::de::DeserializeOwned>(b: &[u8]) -> Result<(SafeTensors<'_>, H)> {
    let ferr = |m: String| SynergiesError::format(Path::new("<bytes>"), m);
    let st = SafeTensors::deserialize(b).map_err(|e| ferr(format!("not a readable safetensors file (truncated or corrupt?): {e}")))?;
    let (_, meta) = SafeTensors::read_metadata(b).map_err(|e| ferr(format!("unreadable safetensors header: {e}")))?;
    let json = meta
        .metadata()
        .as_ref()
        .and_then(|m| m.get(METADATA_KEY))
        .ok_or_else(|| ferr(format!("no `{METADATA_KEY}` entry in the safetensors metadata: not a synergrasp model")))?;
    let h = serde_json::from_str(json).map_err(|e| ferr(format!("bad JSON header: {e}")))?;
    Ok((st, h))
}

/// Little-endian bytes of f64 values (a tensor's data).
pub(crate) fn f64_le_bytes(v: &[f64]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

/// Reads the F64 tensor `name` of `shape` from `st`; an error names the tensor and what is wrong
/// (missing, another dtype or shape, a value that is not finite), with the file as `<bytes>`.
pub(crate) fn read_f64_tensor(st: &SafeTensors<'_>, name: &str, shape: &[usize]) -> Result<Vec<f64>> {
    let aerr = |m: String| SynergiesError::Array { path: Path::new("<bytes>").to_path_buf(), array: name.to_string(), message: m };
    let t = st.tensor(name).map_err(|e| aerr(format!("missing or unreadable: {e}")))?;
    if t.dtype() != Dtype::F64 || t.shape() != shape {
        return Err(aerr(format!("{:?} {:?}; expected F64 {shape:?}", t.dtype(), t.shape())));
    }
    let v: Vec<f64> = t.data().chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8]))).collect();
    if v.iter().any(|x| !x.is_finite()) {
        return Err(aerr("holds a value that is not finite".into()));
    }
    Ok(v)
}

impl StaticModel {
    /// The JSON header of this model, without the tensors' checksum (filled in by [`Self::to_bytes`]).
    pub fn header(&self) -> StaticHeader {
        StaticHeader {
            format: STATIC_FORMAT.into(),
            version: STATIC_VERSION,
            k: self.k(),
            channels: channel_names().iter().map(|s| s.to_string()).collect(),
            num_steps: NUM_STEPS,
            max_force_n: self.max_force_n,
            dataset_hash: self.dataset_hash.clone(),
            pca_num_frames: self.pca.num_frames(),
            grasp_types: self
                .types
                .iter()
                .map(|t| HeaderGraspType {
                    feix_id: t.feix_id,
                    name: grasp_by_feix_id(t.feix_id).map_or("?", |g| g.name).into(),
                    num_grasps: t.num_grasps,
                    num_components: t.gmm.num_components(),
                })
                .collect(),
            config: self.config.clone(),
            tensors_sha256: String::new(),
        }
    }

    /// The model as safetensors bytes.
    pub fn to_bytes(&self) -> Result<Vec<u8>> {
        let mut owned: Vec<(String, Vec<usize>, Vec<u8>)> = vec![
            ("pca.mean".into(), vec![NUM_CHANNELS], f64_le_bytes(self.pca.mean())),
            ("pca.components".into(), vec![NUM_CHANNELS, NUM_CHANNELS], f64_le_bytes(self.pca.all_components().as_flattened())),
            ("pca.variances".into(), vec![NUM_CHANNELS], f64_le_bytes(self.pca.variances())),
            ("max_force_n".into(), vec![1], f64_le_bytes(&[self.max_force_n])),
        ];
        for t in &self.types {
            let (kc, d) = (t.gmm.num_components(), t.gmm.dim());
            owned.push((format!("gmm.{}.weights", t.feix_id), vec![kc], f64_le_bytes(t.gmm.weights())));
            owned.push((format!("gmm.{}.means", t.feix_id), vec![kc, d], f64_le_bytes(t.gmm.means())));
            owned.push((format!("gmm.{}.covariances", t.feix_id), vec![kc, d, d], f64_le_bytes(t.gmm.covariances())));
        }
        let mut header = self.header();
        header.tensors_sha256 = tensors_sha256(owned.iter().map(|(n, _, b)| (n.as_str(), b.as_slice())));
        let header = serde_json::to_string(&header).map_err(|e| SynergiesError::invalid("model header", e.to_string()))?;
        serialize_model(&owned, Dtype::F64, header)
    }

    /// Writes the model as a safetensors file.
    pub fn save(&self, path: impl AsRef<Path>) -> Result<()> {
        save_model_bytes(path.as_ref(), self.to_bytes()?)
    }

    /// Reads a model file; every error names the file.
    pub fn load(path: impl AsRef<Path>) -> Result<StaticModel> {
        load_model_file(path.as_ref(), Self::from_bytes)
    }

    /// Parses safetensors bytes (errors name the file as `<bytes>`; [`StaticModel::load`] puts the path in).
    pub fn from_bytes(b: &[u8]) -> Result<StaticModel> {
        let here = Path::new("<bytes>");
        let ferr = |m: String| SynergiesError::format(here, m);
        let (st, h): (_, StaticHeader) = read_model_header(b)?;
        if h.format != STATIC_FORMAT || h.version != STATIC_VERSION {
            return Err(ferr(format!("format {} version {}; this build reads {STATIC_FORMAT} version {STATIC_VERSION}", h.format, h.version)));
        }
        let names: Vec<String> = channel_names().iter().map(|s| s.to_string()).collect();
        if h.channels != names || h.num_steps != NUM_STEPS {
            return Err(ferr(format!("channels {:?} and {} steps; this build has {names:?} and {NUM_STEPS} steps", h.channels, h.num_steps)));
        }
        let mut listed: Vec<(String, TensorView<'_>)> = st.tensors();
        listed.sort_by(|a, b| a.0.cmp(&b.0));
        let sum = tensors_sha256(listed.iter().map(|(n, t)| (n.as_str(), t.data())));
        if sum != h.tensors_sha256 {
            return Err(ferr(format!("tensor data checksum {sum} differs from the header's {}: the file is corrupt", h.tensors_sha256)));
        }
        let tensor = |name: &str, shape: &[usize]| -> Result<Vec<f64>> {
            let aerr = |m: String| SynergiesError::Array { path: here.to_path_buf(), array: name.to_string(), message: m };
            let t = st.tensor(name).map_err(|e| aerr(format!("missing or unreadable: {e}")))?;
            if t.dtype() != Dtype::F64 || t.shape() != shape {
                return Err(aerr(format!("{:?} {:?}; expected F64 {shape:?}", t.dtype(), t.shape())));
            }
            let v: Vec<f64> = t.data().chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8]))).collect();
            if v.iter().any(|x| !x.is_finite()) {
                return Err(aerr("holds a value that is not finite".into()));
            }
            Ok(v)
        };
        const C: usize = NUM_CHANNELS;
        let mean: [f64; C] = tensor("pca.mean", &[C])?.try_into().unwrap_or([0.0; C]);
        let comps = tensor("pca.components", &[C, C])?;
        let components: [[f64; C]; C] = std::array::from_fn(|r| std::array::from_fn(|c| comps[r * C + c]));
        let variances: [f64; C] = tensor("pca.variances", &[C])?.try_into().unwrap_or([0.0; C]);
        let pca = Pca::from_parts(h.k, mean, components, variances, h.pca_num_frames).map_err(|e| ferr(e.to_string()))?;
        let max_force_n = tensor("max_force_n", &[1])?[0];
        let d = 1 + h.k;
        let mut types = Vec::with_capacity(h.grasp_types.len());
        for g in &h.grasp_types {
            if grasp_by_feix_id(g.feix_id).is_none() {
                return Err(ferr(format!("grasp type with Feix id {} is not in the taxonomy", g.feix_id)));
            }
            let kc = g.num_components;
            let w = tensor(&format!("gmm.{}.weights", g.feix_id), &[kc])?;
            let m = tensor(&format!("gmm.{}.means", g.feix_id), &[kc, d])?;
            let c = tensor(&format!("gmm.{}.covariances", g.feix_id), &[kc, d, d])?;
            let gmm = Gmm::from_parts(d, w, m, c).map_err(|e| ferr(format!("GMM of Feix id {}: {e}", g.feix_id)))?;
            let gmr = gmm.regression()?;
            types.push(GraspTypeModel { feix_id: g.feix_id, num_grasps: g.num_grasps, gmm, gmr });
        }
        Ok(StaticModel { pca, max_force_n, dataset_hash: h.dataset_hash, types, config: h.config })
    }
}

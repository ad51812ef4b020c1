//! The dynamic model's file: safetensors, float32 tensors named as in [`super::param_infos`]
//! (`enc1.w_ih [72, 18]`, ..., `out.b [18]`; LSTM gates in the order i, f, g, o, one bias per
//! layer), and the safetensors `__metadata__` key `synergrasp` holding a JSON [`DynamicHeader`]:
//! architecture, channels, steps, max force, the data set's hash, the split (seed and indices), the
//! configuration and a checksum of the tensors.

use std::path::Path;

use safetensors::tensor::TensorView;
use safetensors::Dtype;
use serde::{Deserialize, Serialize};

use super::net::param_infos;
use super::{Activation, DEC_UNITS, DynamicConfig, DynamicModel, ENC_UNITS, LATENT, NUM_INPUT, Split};
use crate::channels::channel_names;
use crate::dataset::NUM_STEPS;
use crate::error::{Result, SynergiesError};
use crate::model_io::{load_model_file, read_model_header, save_model_bytes, serialize_model, tensors_sha256};

/// The `format` of a dynamic model file.
pub const DYNAMIC_FORMAT: &str = "synergrasp-dynamic-model";
/// The version written; files of other versions are refused.
pub const DYNAMIC_VERSION: u32 = 1;

/// The network's shape, as written in the header (checked on load).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Architecture {
    /// Input and output channels per step (18).
    pub input: usize,
    /// Units of the encoder LSTMs ([18, 13]).
    pub encoder_units: Vec<usize>,
    /// Latent dimension (8).
    pub latent: usize,
    /// Units of the decoder LSTMs ([13, 18]).
    pub decoder_units: Vec<usize>,
    /// Activation of the LSTMs' candidate and cell output.
    pub activation: Activation,
    /// `"ifgo"`: PyTorch's gate order.
    pub gate_order: String,
}

/// The JSON header of a dynamic model file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DynamicHeader {
    /// Always [`DYNAMIC_FORMAT`].
    pub format: String,
    /// [`DYNAMIC_VERSION`].
    pub version: u32,
    /// The network's shape.
    pub architecture: Architecture,
    /// Channel names, in order.
    pub channels: Vec<String>,
    /// Time steps of a pattern.
    pub num_steps: usize,
    /// Newtons per 1.0.
    pub max_force_n: f64,
    /// [`crate::Dataset::content_hash`] of the training data.
    pub dataset_hash: String,
    /// Seed of the split (also in `config`).
    pub split_seed: u64,
    /// The split's grasp indices.
    pub split: Split,
    /// Epochs trained.
    pub epochs_trained: usize,
    /// The configuration.
    pub config: DynamicConfig,
    /// SHA-256 over the tensors (name, length, bytes; by name).
    pub tensors_sha256: String,
}

fn architecture(a: Activation) -> Architecture {
    Architecture {
        input: NUM_INPUT,
        encoder_units: ENC_UNITS.to_vec(),
        latent: LATENT,
        decoder_units: DEC_UNITS.to_vec(),
        activation: a,
        gate_order: "ifgo".into(),
    }
}


impl DynamicModel {
    /// The JSON header (without the checksum, which [`Self::to_bytes`] fills in).
    pub fn header(&self) -> DynamicHeader {
        DynamicHeader {
            format: DYNAMIC_FORMAT.into(),
            version: DYNAMIC_VERSION,
            architecture: architecture(self.config.activation),
            channels: channel_names().iter().map(|s| s.to_string()).collect(),
            num_steps: NUM_STEPS,
            max_force_n: self.max_force_n,
            dataset_hash: self.dataset_hash.clone(),
            split_seed: self.config.split_seed,
            split: self.split.clone(),
            epochs_trained: self.epochs_trained,
            config: self.config.clone(),
            tensors_sha256: String::new(),
        }
    }

    /// The named tensors (name, shape, little-endian bytes) of the model file.
    fn owned_tensors(&self) -> Vec<(String, Vec<usize>, Vec<u8>)> {
        param_infos()
            .into_iter()
            .map(|pi| {
                let b: Vec<u8> = self.params[pi.offset..pi.offset + pi.len()].iter().flat_map(|x| x.to_le_bytes()).collect();
                (pi.name.to_string(), pi.shape, b)
            })
            .collect()
    }

    /// SHA-256 (hex) of the weights as the model file stores them: the header's `tensors_sha256`.
    /// It identifies the weights (not the header), so a [`super::DynamicTemporal`] fitted in this
    /// model's latent space can tell whether it is paired with the same model.
    pub fn tensors_sha256(&self) -> String {
        let owned = self.owned_tensors();
        tensors_sha256(owned.iter().map(|(n, _, b)| (n.as_str(), b.as_slice())))
    }

    /// The model as safetensors bytes.
    pub fn to_bytes(&self) -> Result<Vec<u8>> {
        let owned = self.owned_tensors();
        let mut header = self.header();
        header.tensors_sha256 = tensors_sha256(owned.iter().map(|(n, _, b)| (n.as_str(), b.as_slice())));
        let header = serde_json::to_string(&header).map_err(|e| SynergiesError::invalid("model header", e.to_string()))?;
        serialize_model(&owned, Dtype::F32, header)
    }

    /// Writes the model as a safetensors file.
    pub fn save(&self, path: impl AsRef<Path>) -> Result<()> {
        save_model_bytes(path.as_ref(), self.to_bytes()?)
    }

    /// Reads a model file; every error names the file.
    pub fn load(path: impl AsRef<Path>) -> Result<DynamicModel> {
        load_model_file(path.as_ref(), Self::from_bytes)
    }

    /// Parses safetensors bytes (errors name the file as `<bytes>`; [`Self::load`] puts the path in).
    pub fn from_bytes(b: &[u8]) -> Result<DynamicModel> {
        let here = Path::new("<bytes>");
        let ferr = |m: String| SynergiesError::format(here, m);
        let (st, h): (_, DynamicHeader) = read_model_header(b)?;
        if h.format != DYNAMIC_FORMAT || h.version != DYNAMIC_VERSION {
            return Err(ferr(format!("format {} version {}; this build reads {DYNAMIC_FORMAT} version {DYNAMIC_VERSION}", h.format, h.version)));
        }
        if h.architecture != architecture(h.config.activation) || h.architecture.activation != h.config.activation {
            return Err(ferr(format!("architecture {:?}; this build has {:?}", h.architecture, architecture(h.config.activation))));
        }
        let names: Vec<String> = channel_names().iter().map(|s| s.to_string()).collect();
        if h.channels != names || h.num_steps != NUM_STEPS {
            return Err(ferr(format!("channels {:?} and {} steps; this build has {names:?} and {NUM_STEPS} steps", h.channels, h.num_steps)));
        }
        let listed: Vec<(String, TensorView<'_>)> = st.tensors();
        let sum = tensors_sha256(listed.iter().map(|(n, t)| (n.as_str(), t.data())));
        if sum != h.tensors_sha256 {
            return Err(ferr(format!("tensor data checksum {sum} differs from the header's {}: the file is corrupt", h.tensors_sha256)));
        }
        let infos = param_infos();
        if listed.len() != infos.len() {
            return Err(ferr(format!("{} tensors; a dynamic model has {}", listed.len(), infos.len())));
        }
        let mut params = vec![0.0f32; super::NUM_PARAMS];
        for pi in &infos {
            let aerr = |m: String| SynergiesError::Array { path: here.to_path_buf(), array: pi.name.to_string(), message: m };
            let t = st.tensor(pi.name).map_err(|_| aerr("missing".into()))?;
            if t.dtype() != Dtype::F32 || t.shape() != pi.shape.as_slice() {
                return Err(aerr(format!("{:?} {:?}; expected F32 {:?}", t.dtype(), t.shape(), pi.shape)));
            }
            for (v, c) in params[pi.offset..pi.offset + pi.len()].iter_mut().zip(t.data().chunks_exact(4)) {
                *v = f32::from_le_bytes([c[0], c[1], c[2], c[3]]);
                if !v.is_finite() {
                    return Err(aerr("a value is not finite".into()));
                }
            }
        }
        Ok(DynamicModel {
            params,
            config: h.config,
            max_force_n: h.max_force_n,
            dataset_hash: h.dataset_hash,
            split: h.split,
            epochs_trained: h.epochs_trained,
        })
    }
}

//! synergrasp-synergies: the science of force synergies, without MuJoCo.
//!
//! A grasp is a pattern of 18 normal contact forces ([`channels`]) over 46 time steps, from first
//! contact (t = 0) to the stable grasp (t = 1), normalised to 0..1 of the data set's force scale `max_force_n`
//! ([`dataset`]). Raw recordings of any length and rate are cut and resampled by [`import`].
//!
//! **Static synergies** ([`pca`]). Over all M = N x 46 frames f_n with mean mu and covariance
//! C = 1/(M-1) sum_n (f_n - mu)(f_n - mu)^T = sum_j lambda_j w_j w_j^T, the first k eigenvectors
//! W_k = [w_1 .. w_k]^T are the synergies; s = W_k (f - mu) encodes a frame and
//! f = mu + W_k^T s decodes it ([`pca::Pca::decode_into`], allocation-free, the environment's
//! `static` action space). The reproduction MSE per value is the sum of the dropped eigenvalues
//! lambda_(k+1..18), divided by 18.
//!
//! **Temporal model** ([`gmm`], [`static_model`]). Per grasp type g, a mixture of 5 Gaussians over
//! x = (t, s) in R^(1+k), fitted by k-means++ and EM with a covariance prior
//! (Sigma_j = (N_j S_j + eps I) / (N_j + nu)). Gaussian mixture regression gives the conditional
//! mean E_g(t) = sum_j h_j(t) m_j(t) and covariance Var_g(t) of s given t. New patterns are
//! s(t_i) = E_g(t_i) + L_g(t_i) z_i with L_g L_g^T = Var_g and z_i an AR(1) sequence of standard
//! normal vectors, decoded and clipped to 0..1.
//!
//! **Files.** Data sets are `.npz` (numpy reads them alone); models are safetensors with a JSON
//! header ([`model_io`]).
//!
//! Modules:
//! - [`channels`]: the 18 force channels, in the order used everywhere;
//! - [`taxonomy`]: the grasp types of the GRASP taxonomy that the project models;
//! - [`dataset`]: the data set and its `.npz` format;
//! - [`import`]: CSV recordings to a data set;
//! - [`pca`]: static synergies;
//! - [`gmm`]: Gaussian mixtures, EM, GMR, trajectory sampling;
//! - [`static_model`]: PCA + per-type GMMs: reproduction and generation;
//! - [`model_io`]: the static model's file;
//! - [`error`]: [`SynergiesError`] and [`Result`].

#![allow(clippy::needless_range_loop, reason = "index loops mirror the subscripts of the maths")]

pub mod channels;
pub mod dataset;
pub mod dynamic;
pub mod error;
pub mod gmm;
pub mod import;
pub mod metrics;
pub mod model_io;
pub mod pca;
pub mod static_model;
pub mod taxonomy;

pub use channels::{CHANNELS, Channel, ChannelSet, NUM_CHANNELS, Region};
pub use dataset::{Dataset, Frame, NUM_OBJECTS, NUM_STEPS, PAPER_MAX_FORCE_N, Pattern};
pub use error::{Result, SynergiesError};
pub use gmm::{Gmm, GmmConfig, Gmr, SampleConfig};
pub use import::{ImportConfig, RawGrasp};
pub use pca::{DEFAULT_K, Pca};
pub use static_model::{StaticConfig, StaticModel};
pub use taxonomy::{Family, GRASP_TYPES, GraspType, NUM_GRASP_TYPES};

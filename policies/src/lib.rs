//! synergrasp-policies: the [`Policy`] trait, scripted and learned policies, rollouts.
//!
//! - [`policy`]: [`Policy`], [`Random`], [`HumanPrior`] (the grasp type's GMR mean E_g(t) in the
//!   environment's space), [`Replay`] (a demonstration encoded into the space), [`Demonstrator`]
//!   (the scripted demonstrator, raw space);
//! - [`mlp`]: [`Mlp`], a stable-baselines3 actor exported to safetensors;
//! - [`demonstrator`]: the scripted, human-like demonstrator that records the data set;
//! - [`rollout`](mod@rollout): episodes of a policy and their figures;
//! - [`calibrate`]: the palm-offset calibration's ranking (`synergrasp calibrate`);
//! - [`ablation`]: action spaces x modes x policies x grasp types, with confidence intervals.

pub mod ablation;
pub mod calibrate;
pub mod demonstrator;
pub mod error;
pub mod mlp;
pub mod policy;
pub mod record;
pub mod rollout;

pub use demonstrator::{DemoConfig, DemoParams, Demonstration, demonstrate};
pub use error::{PolicyError, Result};
pub use mlp::Mlp;
pub use policy::{Demonstrator, HumanPrior, Policy, Random, Replay};
pub use rollout::{RolloutReport, rollout};

//! synergrasp-policies: the `Policy` trait, scripted and learned policies, rollouts and
//! ablations. So far: the scripted, human-like [`demonstrator`] that records the demonstration
//! data set.

pub mod demonstrator;
pub mod error;
pub mod record;

pub use demonstrator::{DemoConfig, DemoParams, Demonstration, demonstrate};
pub use error::{PolicyError, Result};

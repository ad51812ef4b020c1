//! synergrasp-env: the synergrasp world in MuJoCo.
pub mod control;
pub mod episode;
pub mod error;
pub mod hand;
pub mod objects;
pub mod preshape;
pub mod quality;
pub mod scene;
pub mod world;

pub use error::{EnvError, Result};
pub use world::World;

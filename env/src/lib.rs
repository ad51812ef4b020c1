//! synergrasp-env: the synergrasp world in MuJoCo.
pub mod actions;
pub mod config;
pub mod contacts;
pub mod control;
pub mod episode;
pub mod error;
pub mod grasp_env;
pub mod hand;
pub mod models;
pub mod mujoco_warnings;
pub mod objects;
pub mod preshape;
pub mod scene;
pub mod vec_env;
pub mod world;

pub use config::{ActionMode, ActionType, EnvConfig};
pub use error::{EnvError, Result};
pub use grasp_env::{GraspEnv, ObsSlice, Step, StepInfo};
pub use models::SynergyModels;
pub use vec_env::VecEnv;
pub use world::World;

//! synergrasp-env: the synergrasp world in MuJoCo: the hand, the objects, their scenes, force
//! control through the tendons, the grasp episode and [`GraspEnv`].
//!
//! # One environment step
//!
//! [`GraspEnv::step`] (`grasp_env.rs`) turns one action into one control step (40 ms):
//!
//! 1. **Check** the action: its length and that every value is finite (`grasp_env.rs`).
//! 2. **Decode** it into 18 contact-force targets (N): through the dynamic (LSTM) or static
//!    (PCA) synergy decoder of [`synergrasp_synergies`], or as raw forces, in absolute or
//!    residual mode ([`actions::ActionMap::decode`], `actions.rs`; the shipped models in
//!    `models.rs`).
//! 3. **Simulate** `frame_skip` physics steps of the episode protocol ([`episode::GraspRun::step`],
//!    `episode.rs`): the mount follows the lift in the last third ([`episode::mount_lift`]), and
//!    before each `mj_step` the force controller turns the targets into tendon controls
//!    ([`control::ForceController::apply`], `control.rs`).
//! 4. **Catch** unstable physics: MuJoCo's warnings are collected, not printed, and end the
//!    episode (`mujoco_warnings.rs`).
//! 5. **Measure**: the hand's contacts on the object ([`contacts`]), their Ferrari-Canny
//!    epsilon ([`synergrasp_quality`]), whether the object is held or dropped ([`episode::HoldEvidence`]),
//!    and the reward's terms (`grasp_env.rs`).
//! 6. **Observe**: joint positions and velocities, touch readings, targets, the object's pose and
//!    the last action, written into a buffer allocated at construction (`grasp_env.rs`).
//!
//! [`GraspEnv::reset`] picks an (object, grasp type) scenario, varies the object and the starting
//! pose ([`randomise`]) and starts from the grasp type's pre-shape: a keyframe of the world
//! ([`world::World`]) computed by [`preshape`] at the palm offset the calibration chose
//! ([`calibration`]). The worlds are built from MJCF that [`hand`], [`objects`] and [`scene`]
//! write (the shipped files: [`assets`]); [`names`] states the model's naming scheme and
//! [`ids`] looks the ids up once. [`trials`] holds the constant-pattern hold and tracking trials of
//! `synergrasp check`; [`vec_env::VecEnv`] steps many environments in parallel.
pub mod actions;
pub mod assets;
pub mod calibration;
pub mod config;
pub mod contacts;
pub mod control;
pub mod episode;
pub mod error;
pub mod grasp_env;
pub mod hand;
pub mod ids;
pub mod models;
pub mod mujoco_warnings;
pub mod names;
pub mod objects;
mod optimise;
pub mod preshape;
pub mod randomise;
pub mod scene;
pub mod trials;
pub mod vec_env;
pub mod world;
mod world_slot;
pub mod stage_timing;

pub use config::{ActionMode, ActionType, EnvConfig, RewardVersion};
pub use error::{EnvError, Result};
pub use grasp_env::{GraspEnv, ObsSlice, Step, StepInfo};
pub use models::SynergyModels;
pub use vec_env::VecEnv;
pub use world::World;

//! synergrasp-synergies: the science of force synergies, without MuJoCo.
//!
//! - [`channels`]: the 18 force channels of the glove, in the order used everywhere;
//! - [`taxonomy`]: the grasp types of the GRASP taxonomy that the project models.

pub mod channels;
pub mod taxonomy;

pub use channels::{CHANNELS, Channel, ChannelSet, NUM_CHANNELS, Region};
pub use taxonomy::{Family, GRASP_TYPES, GraspType, NUM_GRASP_TYPES};

//! synergrasp-synergies: the science of force synergies, without MuJoCo.

pub mod channels;
pub mod dataset;
pub mod error;
pub mod gmm;
pub mod import;
pub mod model_io;
pub mod pca;
pub mod static_model;
pub mod taxonomy;

pub use channels::{CHANNELS, Channel, ChannelSet, NUM_CHANNELS, Region};
pub use dataset::{Dataset, Frame, NUM_OBJECTS, NUM_STEPS, Pattern};
pub use error::{Result, SynergiesError};
pub use taxonomy::{Family, GRASP_TYPES, GraspType, NUM_GRASP_TYPES};

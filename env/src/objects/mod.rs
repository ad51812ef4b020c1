//! The 14 everyday objects of the grasp study, built from MuJoCo primitives.
//!
//! Sizes and masses follow the YCB object set where it has the object (marker, pitcher, bowl,
//! mug, tennis ball, soup can, wood block, ...). Concave shapes are compound bodies: a bowl is a
//! base and a closed wall of tilted plates, a mug and a pitcher carry a handle of three capsules.
//!
//! Object frame: the origin is on the support surface under the object, z up; an object rests
//! there as built. Each object declares its centre of mass and its characteristic radius (the
//! largest distance from the centre of mass to its surface: the torque scale of the grasp
//! quality is its inverse) and, per grasp type it affords, a [`GraspTarget`]: the part of the
//! object that grasp takes and how the hand opposes it.

mod catalogue;
mod part;
mod spec;
mod vec3;

pub use catalogue::{TABLE_EDGE_X, object_by_name, objects};
pub use part::Part;
pub use spec::{GraspTarget, ObjectSpec};

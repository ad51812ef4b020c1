//! [`WorldSlot`]: one world of a [`crate::GraspEnv`] and what its resets need.

use std::sync::Arc;

use mujoco_rs::prelude::*;

use crate::episode::{GraspRun, Protocol};
use crate::error::{EnvError, Result};
use crate::randomise::{HandJoint, ObjectNominal, OpenOutBuffers};
use crate::world::World;

/// The hand's joints in the observation (`hand_qpos`, `hand_qvel`).
pub(crate) const HAND_JOINTS: usize = 25;

/// One world of the environment with what its resets need: the nominal object, the hand's
/// joints, the object's lowest point per keyframe and the grasp run of the episode.
pub(crate) struct WorldSlot {
    pub(crate) world: World,
    /// A second model of the same layout, held while the data's own is modified.
    pub(crate) spare: Option<Arc<MjModel>>,
    pub(crate) nominal: ObjectNominal,
    pub(crate) joints: Vec<HandJoint>,
    /// dof address of the object's free joint.
    pub(crate) object_dof: usize,
    /// The object's lowest point (world z) in each keyframe, nominal size.
    pub(crate) lowest_z: Vec<f64>,
    pub(crate) run: GraspRun,
    /// The work buffers of [`World::open_out_of_object`].
    pub(crate) open_out: OpenOutBuffers,
}

impl WorldSlot {
    pub(crate) fn new(mut world: World, protocol: Protocol) -> Result<WorldSlot> {
        let mut lowest_z = Vec::new();
        for k in 0..world.keyframes.len() {
            world.data.reset_keyframe(k).expect("keyframes of the world");
            world.data.forward();
            lowest_z.push(world.object_lowest_z());
        }
        let nominal = ObjectNominal::of(&world);
        let joints = world.hand_joints();
        if joints.len() != HAND_JOINTS {
            return Err(EnvError::InvalidValue { field: "model".into(), message: format!("the hand has {} joints, the observation expects {HAND_JOINTS}", joints.len()) });
        }
        let m = world.model();
        let f = m.ffi();
        let object_joint = m.name_to_id(mujoco_rs::wrappers::mj_model::MjtObjBase::mjOBJ_JOINT, "object_root").expect("looked up in Ids");
        let object_dof = unsafe { *f.jnt_dofadr.add(object_joint) } as usize;
        let spare = Some(Arc::new(m.clone()));
        // every reset takes its scenario's grasp type; until then the first pre-shape's
        let first = crate::world::find_grasp(&world.keyframes[0].name)?;
        let run = GraspRun::from_here(&world, first, protocol);
        let nv = world.model().ffi().nv as usize;
        Ok(WorldSlot { world, spare, nominal, joints, object_dof, lowest_z, run, open_out: OpenOutBuffers::new(nv) })
    }

    /// Sets the object's mass, size and friction to the nominal values times `[mass, size,
    /// friction]` scales (mass and inertia also with size^3 and size^5). Allocation-free: the
    /// data's model is swapped out for the spare while it is changed.
    pub(crate) fn randomise(&mut self, scales: [f64; 3]) {
        let spare = self.spare.take().expect("the spare model is back after every swap");
        // SAFETY: the spare is a clone of the data's own model and only values change here, never
        // a size, count or address: the layouts stay equal. (The checked `swap_model` would
        // recompute the changed model's layout, about 200 allocations per reset.)
        let mut own = unsafe { self.world.data.swap_model_unchecked(spare) };
        let m = Arc::get_mut(&mut own).expect("a world's model is owned by its data alone");
        self.nominal.apply(m, self.world.ids.object_body, scales);
        // the constraint solver's mass-dependent constants (body_invweight0, dof_invweight0, ...)
        // are the compiled object's: recompute them for the changed one
        // SAFETY: the data is of the same layout (it holds the spare); mj_setConst only uses it
        // as scratch, and the reset loads its keyframe afterwards.
        unsafe { mujoco_rs::mujoco_c::mj_setConst(m.ffi_mut(), self.world.data.ffi_mut()) };
        // SAFETY: as above
        self.spare = Some(unsafe { self.world.data.swap_model_unchecked(own) });
    }
}

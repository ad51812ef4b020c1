//! What varies between episodes and between demonstrations: the object's physical values
//! ([`ObjectNominal`]) and the noise on the hand's starting pose.

use mujoco_rs::prelude::*;

use crate::contacts::{HandContact, object_contacts};
use crate::world::World;

/// The most rounds [`World::open_out_of_object`] takes; each removes the linearised depth of
/// every contact (enough for every pair at size 1.1, env/tests/randomisation.rs).
pub const OPEN_OUT_ITERATIONS: usize = 8;

/// How [`World::open_out_of_object`] shares a step between the joints and the hand's
/// translation: one radian of a joint counts as much as this translation (m), about a phalanx's
/// length, so a fingertip inside the object opens its finger and a palm inside moves the hand.
pub const OPEN_OUT_SHIFT_LEVER_M: f64 = 0.03;

/// The work buffers of [`World::open_out_of_object`], made once per world.
pub struct OpenOutBuffers {
    /// A 3 x nv point Jacobian.
    jac: Vec<f64>,
    /// The joints' step, nv values.
    step: Vec<f64>,
    contacts: Vec<HandContact>,
}

impl OpenOutBuffers {
    /// Buffers for a model of `nv` dofs.
    pub fn new(nv: usize) -> OpenOutBuffers {
        OpenOutBuffers { jac: vec![0.0; 3 * nv], step: vec![0.0; nv], contacts: Vec::new() }
    }
}

/// A hand joint that the starting-pose noise moves ([`World::jitter_hand_pose`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HandJoint {
    /// qpos address.
    pub qpos: usize,
    /// dof address.
    pub dof: usize,
    /// Whether it slides (a palm pad) rather than turns.
    pub slide: bool,
    /// Its range (infinite when unlimited).
    pub range: [f64; 2],
}

/// An object geom's values as compiled.
#[derive(Clone, Debug)]
struct GeomNominal {
    id: usize,
    size: [f64; 3],
    pos: [f64; 3],
    rbound: f64,
    aabb: [f64; 6],
    friction: [f64; 3],
}

/// The object's physical values as compiled, which the variation between episodes and between
/// demonstrations scales ([`ObjectNominal::apply`]).
#[derive(Clone, Debug)]
pub struct ObjectNominal {
    mass: f64,
    inertia: [f64; 3],
    ipos: [f64; 3],
    geoms: Vec<GeomNominal>,
}

impl ObjectNominal {
    /// The object's values in `world`'s model.
    pub fn of(world: &World) -> ObjectNominal {
        let (m, b) = (world.model(), world.ids.object_body);
        let geoms = world
            .ids
            .object_geoms
            .iter()
            .map(|&g| GeomNominal {
                id: g,
                size: m.geom_size()[g],
                pos: m.geom_pos()[g],
                rbound: m.geom_rbound()[g],
                aabb: m.geom_aabb()[g],
                friction: m.geom_friction()[g],
            })
            .collect();
        ObjectNominal { mass: m.body_mass()[b], inertia: m.body_inertia()[b], ipos: m.body_ipos()[b], geoms }
    }

    /// Sets the object (body `body`) of `m` to these values times `[mass, size, friction]`
    /// scales: its geoms grow about the body's origin, and its mass and inertia also scale with
    /// size^3 and size^5 (the same material). Allocation-free.
    pub fn apply(&self, m: &mut MjModel, body: usize, [ms, ss, fs]: [f64; 3]) {
        m.body_mass_mut()[body] = self.mass * ms * ss.powi(3);
        m.body_inertia_mut()[body] = self.inertia.map(|v| v * ms * ss.powi(5));
        m.body_ipos_mut()[body] = self.ipos.map(|v| v * ss);
        for &GeomNominal { id: g, size, pos, rbound, aabb, friction } in &self.geoms {
            m.geom_size_mut()[g] = size.map(|v| v * ss);
            m.geom_pos_mut()[g] = pos.map(|v| v * ss);
            m.geom_rbound_mut()[g] = rbound * ss;
            m.geom_aabb_mut()[g] = aabb.map(|v| v * ss);
            m.geom_friction_mut()[g] = [friction[0] * fs, friction[1], friction[2]];
        }
    }
}

impl World {
    /// The hand's hinge and slide joints (fingers, thumb, palm pads; not its free root), as
    /// [`World::jitter_hand_pose`] moves them.
    pub fn hand_joints(&self) -> Vec<HandJoint> {
        let f = self.model().ffi();
        let mut joints = Vec::new();
        for j in 0..f.njnt as usize {
            // SAFETY: j < njnt, the arrays have njnt entries (jnt_range two each)
            let (ty, body, q, v, limited, range) = unsafe {
                (*f.jnt_type.add(j), *f.jnt_bodyid.add(j) as usize, *f.jnt_qposadr.add(j) as usize, *f.jnt_dofadr.add(j) as usize, *f.jnt_limited.add(j), [*f.jnt_range.add(j * 2), *f.jnt_range.add(j * 2 + 1)])
            };
            if self.ids.hand_bodies.contains(&body) && (ty == 2 || ty == 3) {
                let range = if limited { range } else { [f64::NEG_INFINITY, f64::INFINITY] };
                joints.push(HandJoint { qpos: q, dof: v, slide: ty == 2, range });
            }
        }
        joints
    }

    /// The object's lowest point (world z) in the current state (after forward kinematics),
    /// from its geoms' bounding boxes.
    pub fn object_lowest_z(&self) -> f64 {
        let d = &self.data;
        self.ids
            .object_geoms
            .iter()
            .map(|&g| {
                let (p, r, a) = (d.geom_xpos()[g], d.geom_xmat()[g], self.model().geom_aabb()[g]);
                p[2] + (0..3).map(|i| r[6 + i] * a[i] - r[6 + i].abs() * a[3 + i]).sum::<f64>()
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// After the object's size was scaled by `size` about its origin ([`ObjectNominal::apply`]),
    /// moves it so that its lowest point stays at `lowest` (its nominal lowest point, on the
    /// table or its stand): o_z' = lowest + size (o_z - lowest).
    pub fn keep_object_lowest(&mut self, lowest: f64, size: f64) {
        if size != 1.0 {
            let z = &mut self.data.qpos_mut()[self.ids.object_root_qpos + 2];
            *z = lowest + size * (*z - lowest);
        }
    }

    /// Opens the hand out of an object that the episode's size scale enlarged: the pre-shapes
    /// keep their clearance for the nominal size, so a larger object can start around or inside
    /// the fingers. While a hand geom is more than `max_depth` (m) inside the object (at most
    /// [`OPEN_OUT_ITERATIONS`] rounds), each such contact moves the hand's joints `joints` by the
    /// least-norm step that takes its point out along the contact normal to `max_depth`
    /// (Jacobian transpose, one row per contact), within their ranges. The hand's translation,
    /// with its mount, is part of that step, weighted by [`OPEN_OUT_SHIFT_LEVER_M`]: a contact
    /// that the joints can hardly move (on the palm) moves the hand instead. The posture servos'
    /// targets follow their joints, so the wider posture is held. Returns the rounds taken (0:
    /// nothing was inside). The caller runs `forward` afterwards.
    pub fn open_out_of_object(&mut self, joints: &[HandJoint], max_depth: f64, buf: &mut OpenOutBuffers) -> usize {
        use mujoco_rs::mujoco_c::mj_jac;
        let nv = self.model().ffi().nv as usize;
        let OpenOutBuffers { jac, step, contacts } = buf;
        assert!(jac.len() == 3 * nv && step.len() == nv, "open_out_of_object: buffers of another model");
        for round in 0..OPEN_OUT_ITERATIONS {
            self.data.fwd_position();
            step.iter_mut().for_each(|v| *v = 0.0);
            let mut shift = [0.0f64; 3];
            object_contacts(&self.data, self.ids.object_body, &self.ids.hand_bodies, contacts);
            let mut inside = false;
            for h in contacts.iter() {
                let dist = self.data.contact()[h.index].dist;
                if dist >= -max_depth {
                    continue;
                }
                inside = true;
                // the contact's normal is the direction the hand pushes: out of the object is -n
                let dir: [f64; 3] = h.contact.normal.map(|v| -v);
                let depth = -max_depth - dist;
                let (m, d) = (self.model().ffi() as *const _, self.data.ffi() as *const _ as *mut _);
                // SAFETY: jac has 3 x nv entries; mj_jac only reads the data's kinematics.
                unsafe { mj_jac(m, d, jac.as_mut_ptr(), std::ptr::null_mut(), &h.contact.position, h.hand_body as i32) };
                // the least-norm step of the joints and the weighted translation w t: the point
                // moves along dir by g_j per unit of joint j and by w per unit of t
                let g = |j: &HandJoint| (0..3).map(|a| jac[a * nv + j.dof] * dir[a]).sum::<f64>();
                let w = OPEN_OUT_SHIFT_LEVER_M;
                let norm2 = joints.iter().fold(w * w, |n, j| n + g(j) * g(j));
                for j in joints {
                    step[j.dof] += depth * g(j) / norm2;
                }
                for a in 0..3 {
                    shift[a] += depth * w * w / norm2 * dir[a];
                }
            }
            if !inside {
                return round;
            }
            for j in joints {
                let v = &mut self.data.qpos_mut()[j.qpos];
                *v = (*v + step[j.dof]).clamp(j.range[0], j.range[1]);
            }
            let root = self.ids.hand_root_qpos;
            for a in 0..3 {
                self.data.qpos_mut()[root + a] += shift[a];
                self.data.mocap_pos_mut()[0][a] += shift[a];
            }
            for s in &self.ids.posture {
                let q = self.data.qpos()[s.qpos];
                self.data.ctrl_mut()[s.actuator] = q;
            }
        }
        OPEN_OUT_ITERATIONS
    }

    /// Uniform noise on the starting hand pose: each joint of `joints` moves by up to +-`noise`
    /// rad (a palm pad's slide +-`noise` x 0.1 m, within its range), and the hand with its mount
    /// by up to +-`noise` x 0.1 m per axis. Nothing moves, and nothing is drawn, for a noise of 0.
    /// The caller runs `forward` afterwards.
    pub fn jitter_hand_pose(&mut self, joints: &[HandJoint], noise: f64, rng: &mut impl rand::RngExt) {
        if noise <= 0.0 {
            return;
        }
        for &HandJoint { qpos: q, slide, range, .. } in joints {
            let n = noise * if slide { 0.1 } else { 1.0 } * (2.0 * rng.random::<f64>() - 1.0);
            let v = &mut self.data.qpos_mut()[q];
            *v = (*v + n).clamp(range[0], range[1]);
        }
        let shift: [f64; 3] = std::array::from_fn(|_| noise * 0.1 * (2.0 * rng.random::<f64>() - 1.0));
        let root = self.ids.hand_root_qpos;
        for a in 0..3 {
            self.data.qpos_mut()[root + a] += shift[a];
            self.data.mocap_pos_mut()[0][a] += shift[a];
        }
    }
}

//! What varies between episodes and between demonstrations: the object's physical values
//! ([`ObjectNominal`]) and the noise on the hand's starting pose.

use mujoco_rs::prelude::*;

use crate::world::World;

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

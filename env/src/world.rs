//! The compiled world: one scene (hand, object, table) in MuJoCo, with the ids the rest of the
//! crate needs looked up once.

use std::sync::Arc;

use mujoco_rs::prelude::*;
use mujoco_rs::wrappers::mj_model::MjtObjBase as MjtObj;
use synergrasp_synergies::{CHANNELS, NUM_CHANNELS, taxonomy};

use crate::error::{EnvError, Result};
use crate::hand::{HandSpec, POSTURE_SERVOS};
use crate::objects::{ObjectSpec, objects};
use crate::preshape;
use crate::scene::{Keyframe, scene_xml};

/// Digits of the hand, for grouping geoms and joints.
pub const DIGITS: [&str; 5] = ["thumb", "index", "middle", "ring", "little"];

/// Ids in the compiled model.
#[derive(Clone, Debug)]
pub struct Ids {
    /// sensordata address of each channel's touch sensor.
    pub touch_adr: [usize; NUM_CHANNELS],
    /// Actuator id of each channel's tendon motor.
    pub tendon_actuator: [usize; NUM_CHANNELS],
    /// Tendon id of each channel.
    pub tendon: [usize; NUM_CHANNELS],
    /// Posture servo actuator ids, in [`POSTURE_SERVOS`] order, with their joint's qpos address.
    pub posture: Vec<(usize, usize)>,
    /// Hand base body.
    pub palm_body: usize,
    /// Palm centre site (palmar surface).
    pub palm_site: usize,
    /// Object body.
    pub object_body: usize,
    /// Object geoms.
    pub object_geoms: Vec<usize>,
    /// Support geoms: the table, and the object's stand if it has one.
    pub support_geoms: Vec<usize>,
    /// qpos address of the hand's free joint and of the object's free joint.
    pub hand_root_qpos: usize,
    /// qpos address of the object's free joint.
    pub object_root_qpos: usize,
    /// Hand geoms per digit (thumb..little), and the palm's (palm, pads, ulnar palm).
    pub digit_geoms: [Vec<usize>; 5],
    /// Palm geoms.
    pub palm_geoms: Vec<usize>,
    /// Every body of the hand (`rh_*` but the mount).
    pub hand_bodies: Vec<usize>,
}

impl Ids {
    fn lookup(m: &MjModel) -> Result<Ids> {
        let id = |t: MjtObj, n: &str| {
            m.name_to_id(t, n).ok_or_else(|| EnvError::InvalidValue {
                field: "model".into(),
                message: format!("the scene has no {t:?} named '{n}'"),
            })
        };
        let mut touch_adr = [0; NUM_CHANNELS];
        let mut tendon_actuator = [0; NUM_CHANNELS];
        let mut tendon = [0; NUM_CHANNELS];
        let f = m.ffi();
        for (i, c) in CHANNELS.iter().enumerate() {
            let s = id(MjtObj::mjOBJ_SENSOR, &format!("rh_{}_touch", c.name))?;
            touch_adr[i] = unsafe { *f.sensor_adr.add(s) } as usize;
            tendon_actuator[i] = id(MjtObj::mjOBJ_ACTUATOR, &format!("rh_A_{}", c.name))?;
            tendon[i] = id(MjtObj::mjOBJ_TENDON, &format!("rh_T_{}", c.name))?;
        }
        let jnt_qposadr = |j: usize| unsafe { *f.jnt_qposadr.add(j) } as usize;
        let mut posture = Vec::new();
        for (joint, _) in POSTURE_SERVOS {
            let a = id(MjtObj::mjOBJ_ACTUATOR, &format!("rh_P_{joint}"))?;
            let j = id(MjtObj::mjOBJ_JOINT, &format!("rh_{joint}"))?;
            posture.push((a, jnt_qposadr(j)));
        }
        let object_body = id(MjtObj::mjOBJ_BODY, "object")?;
        let mut object_geoms = Vec::new();
        let mut digit_geoms: [Vec<usize>; 5] = Default::default();
        let mut palm_geoms = Vec::new();
        for g in 0..f.ngeom as usize {
            let b = unsafe { *f.geom_bodyid.add(g) } as usize;
            if b == object_body {
                object_geoms.push(g);
                continue;
            }
            let Some(body) = m.id_to_name(MjtObj::mjOBJ_BODY, b) else { continue };
            if let Some(rest) = body.strip_prefix("rh_") {
                match DIGITS.iter().position(|d| rest.starts_with(d)) {
                    Some(d) => digit_geoms[d].push(g),
                    None => palm_geoms.push(g),
                }
            }
        }
        let hand_bodies = (0..f.nbody as usize)
            .filter(|&b| m.id_to_name(MjtObj::mjOBJ_BODY, b).is_some_and(|n| n.starts_with("rh_") && n != "rh_mount"))
            .collect();
        Ok(Ids {
            hand_bodies,
            touch_adr,
            tendon_actuator,
            tendon,
            posture,
            palm_body: id(MjtObj::mjOBJ_BODY, "rh_palm")?,
            palm_site: id(MjtObj::mjOBJ_SITE, "rh_palm_center")?,
            object_body,
            object_geoms,
            support_geoms: ["table", "stand"].iter().filter_map(|n| m.name_to_id(MjtObj::mjOBJ_GEOM, n)).collect(),
            hand_root_qpos: jnt_qposadr(id(MjtObj::mjOBJ_JOINT, "rh_root")?),
            object_root_qpos: jnt_qposadr(id(MjtObj::mjOBJ_JOINT, "object_root")?),
            digit_geoms,
            palm_geoms,
        })
    }
}

/// One compiled scene with a pre-shape keyframe for every grasp type its object affords.
pub struct World {
    /// The hand's parameters.
    pub hand: HandSpec,
    /// The object.
    pub object: ObjectSpec,
    /// The MJCF the model was compiled from.
    pub xml: String,
    /// Pre-shapes, one per afforded grasp type, in the object's affordance order; keyframe i of
    /// the model is `keyframes[i]`.
    pub keyframes: Vec<Keyframe>,
    /// Ids in the model.
    pub ids: Ids,
    /// Model and data.
    pub data: MjData<Arc<MjModel>>,
    /// Settings of the force controller the trials use.
    pub control: crate::control::ForceControlConfig,
    /// The scene without keyframes, for computing other pre-shapes.
    bare: MjModel,
    /// The object's characteristic radius (m), computed once.
    pub characteristic_radius: f64,
}

/// Look an object up by name, with an error listing the valid names.
pub fn find_object(name: &str) -> Result<ObjectSpec> {
    let all = objects();
    let valid = all.iter().map(|o| o.name).collect::<Vec<_>>().join(", ");
    all.into_iter().find(|o| o.name == name).ok_or(EnvError::UnknownObject { name: name.into(), valid })
}

/// Look a grasp type up by name, with an error listing the valid names.
pub fn find_grasp(name: &str) -> Result<&'static taxonomy::GraspType> {
    taxonomy::grasp_by_name(name)
        .ok_or_else(|| EnvError::UnknownGrasp { name: name.into(), valid: taxonomy::grasp_names().join(", ") })
}

pub(crate) fn compile(xml: &str, object: &str) -> Result<MjModel> {
    MjModel::from_xml_string(xml).map_err(|e| EnvError::Compile { object: object.into(), message: e.to_string() })
}

impl World {
    /// Builds the scene of `object`: compiles it, computes the pre-shapes and compiles again
    /// with them as keyframes. The data is reset to the first pre-shape. The first world of a
    /// process installs the collecting warning handler unless the program has set its own
    /// ([`mujoco_warnings::install_unless_set`](crate::mujoco_warnings::install_unless_set)).
    pub fn new(hand: &HandSpec, object: &str) -> Result<World> {
        crate::mujoco_warnings::install_unless_set();
        hand.validate()?;
        let object = find_object(object)?;
        let bare = compile(&scene_xml(hand, &object, &[]), object.name)?;
        let ids = Ids::lookup(&bare)?;
        let keyframes = object
            .affordances
            .iter()
            .map(|(g, target)| {
                let offset = preshape::calibrated_offset(object.name, g);
                preshape::compute(&bare, &ids, hand, &object, find_grasp(g)?, target, offset).map(|(k, _)| k)
            })
            .collect::<Result<Vec<_>>>()?;
        let xml = scene_xml(hand, &object, &keyframes);
        let model = Arc::new(compile(&xml, object.name)?);
        let mut data = MjData::new(model);
        data.reset_keyframe(0).expect("keyframe 0 exists: every object affords a grasp");
        data.forward();
        let characteristic_radius = object.characteristic_radius();
        Ok(World { hand: hand.clone(), object, xml, keyframes, ids, data, control: Default::default(), bare, characteristic_radius })
    }

    /// The model.
    pub fn model(&self) -> &MjModel {
        self.data.model()
    }

    /// The keyframe index of a grasp type's pre-shape, with an error naming the afforded types.
    pub fn keyframe_of(&self, grasp: &str) -> Result<usize> {
        find_grasp(grasp)?;
        self.keyframes.iter().position(|k| k.name == grasp).ok_or_else(|| EnvError::NotAfforded {
            object: self.object.name.into(),
            grasp: grasp.into(),
            valid: self.keyframes.iter().map(|k| k.name.as_str()).collect::<Vec<_>>().join(", "),
        })
    }

    /// Resets the data to a grasp type's pre-shape and runs `mj_forward`.
    pub fn reset_to(&mut self, grasp: &str) -> Result<()> {
        let k = self.keyframe_of(grasp)?;
        self.data.reset_keyframe(k).expect("keyframe index checked");
        self.data.forward();
        Ok(())
    }

    /// The pre-shape of `grasp` with the palm shifted by `offset` (hand frame, m) from its
    /// rule-based place (the calibration's candidates).
    pub fn preshape_with_offset(&self, grasp: &str, offset: [f64; 3]) -> Result<Keyframe> {
        self.preshape_scored(grasp, offset).map(|(k, _)| k)
    }

    /// [`preshape_with_offset`](Self::preshape_with_offset), with how far its pads miss their
    /// contact targets (the summed inverse-kinematics cost, see [`preshape::compute`]).
    pub fn preshape_scored(&self, grasp: &str, offset: [f64; 3]) -> Result<(Keyframe, f64)> {
        let (g, target) = self.afforded(grasp)?;
        preshape::compute(&self.bare, &self.ids, &self.hand, &self.object, g, target, offset)
    }

    /// The palm offset at which the pre-shape's pads miss their contact targets least (see
    /// [`preshape::ik_place`]); the calibration searches a lattice round it too.
    pub fn ik_place(&self, grasp: &str) -> Result<[f64; 3]> {
        let (g, target) = self.afforded(grasp)?;
        preshape::ik_place(&self.bare, &self.ids, &self.hand, &self.object, g, target)
    }

    /// The grasp type `grasp` and its target on this world's object, or an error naming the
    /// grasps the object affords.
    fn afforded(&self, grasp: &str) -> Result<(&'static taxonomy::GraspType, &crate::objects::GraspTarget)> {
        let g = find_grasp(grasp)?;
        let target = self.object.target(grasp).ok_or_else(|| EnvError::NotAfforded {
            object: self.object.name.into(),
            grasp: grasp.into(),
            valid: self.keyframes.iter().map(|k| k.name.as_str()).collect::<Vec<_>>().join(", "),
        })?;
        Ok((g, target))
    }

    /// Sets the state to a keyframe (velocities zero) and runs `mj_forward`.
    pub fn set_state(&mut self, key: &Keyframe) {
        self.data.reset();
        self.data.qpos_mut().copy_from_slice(&key.qpos);
        self.data.mocap_pos_mut()[0] = key.mocap_pos;
        self.data.mocap_quat_mut()[0] = key.mocap_quat;
        self.data.ctrl_mut().copy_from_slice(&key.ctrl);
        self.data.forward();
    }

    /// The grasp-quality parameters of the object as it lies now: centre = its centre of mass
    /// (world frame), torque scale = 1 / its characteristic radius, its friction, 8 cone edges.
    pub fn quality_params(&self) -> synergrasp_quality::QualityParams {
        synergrasp_quality::QualityParams {
            friction: self.object.friction,
            cone_edges: 8,
            center: self.data.xipos()[self.ids.object_body],
            torque_scale: 1.0 / self.characteristic_radius,
        }
    }

    /// Epsilon, epsilon_unit, epsilon_cone and force closure of the hand's current contacts on
    /// the object (measured normal forces from `mj_contactForce`).
    pub fn grasp_quality(&self, solver: &mut synergrasp_quality::QualitySolver) -> synergrasp_quality::Result<synergrasp_quality::GraspQuality> {
        let contacts = crate::contacts::contacts(&self.data, self.ids.object_body, &self.ids.hand_bodies);
        solver.evaluate(&contacts, &self.quality_params())
    }

    /// The 18 touch sensor readings (N).
    pub fn touch(&self) -> [f64; NUM_CHANNELS] {
        let s = self.data.sensordata();
        std::array::from_fn(|i| s[self.ids.touch_adr[i]])
    }

    /// The object's weight (N): its mass in the current model (a demonstration's or an
    /// episode's, which may scale it) times the model's gravity.
    pub fn object_weight(&self) -> f64 {
        let m = self.data.model();
        let g = m.opt().gravity;
        m.body_mass()[self.ids.object_body] * (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt()
    }

    /// Whether the touch sensors read at least the object's weight in all: a necessary condition
    /// for the sensed contacts to carry it (friction and support are at most the normal forces
    /// they come with, with friction coefficients up to 1). A grasp that hangs the object on a
    /// part without a sensor fails it: the bowl's parallel extension held the bowl on the
    /// thumb's metacarpal with every reading 0 (before the thumb's CMC axes changed), while every
    /// held demonstration of the shipped data set reads at least 3.1 times its object's nominal
    /// weight at its last step (its `forces[:, -1]` summed, times `max_force_n`, against the
    /// mass `synergrasp list objects` gives; the demonstrations scale the mass by 0.8 to 1.25).
    pub fn touch_carries_the_weight(&self) -> bool {
        self.touch().iter().sum::<f64>() >= self.object_weight()
    }

    /// The object's position relative to the palm, in the palm frame (m).
    pub fn object_in_palm(&self) -> [f64; 3] {
        let p = self.data.xpos()[self.ids.palm_body];
        let r = self.data.xmat()[self.ids.palm_body];
        let o = self.data.xipos()[self.ids.object_body];
        let d = [o[0] - p[0], o[1] - p[1], o[2] - p[2]];
        // xmat is row-major world-from-body: body coordinates are R^T d
        [
            r[0] * d[0] + r[3] * d[1] + r[6] * d[2],
            r[1] * d[0] + r[4] * d[1] + r[7] * d[2],
            r[2] * d[0] + r[5] * d[1] + r[8] * d[2],
        ]
    }
}

/// The outcome of a closing-and-lifting trial.
#[derive(Clone, Debug, serde::Serialize)]
pub struct HoldTrial {
    /// Object name.
    pub object: String,
    /// Grasp type name.
    pub grasp: String,
    /// Whether the object stayed within 1 cm of its place in the palm from the start of the lift
    /// to the end of the hold, rose at least half the lift, and the touch sensors read at least
    /// its weight at the end ([`World::touch_carries_the_weight`]).
    pub held: bool,
    /// Largest displacement of the object relative to the palm after closing (m).
    pub displacement: f64,
    /// Height the object's centre rose (m).
    pub lift: f64,
    /// Target force per channel (N).
    pub target: [f64; NUM_CHANNELS],
    /// Mean measured force per channel over the last second of the hold (N).
    pub measured: [f64; NUM_CHANNELS],
    /// Whether each channel touched (reading above 0.05 N) at every step of the last second:
    /// the channels whose steady-state tracking is judged.
    pub steady_contact: [bool; NUM_CHANNELS],
    /// Any MuJoCo warning raised.
    pub warnings: u32,
    /// Grasp quality of the contacts at the end of the hold (None if it could not be scored).
    pub quality: Option<synergrasp_quality::GraspQuality>,
}

/// The uniform force pattern: `force` on every channel the grasp type loads (the hold trial's
/// is [`trial_pattern`]).
pub fn trial_pattern_uniform(grasp: &str, force: f64) -> [f64; NUM_CHANNELS] {
    let g = taxonomy::grasp_by_name(grasp);
    std::array::from_fn(|i| if g.is_some_and(|g| g.channels.contains(i)) { force } else { 0.0 })
}

/// The hold trial's force pattern: `force` on every channel the grasp type loads, but for a
/// power disk, whose palm pads press with half of it.
///
/// Why the power disk differs: its palm presses the disk's face against the fingertips that
/// hook the rim's lower edge, and while the disk lies on its support (the jar lid on its jar)
/// the support takes whatever the palm pushes beyond what the hooks lift. When the lift takes
/// the support away, what is left must balance between palm and hooks, or the disk slides down
/// onto the fingers. In the jar lid's pre-shape two fingertips, the index's and the little
/// finger's, hook the rim (the longer middle and ring fingertips reach past it), lifting about
/// 2 x `force` between them, which four pads at `force` / 2 balance. Measured on the jar lid at
/// 5 N (traced trials): with 5 N on the pads the jar still carries 12.6 N at the end of the
/// closing and the lid drops 18.2 mm in the hand at the lift; with 2.5 N, 5.7 N (the thumb's
/// metacarpal rests on the face too) and 6.8 mm, held; pads from 0.5 to 4 N hold (6.6 to
/// 8.3 mm), 4.5 N does not (12.3 mm). The other grasp types keep the uniform pattern: their
/// pre-shapes and offsets were calibrated with it.
pub fn trial_pattern(grasp: &str, force: f64) -> [f64; NUM_CHANNELS] {
    use synergrasp_synergies::taxonomy::{Family, GraspClass};
    let mut p = trial_pattern_uniform(grasp, force);
    if let Some(g) = taxonomy::grasp_by_name(grasp)
        && g.family == Family::Disk
        && g.class == GraspClass::Power
    {
        for (i, c) in CHANNELS.iter().enumerate() {
            if c.name.starts_with("palm_") && p[i] > 0.0 {
                p[i] = 0.5 * force;
            }
        }
    }
    p
}

/// Default target force of the closing-and-lifting trial on every loaded channel (N).
pub const TRIAL_FORCE_N: f64 = 5.0;
/// Timing of the closing-and-lifting trial (s): close, lift 10 cm (smoothstep), hold.
pub const TRIAL_CLOSE_S: f64 = 0.6;
/// The force pattern rises linearly to its constant value over this time (s): a step would
/// let the first phalanx to touch push the object away before the others arrive.
pub const TRIAL_RAMP_S: f64 = 0.3;
/// Duration of the lift.
pub const TRIAL_LIFT_S: f64 = 1.0;
/// Duration of the hold after the lift.
pub const TRIAL_HOLD_S: f64 = 2.0;
/// Lift height (m).
pub const TRIAL_LIFT_M: f64 = 0.10;

/// How far the mount has risen (m) at fraction `s` (0..1) of a lift of `height_m`: the
/// smoothstep, which starts and ends at rest. The hold trial and the episode protocol lift by it.
pub fn mount_lift(height_m: f64, s: f64) -> f64 {
    height_m * s * s * (3.0 - 2.0 * s)
}

/// The outcome of a force-tracking measurement on a fixed object.
#[derive(Clone, Debug, serde::Serialize)]
pub struct TrackingTrial {
    /// Object name.
    pub object: String,
    /// Grasp type name.
    pub grasp: String,
    /// Target force per channel (N).
    pub target: [f64; NUM_CHANNELS],
    /// Mean measured force over the last 0.3 s of 1 s (N).
    pub measured: [f64; NUM_CHANNELS],
    /// Whether each channel touched at every step of that window.
    pub steady_contact: [bool; NUM_CHANNELS],
}

impl TrackingTrial {
    /// Relative steady-state error (measured - target) / target of each loaded channel in
    /// steady contact.
    pub fn tracking_errors(&self) -> Vec<(usize, f64)> {
        (0..NUM_CHANNELS)
            .filter(|&i| self.target[i] > 0.0 && self.steady_contact[i])
            .map(|i| (i, (self.measured[i] - self.target[i]) / self.target[i]))
            .collect()
    }
}

impl HoldTrial {
    /// Relative steady-state tracking error (measured - target) / target of each channel
    /// with a target and steady contact.
    pub fn tracking_errors(&self) -> Vec<(usize, f64)> {
        (0..NUM_CHANNELS)
            .filter(|&i| self.target[i] > 0.0 && self.steady_contact[i])
            .map(|i| (i, (self.measured[i] - self.target[i]) / self.target[i]))
            .collect()
    }

    /// The share of the measured force (sum over channels) that lands on channels without a
    /// target: phalanges the grasp type does not load, pressed by the loaded ones' tendons
    /// (0 when nothing is measured).
    pub fn off_target_share(&self) -> f64 {
        let total: f64 = self.measured.iter().sum();
        let off: f64 = (0..NUM_CHANNELS).filter(|&i| self.target[i] == 0.0).map(|i| self.measured[i]).sum();
        if total > 0.0 { off / total } else { 0.0 }
    }

    /// Whether the grasp holds on its own pattern: every channel with a target that is in
    /// steady contact tracks it within 10 %, and less than 10 % of the measured force lands on
    /// channels without a target.
    pub fn on_pattern(&self) -> bool {
        self.tracking_errors().iter().all(|(_, e)| e.abs() < 0.10) && self.off_target_share() < 0.10
    }

    /// Whether the grasp tracks its targets (issue #2's measure): some channel with a target is
    /// in steady contact, and every such channel is within 10 % of its target.
    pub fn tracks(&self) -> bool {
        let errors = self.tracking_errors();
        !errors.is_empty() && errors.iter().all(|(_, e)| e.abs() < 0.10)
    }

    /// The channel with the largest relative steady-state tracking error, and that error.
    pub fn tracking_error(&self) -> Option<(usize, f64)> {
        self.tracking_errors().into_iter().max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
    }
}

/// A hand joint that the starting-pose noise moves ([`World::jitter_hand_pose`]): qpos and dof
/// addresses, whether it slides (a palm pad), and its range.
pub type HandJoint = (usize, usize, bool, [f64; 2]);

/// The object's physical values as compiled, which the variation between episodes and between
/// demonstrations scales ([`ObjectNominal::apply`]).
#[derive(Clone, Debug)]
pub struct ObjectNominal {
    mass: f64,
    inertia: [f64; 3],
    ipos: [f64; 3],
    /// Per object geom: id, size, pos, bounding radius, bounding box, friction.
    geoms: Vec<(usize, [f64; 3], [f64; 3], f64, [f64; 6], [f64; 3])>,
}

impl ObjectNominal {
    /// The object's values in `world`'s model.
    pub fn of(world: &World) -> ObjectNominal {
        let (m, b) = (world.model(), world.ids.object_body);
        let geoms = world
            .ids
            .object_geoms
            .iter()
            .map(|&g| (g, m.geom_size()[g], m.geom_pos()[g], m.geom_rbound()[g], m.geom_aabb()[g], m.geom_friction()[g]))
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
        for &(g, size, pos, rbound, aabb, friction) in &self.geoms {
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
                joints.push((q, v, ty == 2, if limited { range } else { [f64::NEG_INFINITY, f64::INFINITY] }));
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
        for &(q, _, slide, range) in joints {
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

    /// Replaces the pre-shape of `grasp` (its model keyframe and its entry in `keyframes`) with
    /// `key`, for instance one of the calibration's candidates
    /// ([`preshape_with_offset`](Self::preshape_with_offset)), so that [`reset_to`](Self::reset_to)
    /// and what starts from it (the demonstrator, the environment) start there.
    pub fn set_preshape(&mut self, grasp: &str, key: &Keyframe) -> Result<()> {
        let k = self.keyframe_of(grasp)?;
        let mut m = self.data.model().clone();
        let (nq, nu) = (self.data.qpos().len(), self.data.ctrl().len());
        m.key_qpos_mut()[k * nq..(k + 1) * nq].copy_from_slice(&key.qpos);
        m.key_mpos_mut()[3 * k..3 * k + 3].copy_from_slice(&key.mocap_pos);
        m.key_mquat_mut()[4 * k..4 * k + 4].copy_from_slice(&key.mocap_quat);
        m.key_ctrl_mut()[k * nu..(k + 1) * nu].copy_from_slice(&key.ctrl);
        self.data.swap_model(Arc::new(m));
        self.keyframes[k] = Keyframe { name: grasp.to_string(), ..key.clone() };
        Ok(())
    }

    /// The scene's MJCF with the pre-shape of `grasp` as keyframe 0 (then the others).
    pub fn scene_xml_for(&self, grasp: &str) -> Result<String> {
        let k = self.keyframe_of(grasp)?;
        let mut keys = self.keyframes.clone();
        keys.swap(0, k);
        Ok(crate::scene::scene_xml(&self.hand, &self.object, &keys))
    }

    /// Force tracking on a fixed object: from a grasp type's pre-shape, with the object welded
    /// in place and the mount still, a step of `force` N on every loaded channel; the steady
    /// state is the mean over the last 0.3 s of 1 s.
    pub fn tracking_trial(&mut self, grasp: &str, force: f64) -> Result<TrackingTrial> {
        let g = find_grasp(grasp)?;
        self.reset_to(grasp)?;
        let fix = self.model().name_to_id(MjtObj::mjOBJ_EQUALITY, "object_fix").expect("scene has object_fix");
        self.data.eq_active_mut()[fix] = true;
        let mut ctl = crate::control::ForceController::new(self.data.model(), self.control.clone(), g);
        let target = trial_pattern_uniform(g.name, force);
        let dt = self.model().opt().timestep;
        let (n, window) = ((1.0 / dt).round() as usize, (0.3 / dt).round() as usize);
        let mut measured = [0.0; NUM_CHANNELS];
        let mut steady_contact = [true; NUM_CHANNELS];
        for step in 0..n {
            ctl.apply(&mut self.data, &target);
            self.data.step();
            if step >= n - window {
                for (i, t) in self.touch().into_iter().enumerate() {
                    measured[i] += t / window as f64;
                    steady_contact[i] &= t > 0.05;
                }
            }
        }
        self.data.eq_active_mut()[fix] = false;
        Ok(TrackingTrial { object: self.object.name.into(), grasp: grasp.into(), target, measured, steady_contact })
    }

    /// Closes the hand from a grasp type's pre-shape with a constant force pattern on its
    /// loaded channels ([`trial_pattern`] of `force_per_channel`, reached by a 0.3 s ramp),
    /// lifts the mount 10 cm, holds 2 s, and reports whether the object stayed.
    pub fn hold_trial(&mut self, grasp: &str, force_per_channel: f64) -> Result<HoldTrial> {
        self.reset_to(grasp)?;
        self.hold_trial_from_here(grasp, force_per_channel)
    }

    /// The hold trial from the current state (see [`World::hold_trial`]).
    pub fn hold_trial_from_here(&mut self, grasp: &str, force_per_channel: f64) -> Result<HoldTrial> {
        let g = find_grasp(grasp)?;
        let mut ctl = crate::control::ForceController::new(self.data.model(), self.control.clone(), g);
        let target = trial_pattern(g.name, force_per_channel);
        let dt = self.model().opt().timestep;
        let z0 = self.data.mocap_pos()[0][2];
        let obj_z0 = self.data.xipos()[self.ids.object_body][2];
        let n_close = (TRIAL_CLOSE_S / dt).round() as usize;
        let n_lift = (TRIAL_LIFT_S / dt).round() as usize;
        let n_hold = (TRIAL_HOLD_S / dt).round() as usize;
        let mut reference = [0.0; 3];
        let mut displacement: f64 = 0.0;
        let mut measured = [0.0; NUM_CHANNELS];
        let mut steady_contact = [true; NUM_CHANNELS];
        let n_last = (1.0 / dt).round() as usize;
        for step in 0..n_close + n_lift + n_hold {
            if step >= n_close {
                let s = ((step - n_close) as f64 / n_lift as f64).min(1.0);
                self.data.mocap_pos_mut()[0][2] = z0 + mount_lift(TRIAL_LIFT_M, s);
            }
            let ramp = (step as f64 * dt / TRIAL_RAMP_S).min(1.0);
            let now: [f64; NUM_CHANNELS] = std::array::from_fn(|i| ramp * target[i]);
            ctl.apply(&mut self.data, &now);
            self.data.step();
            if step + 1 == n_close {
                reference = self.object_in_palm();
            } else if step >= n_close {
                let p = self.object_in_palm();
                let d = ((p[0] - reference[0]).powi(2) + (p[1] - reference[1]).powi(2) + (p[2] - reference[2]).powi(2)).sqrt();
                displacement = displacement.max(d);
            }
            if step >= n_close + n_lift + n_hold - n_last {
                for (i, t) in self.touch().into_iter().enumerate() {
                    measured[i] += t / n_last as f64;
                    steady_contact[i] &= t > 0.05;
                }
            }
        }
        let warnings = self.data.ffi().warning.iter().map(|w| w.number as u32).sum();
        let quality = self.grasp_quality(&mut synergrasp_quality::QualitySolver::new()).ok();
        let lift = self.data.xipos()[self.ids.object_body][2] - obj_z0;
        Ok(HoldTrial {
            object: self.object.name.into(),
            grasp: grasp.into(),
            held: displacement < 0.01 && lift > 0.5 * TRIAL_LIFT_M && measured.iter().sum::<f64>() >= self.object_weight(),
            displacement,
            lift,
            target,
            measured,
            steady_contact,
            warnings,
            quality,
        })
    }
}

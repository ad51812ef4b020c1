//! The compiled world: one scene (hand, object, table) in MuJoCo, with the ids the rest of the
//! crate needs looked up once.

use std::sync::Arc;

use mujoco_rs::prelude::*;
use synergrasp_synergies::{NUM_CHANNELS, taxonomy};

use crate::calibration::calibrated_offset;
use crate::error::{EnvError, Result};
use crate::hand::HandSpec;
use crate::ids::Ids;
use crate::objects::{ObjectSpec, objects};
use crate::preshape;
use crate::scene::{Keyframe, scene_xml};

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
    /// The scene without keyframes, for computing other pre-shapes (read only: shared by the
    /// worlds of one scene).
    bare: Arc<MjModel>,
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

/// What [`World::new`] computes for one (hand, object): the same every time, since the
/// calibrated offsets are embedded.
struct Built {
    xml: String,
    keyframes: Vec<Keyframe>,
    ids: Ids,
    model: MjModel,
    bare: Arc<MjModel>,
}

/// The scenes built so far in this process, one entry per (hand, object). Building a scene (two
/// compilations and an IK solve per pre-shape) costs far more than copying its model, and a
/// VecEnv builds every scene once per environment (figures: `docs/decisions/scene-cache.md`).
fn built(hand: &HandSpec, object: &ObjectSpec) -> Result<Arc<Built>> {
    type Cache = std::sync::Mutex<Vec<(HandSpec, &'static str, Arc<Built>)>>;
    static CACHE: std::sync::OnceLock<Cache> = std::sync::OnceLock::new();
    let cache = CACHE.get_or_init(Default::default);
    let hit = |c: &Cache| c.lock().unwrap_or_else(|e| e.into_inner()).iter().find(|(h, o, _)| h == hand && *o == object.name).map(|(_, _, b)| b.clone());
    if let Some(b) = hit(cache) {
        return Ok(b);
    }
    // built outside the lock: two threads may build the same scene once each, to equal results
    let bare = compile(&scene_xml(hand, object, &[]), object.name)?;
    let ids = Ids::lookup(&bare)?;
    let keyframes = object
        .affordances
        .iter()
        .map(|(g, target)| {
            let offset = calibrated_offset(object.name, g);
            preshape::compute(&bare, &ids, hand, object, find_grasp(g)?, target, offset).map(|(k, _)| k)
        })
        .collect::<Result<Vec<_>>>()?;
    let xml = scene_xml(hand, object, &keyframes);
    let model = compile(&xml, object.name)?;
    let b = Arc::new(Built { xml, keyframes, ids, model, bare: Arc::new(bare) });
    let mut c = cache.lock().unwrap_or_else(|e| e.into_inner());
    if !c.iter().any(|(h, o, _)| h == hand && *o == object.name) {
        c.push((hand.clone(), object.name, b.clone()));
    }
    Ok(b)
}

impl World {
    /// Builds the scene of `object`: compiles it, computes the pre-shapes and compiles again
    /// with them as keyframes (once per process and (hand, object); later worlds of the same
    /// scene start from a copy). The data is reset to the first pre-shape. The first world of a
    /// process installs the collecting warning handler unless the program has set its own
    /// ([`mujoco_warnings::install_unless_set`](crate::mujoco_warnings::install_unless_set)).
    pub fn new(hand: &HandSpec, object: &str) -> Result<World> {
        crate::mujoco_warnings::install_unless_set();
        hand.validate()?;
        let object = find_object(object)?;
        let b = built(hand, &object)?;
        let mut data = MjData::new(Arc::new(b.model.clone()));
        data.reset_keyframe(0).expect("keyframe 0 exists: every object affords a grasp");
        data.forward();
        let characteristic_radius = object.characteristic_radius();
        Ok(World {
            hand: hand.clone(),
            object,
            xml: b.xml.clone(),
            keyframes: b.keyframes.clone(),
            ids: b.ids.clone(),
            data,
            control: Default::default(),
            bare: b.bare.clone(),
            characteristic_radius,
        })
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

    /// The share of the hand's normal force on the object that lands on no sensor zone (0 without
    /// contact): what a glove would not record.
    pub fn outside_zones_share(&self) -> f64 {
        let mut hand = Vec::new();
        crate::contacts::object_contacts(&self.data, self.ids.object_body, &self.ids.hand_bodies, &mut hand);
        let channels = crate::contacts::touch_channels(&self.data, &self.ids, &hand);
        // folds from +0: an empty f64 sum is -0
        let total = hand.iter().map(|h| h.contact.force).fold(0.0, |a, f| a + f);
        let outside = hand.iter().zip(&channels).filter(|(_, c)| c.is_none()).map(|(h, _)| h.contact.force).fold(0.0, |a, f| a + f);
        if total > 0.0 { outside / total } else { 0.0 }
    }

    /// The 18 touch sensor readings (N).
    pub fn touch(&self) -> [f64; NUM_CHANNELS] {
        self.ids.touch(self.data.sensordata())
    }

    /// The object's weight (N): its mass in the current model (a demonstration's or an
    /// episode's, which may scale it) times the model's gravity.
    pub fn object_weight(&self) -> f64 {
        let m = self.data.model();
        let g = m.opt().gravity;
        m.body_mass()[self.ids.object_body] * (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt()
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
        Ok(scene_xml(&self.hand, &self.object, &keys))
    }
}

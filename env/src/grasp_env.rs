//! [`GraspEnv`]: the synergy-space grasping environment.

use std::sync::Arc;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use synergrasp_synergies::{GRASP_TYPES, NUM_CHANNELS, NUM_GRASP_TYPES, taxonomy};

use crate::actions::ActionMap;
use crate::config::{EnvConfig, RewardVersion};
use crate::episode::Protocol;
use crate::error::{EnvError, Result};
use crate::hand::HandSpec;
use crate::preshape::IK_PENETRATION_M;
use crate::models::SynergyModels;
use crate::contacts::{HandContact, object_contacts};
use crate::stage_timing::{StageTimes, timed};
use crate::world::World;
use crate::world_slot::{HAND_JOINTS, WorldSlot};
use synergrasp_quality::{Contact, QualitySolver};

/// One named slice of the observation vector.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct ObsSlice {
    /// Name of the part.
    pub name: &'static str,
    /// First index.
    pub start: usize,
    /// Number of values.
    pub len: usize,
}

/// What an environment reports besides observation and reward (Gymnasium's `info`).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct StepInfo {
    /// Object of the episode.
    pub object: &'static str,
    /// Grasp type of the episode.
    pub grasp_type: &'static str,
    /// Control steps done.
    pub step: usize,
    /// Ferrari-Canny epsilon of the measured contacts, forces normalised by F_max (0 without
    /// force closure).
    pub epsilon: f64,
    /// The same with every touching contact at unit force.
    pub epsilon_unit: f64,
    /// `epsilon / max_i f_i`: the epsilon of the measured contacts scaled so that the most
    /// loaded one carries 1 (scale-free: squeezing harder does not raise it; at most
    /// `epsilon_unit`); the quality of reward v1 ([`synergrasp_quality::QualitySolver::epsilon_relative`]).
    pub quality: f64,
    /// Whether the contacts can resist any wrench (epsilon > 0).
    pub force_closure: bool,
    /// Whether the object is held: after the lift's start it stayed within 1 cm of its place
    /// in the palm and rose at least half of the lift so far, and the touch sensors read at least
    /// its weight ([`crate::episode::HoldEvidence::held`]). At the last step: the grasp held.
    pub is_success: bool,
    /// Whether the object was dropped (the episode terminates).
    pub dropped: bool,
    /// Whether the physics became unstable (MuJoCo warning or non-finite state; the episode is
    /// truncated).
    pub sim_unstable: bool,
    /// Number of hand-object contacts.
    pub num_contacts: usize,
    /// The object's distance from its place in the palm at the lift's start (m).
    pub displacement_m: f64,
    /// The 18 touch readings (N).
    pub measured_forces: [f64; NUM_CHANNELS],
    /// The 18 target forces (N).
    pub target_forces: [f64; NUM_CHANNELS],
    /// Reward terms, with their sign; `reward = reward_quality + reward_epsilon + reward_hold +
    /// reward_effort + reward_drop`, summed in that order. The terms of the other reward version
    /// are 0 (v1: `reward_epsilon`; v0: `reward_quality`).
    pub reward_quality: f64,
    /// See `reward_quality`.
    pub reward_epsilon: f64,
    /// See `reward_quality`.
    pub reward_hold: f64,
    /// See `reward_quality`.
    pub reward_effort: f64,
    /// See `reward_quality`.
    pub reward_drop: f64,
    /// Mass, size and friction scale of the object in this episode.
    pub object_scales: [f64; 3],
}

impl StepInfo {
    fn empty() -> StepInfo {
        StepInfo {
            object: "",
            grasp_type: "",
            step: 0,
            epsilon: 0.0,
            epsilon_unit: 0.0,
            quality: 0.0,
            force_closure: false,
            is_success: false,
            dropped: false,
            sim_unstable: false,
            num_contacts: 0,
            displacement_m: 0.0,
            measured_forces: [0.0; NUM_CHANNELS],
            target_forces: [0.0; NUM_CHANNELS],
            reward_quality: 0.0,
            reward_epsilon: 0.0,
            reward_hold: 0.0,
            reward_effort: 0.0,
            reward_drop: 0.0,
            object_scales: [1.0; 3],
        }
    }

    /// The reward: the terms summed in their documented order.
    pub fn reward(&self) -> f64 {
        self.reward_quality + self.reward_epsilon + self.reward_hold + self.reward_effort + self.reward_drop
    }
}

/// The outcome of one [`GraspEnv::step`]; the observation is [`GraspEnv::observation`] and the
/// info [`GraspEnv::info`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    /// The reward.
    pub reward: f64,
    /// The object was dropped.
    pub terminated: bool,
    /// The grasp's 46 control steps are done, or the physics became unstable.
    pub truncated: bool,
}

/// One (object, grasp type) pair.
#[derive(Clone, Debug)]
struct Scenario {
    world: usize,
    grasp: &'static taxonomy::GraspType,
    keyframe: usize,
}


#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Phase {
    NeedsReset,
    Running,
    Ended,
}

/// The synergy-space grasping environment.
///
/// ## Description
/// A human-like right hand (MMM proportions, 18 touch sensors, tendon-driven) stands in the
/// pre-shape of a grasp type around an everyday object on a table. Over 46 control steps (the
/// paper's 46 time steps from first contact to a stable grasp) the agent sets the 18 contact-force
/// targets through a force-synergy space; in the last third the hand's mount lifts 10 cm
/// (smoothstep), so the grasp must hold the object.
///
/// ## Action space
/// `Box(-1, 1, (dim,), float32)`: `dim` = 8 for `action_type = dynamic` (default: one step of
/// the LSTM decoder per control step), k for `static` (`synergies`, default 8), 18 for `raw`.
/// `action_mode` `absolute` spans the human-like region of the space, `residual` offsets the
/// grasp type's human-like mean E_g(t) in GMR standard deviations (see [`crate::actions`]).
/// Values outside [-1, 1] are clipped; a wrong length or a non-finite value is an error.
///
/// ## Observation space
/// `Box(-inf, inf, (n,), float32)`, in the order of [`GraspEnv::observation_structure`]:
/// `hand_qpos` (the hand's 25 joints: 21 hinges in rad, palm pads in m), `hand_qvel`,
/// `measured_forces` and `target_forces` (18 each, / F_max), `object_pos` and `object_quat`
/// (the object's centre of mass and orientation in the palm frame, m and w-x-y-z),
/// `object_linvel` and `object_angvel` (palm frame), `phase` (t/T: control steps done / 46),
/// `grasp_type` (one-hot over the 16 modelled types, taxonomy order) and `previous_action`.
/// Never NaN: a non-finite state ends the episode and is reported as zeros.
///
/// ## Rewards
/// `reward` chooses the version (`EnvConfig::reward`, default `v1`). After control step i
/// (t = i / 46), with epsilon the Ferrari-Canny epsilon of the measured contact forces (torques
/// about the object's centre, scaled by 1 / its radius; 8-edge friction cones) and f_j the
/// contacts' normal forces:
///
/// **v1** (default, `synergrasp/Grasp-v1`):
///
/// `reward = w_q * t * q_i * counts_i + w_success * success_end - w_effort * mean(target) / F_max - w_drop * dropped`
///
/// - `q_i = epsilon / max_j f_j` (`info.quality`): the epsilon of the contacts once their forces
///   are scaled so that the most loaded carries 1. It is scale-free: multiplying every contact
///   force by one factor leaves it unchanged, so squeezing harder earns nothing, while a grasp
///   whose contacts surround the object and share the load earns more. `counts_i` = 1 before
///   the lift, and while lifting only while the object stays within 1 cm of its place in the
///   palm: only a holding grasp's quality is paid. The factor t weights the formed grasp over
///   the first touches.
/// - `success_end` = 1 at the last step when the grasp held (`info.is_success`): holding is the
///   task's success condition, paid once as a terminal bonus, so that it does not outweigh the
///   quality as the per-step hold of v0 did (most of a good grasp's return there).
/// - dropping (moving more than `drop_distance_m` in the palm while lifting) ends the episode
///   with `-w_drop`; effort, the mean force target, is a cost at every step.
///
/// Weights `quality_weight` = 20, `success_weight` = 5, `effort_weight` = 0.5, `drop_weight` = 10,
/// chosen so that the quality term is the larger part of the return of the human prior's
/// grasps that hold well and holding still pays more than a whole episode's effort (the figures
/// and their commands: `docs/decisions/reward.md`).
///
/// **v0** (the first release, `synergrasp/Grasp-v0`, kept to reproduce its results):
///
/// `reward = w_eps * t * epsilon' + w_hold * held_i - w_effort * mean(target) / F_max - w_drop * dropped`
///
/// with epsilon' the epsilon of the contact forces / F_max (it grows with squeeze) and `held_i`
/// = 1 while lifting and the object stays within 1 cm of its place in the palm; weights
/// `epsilon_weight` = 10, `hold_weight` = 1, `effort_weight` = 0.5, `drop_weight` = 10.
///
/// The terms are in `info` as `reward_quality`, `reward_epsilon`, `reward_hold` (v1: the success
/// bonus; v0: the per-step hold), `reward_effort`, `reward_drop`, with their sign; they sum, in
/// that order, to the reward, and the other version's term is 0. Every term of a reset is 0.
///
/// ## Starting state
/// A scenario (object, grasp type) is drawn uniformly from the configuration's; the object's
/// mass, size and friction are scaled by factors drawn from their ranges; the hand takes the
/// grasp type's calibrated pre-shape plus uniform noise (`reset_noise_scale`), one `mj_forward`,
/// no settling.
///
/// ## Episode end
/// Terminated when the object is dropped: after the lift's start it moved more than
/// `drop_distance_m` (3 cm) from its place in the palm. Truncated after 46 control steps, or when
/// the physics becomes unstable (`info.sim_unstable`).
///
/// ## Arguments
/// [`EnvConfig`], every field documented with its default.
///
/// ## Version history
/// - v1: reward v1 (the scale-free quality, a success bonus instead of the per-step hold); the
///   dynamics, spaces and observation are v0's.
/// - v0: first release (`reward = "v0"`).
pub struct GraspEnv {
    config: EnvConfig,
    scenarios: Vec<Scenario>,
    worlds: Vec<WorldSlot>,
    actions: ActionMap,
    protocol: Protocol,
    rng: ChaCha8Rng,
    current: usize,
    phase: Phase,
    solver: QualitySolver,
    hand_contacts: Vec<HandContact>,
    contacts: Vec<Contact>,
    obs: Vec<f32>,
    structure: Vec<ObsSlice>,
    prev_action: Vec<f32>,
    info: StepInfo,
    object_scales: [f64; 3],
    /// The env's own stages' time, when timing is on (the physics' is in each world's run).
    timing: Option<StageTimes>,
}

impl GraspEnv {
    /// An environment with the models of the configuration (the shipped ones by default).
    pub fn new(config: EnvConfig) -> Result<GraspEnv> {
        config.validate()?;
        let models = SynergyModels::load(config.static_model.as_deref(), config.dynamic_model.as_deref(), config.dynamic_temporal.as_deref())?;
        Self::with_models(config, models)
    }

    /// An environment with given models (shared between environments).
    pub fn with_models(config: EnvConfig, models: Arc<SynergyModels>) -> Result<GraspEnv> {
        config.validate()?;
        let mut pairs = config.scenarios()?;
        if config.grasp_types.is_empty() && config.grasp_type.is_none() {
            // the default types: the analysed ones that have demonstrations to learn from
            let fitted = |g: &str| {
                let id = taxonomy::grasp_by_name(g).expect("taxonomy name").feix_id;
                models.static_model.type_model(id).is_ok() && models.temporal.type_model(id).is_ok()
            };
            pairs.retain(|(_, g)| fitted(g));
        }
        if config.objects.is_empty() && config.object.is_none()
            && let Some(rec) = &models.recorded_pairs
        {
            // the default objects of a type: those the demonstrator holds it on (all that
            // afford it when there are none)
            let held: Vec<(&'static str, &'static str)> = pairs.iter().copied().filter(|(o, g)| rec.iter().any(|(ro, rg)| ro == o && rg == g)).collect();
            pairs.retain(|(o, g)| held.contains(&(o, g)) || !held.iter().any(|(_, hg)| hg == g));
        }
        if pairs.is_empty() {
            return Err(EnvError::InvalidValue {
                field: "grasp_types".into(),
                message: "none of the analysed grasp types on the objects chosen has demonstrations in the synergy models; name the grasp types".into(),
            });
        }
        let protocol = Protocol { frame_skip: config.frame_skip, ..Protocol::default() };
        let hand = HandSpec::default();
        let mut worlds: Vec<WorldSlot> = Vec::new();
        let mut scenarios = Vec::new();
        for (object, grasp) in pairs {
            let w = match worlds.iter().position(|s| s.world.object.name == object) {
                Some(w) => w,
                None => {
                    worlds.push(WorldSlot::new(World::new(&hand, object)?, protocol.clone())?);
                    worlds.len() - 1
                }
            };
            let keyframe = worlds[w].world.keyframe_of(grasp)?;
            scenarios.push(Scenario { world: w, grasp: taxonomy::grasp_by_name(grasp).expect("scenario names are checked"), keyframe });
        }
        let needed: Vec<usize> = scenarios.iter().map(|s| s.grasp.index).collect();
        let actions = ActionMap::new(&config, models, &needed)?;
        let dim = actions.dim();
        let mut structure = Vec::new();
        let mut start = 0;
        for (name, len) in [
            ("hand_qpos", HAND_JOINTS),
            ("hand_qvel", HAND_JOINTS),
            ("measured_forces", NUM_CHANNELS),
            ("target_forces", NUM_CHANNELS),
            ("object_pos", 3),
            ("object_quat", 4),
            ("object_linvel", 3),
            ("object_angvel", 3),
            ("phase", 1),
            ("grasp_type", NUM_GRASP_TYPES),
            ("previous_action", dim),
        ] {
            structure.push(ObsSlice { name, start, len });
            start += len;
        }
        Ok(GraspEnv {
            config,
            scenarios,
            worlds,
            actions,
            protocol,
            rng: ChaCha8Rng::seed_from_u64(rand::rng().random()),
            current: 0,
            phase: Phase::NeedsReset,
            solver: QualitySolver::new(),
            hand_contacts: Vec::with_capacity(256),
            contacts: Vec::with_capacity(256),
            obs: vec![0.0; start],
            structure,
            prev_action: vec![0.0; dim],
            info: StepInfo::empty(),
            object_scales: [1.0; 3],
            timing: None,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &EnvConfig {
        &self.config
    }

    /// Dimension of the action.
    pub fn action_dim(&self) -> usize {
        self.actions.dim()
    }

    /// Length of the observation.
    pub fn observation_dim(&self) -> usize {
        self.obs.len()
    }

    /// The observation's named slices, in order, covering it exactly.
    pub fn observation_structure(&self) -> &[ObsSlice] {
        &self.structure
    }

    /// Physics steps per control step.
    pub fn frame_skip(&self) -> usize {
        self.protocol.frame_skip
    }

    /// Control steps per episode (46).
    pub fn max_episode_steps(&self) -> usize {
        self.protocol.control_steps
    }

    /// The (object, grasp type) pairs reset draws from.
    pub fn scenarios(&self) -> Vec<(&'static str, &'static str)> {
        self.scenarios.iter().map(|s| (self.worlds[s.world].world.object.name, s.grasp.name)).collect()
    }

    /// The current scenario's world (model and data).
    pub fn world(&self) -> &World {
        &self.worlds[self.scenarios[self.current].world].world
    }

    /// Mutable access to the current scenario's world, for tests and tools (e.g. to inject a
    /// fault); a changed state takes effect at the next step.
    pub fn world_mut(&mut self) -> &mut World {
        &mut self.worlds[self.scenarios[self.current].world].world
    }

    /// The current episode's grasp type.
    pub fn grasp_type(&self) -> &'static taxonomy::GraspType {
        self.scenarios[self.current].grasp
    }

    /// The action map (decoders, priors).
    pub fn action_map(&self) -> &ActionMap {
        &self.actions
    }

    /// Control steps done in this episode.
    pub fn step_index(&self) -> usize {
        self.worlds[self.scenarios[self.current].world].run.step_index()
    }

    /// Starts (or stops) timing the stages of [`Self::step`] (decoder, force control, physics,
    /// contacts, epsilon, observation), summed over all scenarios from zero (for `synergrasp bench`).
    pub fn set_stage_timing(&mut self, on: bool) {
        for w in &mut self.worlds {
            w.run.set_timing(on);
        }
        self.timing = on.then(StageTimes::default);
    }

    /// The stages' time since [`Self::set_stage_timing`] (zero when it is off).
    pub fn stage_times(&self) -> StageTimes {
        self.worlds.iter().filter_map(|w| w.run.timing()).fold(self.timing.unwrap_or_default(), |a, b| a.add(&b))
    }

    /// The current observation.
    pub fn observation(&self) -> &[f32] {
        &self.obs
    }

    /// The info of the last reset or step.
    pub fn info(&self) -> &StepInfo {
        &self.info
    }

    /// The compiled MJCF of the current scenario's scene with its pre-shape as keyframe 0.
    pub fn scene_xml(&self) -> Result<String> {
        let s = &self.scenarios[self.current];
        self.worlds[s.world].world.scene_xml_for(s.grasp.name)
    }

    /// Starts an episode. With a seed the generator is re-seeded (Gymnasium's semantics); without,
    /// it continues (the first reset without a seed draws one from the operating system).
    pub fn reset(&mut self, seed: Option<u64>) -> Result<&[f32]> {
        if let Some(s) = seed {
            self.rng = ChaCha8Rng::seed_from_u64(s);
        }
        self.current = if self.scenarios.len() == 1 { 0 } else { self.rng.random_range(0..self.scenarios.len()) };
        let draw = |rng: &mut ChaCha8Rng, [lo, hi]: [f64; 2]| lo + (hi - lo) * rng.random::<f64>();
        let scales = [
            draw(&mut self.rng, self.config.mass_scale_range),
            draw(&mut self.rng, self.config.size_scale_range),
            draw(&mut self.rng, self.config.friction_scale_range),
        ];
        self.object_scales = scales;
        let s = self.scenarios[self.current].clone();
        let noise = self.config.reset_noise_scale;
        let slot = &mut self.worlds[s.world];
        slot.randomise(scales);
        let w = &mut slot.world;
        w.data.reset_keyframe(s.keyframe).expect("keyframe index checked at construction");
        w.keep_object_lowest(slot.lowest_z[s.keyframe], scales[1]);
        w.jitter_hand_pose(&slot.joints, noise, &mut self.rng);
        // only a larger object can start inside the hand; a nominal or smaller one starts as
        // calibrated (an IK-placed pad may start up to IK_PENETRATION_M inside, plus the noise)
        if scales[1] > 1.0 {
            w.open_out_of_object(&slot.joints, IK_PENETRATION_M, &mut slot.open_out);
        }
        w.data.forward();
        slot.run.restart(w, s.grasp);
        self.actions.reset();
        self.prev_action.iter_mut().for_each(|v| *v = 0.0);
        self.phase = Phase::Running;
        let targets = [0.0; NUM_CHANNELS];
        // the stage times are a step's: the reset's measurement is left out of them
        let timing = self.timing.take();
        self.measure(&targets, false, false);
        self.timing = timing;
        self.write_observation(&targets);
        Ok(&self.obs)
    }

    /// One control step (see the type's documentation). The action must have
    /// [`Self::action_dim`] finite values; an error changes nothing.
    pub fn step(&mut self, action: &[f32]) -> Result<Step> {
        match self.phase {
            Phase::NeedsReset => return Err(EnvError::NeedsReset { message: "step called before reset; call reset first".into() }),
            Phase::Ended => {
                return Err(EnvError::NeedsReset { message: "step called after the episode ended (terminated or truncated); call reset".into() });
            }
            Phase::Running => {}
        }
        check_action(action, self.actions.dim(), None)?;
        let s = &self.scenarios[self.current];
        let (gi, wi) = (s.grasp.index, s.world);
        let slot = &mut self.worlds[wi];
        let mut targets = [0.0; NUM_CHANNELS];
        let actions = &mut self.actions;
        timed(&mut self.timing, |t| &mut t.decode, || actions.decode(action, gi, slot.run.step_index(), &mut targets));
        slot.run.step(&mut slot.world, &targets);
        let unstable = unstable(&slot.world);
        for (p, &a) in self.prev_action.iter_mut().zip(action) {
            *p = a.clamp(-1.0, 1.0);
        }
        let slot = &self.worlds[wi];
        let dropped = !unstable && slot.run.lifting() && slot.run.current_displacement() > self.config.drop_distance_m;
        let done = slot.run.is_done();
        self.measure(&targets, dropped, unstable);
        let start = self.timing.is_some().then(std::time::Instant::now);
        self.write_observation(&targets);
        if let (Some(t), Some(start)) = (&mut self.timing, start) {
            t.observation += start.elapsed();
            t.control_steps += 1;
        }
        self.phase = if dropped || done || unstable { Phase::Ended } else { Phase::Running };
        Ok(Step { reward: self.info.reward(), terminated: dropped, truncated: !dropped && (done || unstable) })
    }

    /// Contacts, quality, success and the reward terms into `self.info`.
    fn measure(&mut self, targets: &[f64; NUM_CHANNELS], dropped: bool, unstable: bool) {
        let s = &self.scenarios[self.current];
        let slot = &self.worlds[s.world];
        let w = &slot.world;
        let f_max = self.actions.max_force_n();
        let (mut epsilon, mut epsilon_unit, mut quality) = (0.0, 0.0, 0.0);
        self.hand_contacts.clear();
        if !unstable {
            let (hand_contacts, contacts) = (&mut self.hand_contacts, &mut self.contacts);
            timed(&mut self.timing, |t| &mut t.contacts, || {
                object_contacts(&w.data, w.ids.object_body, &w.ids.hand_bodies, hand_contacts);
                contacts.clear();
                for h in hand_contacts.iter() {
                    let c = h.contact;
                    contacts.push(Contact { force: c.force / f_max, ..c });
                }
            });
            let mut params = w.quality_params();
            params.friction *= self.object_scales[2];
            params.torque_scale /= self.object_scales[1];
            // a degenerate contact (zero normal) cannot occur in MuJoCo's output; treat an error as no closure
            let (solver, contacts) = (&mut self.solver, &self.contacts);
            (epsilon, epsilon_unit) = timed(&mut self.timing, |t| &mut t.epsilon, || {
                let epsilon = solver.epsilon(contacts, &params).unwrap_or(0.0);
                let unit = if epsilon > 0.0 { solver.epsilon_unit(contacts, &params).unwrap_or(0.0) } else { 0.0 };
                (epsilon, unit)
            });
            quality = synergrasp_quality::relative_to_peak(epsilon, &self.contacts);
        }
        let run = &slot.run;
        let step = run.step_index();
        let t = step as f64 / self.protocol.control_steps as f64;
        let held_now = run.lifting() && run.current_displacement() < self.protocol.hold_tolerance_m && !dropped && !unstable;
        let c = &self.config;
        let info = &mut self.info;
        info.object = w.object.name;
        info.grasp_type = s.grasp.name;
        info.step = step;
        info.epsilon = epsilon;
        info.epsilon_unit = epsilon_unit;
        info.quality = quality;
        info.force_closure = epsilon > 0.0;
        info.is_success = !unstable && !dropped && run.held(w);
        info.dropped = dropped;
        info.sim_unstable = unstable;
        info.num_contacts = self.hand_contacts.len();
        info.displacement_m = run.current_displacement();
        // as in the observation: a non-finite reading (unstable physics) is reported as 0
        info.measured_forces = w.touch().map(|v| if v.is_finite() { v } else { 0.0 });
        info.target_forces = *targets;
        info.object_scales = self.object_scales;
        info.reward_quality = 0.0;
        info.reward_epsilon = 0.0;
        info.reward_hold = 0.0;
        info.reward_effort = 0.0;
        info.reward_drop = 0.0;
        if step > 0 {
            // the formulas and their reasons: the type's "Rewards" section
            match c.reward {
                RewardVersion::V1 => {
                    // while lifting, only a grasp that holds has its quality paid
                    let counts = !run.lifting() || held_now;
                    info.reward_quality = if counts { c.quality_weight * t * quality } else { 0.0 };
                    info.reward_hold = if info.is_success && run.is_done() { c.success_weight } else { 0.0 };
                }
                RewardVersion::V0 => {
                    info.reward_epsilon = c.epsilon_weight * t * epsilon;
                    info.reward_hold = if held_now { c.hold_weight } else { 0.0 };
                }
            }
            info.reward_effort = -c.effort_weight * targets.iter().sum::<f64>() / (NUM_CHANNELS as f64 * f_max);
            info.reward_drop = if dropped { -c.drop_weight } else { 0.0 };
        }
    }

    fn write_observation(&mut self, targets: &[f64; NUM_CHANNELS]) {
        let s = &self.scenarios[self.current];
        let slot = &self.worlds[s.world];
        let w = &slot.world;
        let d = &w.data;
        let f_max = self.actions.max_force_n();
        let o = &mut self.obs;
        let mut i = 0;
        let mut put = |v: f64| {
            o[i] = if v.is_finite() { v as f32 } else { 0.0 };
            i += 1;
        };
        let (qpos, qvel) = (d.qpos(), d.qvel());
        for j in &slot.joints {
            put(qpos[j.qpos]);
        }
        for j in &slot.joints {
            put(qvel[j.dof]);
        }
        let touch = w.touch();
        for c in 0..NUM_CHANNELS {
            put(touch[c] / f_max);
        }
        for c in 0..NUM_CHANNELS {
            put(targets[c] / f_max);
        }
        let r = d.xmat()[w.ids.palm_body];
        let to_palm = |v: [f64; 3]| [r[0] * v[0] + r[3] * v[1] + r[6] * v[2], r[1] * v[0] + r[4] * v[1] + r[7] * v[2], r[2] * v[0] + r[5] * v[1] + r[8] * v[2]];
        for v in w.object_in_palm() {
            put(v);
        }
        let qp = d.xquat()[w.ids.palm_body];
        let qo = d.xquat()[w.ids.object_body];
        for v in quat_mul([qp[0], -qp[1], -qp[2], -qp[3]], qo) {
            put(v);
        }
        let dof = slot.object_dof;
        let lin = [qvel[dof], qvel[dof + 1], qvel[dof + 2]];
        for v in to_palm(lin) {
            put(v);
        }
        // a free joint's angular velocity is in the body's local frame: to world, then to the palm
        let ro = d.xmat()[w.ids.object_body];
        let wl = [qvel[dof + 3], qvel[dof + 4], qvel[dof + 5]];
        let ww = [ro[0] * wl[0] + ro[1] * wl[1] + ro[2] * wl[2], ro[3] * wl[0] + ro[4] * wl[1] + ro[5] * wl[2], ro[6] * wl[0] + ro[7] * wl[1] + ro[8] * wl[2]];
        for v in to_palm(ww) {
            put(v);
        }
        put(slot.run.step_index() as f64 / self.protocol.control_steps as f64);
        for g in GRASP_TYPES.iter() {
            put(if g.index == s.grasp.index { 1.0 } else { 0.0 });
        }
        for &a in &self.prev_action {
            put(a as f64);
        }
        debug_assert_eq!(i, o.len());
    }
}

/// Checks an action's length and values.
pub(crate) fn check_action(action: &[f32], dim: usize, batch_index: Option<usize>) -> Result<()> {
    let what = || batch_index.map_or("action".to_string(), |i| format!("actions[{i}]"));
    if action.len() != dim {
        return Err(EnvError::InvalidAction { message: format!("{} has {} values; this environment's action space has {dim}", what(), action.len()) });
    }
    if let Some(j) = action.iter().position(|v| !v.is_finite()) {
        return Err(EnvError::InvalidAction { message: format!("{}[{j}] is {}; actions must be finite (they are clipped to [-1, 1])", what(), action[j]) });
    }
    Ok(())
}

fn unstable(w: &World) -> bool {
    let d = &w.data;
    d.ffi().warning.iter().any(|x| x.number > 0) || d.qpos().iter().any(|v| !v.is_finite()) || d.qvel().iter().any(|v| !v.is_finite())
}

fn quat_mul(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

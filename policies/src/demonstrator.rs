//! The scripted, human-like demonstrator: one grasp of one object, acting on the 18 raw force
//! targets (N) through the episode protocol ([`GraspRun`]: 46 control steps from the pre-shape,
//! the mount lifting 10 cm in the last third), recorded from the **touch sensors**.
//!
//! # The strategy
//!
//! Per channel c that the grasp type loads (taxonomy `channels`; the others get 0 N), the target
//! at the end of control step i (i = 0..45) is
//!
//! ```text
//! target_c(i) = P_c * mj((i + 1 - onset_c) / rise_c) * (1 + b * ss((i + 1 - lift) / (46 - lift)))
//! ```
//!
//! with mj(x) = 10x^3 - 15x^4 + 6x^5 the minimum-jerk profile and ss the smoothstep, both clamped
//! to 0..1 outside 0..1, `lift` the protocol's first lift step (31) and b the grip force increase
//! during the lift (humans couple grip force to load force).
//!
//! * **Onsets** are staggered by digit, thumb and index first: thumb and index in 0..0.75 steps,
//!   middle 0.5..1.75, ring 1..2.5, little 1.25..3, palm 1..3 ([`DIGIT_ONSET`]: the little
//!   finger up to 120 ms after the thumb); within a digit the middle phalanx starts 0..1.5
//!   steps and the proximal one 0.5..2.5 steps after the distal one. All onsets and rise times
//!   are divided by a speed factor. Wider windows let the first digits push a light ball or disk
//!   out of the hand before the last ones arrive (`docs/decisions/demonstrator.md`).
//! * **Plateau** P_c = min(L * w_c, `max_target_n`) with per-channel weights w_c = digit factor x
//!   channel factor (each drawn around 1) and the level
//!   `L = max(floor, margin * F_gfo / n)`: F_gfo is the smallest sum of normal
//!   forces that holds the object's weight within its friction cones ([`optimal_forces`] on the
//!   hand's contacts with the object), `n` the number of loaded channels, `margin` a human
//!   grip-to-load safety margin drawn in 1.5..3. The optimisation runs after every step from
//!   first contact (the object touches two parts of the hand: digits or palm) until it is
//!   feasible with `margin * F_gfo / n <= gfo_cap_n` (a larger optimum means nearly degenerate
//!   contacts, not yet a grasp), up to step `plan_step_max` (then L is the floor); the plateau then moves from the floor
//!   level to L over `replan_steps` (smoothstep). The floor (drawn per demonstration, 4..8 N)
//!   keeps a light object squeezed (the choice's figures: `docs/decisions/demonstrator.md`).
//! * **Timing**: rise times are drawn per digit (the phalanges of a digit move together) with
//!   a small per-channel factor.
//! * **Object and pose variation**: the object's mass (with its inertia), its size (about its
//!   origin, its lowest point kept on its support, the mass growing with the cube) and its
//!   friction are scaled by factors drawn per demonstration ([`ObjectNominal::apply`], as the
//!   environment's randomisation does); the model is copied, changed and swapped into the
//!   world's data for the demonstration and swapped back afterwards. The hand starts from its
//!   calibrated pre-shape with the environment's reset noise ([`World::jitter_hand_pose`]:
//!   joints +-0.01 rad, the hand +-1 mm). The size varies by 2 % at most: the pre-shapes are
//!   placed 2 mm from the nominal object (`docs/decisions/demonstrator.md`).
//!
//! Everything is drawn from a ChaCha8 generator seeded with the demonstration's seed: the same
//! (world, grasp, seed, config) gives the same demonstration, bit for bit.

use std::sync::Arc;

use mujoco_rs::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use synergrasp_env::World;
use synergrasp_env::randomise::ObjectNominal;
use synergrasp_env::episode::{GraspRun, Protocol};
use synergrasp_env::contacts::{HandContact, object_contacts, touch_channels};
use synergrasp_env::world::find_grasp;
use synergrasp_quality::Contact;
use synergrasp_quality::gfo::{optimal_forces, weight_wrench};
use synergrasp_synergies::{CHANNELS, NUM_CHANNELS};

use crate::error::{PolicyError, Result};

/// The demonstrator's ranges. Every `(lo, hi)` pair is a uniform draw per demonstration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DemoConfig {
    /// Grip-to-load safety margin on the grasp-force optimum (default 1.5..3, human ratios).
    pub margin: (f64, f64),
    /// Floor of the per-channel force level, N (default 4..8; chosen by measurement, see the
    /// module docs).
    pub floor_n: (f64, f64),
    /// Largest target of a channel, N (default 16).
    pub max_target_n: f64,
    /// Speed factor: onsets and rise times are divided by it (default 0.8..1.3).
    pub speed: (f64, f64),
    /// Onset window per digit (thumb, index, middle, ring, little, palm), control steps at
    /// speed 1 (default [`DIGIT_ONSET`]).
    pub digit_onset: [(f64, f64); 6],
    /// Rise time of a channel from onset to plateau at speed 1, control steps (default 10..16).
    pub rise_steps: (f64, f64),
    /// Per-digit force factor (default 0.75..1.25).
    pub digit_factor: (f64, f64),
    /// Per-channel force factor on top of the digit's (default 0.9..1.1).
    pub channel_factor: (f64, f64),
    /// Per-channel rise time factor on top of the digit's (default 0.9..1.1): the phalanges of
    /// a digit move together, as the tendons and the hand's coupling make them.
    pub channel_rise_factor: (f64, f64),
    /// Largest level an optimum may set, N (default 12): an optimum above it is taken for
    /// nearly degenerate contacts (a pinch that meets the proximal thumb phalanx first can need
    /// thousands of newtons), and the search goes on at the next step.
    pub gfo_cap_n: f64,
    /// Relative grip force increase during the lift (default 0..0.25).
    pub lift_boost: (f64, f64),
    /// Object mass factor (default 0.8..1.25).
    pub mass_scale: (f64, f64),
    /// Object friction factor (default 0.85..1.15).
    pub friction_scale: (f64, f64),
    /// Object size factor (default 0.98..1.02): the object grows about its origin, its lowest
    /// point stays on its support, and its mass grows with the cube (on top of `mass_scale`),
    /// as the environment's `size_scale_range` does. The pre-shapes are placed for the nominal
    /// size, 2 mm from it: a few per cent more and the fingers start inside the object.
    pub size_scale: (f64, f64),
    /// Noise on the starting hand pose (default 0.01, the environment's `reset_noise_scale`):
    /// each hand joint +-0.01 rad (the palm pads +-1 mm), the hand +-1 mm per axis
    /// ([`World::jitter_hand_pose`]).
    pub pose_noise: f64,
    /// The grasp-force optimisation runs after every step from first contact until it is
    /// feasible, up to this control step (default 12); the plateau then moves to the new level
    /// over `replan_steps`.
    pub plan_step_max: usize,
    /// Steps over which the plateau moves from the floor level to the planned level (smoothstep,
    /// default 6).
    pub replan_steps: f64,
    /// Record each control step's touch readings as their mean over its physics steps (a light
    /// box filter against the 0.05-0.4 N chatter of the sensors) instead of the reading at its
    /// end (default true). The physics is the same either way: the episode runs the protocol's
    /// physics steps with the same targets and the same lift.
    pub record_step_mean: bool,
}

impl Default for DemoConfig {
    fn default() -> Self {
        DemoConfig {
            margin: (1.5, 3.0),
            floor_n: (4.0, 8.0),
            max_target_n: 16.0,
            speed: (0.8, 1.3),
            digit_onset: DIGIT_ONSET,
            rise_steps: (10.0, 16.0),
            digit_factor: (0.75, 1.25),
            channel_factor: (0.9, 1.1),
            channel_rise_factor: (0.9, 1.1),
            gfo_cap_n: 12.0,
            lift_boost: (0.0, 0.25),
            mass_scale: (0.8, 1.25),
            friction_scale: (0.85, 1.15),
            size_scale: (0.98, 1.02),
            pose_noise: 0.01,
            plan_step_max: 12,
            replan_steps: 6.0,
            record_step_mean: true,
        }
    }
}

/// Segment of each channel within its digit: 0 distal, 1 middle, 2 proximal (palm pads: 0).
pub const CHANNEL_SEGMENT: [usize; NUM_CHANNELS] = [0, 2, 0, 1, 2, 0, 1, 2, 0, 1, 2, 0, 1, 2, 0, 0, 0, 0];

/// Onset window per digit (thumb, index, middle, ring, little, palm), control steps at speed 1.
pub const DIGIT_ONSET: [(f64, f64); 6] = [(0.0, 0.75), (0.0, 0.75), (0.5, 1.75), (1.0, 2.5), (1.25, 3.0), (1.0, 3.0)];

/// The parameters drawn for one demonstration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DemoParams {
    /// Onset of each channel, control steps.
    pub onset: [f64; NUM_CHANNELS],
    /// Rise time of each channel, control steps.
    pub rise: [f64; NUM_CHANNELS],
    /// Force weight of each channel (0 for channels the grasp type does not load).
    pub weight: [f64; NUM_CHANNELS],
    /// Safety margin.
    pub margin: f64,
    /// Floor of the force level, N.
    pub floor_n: f64,
    /// Grip force increase during the lift.
    pub lift_boost: f64,
    /// Object mass factor.
    pub mass_scale: f64,
    /// Object friction factor.
    pub friction_scale: f64,
    /// Object size factor.
    pub size_scale: f64,
}

impl DemoParams {
    /// Draws the parameters of a demonstration of `grasp` (a taxonomy name) for a seed.
    pub fn draw(grasp: &str, seed: u64, cfg: &DemoConfig) -> Result<DemoParams> {
        let g = find_grasp(grasp)?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut u = |r: (f64, f64)| if r.1 > r.0 { rng.random_range(r.0..r.1) } else { r.0 };
        let speed = u(cfg.speed);
        let margin = u(cfg.margin);
        let floor_n = u(cfg.floor_n);
        let lift_boost = u(cfg.lift_boost);
        let mass_scale = u(cfg.mass_scale);
        let friction_scale = u(cfg.friction_scale);
        let digit_onset: [f64; 6] = std::array::from_fn(|d| u(cfg.digit_onset[d]));
        let digit_factor: [f64; 6] = std::array::from_fn(|_| u(cfg.digit_factor));
        let digit_rise: [f64; 6] = std::array::from_fn(|_| u(cfg.rise_steps));
        let mut onset = [0.0; NUM_CHANNELS];
        let mut rise = [0.0; NUM_CHANNELS];
        let mut weight = [0.0; NUM_CHANNELS];
        for c in 0..NUM_CHANNELS {
            // every channel draws, loaded or not, so that the draws do not depend on the set
            let seg = match CHANNEL_SEGMENT[c] {
                0 => 0.0,
                1 => u((0.0, 1.5)),
                _ => u((0.5, 2.5)),
            };
            // the channel's hand region, `Region` order: thumb .. little, palm
            let digit = CHANNELS[c].region as usize;
            let r = digit_rise[digit] * u(cfg.channel_rise_factor);
            let w = u(cfg.channel_factor);
            onset[c] = (digit_onset[digit] + seg) / speed;
            rise[c] = r / speed;
            weight[c] = if g.channels.contains(c) { digit_factor[digit] * w } else { 0.0 };
        }
        // drawn last, so that the draws before it are those of a recording without size variation
        let size_scale = u(cfg.size_scale);
        Ok(DemoParams { onset, rise, weight, margin, floor_n, lift_boost, mass_scale, friction_scale, size_scale })
    }
}

/// One recorded demonstration.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Demonstration {
    /// Object name.
    pub object: String,
    /// Grasp type name.
    pub grasp: String,
    /// The seed.
    pub seed: u64,
    /// The parameters drawn.
    pub params: DemoParams,
    /// Touch readings of each of the 46 control steps (their mean over the step, or the reading
    /// at its end: `DemoConfig::record_step_mean`), N: the recording.
    pub forces_n: Vec<[f64; NUM_CHANNELS]>,
    /// The targets commanded during each step, N.
    pub targets_n: Vec<[f64; NUM_CHANNELS]>,
    /// Whether the object was held through the lift ([`GraspRun::held`]) with stable physics
    /// (no MuJoCo warning).
    pub held: bool,
    /// Whether the physics stayed stable: MuJoCo raised no warning (on an unstable state it
    /// warns and resets the state, so the rest of the recording is not the grasp).
    pub stable: bool,
    /// Largest displacement of the object in the palm after the lift's start, m.
    pub displacement_m: f64,
    /// The step after which the plateau was planned (the grasp-force optimisation found a
    /// solution, or `plan_step_max`).
    pub plan_step: usize,
    /// The grasp-force optimum F_gfo at that step (sum of normal forces, N), if it was feasible.
    pub gfo_total_n: Option<f64>,
    /// The force level L, N.
    pub level_n: f64,
    /// The object mass used (kg) and friction.
    pub mass_kg: f64,
    /// The object friction used.
    pub friction: f64,
    /// The final contacts of the hand on the object, in the object frame (position m, inward
    /// unit normal, normal force N).
    pub final_contacts: Vec<Contact>,
    /// Per final contact, the force channel whose touch sensor counts it ([`touch_channels`]),
    /// `None` outside every sensor zone.
    pub final_contact_channels: Vec<Option<u8>>,
    /// Wall time of the physics, seconds of simulation (46 x frame_skip x timestep).
    pub duration_s: f64,
}

fn min_jerk(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    x * x * x * (10.0 + x * (-15.0 + 6.0 * x))
}

fn smoothstep(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// The targets of step `i` (N) for plateaus `plateau`.
fn targets_at(i: usize, p: &DemoParams, plateau: &[f64; NUM_CHANNELS], protocol: &Protocol) -> [f64; NUM_CHANNELS] {
    let t = (i + 1) as f64;
    let lift = protocol.lift_from_step as f64;
    let boost = 1.0 + p.lift_boost * smoothstep((t - lift) / (protocol.control_steps as f64 - lift).max(1.0));
    std::array::from_fn(|c| plateau[c] * min_jerk((t - p.onset[c]) / p.rise[c]) * boost)
}

/// The demonstrator's strategy for one episode, step by step: the targets of each control step,
/// and after each step the grasp-force planning from the hand's contacts (see the module docs).
/// [`demonstrate`] runs it; [`crate::Demonstrator`] runs it as a policy in the raw action space.
pub struct DemoStrategy {
    p: DemoParams,
    cfg: DemoConfig,
    protocol: Protocol,
    mass: f64,
    friction: f64,
    hand_bodies: Vec<usize>,
    geom_digit: Vec<(usize, usize)>,
    n_loaded: usize,
    level: f64,
    floor_plateau: [f64; NUM_CHANNELS],
    planned_plateau: [f64; NUM_CHANNELS],
    planned: Option<usize>,
    gfo_total_n: Option<f64>,
    touched: Option<usize>,
    contacts: Vec<HandContact>,
}

impl DemoStrategy {
    /// The strategy of a demonstration with parameters `p` on `world`'s object of mass `mass`
    /// (kg) and friction `friction`.
    pub fn new(world: &World, p: DemoParams, cfg: &DemoConfig, protocol: &Protocol, mass: f64, friction: f64) -> DemoStrategy {
        let (hand_bodies, geom_digit) = hand_layout(world);
        let n_loaded = p.weight.iter().filter(|&&w| w > 0.0).count().max(1);
        let level = p.floor_n;
        let plateau = Self::plateau_of(&p, cfg, level);
        DemoStrategy {
            p,
            cfg: cfg.clone(),
            protocol: protocol.clone(),
            mass,
            friction,
            hand_bodies,
            geom_digit,
            n_loaded,
            level,
            floor_plateau: plateau,
            planned_plateau: plateau,
            planned: None,
            gfo_total_n: None,
            touched: None,
            contacts: Vec::new(),
        }
    }

    fn plateau_of(p: &DemoParams, cfg: &DemoConfig, level: f64) -> [f64; NUM_CHANNELS] {
        std::array::from_fn(|c| (level * p.weight[c]).min(cfg.max_target_n))
    }

    /// The targets (N) of control step `i`.
    pub fn targets(&self, i: usize) -> [f64; NUM_CHANNELS] {
        let blend = self.planned.map_or(0.0, |s| smoothstep((i + 1 - s) as f64 / self.cfg.replan_steps));
        let plateau: [f64; NUM_CHANNELS] = std::array::from_fn(|c| self.floor_plateau[c] + blend * (self.planned_plateau[c] - self.floor_plateau[c]));
        targets_at(i, &self.p, &plateau, &self.protocol)
    }

    /// After control step `i`: from first contact on, plans the force level by the grasp-force
    /// optimisation on the hand's contacts, until it is feasible (or `plan_step_max`).
    pub fn observe(&mut self, i: usize, world: &World) {
        if self.planned.is_some() {
            return;
        }
        let (p, cfg) = (&self.p, &self.cfg);
        object_contacts(&world.data, world.ids.object_body, &self.hand_bodies, &mut self.contacts);
        let mut digits = [false; 6];
        for h in &self.contacts {
            if let Some(&(_, d)) = self.geom_digit.iter().find(|(g, _)| *g == h.hand_geom) {
                digits[d] = true;
            }
        }
        if self.touched.is_none() && digits.iter().filter(|&&d| d).count() >= 2 {
            self.touched = Some(i + 1);
        }
        if self.touched.is_some() {
            let com = world.data.xipos()[world.ids.object_body];
            let g = world.data.model().opt().gravity;
            let ext = weight_wrench(self.mass, com, com, g);
            let cs: Vec<Contact> = self.contacts.iter().map(|h| Contact { force: 1.0, ..h.contact }).collect();
            // a solution above the cap means nearly degenerate contacts, not yet a grasp
            if let Ok(sol) = optimal_forces(&cs, self.friction, com, ext)
                && p.margin * sol.total_normal / self.n_loaded as f64 <= cfg.gfo_cap_n
            {
                self.planned = Some(i + 1);
                self.gfo_total_n = Some(sol.total_normal);
                self.level = self.level.max(p.margin * sol.total_normal / self.n_loaded as f64);
                self.planned_plateau = Self::plateau_of(p, cfg, self.level);
            }
        }
        if self.planned.is_none() && i + 1 >= cfg.plan_step_max {
            self.planned = Some(i + 1);
        }
    }
}

/// The hand's bodies and the digit (0..4, palm 5) of each hand geom, from the world's ids.
fn hand_layout(world: &World) -> (Vec<usize>, Vec<(usize, usize)>) {
    let gb = world.data.model().geom_bodyid();
    let mut bodies = Vec::new();
    let mut geom_digit = Vec::new();
    let groups = world.ids.digit_geoms.iter().chain(std::iter::once(&world.ids.palm_geoms));
    for (d, geoms) in groups.enumerate() {
        for &g in geoms {
            let b = gb[g] as usize;
            if !bodies.contains(&b) {
                bodies.push(b);
            }
            geom_digit.push((g, d));
        }
    }
    (bodies, geom_digit)
}

/// A copy of the world's model with the object's mass (and inertia), size and friction scaled.
fn perturbed_model(world: &World, p: &DemoParams) -> MjModel {
    let mut m = world.data.model().clone();
    ObjectNominal::of(world).apply(&mut m, world.ids.object_body, [p.mass_scale, p.size_scale, p.friction_scale]);
    m
}

/// Records one demonstration of `grasp` on the world's object for a seed, with the default
/// episode protocol. The world's model is restored afterwards (its data is left in the final
/// state of the episode).
pub fn demonstrate(world: &mut World, grasp: &str, seed: u64, cfg: &DemoConfig) -> Result<Demonstration> {
    demonstrate_with(world, grasp, seed, cfg, Protocol::default())
}

/// [`demonstrate`] with a given protocol.
pub fn demonstrate_with(world: &mut World, grasp: &str, seed: u64, cfg: &DemoConfig, protocol: Protocol) -> Result<Demonstration> {
    check_config(cfg)?;
    world.keyframe_of(grasp)?;
    let p = DemoParams::draw(grasp, seed, cfg)?;
    let base_mass = world.data.model().body_mass()[world.ids.object_body];
    let base_friction = world.object.friction;
    // the object's lowest point at its nominal size, which a scaled object keeps
    world.reset_to(grasp)?;
    world.data.forward();
    let lowest = world.object_lowest_z();
    let changed = p.mass_scale != 1.0 || p.friction_scale != 1.0 || p.size_scale != 1.0;
    let original = changed.then(|| world.data.swap_model(Arc::new(perturbed_model(world, &p))));
    let out = run_episode(world, grasp, seed, cfg, protocol, p, base_mass, base_friction, lowest);
    if let Some(m) = original {
        world.data.swap_model(m);
    }
    out
}

#[allow(clippy::too_many_arguments)]
fn run_episode(
    world: &mut World,
    grasp: &str,
    seed: u64,
    cfg: &DemoConfig,
    protocol: Protocol,
    p: DemoParams,
    base_mass: f64,
    base_friction: f64,
    lowest: f64,
) -> Result<Demonstration> {
    let mass = base_mass * p.mass_scale * p.size_scale.powi(3);
    let size_scale = p.size_scale;
    let friction = base_friction * p.friction_scale;
    let mut strategy = DemoStrategy::new(world, p, cfg, &protocol, mass, friction);
    // The same physics as `protocol`, run one physics step per call so that the touch readings
    // can be averaged over each control step (see `DemoConfig::record_step_mean`).
    let fs = protocol.frame_skip.max(1);
    let fine = Protocol {
        control_steps: protocol.control_steps * fs,
        frame_skip: 1,
        lift_from_step: protocol.lift_from_step * fs,
        ..protocol.clone()
    };
    // the pre-shape, the object grown or shrunk on its support, the hand's pose jittered (a
    // stream of the seed's generator of its own, so that the parameters' draws stay as they are)
    world.reset_to(grasp)?;
    world.keep_object_lowest(lowest, size_scale);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(1);
    world.jitter_hand_pose(&world.hand_joints(), cfg.pose_noise, &mut rng);
    world.data.forward();
    let mut run = GraspRun::from_here(world, find_grasp(grasp)?, if cfg.record_step_mean { fine } else { protocol.clone() });
    let dt = world.data.model().opt().timestep;
    let steps = protocol.control_steps;
    let mut forces_n = Vec::with_capacity(steps);
    let mut targets_n = Vec::with_capacity(steps);
    for i in 0..steps {
        let targets = strategy.targets(i);
        let touch = if cfg.record_step_mean {
            let mut sum = [0.0; NUM_CHANNELS];
            for _ in 0..fs {
                let t = run.step(world, &targets);
                for c in 0..NUM_CHANNELS {
                    sum[c] += t[c] / fs as f64;
                }
            }
            sum
        } else {
            run.step(world, &targets)
        };
        forces_n.push(touch);
        targets_n.push(targets);
        strategy.observe(i, world);
    }
    let DemoStrategy { p, planned, gfo_total_n, level, hand_bodies, mut contacts, .. } = strategy;
    // A demonstration in which MuJoCo raised a warning (unstable physics: it then resets the
    // state, and the rest of the recording is not the grasp) is not kept, whatever the object
    // did after.
    let stable = world.data.ffi().warning.iter().all(|w| w.number == 0);
    let held = stable && run.held(world);
    object_contacts(&world.data, world.ids.object_body, &hand_bodies, &mut contacts);
    let o = world.data.xpos()[world.ids.object_body];
    let r = world.data.xmat()[world.ids.object_body];
    let to_obj = |v: [f64; 3]| [r[0] * v[0] + r[3] * v[1] + r[6] * v[2], r[1] * v[0] + r[4] * v[1] + r[7] * v[2], r[2] * v[0] + r[5] * v[1] + r[8] * v[2]];
    let final_contact_channels = touch_channels(&world.data, &world.ids, &contacts);
    let final_contacts = contacts
        .iter()
        .map(|h| {
            let q = h.contact.position;
            Contact { position: to_obj([q[0] - o[0], q[1] - o[1], q[2] - o[2]]), normal: to_obj(h.contact.normal), force: h.contact.force }
        })
        .collect();
    Ok(Demonstration {
        object: world.object.name.into(),
        grasp: grasp.into(),
        seed,
        params: p,
        forces_n,
        targets_n,
        held,
        stable,
        displacement_m: run.displacement(),
        plan_step: planned.unwrap_or(steps),
        gfo_total_n,
        level_n: level,
        mass_kg: mass,
        friction,
        final_contacts,
        final_contact_channels,
        duration_s: (steps * protocol.frame_skip) as f64 * dt,
    })
}

/// How far recorded force patterns (control steps x channels, N) spread: the RMS distance of
/// their values from their mean pattern, N (infinite for fewer than two). The calibration ranks
/// palm offsets by it (`synergrasp calibrate`): a place where the same phalanges touch from one
/// demonstration to the next spreads little.
pub fn force_spread(patterns: &[Vec<[f64; NUM_CHANNELS]>]) -> f64 {
    let n = patterns.len();
    if n < 2 {
        return f64::INFINITY;
    }
    let steps = patterns[0].len();
    let mut mean = vec![[0.0; NUM_CHANNELS]; steps];
    for p in patterns {
        for (m, row) in mean.iter_mut().zip(p) {
            for (mc, v) in m.iter_mut().zip(row) {
                *mc += v / n as f64;
            }
        }
    }
    let ss: f64 = patterns.iter().flat_map(|p| p.iter().zip(&mean).flat_map(|(row, m)| row.iter().zip(m).map(|(v, mc)| (v - mc).powi(2)))).sum();
    (ss / (n * steps * NUM_CHANNELS) as f64).sqrt()
}

fn check_config(cfg: &DemoConfig) -> Result<()> {
    let ranges = [
        ("margin", cfg.margin, 0.0),
        ("floor_n", cfg.floor_n, 0.0),
        ("speed", cfg.speed, 1e-3),
        ("rise_steps", cfg.rise_steps, 1e-3),
        ("digit_factor", cfg.digit_factor, 0.0),
        ("channel_factor", cfg.channel_factor, 0.0),
        ("channel_rise_factor", cfg.channel_rise_factor, 1e-3),
        ("lift_boost", cfg.lift_boost, -1.0),
        ("mass_scale", cfg.mass_scale, 1e-3),
        ("friction_scale", cfg.friction_scale, 0.0),
        ("size_scale", cfg.size_scale, 1e-3),
    ];
    let onsets = cfg.digit_onset.iter().enumerate().map(|(d, &r)| (format!("digit_onset[{d}]"), r, 0.0));
    for (name, (lo, hi), min) in ranges.into_iter().map(|(n, r, m)| (n.to_string(), r, m)).chain(onsets) {
        if !(lo.is_finite() && hi.is_finite() && lo >= min && hi >= lo) {
            return Err(PolicyError::InvalidValue {
                field: format!("DemoConfig.{name}"),
                message: format!("must be a finite range lo..hi with {min} <= lo <= hi, got {lo}..{hi}"),
            });
        }
    }
    if !(cfg.gfo_cap_n.is_finite() && cfg.gfo_cap_n >= 0.0 && cfg.replan_steps.is_finite() && cfg.replan_steps > 0.0) {
        return Err(PolicyError::InvalidValue { field: "DemoConfig.gfo_cap_n/replan_steps".into(), message: format!("must be >= 0 and > 0, got {} and {}", cfg.gfo_cap_n, cfg.replan_steps) });
    }
    if !(cfg.pose_noise.is_finite() && (0.0..=0.2).contains(&cfg.pose_noise)) {
        return Err(PolicyError::InvalidValue { field: "DemoConfig.pose_noise".into(), message: format!("must be in 0..0.2 (rad; 0.1 x it in m), got {}", cfg.pose_noise) });
    }
    if !(cfg.max_target_n.is_finite() && cfg.max_target_n > 0.0) {
        return Err(PolicyError::InvalidValue { field: "DemoConfig.max_target_n".into(), message: format!("must be > 0, got {}", cfg.max_target_n) });
    }
    Ok(())
}

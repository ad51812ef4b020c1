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
//! target_c(i) = P_c * mj((i + 1 - onset_c) / rise_c)
//! ```
//!
//! with mj(x) = 10x^3 - 15x^4 + 6x^5 the minimum-jerk profile, clamped to 0..1 outside 0..1.
//!
//! * **The grip follows the load and the friction** (Johansson and Westling's precision-grip
//!   studies: the grip is set by the load and the friction at the skin with a safety margin over
//!   the slip limit, and raised when the object slips). The plateaus share one total grip force G, the sum of the normal forces:
//!   P_c = min(G s_c, `max_target_n`) over the channels the grip is shared by.
//!   - **Closing**: until the grip is planned each loaded channel is commanded `closing_n`
//!     times its force factor, what brings a force-controlled digit onto the object.
//!   - **Planned grip**: from first contact (the object touches two parts of the hand: digits or
//!     palm) the grasp-force optimisation runs after every step on the hand's actual contacts
//!     ([`optimal_forces`]: the smallest sum of normal forces F_min that holds the actual mass
//!     under gravity plus the lift's peak acceleration, [`Protocol::lift_peak_acceleration`],
//!     within the actual friction cones), until it is feasible with `margin * F_min / n` at
//!     most `gfo_cap_n` (n the loaded channels in touch; a larger optimum means nearly
//!     degenerate contacts, not yet a grasp), up to step `plan_step_max`. Then
//!     `G = margin * F_min` is shared over the loaded channels in touch (all loaded ones if none
//!     is), the others keep closing, and the plateaus move to it over `replan_steps`
//!     (smoothstep), above or below the closing command: there is no floor. Without a feasible
//!     optimum by then the digits keep their closing command (G is its sum): two contacts alone,
//!     as in a lateral pinch of the card, cannot resist the weight's torque about the line
//!     between them without torsional friction, so the optimum has no answer for them.
//!   - **Slip response**: during the lift, each time the object has moved another
//!     [`SLIP_DISPLACEMENT_M`] in the palm since the lift's start, G is multiplied by
//!     [`SLIP_GRIP_GAIN`] (at most `max_target_n` per channel in touch) within 2 control steps.
//!   - `margin` is the grip factor shared by every digit of a demonstration, drawn in 1.3..2.5:
//!     in precision-grip lifts humans keep safety margins of about 10-40 % of the grip force,
//!     1.1-1.7 times the slip limit (Westling and Johansson 1984), and grasps with more digits
//!     are held with larger margins (Kinoshita et al. 1995).
//! * **Force sharing**: the thumb (with the palm in palm opposition) opposes the fingers, so
//!   each side carries half of G where both are loaded; the palm and the thumb split their
//!   half equally (no literature figure; the balance fixes only the sum); the fingers share
//!   theirs in the proportions of a five-digit grip, index 42, middle 27, ring 17, little 14 %
//!   ([`FINGER_SHARE`], Kinoshita, Kawai and Ikuta 1995), renormalised over the fingers the
//!   type loads; within a digit the loaded phalanges share equally. Every share is multiplied
//!   by the digit's factor (drawn per digit, 0.85..1.15) and the channel's (0.95..1.05), the
//!   smaller, independent part of human variation on top of the shared grip factor.
//! * **Onsets** are staggered by digit, thumb and index first: thumb and index in 0..0.75 steps,
//!   middle 0.5..1.75, ring 1..2.5, little 1.25..3, palm 1..3 ([`DIGIT_ONSET`]: the little
//!   finger up to 120 ms after the thumb); within a digit the middle phalanx starts 0..1.5
//!   steps and the proximal one 0.5..2.5 steps after the distal one. All onsets and rise times
//!   are divided by a speed factor. Wider windows let the first digits push a light ball or disk
//!   out of the hand before the last ones arrive (`docs/decisions/demonstrator.md`).
//! * **Timing**: rise times are drawn per digit (the phalanges of a digit move together) with
//!   a small per-channel factor.
//! * **Object and pose variation**: the object's mass (with its inertia), its size (about its
//!   origin, its lowest point kept on its support, the mass growing with the cube) and its
//!   friction are scaled by factors drawn per demonstration ([`ObjectNominal::apply`], then
//!   `mj_setConst`, as the environment's randomisation does); the model is copied, changed and
//!   swapped into the world's data for the demonstration and swapped back afterwards. The hand
//!   starts from its calibrated pre-shape with the environment's reset noise
//!   ([`World::jitter_hand_pose`]: joints +-0.01 rad, the hand +-1 mm). The size varies by 2 %
//!   at most: the pre-shapes are placed 2 mm from the nominal object
//!   (`docs/decisions/demonstrator.md`).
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
    /// The grip factor: the total grip force over the slip limit, shared by every digit of a
    /// demonstration (default 1.3..2.5, human safety margins: the module docs).
    pub margin: (f64, f64),
    /// The closing command of each loaded channel before the grip is planned, N times the
    /// channel's force factor (default 2): a force-controlled digit needs a command to reach
    /// the object; once the grip is planned the channels in touch take their share of it,
    /// whether above or below.
    pub closing_n: f64,
    /// Largest target of a channel, N (default 16).
    pub max_target_n: f64,
    /// Speed factor: onsets and rise times are divided by it (default 0.8..1.3).
    pub speed: (f64, f64),
    /// Onset window per digit (thumb, index, middle, ring, little, palm), control steps at
    /// speed 1 (default [`DIGIT_ONSET`]).
    pub digit_onset: [(f64, f64); 6],
    /// Rise time of a channel from onset to plateau at speed 1, control steps (default 10..16).
    pub rise_steps: (f64, f64),
    /// Per-digit factor on the digit's force share (default 0.85..1.15).
    pub digit_factor: (f64, f64),
    /// Per-channel factor on top of the digit's (default 0.95..1.05).
    pub channel_factor: (f64, f64),
    /// Per-channel rise time factor on top of the digit's (default 0.9..1.1): the phalanges of
    /// a digit move together, as the tendons and the hand's coupling make them.
    pub channel_rise_factor: (f64, f64),
    /// Largest per-channel level (`margin * F_min / n`) an optimum may set, N (default 12): an
    /// optimum above it is taken for nearly degenerate contacts (a pinch that meets the proximal
    /// thumb phalanx first can need thousands of newtons), and the search goes on at the next
    /// step.
    pub gfo_cap_n: f64,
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
    /// Steps over which the plateaus move from the closing commands to the planned grip
    /// (smoothstep, default 6).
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
            margin: (1.3, 2.5),
            closing_n: 2.0,
            max_target_n: 16.0,
            speed: (0.8, 1.3),
            digit_onset: DIGIT_ONSET,
            rise_steps: (10.0, 16.0),
            digit_factor: (0.85, 1.15),
            channel_factor: (0.95, 1.05),
            channel_rise_factor: (0.9, 1.1),
            gfo_cap_n: 12.0,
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

/// Each finger's share of the fingers' normal force (index, middle, ring, little) in a
/// five-digit grip: Kinoshita, Kawai and Ikuta (1995), Ergonomics 38(6), 1212-1230.
pub const FINGER_SHARE: [f64; 4] = [0.42, 0.27, 0.17, 0.14];

/// A touch reading above this (N) counts the channel as in touch when the grip is planned.
pub const TOUCH_N: f64 = 0.2;

/// The parameters drawn for one demonstration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DemoParams {
    /// Onset of each channel, control steps.
    pub onset: [f64; NUM_CHANNELS],
    /// Rise time of each channel, control steps.
    pub rise: [f64; NUM_CHANNELS],
    /// Force factor of each channel, digit factor x channel factor (0 for channels the grasp
    /// type does not load).
    pub weight: [f64; NUM_CHANNELS],
    /// The grip factor over the slip limit.
    pub margin: f64,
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
        let size_scale = u(cfg.size_scale);
        Ok(DemoParams { onset, rise, weight, margin, mass_scale, friction_scale, size_scale })
    }
}

/// Each channel's share of the total grip force (summing to 1 over the channels in `mask` with a
/// force factor in `weight`; the module docs): the thumb-and-palm side and the fingers' side
/// half each where both are loaded, the fingers by [`FINGER_SHARE`], a digit's phalanges
/// equally, every share times its factor.
pub fn channel_shares(weight: &[f64; NUM_CHANNELS], mask: &[bool; NUM_CHANNELS]) -> [f64; NUM_CHANNELS] {
    let on = |c: usize| mask[c] && weight[c] > 0.0;
    let (mut digit_w, mut digit_n) = ([0.0; 6], [0usize; 6]);
    for c in (0..NUM_CHANNELS).filter(|&c| on(c)) {
        let d = CHANNELS[c].region as usize;
        digit_w[d] += weight[c];
        digit_n[d] += 1;
    }
    // a digit's importance within its side, times its mean factor
    let fingers = |d: usize| (1..=4).contains(&d);
    let importance: [f64; 6] = std::array::from_fn(|d| {
        if digit_n[d] == 0 {
            0.0
        } else {
            let base = if fingers(d) { FINGER_SHARE[d - 1] } else { 1.0 };
            base * digit_w[d] / digit_n[d] as f64
        }
    });
    let side = |f: bool| (0..6).filter(|&d| fingers(d) == f).map(|d| importance[d]).sum::<f64>();
    let (opposing, finger_side) = (side(false), side(true));
    let half = if opposing > 0.0 && finger_side > 0.0 { 0.5 } else { 1.0 };
    std::array::from_fn(|c| {
        if !on(c) {
            return 0.0;
        }
        let d = CHANNELS[c].region as usize;
        let side_total = if fingers(d) { finger_side } else { opposing };
        half * importance[d] / side_total * weight[c] / digit_w[d]
    })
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
    /// The total grip force G at the end (sum of the plateaus' normal forces before the cap:
    /// planned, then raised by the slip responses), N.
    pub grip_n: f64,
    /// The grip G as planned (`margin` times the optimum, or the closing commands' sum), N.
    pub planned_grip_n: f64,
    /// Slip responses during the lift ([`SLIP_GRIP_GAIN`] each).
    pub slips: usize,
    /// The sum of the final contacts' normal forces, N.
    pub final_normal_n: f64,
    /// The smallest sum of normal forces at the final contacts that holds the object's weight
    /// ([`optimal_forces`]; `None` if they cannot): `final_normal_n` over it is the grasp's
    /// safety margin.
    pub final_min_normal_n: Option<f64>,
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
fn targets_at(i: usize, p: &DemoParams, plateau: &[f64; NUM_CHANNELS]) -> [f64; NUM_CHANNELS] {
    let t = (i + 1) as f64;
    std::array::from_fn(|c| plateau[c] * min_jerk((t - p.onset[c]) / p.rise[c]))
}

/// The demonstrator's strategy for one episode, step by step: the targets of each control step,
/// and after each step the grasp-force planning from the hand's contacts and the response to a
/// slip (see the module docs). [`demonstrate`] runs it; [`crate::Demonstrator`] runs it as a
/// policy in the raw action space.
pub struct DemoStrategy {
    p: DemoParams,
    cfg: DemoConfig,
    protocol: Protocol,
    /// The object's mass (kg) and friction in this demonstration.
    mass: f64,
    friction: f64,
    /// Gravity with the lift's peak inertia: the load the grip must carry.
    gravity: [f64; 3],
    loaded: [bool; NUM_CHANNELS],
    hand_bodies: Vec<usize>,
    geom_digit: Vec<(usize, usize)>,
    grip: f64,
    planned_grip: f64,
    /// The plateaus move from `from` to `to` over `blend_steps` from step `blend_start`.
    from: [f64; NUM_CHANNELS],
    to: [f64; NUM_CHANNELS],
    blend_start: usize,
    blend_steps: f64,
    /// The channels the grip is shared over.
    mask: [bool; NUM_CHANNELS],
    planned: Option<usize>,
    gfo_total_n: Option<f64>,
    touched: Option<usize>,
    /// The object's place in the palm at the lift's start, and its displacement at the last
    /// slip response.
    lift_place: Option<[f64; 3]>,
    slipped_m: f64,
    slips: usize,
    contacts: Vec<HandContact>,
}

/// The object's displacement in the palm during the lift (m) beyond the last response's that
/// counts as a slip: 2 mm, a fifth of the hold tolerance.
pub const SLIP_DISPLACEMENT_M: f64 = 0.002;

/// A slip raises the grip by this factor within one control step (40 ms): humans answer a slip
/// with a grip force increase after about 70 ms and keep the raised level (Johansson and
/// Westling 1987).
pub const SLIP_GRIP_GAIN: f64 = 1.5;

/// Control steps over which the plateaus follow a slip response (the plan's take
/// `replan_steps`).
const SLIP_RESPONSE_STEPS: f64 = 2.0;

impl DemoStrategy {
    /// The strategy of a demonstration with parameters `p` on `world`'s object of mass `mass`
    /// (kg) and friction `friction`.
    pub fn new(world: &World, p: DemoParams, cfg: &DemoConfig, protocol: &Protocol, mass: f64, friction: f64) -> DemoStrategy {
        let (hand_bodies, geom_digit) = hand_layout(world);
        let m = world.data.model();
        let g = m.opt().gravity;
        let g_norm = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
        let lift_gain = if g_norm > 0.0 { 1.0 + protocol.lift_peak_acceleration(m.opt().timestep) / g_norm } else { 1.0 };
        let gravity = g.map(|v| v * lift_gain);
        let loaded: [bool; NUM_CHANNELS] = std::array::from_fn(|c| p.weight[c] > 0.0);
        let closing: [f64; NUM_CHANNELS] = std::array::from_fn(|c| (cfg.closing_n * p.weight[c]).min(cfg.max_target_n));
        let grip = closing.iter().sum();
        DemoStrategy {
            p,
            cfg: cfg.clone(),
            protocol: protocol.clone(),
            mass,
            friction,
            gravity,
            loaded,
            hand_bodies,
            geom_digit,
            grip,
            planned_grip: grip,
            from: closing,
            to: closing,
            blend_start: 0,
            blend_steps: 1.0,
            mask: loaded,
            planned: None,
            gfo_total_n: None,
            touched: None,
            lift_place: None,
            slipped_m: 0.0,
            slips: 0,
            contacts: Vec::new(),
        }
    }

    fn plateau(&self, i: usize) -> [f64; NUM_CHANNELS] {
        let blend = smoothstep((i + 1).saturating_sub(self.blend_start) as f64 / self.blend_steps);
        std::array::from_fn(|c| self.from[c] + blend * (self.to[c] - self.from[c]))
    }

    /// From step `i + 1` on, the plateaus move to the grip shared over the mask's channels (the
    /// other loaded channels keep closing) over `steps`.
    fn set_grip(&mut self, i: usize, steps: f64) {
        let share = channel_shares(&self.p.weight, &self.mask);
        let now = self.plateau(i);
        let closing = self.cfg.closing_n;
        self.to = std::array::from_fn(|c| if self.mask[c] { (self.grip * share[c]).min(self.cfg.max_target_n) } else { (closing * self.p.weight[c]).min(self.cfg.max_target_n) });
        self.from = now;
        self.blend_start = i + 1;
        self.blend_steps = steps;
    }

    /// The targets (N) of control step `i`.
    pub fn targets(&self, i: usize) -> [f64; NUM_CHANNELS] {
        targets_at(i, &self.p, &self.plateau(i))
    }

    /// Slip responses so far.
    pub fn slips(&self) -> usize {
        self.slips
    }

    /// After control step `i`: from first contact on, plans the grip by the grasp-force
    /// optimisation on the hand's contacts until it is feasible (or `plan_step_max`); during the
    /// lift, answers each slip of the object in the palm by raising the grip.
    pub fn observe(&mut self, i: usize, world: &World) {
        if self.planned.is_some() {
            self.watch_slip(i, world);
            return;
        }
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
        let touch = world.touch();
        let touching: [bool; NUM_CHANNELS] = std::array::from_fn(|c| self.loaded[c] && touch[c] > TOUCH_N);
        let mask = if touching.iter().any(|&t| t) { touching } else { self.loaded };
        if self.touched.is_some() {
            let n = mask.iter().filter(|&&m| m).count().max(1) as f64;
            let com = world.data.xipos()[world.ids.object_body];
            let ext = weight_wrench(self.mass, com, com, self.gravity);
            let cs: Vec<Contact> = self.contacts.iter().map(|h| Contact { force: 1.0, ..h.contact }).collect();
            // a solution above the cap means nearly degenerate contacts, not yet a grasp
            if let Ok(sol) = optimal_forces(&cs, self.friction, com, ext)
                && self.p.margin * sol.total_normal / n <= self.cfg.gfo_cap_n
            {
                self.planned = Some(i + 1);
                self.gfo_total_n = Some(sol.total_normal);
                self.grip = self.p.margin * sol.total_normal;
                self.planned_grip = self.grip;
            }
        }
        if self.planned.is_some() {
            self.mask = mask;
            self.set_grip(i, self.cfg.replan_steps);
        } else if i + 1 >= self.cfg.plan_step_max {
            // without a feasible optimum the digits keep closing; a slip raises their commands
            self.planned = Some(i + 1);
        }
    }

    fn watch_slip(&mut self, i: usize, world: &World) {
        if i + 1 < self.protocol.lift_from_step {
            return;
        }
        let here = world.object_in_palm();
        let Some(place) = self.lift_place else {
            self.lift_place = Some(here);
            return;
        };
        let d = ((here[0] - place[0]).powi(2) + (here[1] - place[1]).powi(2) + (here[2] - place[2]).powi(2)).sqrt();
        if d > self.slipped_m + SLIP_DISPLACEMENT_M {
            self.slipped_m = d;
            self.slips += 1;
            // at most what the channels it is shared over can take
            let n = self.mask.iter().filter(|&&m| m).count() as f64;
            self.grip = (self.grip * SLIP_GRIP_GAIN).min(self.cfg.max_target_n * n);
            self.set_grip(i, SLIP_RESPONSE_STEPS);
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
/// The solver's mass-dependent constants (`body_invweight0`, ...) are recomputed for it.
fn perturbed_model(world: &mut World, p: &DemoParams) -> MjModel {
    let mut m = world.data.model().clone();
    ObjectNominal::of(world).apply(&mut m, world.ids.object_body, [p.mass_scale, p.size_scale, p.friction_scale]);
    // SAFETY: the world's data is of `m`'s layout (a clone whose values alone changed);
    // mj_setConst only uses it as scratch, and the episode resets the state afterwards.
    unsafe { mujoco_rs::mujoco_c::mj_setConst(m.ffi_mut(), world.data.ffi_mut()) };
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
    let original = if changed {
        let m = perturbed_model(world, &p);
        Some(world.data.swap_model(Arc::new(m)))
    } else {
        None
    };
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
    let slips = strategy.slips();
    let DemoStrategy { p, planned, gfo_total_n, grip, planned_grip, hand_bodies, mut contacts, .. } = strategy;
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
    let final_normal_n = contacts.iter().map(|h| h.contact.force).sum();
    let com = world.data.xipos()[world.ids.object_body];
    let unit: Vec<Contact> = contacts.iter().map(|h| Contact { force: 1.0, ..h.contact }).collect();
    let weight = weight_wrench(mass, com, com, world.data.model().opt().gravity);
    let final_min_normal_n = optimal_forces(&unit, friction, com, weight).ok().map(|s| s.total_normal);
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
        grip_n: grip,
        planned_grip_n: planned_grip,
        slips,
        final_normal_n,
        final_min_normal_n,
        mass_kg: mass,
        friction,
        final_contacts,
        final_contact_channels,
        duration_s: (steps * protocol.frame_skip) as f64 * dt,
    })
}

/// How far recorded force patterns (control steps x channels, N) spread: the RMS distance of
/// their values from their mean pattern, N (infinite for fewer than two): how consistent the
/// grasps of one place are (the `offset_sweep` tool; the calibration does not rank by it).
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
        ("speed", cfg.speed, 1e-3),
        ("rise_steps", cfg.rise_steps, 1e-3),
        ("digit_factor", cfg.digit_factor, 0.0),
        ("channel_factor", cfg.channel_factor, 0.0),
        ("channel_rise_factor", cfg.channel_rise_factor, 1e-3),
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
    if !(cfg.closing_n.is_finite() && cfg.closing_n >= 0.0) {
        return Err(PolicyError::InvalidValue { field: "DemoConfig.closing_n".into(), message: format!("must be >= 0, got {}", cfg.closing_n) });
    }
    if !(cfg.max_target_n.is_finite() && cfg.max_target_n > 0.0) {
        return Err(PolicyError::InvalidValue { field: "DemoConfig.max_target_n".into(), message: format!("must be > 0, got {}", cfg.max_target_n) });
    }
    Ok(())
}

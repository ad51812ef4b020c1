//! Force control through the tendons: 18 target normal forces (N) -> 18 tendon actuator
//! controls, once per physics step, without allocation.
//!
//! **Feed-forward.** Channel k is to press with force f_k along the direction n_k at the point
//! p_k: its contact point and normal while it touches (force-weighted over its contacts, from
//! `mj_contactForce`), its site centre and palmar direction before. The joint torques that do
//! this are tau = sum_k f_k J_k(p_k)^T n_k, plus the passive spring torque of each tendon-driven
//! joint (gravity is compensated in the model, `gravcomp`). Each digit's tendons are then solved
//! from tau by back-substitution from the distal joint, which only the distal tendon crosses, to
//! the knuckle, using the tendon Jacobian (the fixed tendons' moment arms). The tendons only
//! pull: a tendon's force is clipped to [0, max]. With co-activation every tendon of a digit that
//! has a loaded channel pulls as much as the digit's balance needs, so a pad force comes from
//! the distal, middle and proximal tendons together, as the flexors co-contract in a human
//! pinch; a digit with no loaded channel is slack. Without it only the loaded channels' tendons
//! pull, and a fingertip target curls the finger until its other phalanges touch. By default
//! ([`Coactivation::PadGrasps`]) the pad grasps co-activate and the grasps that wrap, hook or
//! cup the object do not. With `extensors`, every actuator acts both ways (a flexor-extensor
//! pair): all of a digit's tendons take part and a channel without a target that touches is
//! driven to zero force.
//!
//! Why the default: co-activation in every grasp makes the pad grasps track their targets but
//! leaves the jar lid's power disk holding in none of the pilot demonstrations; pull-only control
//! lets the pad grasps' fingers press with their unloaded phalanges; extensors lose the parallel
//! extension and the power disk. Co-activating in the pad grasps only keeps the pad grasps
//! tracking and the power grasps holding, since the unloaded phalanges a wrap curls onto the
//! object help it hold. The measurements behind this, and how to repeat them:
//! `docs/decisions/force-control-modes.md`.
//!
//! **Feedback.** A PI loop on each channel's touch sensor, low-pass filtered, corrects the
//! commanded force: f_cmd = f* + Kp (f* - f) + Ki int (f* - f) dt. It integrates only while the
//! channel touches (a free finger has no force to track) and its integral is bounded, so a
//! target that cannot be reached (the channel cannot touch in this grasp) does not wind up.

use mujoco_rs::mujoco_c::{mj_contactForce, mj_jac};
use mujoco_rs::prelude::*;
use mujoco_rs::wrappers::mj_model::MjtObjBase as MjtObj;
use synergrasp_synergies::channels::Region;
use synergrasp_synergies::taxonomy::{Family, GraspType};
use synergrasp_synergies::{CHANNELS, NUM_CHANNELS};

use crate::ids::{Ids, TouchZone, touch_readings};
use crate::names;

/// Settings of the force controller.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ForceControlConfig {
    /// Proportional gain on the force error (default 0.3).
    pub kp: f64,
    /// Integral gain, 1/s (default 15).
    pub ki: f64,
    /// Time constant of the touch sensors' low-pass filter, s (default 0.004).
    pub filter_tau: f64,
    /// A channel touches when its filtered reading exceeds this, N (default 0.05).
    pub contact_threshold: f64,
    /// Bound of the integral term, N (default 10).
    pub integral_limit: f64,
    /// Use the actuators both ways (default false): unloaded channels of a digit then push or
    /// hold back to balance the loaded ones. Off, a channel with no target is slack and the
    /// others only pull.
    pub extensors: bool,
    /// In which grasps every tendon of a digit that has a loaded channel pulls as much as the
    /// digit's balance needs (default: pad grasps): a pad force then comes from the distal,
    /// middle and proximal tendons together, as the flexors co-contract in a human pinch.
    /// Otherwise only the loaded channels' tendons pull. Ignored with `extensors`.
    pub coactivation: Coactivation,
}

/// The grasps in which the tendons of a loaded digit co-activate (see the module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Coactivation {
    /// The pad grasps (the taxonomy's pad family: pinches, tripod, prismatic grasps, parallel
    /// extension), not the grasps that wrap, hook or cup the object (the default).
    #[default]
    PadGrasps,
    /// Every grasp.
    Always,
    /// No grasp: only the loaded channels' tendons pull.
    Never,
}

impl std::str::FromStr for Coactivation {
    type Err = String;

    /// `pad_grasps`, `always` or `never` (also with `-` for `_`).
    fn from_str(s: &str) -> Result<Self, String> {
        match s.replace('-', "_").as_str() {
            "pad_grasps" => Ok(Coactivation::PadGrasps),
            "always" => Ok(Coactivation::Always),
            "never" => Ok(Coactivation::Never),
            _ => Err(format!("unknown co-activation {s:?}; valid: pad_grasps, always, never")),
        }
    }
}

impl Coactivation {
    /// Whether the tendons co-activate in grasp type `g`.
    pub fn applies_to(self, g: &GraspType) -> bool {
        match self {
            Coactivation::PadGrasps => g.family == Family::Pad,
            Coactivation::Always => true,
            Coactivation::Never => false,
        }
    }
}

impl Default for ForceControlConfig {
    fn default() -> Self {
        ForceControlConfig { kp: 0.3, ki: 15.0, filter_tau: 0.004, contact_threshold: 0.05, integral_limit: 10.0, extensors: false, coactivation: Coactivation::PadGrasps }
    }
}

/// A tendon's place in its digit's back-substitution: the dof it alone (among the tendons not
/// yet solved) crosses.
#[derive(Clone, Copy, Debug)]
struct Solve {
    channel: usize,
    dof: usize,
}

/// A tendon-driven dof and its joint's spring.
#[derive(Clone, Copy, Debug)]
struct DrivenDof {
    dof: usize,
    stiffness: f64,
    qpos: usize,
    spring_ref: f64,
}

/// The force controller of one world. Built once per model; `reset` per episode.
#[derive(Clone, Debug)]
pub struct ForceController {
    cfg: ForceControlConfig,
    /// Whether the tendons co-activate in the current grasp (`cfg.coactivation` applied to it).
    coactivate: bool,
    /// Channel of each geom (or none): phalanx capsules and pads, palm pads.
    geom_channel: Vec<Option<u8>>,
    /// Body of each channel's site, the site id.
    site_body: [usize; NUM_CHANNELS],
    site: [usize; NUM_CHANNELS],
    /// The touch zones; a channel's reading is the sum of its zones'.
    touch_zones: Vec<TouchZone>,
    /// Actuator of each channel.
    actuator: [usize; NUM_CHANNELS],
    /// Moment arm of each channel's tendon on each dof (row-major 18 x nv): the fixed
    /// tendons' coefficients, constant, read from the model once.
    arm: Vec<f64>,
    /// Back-substitution order, distal first within each digit.
    order: Vec<Solve>,
    /// Dofs driven by tendons, whose springs the feed-forward compensates.
    driven: Vec<DrivenDof>,
    ctrl_max: f64,
    nv: usize,
    // state
    filtered: [f64; NUM_CHANNELS],
    integral: [f64; NUM_CHANNELS],
    // scratch, allocated once
    jacp: Vec<f64>,
    tau: Vec<f64>,
    point: [[f64; 3]; NUM_CHANNELS],
    normal: [[f64; 3]; NUM_CHANNELS],
    weight: [f64; NUM_CHANNELS],
    /// The last commanded tendon forces (N).
    pub tendon_force: [f64; NUM_CHANNELS],
}

impl ForceController {
    /// Builds the controller for a model made by the scene builder, with its [`Ids`].
    pub fn new(model: &MjModel, ids: &Ids, cfg: ForceControlConfig, grasp: &GraspType) -> ForceController {
        let f = model.ffi();
        let id = |t: MjtObj, n: &str| model.name_to_id(t, n).unwrap_or_else(|| panic!("{t:?} {n} missing"));
        let geom_channel = ids.geom_channel.clone();
        let site = ids.channel_site;
        let site_body = site.map(|s| unsafe { *f.site_bodyid.add(s) } as usize);
        let touch_zones = ids.touch_zones.clone();
        let actuator = ids.tendon_actuator;
        let nv = f.nv as usize;
        let mut arm = vec![0.0; NUM_CHANNELS * nv];
        for (i, c) in CHANNELS.iter().enumerate() {
            let t = ids.tendon[i];
            let (adr, num) = unsafe { (*f.tendon_adr.add(t) as usize, *f.tendon_num.add(t) as usize) };
            for w in adr..adr + num {
                // SAFETY: w < nwrap; a fixed tendon's wraps are joints (type 1) with a coefficient
                let (ty, obj, coef) = unsafe { (*f.wrap_type.add(w), *f.wrap_objid.add(w) as usize, *f.wrap_prm.add(w)) };
                assert_eq!(ty, 1, "tendon {} must be a fixed tendon", names::tendon(c.name));
                arm[i * nv + unsafe { *f.jnt_dofadr.add(obj) as usize }] = coef;
            }
        }
        let dof = |joint: &str| unsafe { *f.jnt_dofadr.add(id(MjtObj::mjOBJ_JOINT, &names::part(joint))) as usize };
        let mut order = Vec::new();
        for digit in ["index", "middle", "ring", "little"] {
            for (part, joint) in [("dp", "dip"), ("mp", "pip"), ("pp", "mcp")] {
                order.push(Solve { channel: chan(&format!("{digit}_{part}")), dof: dof(&format!("{digit}_{joint}")) });
            }
        }
        order.push(Solve { channel: chan("thumb_dp"), dof: dof("thumb_ip") });
        order.push(Solve { channel: chan("thumb_pp"), dof: dof("thumb_mcp") });
        for pad in ["palm_thenar", "palm_hypothenar", "palm_distal_radial", "palm_distal_ulnar"] {
            order.push(Solve { channel: chan(pad), dof: dof(&format!("{pad}_slide")) });
        }
        // every dof a tendon crosses: its spring is compensated in the feed-forward
        let mut driven = Vec::new();
        for j in 0..f.njnt as usize {
            let name = model.id_to_name(MjtObj::mjOBJ_JOINT, j).unwrap_or("");
            let tendon_driven = ["_mcp", "_pip", "_dip", "_ip", "_cmc_flex", "_slide"].iter().any(|s| name.ends_with(s));
            if name.starts_with(names::PREFIX) && tendon_driven {
                let (d, q) = unsafe { (*f.jnt_dofadr.add(j) as usize, *f.jnt_qposadr.add(j) as usize) };
                let (k, r) = unsafe { (*f.jnt_stiffness.add(j), *f.qpos_spring.add(q)) };
                driven.push(DrivenDof { dof: d, stiffness: k, qpos: q, spring_ref: r });
            }
        }
        let a0 = actuator[0];
        let ctrl_max = unsafe { *f.actuator_ctrlrange.add(2 * a0 + 1) };
        ForceController {
            coactivate: cfg.coactivation.applies_to(grasp),
            cfg,
            geom_channel,
            site_body,
            site,
            touch_zones,
            actuator,
            arm,
            order,
            driven,
            ctrl_max,
            nv,
            filtered: [0.0; NUM_CHANNELS],
            integral: [0.0; NUM_CHANNELS],
            jacp: vec![0.0; 3 * nv],
            tau: vec![0.0; nv],
            point: [[0.0; 3]; NUM_CHANNELS],
            normal: [[0.0; 3]; NUM_CHANNELS],
            weight: [0.0; NUM_CHANNELS],
            tendon_force: [0.0; NUM_CHANNELS],
        }
    }

    /// Forgets the filter and integrator state and takes the episode's grasp type (call at
    /// every episode start).
    pub fn reset(&mut self, grasp: &GraspType) {
        self.coactivate = self.cfg.coactivation.applies_to(grasp);
        self.filtered = [0.0; NUM_CHANNELS];
        self.integral = [0.0; NUM_CHANNELS];
        self.tendon_force = [0.0; NUM_CHANNELS];
    }

    /// The filtered touch readings (N).
    pub fn filtered(&self) -> &[f64; NUM_CHANNELS] {
        &self.filtered
    }

    /// The feedback integrators (N), per channel.
    pub fn integral(&self) -> &[f64; NUM_CHANNELS] {
        &self.integral
    }

    /// Per channel, the contact point and normal (the direction the hand pushes) of the last
    /// [`apply`](Self::apply): force-weighted over its contacts, or its site centre and palmar
    /// direction when it touched nothing.
    pub fn contact_frames(&self) -> (&[[f64; 3]; NUM_CHANNELS], &[[f64; 3]; NUM_CHANNELS]) {
        (&self.point, &self.normal)
    }

    /// Computes the tendon controls for the targets (N) and writes them into `data.ctrl`.
    /// Call once per physics step, before `mj_step`.
    pub fn apply<M: mujoco_rs::wrappers::mj_model::traits::ModelType>(&mut self, data: &mut MjData<M>, targets: &[f64; NUM_CHANNELS]) {
        let dt = data.model().opt().timestep;
        let alpha = dt / (self.cfg.filter_tau + dt);
        // measured forces and the feedback-corrected demand
        let mut demand = [0.0; NUM_CHANNELS];
        {
            let s = data.sensordata();
            let reading = touch_readings(&self.touch_zones, s);
            for i in 0..NUM_CHANNELS {
                self.filtered[i] += alpha * (reading[i] - self.filtered[i]);
                let e = targets[i] - self.filtered[i];
                let touching = self.filtered[i] > self.cfg.contact_threshold;
                // with extensors, a channel without a target that touches is driven back to
                // zero force too; without, it is slack
                let tracked = targets[i] > 0.0 || (self.cfg.extensors && touching);
                if touching && tracked {
                    let lim = self.cfg.integral_limit;
                    self.integral[i] = (self.integral[i] + self.cfg.ki * e * dt).clamp(-lim, lim);
                } else {
                    // out of contact: bleed the integral off, do not wind up
                    self.integral[i] *= 0.99;
                }
                let d = targets[i] + self.cfg.kp * e + self.integral[i];
                demand[i] = match (tracked, self.cfg.extensors) {
                    (false, _) => 0.0,
                    (true, true) => d,
                    (true, false) => d.max(0.0),
                };
            }
        }
        self.contact_geometry(data);
        // joint torques for the demanded forces
        self.tau.iter_mut().for_each(|t| *t = 0.0);
        let (m, d) = (data.model().ffi() as *const _, data.ffi() as *const _ as *mut _);
        #[allow(clippy::needless_range_loop)] // k indexes demand, point, normal and site_body
        for k in 0..NUM_CHANNELS {
            if demand[k] == 0.0 {
                continue;
            }
            // SAFETY: m and d are the valid model and data of `data`; jacp has 3 * nv entries;
            // mj_jac only reads the data's kinematics.
            unsafe { mj_jac(m, d, self.jacp.as_mut_ptr(), std::ptr::null_mut(), &self.point[k], self.site_body[k] as i32) };
            let n = self.normal[k];
            for v in 0..self.nv {
                let jn = self.jacp[v] * n[0] + self.jacp[self.nv + v] * n[1] + self.jacp[2 * self.nv + v] * n[2];
                self.tau[v] += demand[k] * jn;
            }
        }
        {
            let q = data.qpos();
            for d in &self.driven {
                self.tau[d.dof] += d.stiffness * (q[d.qpos] - d.spring_ref);
            }
        }
        // per hand region (`Region` order: thumb .. little, palm), for co-activation: whether
        // a channel is loaded; the palm pads are independent slides, so the palm never counts
        let mut digit_loaded = [false; 6];
        for (c, &t) in CHANNELS.iter().zip(targets) {
            digit_loaded[c.region as usize] |= t > 0.0 && c.region != Region::Palm;
        }
        // back-substitution through the tendon moment arms
        let mut force = [0.0; NUM_CHANNELS];
        let mut solved = [false; NUM_CHANNELS];
        for s in &self.order {
            let mut t = self.tau[s.dof];
            for (c, done) in solved.iter().enumerate() {
                if *done {
                    t -= self.arm[c * self.nv + s.dof] * force[c];
                }
            }
            let arm = self.arm[s.channel * self.nv + s.dof];
            force[s.channel] = if self.cfg.extensors {
                // every tendon of a digit takes part, loaded or not: the unloaded ones hold the
                // proximal joints against the torques of the pressing ones
                (t / arm).clamp(-self.ctrl_max, self.ctrl_max)
            } else if targets[s.channel] > 0.0 || (self.coactivate && digit_loaded[CHANNELS[s.channel].region as usize]) {
                (t / arm).clamp(0.0, self.ctrl_max)
            } else {
                0.0
            };
            solved[s.channel] = true;
        }
        self.tendon_force = force;
        let ctrl = data.ctrl_mut();
        for i in 0..NUM_CHANNELS {
            ctrl[self.actuator[i]] = force[i];
        }
    }

    /// Per channel: the force-weighted contact point and normal (the direction the hand pushes)
    /// of its contacts, or its site centre and palmar direction when it touches nothing.
    fn contact_geometry<M: mujoco_rs::wrappers::mj_model::traits::ModelType>(&mut self, data: &MjData<M>) {
        self.weight = [0.0; NUM_CHANNELS];
        self.point = [[0.0; 3]; NUM_CHANNELS];
        self.normal = [[0.0; 3]; NUM_CHANNELS];
        let (m, d) = (data.model().ffi() as *const _, data.ffi() as *const _);
        for (i, c) in data.contact().iter().enumerate() {
            let (g1, g2) = (c.geom[0] as usize, c.geom[1] as usize);
            let (ch, sign) = match (self.geom_channel[g1], self.geom_channel[g2]) {
                (Some(ch), _) => (ch as usize, 1.0),
                (None, Some(ch)) => (ch as usize, -1.0),
                _ => continue,
            };
            let mut wrench = [0.0f64; 6];
            // SAFETY: i < ncon; wrench has 6 entries.
            unsafe { mj_contactForce(m, d, i as i32, &mut wrench) };
            let fnorm = wrench[0].max(0.0) + 1e-9;
            for a in 0..3 {
                self.point[ch][a] += fnorm * c.pos[a];
                self.normal[ch][a] += fnorm * sign * c.frame[a];
            }
            self.weight[ch] += fnorm;
        }
        for ch in 0..NUM_CHANNELS {
            let w = self.weight[ch];
            let nn = (self.normal[ch][0].powi(2) + self.normal[ch][1].powi(2) + self.normal[ch][2].powi(2)).sqrt();
            if w > 0.0 && nn > 1e-12 {
                for a in 0..3 {
                    self.point[ch][a] /= w;
                    self.normal[ch][a] /= nn;
                }
            } else {
                self.point[ch] = data.site_xpos()[self.site[ch]];
                // palmar direction: -z of the body frame (a capsule site's own z is its axis)
                let b = data.xmat()[self.site_body[ch]];
                self.normal[ch] = [-b[2], -b[5], -b[8]];
            }
        }
    }
}

fn chan(name: &str) -> usize {
    CHANNELS.iter().position(|c| c.name == name).unwrap_or_else(|| panic!("channel {name}"))
}

//! The closing-and-lifting trial (`synergrasp check`, the calibration) and the force-tracking
//! measurement on a fixed object: constant force patterns from a pre-shape, no policy.

use mujoco_rs::wrappers::mj_model::MjtObjBase as MjtObj;
use synergrasp_synergies::{CHANNELS, NUM_CHANNELS, taxonomy};

use crate::control::ForceController;
use crate::episode::{HOLD_TOLERANCE_M, HoldEvidence, mount_lift};
use crate::error::Result;
use synergrasp_quality::{GraspQuality, QualitySolver};
use crate::world::{World, find_grasp};

/// The outcome of a closing-and-lifting trial.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct HoldTrial {
    /// Object name.
    pub object: String,
    /// Grasp type name.
    pub grasp: String,
    /// Whether the object stayed within 1 cm of its place in the palm from the start of the lift
    /// to the end of the hold, rose at least half the lift, and the touch sensors read at least
    /// its weight at the end ([`HoldEvidence::held`]).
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
    pub quality: Option<GraspQuality>,
    /// The contacts the grasp type's taxonomy entry requires that `measured` does not carry
    /// ([`taxonomy::GraspType::missing_contacts`]).
    pub missing_contacts: Vec<String>,
    /// Share of the hand's normal force on the object at the end of the hold that lands on no
    /// sensor zone ([`World::outside_zones_share`]).
    pub outside_zones_share: f64,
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
/// hook the rim's lower edge (about 2 x `force` between the index's and the little finger's),
/// which four pads at `force` / 2 balance once the lift takes the support away; at full force
/// the disk slides down onto the fingers (`docs/decisions/preshape-postures.md`). The other
/// grasp types keep the uniform pattern: their pre-shapes and offsets were calibrated with it.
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

/// (channel, (measured - target) / target) of each channel with a target in steady contact.
fn relative_errors(target: &[f64; NUM_CHANNELS], measured: &[f64; NUM_CHANNELS], steady: &[bool; NUM_CHANNELS]) -> Vec<(usize, f64)> {
    (0..NUM_CHANNELS).filter(|&i| target[i] > 0.0 && steady[i]).map(|i| (i, (measured[i] - target[i]) / target[i])).collect()
}

impl TrackingTrial {
    /// Relative steady-state error (measured - target) / target of each loaded channel in
    /// steady contact.
    pub fn tracking_errors(&self) -> Vec<(usize, f64)> {
        relative_errors(&self.target, &self.measured, &self.steady_contact)
    }
}

impl HoldTrial {
    /// Relative steady-state tracking error (measured - target) / target of each channel
    /// with a target and steady contact.
    pub fn tracking_errors(&self) -> Vec<(usize, f64)> {
        relative_errors(&self.target, &self.measured, &self.steady_contact)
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

impl World {
    /// Force tracking on a fixed object: from a grasp type's pre-shape, with the object welded
    /// in place and the mount still, a step of `force` N on every loaded channel; the steady
    /// state is the mean over the last 0.3 s of 1 s.
    pub fn tracking_trial(&mut self, grasp: &str, force: f64) -> Result<TrackingTrial> {
        let g = find_grasp(grasp)?;
        self.reset_to(grasp)?;
        let fix = self.model().name_to_id(MjtObj::mjOBJ_EQUALITY, "object_fix").expect("scene has object_fix");
        self.data.eq_active_mut()[fix] = true;
        let mut ctl = ForceController::new(self.data.model(), &self.ids, self.control.clone(), g);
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
        let mut ctl = ForceController::new(self.data.model(), &self.ids, self.control.clone(), g);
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
        let quality = self.grasp_quality(&mut QualitySolver::new()).ok();
        let lift = self.data.xipos()[self.ids.object_body][2] - obj_z0;
        let missing_contacts = g.missing_contacts(&measured).into_iter().map(String::from).collect();
        let outside_zones_share = self.outside_zones_share();
        Ok(HoldTrial {
            object: self.object.name.into(),
            grasp: grasp.into(),
            held: HoldEvidence {
                displacement_m: displacement,
                object_rise_m: lift,
                mount_rise_m: TRIAL_LIFT_M,
                touch_total_n: measured.iter().sum(),
                weight_n: self.object_weight(),
            }
            .held(HOLD_TOLERANCE_M),
            displacement,
            lift,
            target,
            measured,
            steady_contact,
            warnings,
            quality,
            missing_contacts,
            outside_zones_share,
        })
    }
}

//! The grasp episode protocol shared by the demonstrations and the environment: 46 control
//! steps from the pre-shape (the paper's 46 time steps from first contact to stable grasp);
//! in the last third the mount lifts the object 10 cm (smoothstep), so the grasp must hold it.

use synergrasp_synergies::NUM_CHANNELS;
use synergrasp_synergies::taxonomy::GraspType;

use crate::control::ForceController;
use crate::stage_timing::{StageTimes, timed};
use crate::error::Result;
use crate::world::World;

/// The largest displacement of the object in the palm frame from the lift's start for a hold
/// (m): a centimetre, about a finger pad's width.
pub const HOLD_TOLERANCE_M: f64 = 0.01;

/// How far the mount has risen (m) at fraction `s` (0..1) of a lift of `height_m`: the
/// smoothstep, which starts and ends at rest. The hold trial and the episode protocol lift by it.
pub fn mount_lift(height_m: f64, s: f64) -> f64 {
    height_m * s * s * (3.0 - 2.0 * s)
}

/// What the hold rule judges, measured from the lift's start.
#[derive(Clone, Copy, Debug)]
pub struct HoldEvidence {
    /// Largest distance of the object from its place in the palm (m).
    pub displacement_m: f64,
    /// How far the object's centre rose (m).
    pub object_rise_m: f64,
    /// How far the mount rose (m).
    pub mount_rise_m: f64,
    /// The touch readings' sum (N).
    pub touch_total_n: f64,
    /// The object's weight (N).
    pub weight_n: f64,
}

impl HoldEvidence {
    /// The hold rule of the episodes and the hold trial: the object stayed within `tolerance_m`
    /// of its place in the palm, rose more than half as far as the mount, and the touch sensors
    /// read at least its weight in all, a necessary condition for the sensed contacts to carry
    /// it (friction and support are at most the normal forces they come with, with friction
    /// coefficients up to 1): a grasp that hangs the object on a part without a sensor fails.
    pub fn held(&self, tolerance_m: f64) -> bool {
        self.displacement_m < tolerance_m && self.object_rise_m > 0.5 * self.mount_rise_m && self.touch_total_n >= self.weight_n
    }
}

/// The protocol's numbers.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Protocol {
    /// Control steps per episode (default 46).
    pub control_steps: usize,
    /// Physics steps (2 ms) per control step (default 20: an episode lasts 1.84 s).
    pub frame_skip: usize,
    /// The first control step of the lift (default 31: the last third).
    pub lift_from_step: usize,
    /// Lift height (m, default 0.10), reached at the last step.
    pub lift_height_m: f64,
    /// Largest displacement of the object in the palm frame from the lift's start, for a
    /// hold (m, default 0.01).
    pub hold_tolerance_m: f64,
}

impl Default for Protocol {
    fn default() -> Self {
        Protocol { control_steps: 46, frame_skip: 20, lift_from_step: 31, lift_height_m: 0.10, hold_tolerance_m: HOLD_TOLERANCE_M }
    }
}

impl Protocol {
    /// The lift's largest upward acceleration (m/s^2) with physics steps of `timestep` s: the
    /// smoothstep's 6 h / T^2 at the lift's start (1.7 m/s^2 by default, a sixth of gravity).
    pub fn lift_peak_acceleration(&self, timestep: f64) -> f64 {
        let t = (self.control_steps.saturating_sub(self.lift_from_step)).max(1) as f64 * self.frame_skip as f64 * timestep;
        6.0 * self.lift_height_m / (t * t)
    }
}

/// One running grasp episode on a world: the force controller, the step counter and the lift.
pub struct GraspRun {
    /// The protocol.
    pub protocol: Protocol,
    ctl: ForceController,
    step: usize,
    mount_z0: f64,
    object_z0: f64,
    reference: Option<[f64; 3]>,
    displacement: f64,
    current: f64,
    /// When set: the time of the force controller and of `mj_step`, and the calls (for benchmarks).
    timing: Option<StageTimes>,
}

impl GraspRun {
    /// Resets `world` to the pre-shape of `grasp` and starts an episode.
    pub fn start(world: &mut World, grasp: &str, protocol: Protocol) -> Result<GraspRun> {
        world.reset_to(grasp)?;
        Ok(GraspRun::from_here(world, crate::world::find_grasp(grasp)?, protocol))
    }

    /// Starts an episode from the world's current state (after `mj_forward`).
    pub fn from_here(world: &World, grasp: &GraspType, protocol: Protocol) -> GraspRun {
        let ctl = ForceController::new(world.data.model(), &world.ids, world.control.clone(), grasp);
        let mut run = GraspRun { protocol, ctl, step: 0, mount_z0: 0.0, object_z0: 0.0, reference: None, displacement: 0.0, current: 0.0, timing: None };
        run.restart(world, grasp);
        run
    }

    /// Starts a new episode of grasp type `grasp` from the world's current state, reusing the
    /// controller (allocation-free).
    pub fn restart(&mut self, world: &World, grasp: &GraspType) {
        self.ctl.reset(grasp);
        self.step = 0;
        self.mount_z0 = world.data.mocap_pos()[0][2];
        self.object_z0 = world.data.xipos()[world.ids.object_body][2];
        self.reference = None;
        self.displacement = 0.0;
        self.current = 0.0;
    }

    /// Control steps done.
    pub fn step_index(&self) -> usize {
        self.step
    }

    /// Whether all control steps are done.
    pub fn is_done(&self) -> bool {
        self.step >= self.protocol.control_steps
    }

    /// One control step: `frame_skip` physics steps tracking `targets` (N) with the mount on
    /// its lift trajectory. Returns the touch readings (N) at the end of the step.
    pub fn step(&mut self, world: &mut World, targets: &[f64; NUM_CHANNELS]) -> [f64; NUM_CHANNELS] {
        let p = &self.protocol;
        let lift_steps = (p.control_steps - p.lift_from_step).max(1) * p.frame_skip;
        for k in 0..p.frame_skip {
            let physics = self.step * p.frame_skip + k;
            let lift_start = p.lift_from_step * p.frame_skip;
            if physics >= lift_start {
                let s = ((physics - lift_start + 1) as f64 / lift_steps as f64).min(1.0);
                world.data.mocap_pos_mut()[0][2] = self.mount_z0 + mount_lift(p.lift_height_m, s);
            }
            let ctl = &mut self.ctl;
            timed(&mut self.timing, |t| &mut t.control, || ctl.apply(&mut world.data, targets));
            timed(&mut self.timing, |t| &mut t.physics, || world.data.step());
            if let Some(t) = &mut self.timing {
                t.physics_steps += 1;
            }
        }
        self.step += 1;
        if self.step == p.lift_from_step {
            self.reference = Some(world.object_in_palm());
        } else if let Some(r) = self.reference {
            let o = world.object_in_palm();
            let d = ((o[0] - r[0]).powi(2) + (o[1] - r[1]).powi(2) + (o[2] - r[2]).powi(2)).sqrt();
            self.current = d;
            self.displacement = self.displacement.max(d);
        }
        world.touch()
    }

    /// Whether the object is held: the lift has started and [`HoldEvidence::held`] holds with
    /// the protocol's tolerance, the mount's rise so far and the touch readings now.
    pub fn held(&self, world: &World) -> bool {
        if self.reference.is_none() {
            return false;
        }
        let evidence = HoldEvidence {
            displacement_m: self.displacement,
            object_rise_m: world.data.xipos()[world.ids.object_body][2] - self.object_z0,
            mount_rise_m: self.protocol.lift_height_m * self.lift_fraction(),
            touch_total_n: world.touch().iter().sum(),
            weight_n: world.object_weight(),
        };
        evidence.held(self.protocol.hold_tolerance_m)
    }

    /// Starts (or stops, `false`) timing the force controller and the `mj_step` calls, from zero.
    pub fn set_timing(&mut self, on: bool) {
        self.timing = on.then(StageTimes::default);
    }

    /// The force controller's and `mj_step`'s time and the physics steps since timing started
    /// (the other stages are zero).
    pub fn timing(&self) -> Option<StageTimes> {
        self.timing
    }

    /// Whether the lift has started (the reference place in the palm is taken).
    pub fn lifting(&self) -> bool {
        self.reference.is_some()
    }

    /// The object's distance from its place in the palm at the lift's start, now (m; 0 before).
    pub fn current_displacement(&self) -> f64 {
        self.current
    }

    /// The commanded tendon forces of the last physics step (N).
    pub fn tendon_forces(&self) -> &[f64; NUM_CHANNELS] {
        &self.ctl.tendon_force
    }

    /// Largest displacement of the object in the palm since the lift's start (m).
    pub fn displacement(&self) -> f64 {
        self.displacement
    }

    fn lift_fraction(&self) -> f64 {
        let p = &self.protocol;
        let done = self.step.saturating_sub(p.lift_from_step) as f64;
        (done / (p.control_steps - p.lift_from_step).max(1) as f64).min(1.0)
    }
}

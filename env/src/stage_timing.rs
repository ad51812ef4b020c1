//! Where a control step's time goes, for `synergrasp bench`: off by default; when on, a clock is
//! read around each stage of [`GraspEnv::step`](crate::GraspEnv::step) (no allocation).
use std::time::{Duration, Instant};

/// Time summed per stage of the control step, and the steps it covers.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageTimes {
    /// The action map: synergy decoder or raw forces into 18 targets (step 2).
    pub decode: Duration,
    /// The force controller, before every physics step (step 3).
    pub control: Duration,
    /// `mj_step` itself (step 3).
    pub physics: Duration,
    /// The hand's contacts on the object and their wrench inputs (step 5).
    pub contacts: Duration,
    /// The grasp-quality solver (step 5).
    pub epsilon: Duration,
    /// The observation buffer (step 6).
    pub observation: Duration,
    /// Physics steps timed.
    pub physics_steps: u64,
    /// Control steps timed.
    pub control_steps: u64,
}

impl StageTimes {
    /// The sum of `self` and `other`, stage by stage.
    pub fn add(&self, other: &StageTimes) -> StageTimes {
        StageTimes {
            decode: self.decode + other.decode,
            control: self.control + other.control,
            physics: self.physics + other.physics,
            contacts: self.contacts + other.contacts,
            epsilon: self.epsilon + other.epsilon,
            observation: self.observation + other.observation,
            physics_steps: self.physics_steps + other.physics_steps,
            control_steps: self.control_steps + other.control_steps,
        }
    }
}

/// Runs `f`, adding its time to the stage that `stage` picks when timing is on.
#[inline]
pub(crate) fn timed<R>(times: &mut Option<StageTimes>, stage: fn(&mut StageTimes) -> &mut Duration, f: impl FnOnce() -> R) -> R {
    match times {
        None => f(),
        Some(t) => {
            let start = Instant::now();
            let r = f();
            *stage(t) += start.elapsed();
            r
        }
    }
}

//! The palm-offset calibration (`synergrasp calibrate`): per (object, grasp type), which
//! candidate offset of the pre-shape's palm (`synergrasp_env::calibration`) the table
//! `env/assets/preshapes.json` keeps.
//!
//! For every afforded grasp type, the hold trial runs from each offset of two lattices
//! ([`calibration_grid`]): one round the rule-based place (offset 0) and, where the pre-shape puts
//! pads on contact targets by inverse kinematics, one round the place where they miss them least
//! (`World::ik_place`: the fingers' pads move in their flexion planes and may not reach the
//! rule-based meeting point). A candidate whose pre-shape starts pressing a channel with more
//! than [`START_FORCE_FACTOR`] times the trial force does not count.
//!
//! The trial is one grasp at the nominal object and pose, while the demonstrations vary the
//! object, the pose, the force levels and the timing. So the best [`ROBUSTNESS_CANDIDATES`]
//! holding offsets by the single trial ([`Candidate::trial_key`]) each get [`ROBUSTNESS_DEMOS`]
//! demonstrations, and the winner is, in this order ([`Candidate::better_than`]): one that tracks
//! its targets (`HoldTrial::tracks`); the one whose demonstrations hold most often, up to
//! [`ENOUGH_HELD`]; one whose trial presses the object with the sensed, palmar surfaces (less
//! than [`OUTSIDE_ZONES_MAX`] of its force outside every touch zone: a grasp that holds on the
//! backs of its fingers is not its type); the one whose held demonstrations most often carry every contact that the
//! grasp type's taxonomy entry requires (`GraspType::missing_contacts_at_end`); one that holds on
//! the grasp's own pattern (`HoldTrial::on_pattern`); then the single trial's order. Every
//! criterion is physical: holding, the contacts made, robustness; none is a figure of the
//! synergy evaluation (how much the demonstrations' forces spread, which lowers the synergies'
//! reproduction error, is not one: `docs/decisions/calibration.md`). The rule-based place is kept when none
//! holds. The figures behind each constant: `docs/decisions/calibration.md`.

use synergrasp_env::World;
use synergrasp_env::calibration::{calibration_grid, calibration_neighbours};
use synergrasp_env::control::Coactivation;
use synergrasp_env::hand::HandSpec;
use synergrasp_env::scene::Keyframe;
use synergrasp_synergies::NUM_CHANNELS;

use crate::demonstrator::{DemoConfig, demonstrate};
use crate::error::Result;

/// How the calibration runs its trials.
#[derive(Clone, Copy, Debug)]
pub struct CalibrationSettings {
    /// Target force of the hold trial on every loaded channel, N.
    pub target_force: f64,
    /// Whether the tendon actuators act both ways (`ForceControlConfig::extensors`).
    pub extensors: bool,
    /// In which grasps the tendons of a loaded digit co-activate.
    pub coactivation: Coactivation,
}

/// Holding lattice neighbours an offset needs not to count as a knife edge: the demonstrator's
/// variation falls off an offset that holds alone.
pub const MIN_SUPPORT: usize = 2;

/// Demonstrations run from each of a pair's best candidates ([`ROBUSTNESS_CANDIDATES`]) to
/// measure how the demonstrator's variation treats it, with seeds of their own
/// (`robustness_seed`), not the recording's.
pub const ROBUSTNESS_DEMOS: u64 = 8;

/// Demonstrations (of [`ROBUSTNESS_DEMOS`]) a candidate must hold in for the calibration to
/// rank it by the contacts it makes rather than by how often it holds: the data set keeps only
/// held grasps.
pub const ENOUGH_HELD: u64 = 6;

/// How many of a pair's candidates, best first by the single trial ([`Candidate::trial_key`]),
/// get the [`ROBUSTNESS_DEMOS`] demonstrations: the single trial's order is only a rough guide
/// to where the demonstrator's varied grasps hold and agree.
pub const ROBUSTNESS_CANDIDATES: usize = 24;

/// The seed of the calibration's demonstration `i` (a range of its own: the recording's seeds
/// are SplitMix64 hashes, see [`crate::record`]).
fn robustness_seed(i: u64) -> u64 {
    0xCA11_B000_0000_0000 + i
}

/// A candidate whose pre-shape already presses a channel with more than this times the trial's
/// force does not count as holding: it starts by crushing the object instead of from just
/// before contact (a digit placed by inverse kinematics may start slightly inside the object).
pub const START_FORCE_FACTOR: f64 = 2.0;

/// A candidate presses with its palmar surfaces when less than this share of its trial's force
/// on the object lands outside every touch zone (`HoldTrial::outside_zones_share`): the rest
/// is the backs and sides of the segments, which a grasp of its type does not press with.
pub const OUTSIDE_ZONES_MAX: f64 = 0.1;

/// A holding candidate offset of the calibration.
pub struct Candidate {
    /// The palm offset (hand frame, m).
    pub offset: [f64; 3],
    /// Whether its trial tracked the targets (`HoldTrial::tracks`).
    pub tracks: bool,
    /// Whether its trial held on the grasp's own pattern.
    pub on: bool,
    /// Its holding lattice neighbours.
    pub support: usize,
    /// Its trial's largest displacement of the object in the palm (m).
    pub displacement: f64,
    /// The required contacts its trial did not carry (`HoldTrial::missing_contacts`).
    pub missing: usize,
    /// Its trial pressed with less than [`OUTSIDE_ZONES_MAX`] of its force outside the zones.
    pub palmar: bool,
    /// Of its [`ROBUSTNESS_DEMOS`] demonstrations, how many held (0 before they ran).
    pub demos_held: u64,
    /// Of those, how many carried every required contact at the end (0 before they ran).
    pub demos_complete: u64,
}

impl Candidate {
    /// The single trial's order: tracking first, then not a knife edge (at least
    /// [`MIN_SUPPORT`] holding lattice neighbours), then pressing with its palmar surfaces,
    /// then the fewest required contacts missing, then on pattern, then the most holding
    /// neighbours.
    pub fn trial_key(&self) -> (bool, bool, bool, std::cmp::Reverse<usize>, bool, usize) {
        (self.tracks, self.support >= MIN_SUPPORT, self.palmar, std::cmp::Reverse(self.missing), self.on, self.support)
    }

    /// The calibration's order: tracking first, then the most held demonstrations up to
    /// [`ENOUGH_HELD`] (more do not count), then pressing with its palmar surfaces (the
    /// single trial), then the most of them with every required contact, then on pattern, then
    /// the single trial's order ([`trial_key`](Self::trial_key)), then the smallest
    /// displacement; on a tie the earlier candidate stays.
    pub fn better_than(&self, other: &Candidate) -> bool {
        let key = |c: &Candidate| (c.tracks, c.demos_held.min(ENOUGH_HELD), c.palmar, c.demos_complete, c.on);
        key(self)
            .cmp(&key(other))
            .then(self.trial_key().cmp(&other.trial_key()))
            .then(other.displacement.total_cmp(&self.displacement))
            .is_gt()
    }
}

/// What a candidate's demonstrations show: how many held, and how many of those carried every
/// required contact at the end.
struct Robustness {
    held: u64,
    complete: u64,
}

/// Runs [`ROBUSTNESS_DEMOS`] demonstrations of `grasp` from `key` (see [`Robustness`]). The
/// world's pre-shape of `grasp` is `key` afterwards.
fn robustness(world: &mut World, grasp: &str, key: &Keyframe) -> Result<Robustness> {
    world.set_preshape(grasp, key)?;
    let g = synergrasp_env::world::find_grasp(grasp)?;
    let cfg = DemoConfig::default();
    let mut held: Vec<Vec<[f64; NUM_CHANNELS]>> = Vec::new();
    for i in 0..ROBUSTNESS_DEMOS {
        let d = demonstrate(world, grasp, robustness_seed(i), &cfg)?;
        if d.held {
            held.push(d.forces_n);
        }
    }
    let complete = held.iter().filter(|f| g.missing_contacts_at_end(f).is_empty()).count() as u64;
    Ok(Robustness { held: held.len() as u64, complete })
}


/// The hold trial's outcome from one candidate offset.
struct TrialOutcome {
    held: bool,
    /// Held and tracked its targets (`HoldTrial::tracks`).
    tracks: bool,
    /// Held on the grasp's own pattern (`HoldTrial::on_pattern`).
    on: bool,
    /// Required contacts not carried at the end of the trial.
    missing: usize,
    /// Less than [`OUTSIDE_ZONES_MAX`] of the force outside the zones.
    palmar: bool,
    displacement: f64,
}

/// The calibration of one (object, grasp type).
#[derive(Clone, Debug)]
pub struct Calibrated {
    /// The table key, `object/grasp`.
    pub key: String,
    /// When some offset holds: the chosen offset and its report line.
    pub result: Option<ChosenOffset>,
}

/// The offset the calibration chose, with a line that says why.
#[derive(Clone, Debug)]
pub struct ChosenOffset {
    /// The palm offset (hand frame, m).
    pub offset: [f64; 3],
    /// What held from where, and the winner's figures.
    pub report: String,
}

/// Calibrates every afforded grasp of one object.
pub fn calibrate_object(settings: &CalibrationSettings, object: &str) -> Result<Vec<Calibrated>> {
    let grid = calibration_grid();
    let mut world = World::new(&HandSpec::default(), object)?;
    world.control.extensors = settings.extensors;
    world.control.coactivation = settings.coactivation;
    let affordances: Vec<String> = world.object.affordances.iter().map(|(g, _)| g.to_string()).collect();
    let mut out = Vec::new();
    for g in &affordances {
        // two lattices: round the rule-based place and round the place where the pads miss
        // their contact targets least (the same where the grasp has none)
        let ik = world.ik_place(g)?;
        let bases: Vec<(&str, [f64; 3])> = if ik == [0.0; 3] { vec![("rule", [0.0; 3])] } else { vec![("rule", [0.0; 3]), ("pads", ik)] };
        let mut holding: Vec<Candidate> = Vec::new();
        let mut summary = Vec::new();
        for (name, base) in bases {
            let offsets: Vec<[f64; 3]> = grid.iter().map(|o| [base[0] + o[0], base[1] + o[1], base[2] + o[2]]).collect();
            let mut trials = Vec::with_capacity(offsets.len());
            for &offset in &offsets {
                let key = world.preshape_with_offset(g, offset)?;
                world.set_state(&key);
                trials.push(if world.touch().iter().any(|&f| f > START_FORCE_FACTOR * settings.target_force) {
                    TrialOutcome { held: false, tracks: false, on: false, missing: usize::MAX, palmar: false, displacement: f64::INFINITY }
                } else {
                    let t = world.hold_trial_from_here(g, settings.target_force)?;
                    TrialOutcome { held: t.held, tracks: t.held && t.tracks(), on: t.held && t.on_pattern(), missing: t.missing_contacts.len(), palmar: t.outside_zones_share < OUTSIDE_ZONES_MAX, displacement: t.displacement }
                });
            }
            let n_held = trials.iter().filter(|t| t.held).count();
            let n_on = trials.iter().filter(|t| t.on).count();
            summary.push(format!("{n_held} ({n_on} on pattern) of {} round the {name} place", offsets.len()));
            for (i, t) in trials.iter().enumerate() {
                let support = calibration_neighbours(i).into_iter().filter(|&j| trials[j].held).count();
                if t.held {
                    holding.push(Candidate {
                        offset: offsets[i],
                        tracks: t.tracks,
                        on: t.on,
                        support,
                        missing: t.missing,
                        palmar: t.palmar,
                        displacement: t.displacement,
                        demos_held: 0,
                        demos_complete: 0,
                    });
                }
            }
        }
        // the best candidates by the single trial get demonstrations (a stable sort: on a tie
        // the earlier candidate stays first)
        holding.sort_by(|a, b| b.trial_key().cmp(&a.trial_key()).then(a.displacement.total_cmp(&b.displacement)));
        holding.truncate(ROBUSTNESS_CANDIDATES);
        let original = world.keyframes[world.keyframe_of(g)?].clone();
        for c in &mut holding {
            let key = world.preshape_with_offset(g, c.offset)?;
            let r = robustness(&mut world, g, &key)?;
            (c.demos_held, c.demos_complete) = (r.held, r.complete);
        }
        world.set_preshape(g, &original)?;
        let mut best: Option<Candidate> = None;
        for c in holding {
            if best.as_ref().is_none_or(|b| c.better_than(b)) {
                best = Some(c);
            }
        }
        let result = best.map(|c| {
            let line = format!(
                "{object:<12} {g:<20} held from {}; offset {:?} m ({}{}{} holding neighbours){}, displacement {:.1} mm, {} of {ROBUSTNESS_DEMOS} demonstrations held, {} with every required contact",
                summary.join(", "),
                c.offset,
                if c.tracks { "tracks, " } else { "" },
                if c.on { "on pattern, " } else { "" },
                c.support,
                if c.palmar { "" } else { ", not on its palmar surfaces" },
                1e3 * c.displacement,
                c.demos_held,
                c.demos_complete
            );
            ChosenOffset { offset: c.offset, report: line }
        });
        out.push(Calibrated { key: format!("{object}/{g}"), result });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(tracks: bool, on: bool, support: usize, displacement: f64) -> Candidate {
        Candidate { offset: [0.0; 3], tracks, on, support, missing: 0, palmar: true, displacement, demos_held: 0, demos_complete: 0 }
    }

    fn d(demos_held: u64, support: usize) -> Candidate {
        Candidate { demos_held, ..c(true, true, support, 0.005) }
    }

    #[test]
    fn candidates_rank_tracking_then_demonstrations_then_palmar_surfaces_then_required_contacts_then_pattern_then_the_single_trial() {
        // tracking beats a well-supported offset that does not track, even with more held demonstrations
        assert!(c(true, false, 0, 0.009).better_than(&Candidate { demos_held: 8, ..c(false, true, 6, 0.001) }));
        // then more held demonstrations, whatever the pattern and the lattice support, up to
        // ENOUGH_HELD: beyond it more do not count, and the contacts decide
        assert!(Candidate { demos_held: ENOUGH_HELD, ..c(true, false, 0, 0.009) }.better_than(&Candidate { demos_held: ENOUGH_HELD - 1, ..c(true, true, 6, 0.001) }));
        assert!(Candidate { demos_held: ENOUGH_HELD, ..c(true, true, 0, 0.009) }.better_than(&Candidate { demos_held: 8, ..c(true, false, 6, 0.001) }));
        assert!(d(8, 0).better_than(&d(ENOUGH_HELD - 1, 6)));
        // then pressing with the palmar surfaces, before the required contacts
        assert!(Candidate { demos_complete: 0, ..d(8, 0) }.better_than(&Candidate { palmar: false, demos_complete: 8, ..d(8, 6) }));
        // then more held demonstrations with every required contact, before the pattern
        assert!(Candidate { demos_complete: 3, ..c(true, false, 0, 0.009) }.better_than(&Candidate { demos_complete: 2, ..c(true, true, 6, 0.001) }));
        // then on pattern
        assert!(Candidate { demos_held: 8, ..c(true, true, 0, 0.009) }.better_than(&Candidate { demos_held: 8, ..c(true, false, 6, 0.001) }));
        // then (the demonstrations tied) the single trial's order: tracking, not a knife edge,
        // on pattern, more support, then the smaller displacement
        assert!(d(ENOUGH_HELD, 6).better_than(&d(8, 0)));
        assert!(c(true, false, 2, 0.009).better_than(&c(true, false, 1, 0.001)));
        assert!(c(true, true, 3, 0.009).better_than(&c(true, true, 2, 0.001)));
        // the single trial's order (which picks the candidates that get demonstrations): fewer
        // missing contacts before the pattern and the support, after the palmar surfaces
        assert!(Candidate { missing: 2, ..c(true, false, 2, 0.009) }.trial_key() > Candidate { missing: 0, palmar: false, ..c(true, true, 6, 0.001) }.trial_key());
        assert!(Candidate { missing: 0, ..c(true, false, 2, 0.009) }.trial_key() > Candidate { missing: 1, ..c(true, true, 6, 0.001) }.trial_key());
        assert!(c(true, true, 3, 0.002).better_than(&c(true, true, 3, 0.004)));
        // a tie keeps the earlier candidate
        assert!(!c(true, true, 3, 0.002).better_than(&c(true, true, 3, 0.002)));
        assert!(!d(8, 3).better_than(&d(8, 3)));
    }
}

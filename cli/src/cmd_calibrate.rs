//! `synergrasp calibrate --out FILE.json`: choose each pre-shape's palm offset by simulation.
use std::collections::BTreeMap;
use std::process::ExitCode;

use synergrasp_env::World;
use synergrasp_env::hand::HandSpec;
use synergrasp_env::objects::objects;
use synergrasp_env::preshape::{calibrated_offset, calibration_grid, calibration_neighbours};

/// Arguments of `synergrasp calibrate`.
#[derive(clap::Args, Debug)]
pub struct CalibrateArgs {
    /// Output table (`env/assets/preshapes.json` is the one the library embeds).
    #[arg(long)]
    pub out: std::path::PathBuf,
    /// Target force of the hold trial on every loaded channel, N (the power disk's palm pads
    /// get half, see `trial_pattern`).
    #[arg(long, default_value_t = synergrasp_env::world::TRIAL_FORCE_N)]
    pub force: f64,
    /// Use the tendon actuators both ways (flexor-extensor pairs), see ForceControlConfig.
    #[arg(long)]
    pub extensors: bool,
    /// In which grasps the tendons of a loaded digit co-activate (pull together as the digit's
    /// balance needs) instead of only the loaded channels' tendons pulling, see
    /// ForceControlConfig. Ignored with `--extensors`.
    #[arg(long, value_enum, default_value_t)]
    pub coactivation: crate::CoactivationArg,
    /// Calibrate only this object's grasps (repeat for several); the other objects' entries are
    /// copied from the table the library embeds. Default: every object (in parallel: 4 min 40 s on 2 cores).
    #[arg(long = "object", value_name = "NAME")]
    pub objects: Vec<String>,
}

/// Runs the subcommand: for every (object, grasp type), the hold trial from each candidate
/// offset of two lattices ([`calibration_grid`]): one round the rule-based place (offset 0) and,
/// where the pre-shape puts pads on contact targets by inverse kinematics, one round the place
/// where they miss them least (`World::ik_place`: the rule-based place puts the closed
/// posture's pad meeting point at the target's centre, which the fingers, whose pads move in
/// their flexion planes, may not reach; measured with `synergrasp check` against the table of
/// one lattice: 25 instead of 21 of the 41 pairs hold, the apple's precision sphere, the can's
/// prismatic 4 finger and the marker's tripod and prismatic 2 finger among them; 20 instead of
/// 15 track, 11 instead of 8 on their own pattern). Among the offsets whose trial holds, the
/// winner is, in this order ([`Candidate::better_than`]): one that tracks its targets
/// (`HoldTrial::tracks`: the loaded channels in steady contact within 10 %, what issue #2
/// asks of the hold trial); one that is not a knife edge (at least [`MIN_SUPPORT`] holding
/// neighbours in its lattice: an offset that holds alone is one that the demonstrator's
/// variation of object mass and friction, force levels and timing falls off); one that holds on
/// the grasp's own pattern (`HoldTrial::on_pattern`: it tracks and under 10 % of the force lands
/// on channels without a target; an offset that holds by pressing with phalanges the grasp type
/// does not load records forces off its pattern); the one with the most holding neighbours; the
/// smallest displacement; the first. The rule-based place (offset 0) is kept when none holds.
pub fn run(args: &CalibrateArgs) -> ExitCode {
    for name in &args.objects {
        if let Err(e) = synergrasp_env::world::find_object(name) {
            eprintln!("synergrasp calibrate: {e}");
            return ExitCode::from(2);
        }
    }
    let chosen = |name: &str| args.objects.is_empty() || args.objects.iter().any(|n| n == name);
    // the objects are independent: one world per object, calibrated in parallel (rayon); the
    // report is printed in the object order
    use rayon::prelude::*;
    let per_object: Vec<Vec<Calibrated>> =
        objects().par_iter().filter(|o| chosen(o.name)).map(|o| calibrate_object(args, o.name)).collect();
    let mut table = BTreeMap::new();
    for o in objects().iter().filter(|o| !chosen(o.name)) {
        for (g, _) in &o.affordances {
            let offset = calibrated_offset(o.name, g);
            if offset != [0.0; 3] {
                table.insert(format!("{}/{g}", o.name), offset);
            }
        }
    }
    let (mut held, mut total) = (0, 0);
    for Calibrated { key, result } in per_object.into_iter().flatten() {
        total += 1;
        match result {
            Some((offset, line)) => {
                held += 1;
                eprintln!("{line}");
                if offset != [0.0; 3] {
                    table.insert(key, offset);
                }
            }
            None => {
                let (object, grasp) = key.split_once('/').expect("object/grasp");
                eprintln!("{object:<12} {grasp:<20} no candidate holds");
            }
        }
    }
    eprintln!("{held} of {total} calibrated grasps hold with their calibrated pre-shape");
    match std::fs::write(&args.out, serde_json::to_string_pretty(&table).expect("plain values") + "\n") {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("synergrasp calibrate: cannot write {}: {e}", args.out.display());
            ExitCode::FAILURE
        }
    }
}

/// Holding lattice neighbours an offset needs not to count as a knife edge. Measured: the
/// tennis ball's power sphere on pattern at an offset with one holding neighbour dropped 101 of
/// 112 demonstrations (the demonstrator's variation falls off it), against 23 of 49 at the
/// offset with the most support.
const MIN_SUPPORT: usize = 2;

/// A holding candidate offset of the calibration.
struct Candidate {
    offset: [f64; 3],
    /// Whether its trial tracked the targets (`HoldTrial::tracks`).
    tracks: bool,
    /// Whether its trial held on the grasp's own pattern.
    on: bool,
    /// Its holding lattice neighbours.
    support: usize,
    displacement: f64,
}

impl Candidate {
    /// The calibration's order: tracking first, then not a knife edge (at least
    /// [`MIN_SUPPORT`] holding lattice neighbours), then on pattern, then the most holding
    /// neighbours, then the smallest displacement; on a tie the earlier candidate stays.
    fn better_than(&self, other: &Candidate) -> bool {
        let key = |c: &Candidate| (c.tracks, c.support >= MIN_SUPPORT, c.on, c.support);
        key(self).cmp(&key(other)).then(other.displacement.total_cmp(&self.displacement)).is_gt()
    }
}

/// The calibration of one (object, grasp type).
struct Calibrated {
    /// The table key, `object/grasp`.
    key: String,
    /// When some offset holds: the chosen offset and its report line.
    result: Option<([f64; 3], String)>,
}

/// Calibrates every afforded grasp of one object.
fn calibrate_object(args: &CalibrateArgs, object: &str) -> Vec<Calibrated> {
    let grid = calibration_grid();
    let mut world = World::new(&HandSpec::default(), object).expect("every object builds");
    world.control.extensors = args.extensors;
    world.control.coactivation = args.coactivation.into();
    let affordances: Vec<String> = world.object.affordances.iter().map(|(g, _)| g.to_string()).collect();
    let mut out = Vec::new();
    for g in &affordances {
        // two lattices: round the rule-based place and round the place where the pads miss
        // their contact targets least (the same where the grasp has none)
        let ik = world.ik_place(g).expect("afforded");
        let bases: Vec<(&str, [f64; 3])> = if ik == [0.0; 3] { vec![("rule", [0.0; 3])] } else { vec![("rule", [0.0; 3]), ("pads", ik)] };
        let mut best: Option<Candidate> = None;
        let mut summary = Vec::new();
        for (name, base) in bases {
            let offsets: Vec<[f64; 3]> = grid.iter().map(|o| [base[0] + o[0], base[1] + o[1], base[2] + o[2]]).collect();
            // per offset: held, tracking (`HoldTrial::tracks`), on its own pattern
            // (`HoldTrial::on_pattern`), displacement
            let trials: Vec<(bool, bool, bool, f64)> = offsets
                .iter()
                .map(|&offset| {
                    let key = world.preshape_with_offset(g, offset).expect("afforded");
                    world.set_state(&key);
                    let t = world.hold_trial_from_here(g, args.force).expect("afforded");
                    (t.held, t.held && t.tracks(), t.held && t.on_pattern(), t.displacement)
                })
                .collect();
            let n_held = trials.iter().filter(|t| t.0).count();
            let n_on = trials.iter().filter(|t| t.2).count();
            summary.push(format!("{n_held} ({n_on} on pattern) of {} round the {name} place", offsets.len()));
            for (i, &(h, tracks, on, d)) in trials.iter().enumerate() {
                let support = calibration_neighbours(i).into_iter().filter(|&j| trials[j].0).count();
                let c = Candidate { offset: offsets[i], tracks, on, support, displacement: d };
                if h && best.as_ref().is_none_or(|b| c.better_than(b)) {
                    best = Some(c);
                }
            }
        }
        let result = best.map(|c| {
            let line = format!(
                "{object:<12} {g:<20} held from {}; offset {:?} m ({}{}{} holding neighbours), displacement {:.1} mm",
                summary.join(", "),
                c.offset,
                if c.tracks { "tracks, " } else { "" },
                if c.on { "on pattern, " } else { "" },
                c.support,
                1e3 * c.displacement
            );
            (c.offset, line)
        });
        out.push(Calibrated { key: format!("{object}/{g}"), result });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(tracks: bool, on: bool, support: usize, displacement: f64) -> Candidate {
        Candidate { offset: [0.0; 3], tracks, on, support, displacement }
    }

    #[test]
    fn candidates_rank_tracking_then_support_then_pattern_then_displacement() {
        // tracking beats a well-supported offset that does not track
        assert!(c(true, false, 0, 0.009).better_than(&c(false, false, 6, 0.001)));
        // among tracking offsets, two holding neighbours beat a knife edge on pattern
        assert!(c(true, false, 2, 0.009).better_than(&c(true, true, 1, 0.001)));
        // then on pattern, then more support, then the smaller displacement
        assert!(c(true, true, 2, 0.009).better_than(&c(true, false, 5, 0.001)));
        assert!(c(true, true, 3, 0.009).better_than(&c(true, true, 2, 0.001)));
        assert!(c(true, true, 3, 0.002).better_than(&c(true, true, 3, 0.004)));
        // a tie keeps the earlier candidate
        assert!(!c(true, true, 3, 0.002).better_than(&c(true, true, 3, 0.002)));
        assert!(!c(false, false, 6, 0.001).better_than(&c(true, false, 0, 0.009)));
    }
}

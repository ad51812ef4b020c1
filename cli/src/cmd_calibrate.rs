//! `synergrasp calibrate --out FILE.json`: choose each pre-shape's palm offset by simulation.
use std::collections::BTreeMap;
use std::process::ExitCode;

use synergrasp_env::World;
use synergrasp_env::hand::HandSpec;
use synergrasp_env::objects::objects;
use synergrasp_env::preshape::{calibrated_offset, calibration_grid, calibration_neighbours};
use synergrasp_synergies::NUM_CHANNELS;

/// Arguments of `synergrasp calibrate`.
#[derive(clap::Args, Debug)]
pub struct CalibrateArgs {
    /// Output table (`env/assets/preshapes.json` is the one the library embeds).
    #[arg(long)]
    pub out: std::path::PathBuf,
    /// Target force of the hold trial on every loaded channel, N (the power disk's palm pads
    /// get half, see `trial_pattern`).
    #[arg(long, default_value_t = synergrasp_env::world::TRIAL_FORCE_N)]
    pub target_force: f64,
    /// Overwrite --out if it exists (as regenerating `env/assets/preshapes.json` does).
    #[arg(long)]
    pub force: bool,
    /// Use the tendon actuators both ways (flexor-extensor pairs), see ForceControlConfig.
    #[arg(long)]
    pub extensors: bool,
    /// In which grasps the tendons of a loaded digit co-activate (pull together as the digit's
    /// balance needs) instead of only the loaded channels' tendons pulling, see
    /// ForceControlConfig. Ignored with `--extensors`.
    #[arg(long, value_enum, default_value_t)]
    pub coactivation: crate::CoactivationArg,
    /// Calibrate only this object's grasps (repeat for several); the other objects' entries are
    /// copied from the table the library embeds. Default: every object (in parallel: 13 min on 2 cores).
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
/// 15 track, 11 instead of 8 on their own pattern). A candidate whose pre-shape starts pressing
/// a channel with more than [`START_FORCE_FACTOR`] times the trial force does not count.
///
/// The trial is one grasp at the nominal object and pose; the demonstrations vary the object's
/// mass, size and friction, the hand's pose, the force levels and the timing. So the best
/// [`ROBUSTNESS_CANDIDATES`] holding offsets by the single trial ([`Candidate::trial_key`]:
/// tracking, not a knife edge (at least [`MIN_SUPPORT`] holding lattice neighbours), on
/// pattern, the most holding neighbours, the smallest displacement) each get
/// [`ROBUSTNESS_DEMOS`] demonstrations. The winner is, in this order
/// ([`Candidate::better_than`]): one that tracks its targets (`HoldTrial::tracks`: the loaded
/// channels in steady contact within 10 %, what issue #2 asks of the hold trial); the one
/// whose demonstrations hold most often, up to [`ENOUGH_HELD`] of them; one that holds on the
/// grasp's own pattern (`HoldTrial::on_pattern`: it tracks and under 10 % of the force lands on
/// channels without a target; an offset that holds by pressing with phalanges the grasp type
/// does not load records forces off its pattern); the one whose held demonstrations' forces
/// spread least (the RMS
/// distance from their mean pattern: a place where the same phalanges touch from one grasp to
/// the next); then the single trial's order. The rule-based place (offset 0) is kept when none
/// holds.
///
/// Why the demonstrations (`synergrasp demos` with the table of each calibration, measured
/// before the thumb's CMC axes changed): ranked by
/// the single trial, 281 of the default recording's 747 attempts dropped the object, and 8
/// static synergies reproduced it to 0.717 N (12 components for 95 % of the variance); ranked by
/// the demonstrations, 150 of 616 (the recorder stops once every quota is met), and 0.590 N
/// (11 components). The hammer's medium wrap, the pair whose grasps the static synergies
/// reproduced worst, went from 1.27 to 0.59 N. (Tracking, then on pattern, then the
/// demonstrations gave the same table but for one pair, with 154 dropped and 0.629 N.) With 8
/// demonstrations a hold rate is a coarse estimate: the marker's palmar pinch holds in 3 to 5 of
/// 8 from either of its two best offsets, depending on the seeds.
pub fn run(args: &CalibrateArgs) -> ExitCode {
    for name in &args.objects {
        if let Err(e) = synergrasp_env::world::find_object(name) {
            eprintln!("synergrasp calibrate: {e}");
            return ExitCode::from(2);
        }
    }
    // writing the embedded table is this command's job
    if let Err(e) = (crate::output::Policy { force: args.force, into_assets: true }).file("--out", &args.out) {
        eprintln!("synergrasp calibrate: {e}");
        return ExitCode::from(2);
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

/// Demonstrations run from each of a pair's best candidates ([`ROBUSTNESS_CANDIDATES`]) to
/// measure how the demonstrator's variation treats it, with seeds of their own
/// ([`robustness_seed`]), not the recording's.
pub const ROBUSTNESS_DEMOS: u64 = 8;

/// Demonstrations (of [`ROBUSTNESS_DEMOS`]) a candidate must hold in for the calibration to
/// rank it by the consistency of its forces rather than by how often it holds: the data set
/// keeps only held grasps, and the static synergies reproduce it by what its grasps share.
/// Ranked by the most held demonstrations (of 8), the default recording dropped 71 of 537
/// attempts and 8 static synergies reproduced it to 1.223 % of F_max (0.502 N, 9 components
/// for 95 %); with 6 of 8 enough, 106 of 572 and 1.028 % (0.422 N, 9); with 5, 134 of 600 and
/// 1.039 % (0.418 N, F_max 40.21 N instead of 41.07 N).
pub const ENOUGH_HELD: u64 = 6;

/// How many of a pair's candidates, best first by the single trial ([`Candidate::trial_key`]),
/// get the [`ROBUSTNESS_DEMOS`] demonstrations. The single trial is one grasp at the nominal
/// object and pose, so its order is a rough guide to where the demonstrator's varied grasps
/// hold and agree: measured with 24 instead of 12 (`synergrasp calibrate`, then `synergrasp
/// demos` and `synergrasp evaluate`), 4 of the 35 pairs pick a candidate the single trial ranks
/// 13th to 24th (the marker's small diameter, the bottle's large diameter, the box's palmar
/// pinch, the tennis ball's precision sphere), and the recording's static error is 0.966 % of
/// F_max instead of 1.010 % (0.980 % instead of 1.021 % with `--seed 1`, 0.883 % instead of
/// 0.921 % with `--seed 2`). The calibration then takes 12 min 53 s here (with 12, last timed
/// at 10 min 25 s). (Earlier, 18 instead of 12: 1.020 % instead of 1.028 %.)
pub const ROBUSTNESS_CANDIDATES: usize = 24;

/// The seed of the calibration's demonstration `i` (a range of its own: the recording's seeds
/// are SplitMix64 hashes, see `synergrasp_policies::record`).
fn robustness_seed(i: u64) -> u64 {
    0xCA11_B000_0000_0000 + i
}

/// A candidate whose pre-shape already presses a channel with more than this times the trial's
/// force does not count as holding: it starts by crushing the object instead of from just
/// before contact. (The pre-shape lets a digit placed by inverse kinematics overlap the object
/// by up to 3 mm, so that the pad stays on its target, see `preshape::compute`; at the shipped
/// pre-shapes that gives starting readings of up to 5.2 N, the can's precision disk
/// (`start_clearance`, an example of the policies crate). Without this bound the calibration chose an offset of the screwdriver's prismatic 2 finger
/// whose index and middle proximal phalanges started 2.6 and 1.8 mm inside the shaft, at 58 N,
/// which became the recording's largest force, 71 N against 32 N.)
const START_FORCE_FACTOR: f64 = 2.0;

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
    /// Of its [`ROBUSTNESS_DEMOS`] demonstrations, how many held (0 before they ran).
    demos_held: u64,
    /// The spread of the held demonstrations' recorded forces: the RMS distance of their 46 x 18
    /// values from their mean pattern, N (infinite before they ran or with fewer than two held).
    spread_n: f64,
}

impl Candidate {
    /// The single trial's order: tracking first, then not a knife edge (at least
    /// [`MIN_SUPPORT`] holding lattice neighbours), then on pattern, then the most holding
    /// neighbours.
    fn trial_key(&self) -> (bool, bool, bool, usize) {
        (self.tracks, self.support >= MIN_SUPPORT, self.on, self.support)
    }

    /// The calibration's order: tracking first, then the most held demonstrations up to
    /// [`ENOUGH_HELD`] (more do not count), then on pattern, then the smallest spread of their
    /// forces, then the single trial's order ([`trial_key`](Self::trial_key)), then the
    /// smallest displacement; on a tie the earlier candidate stays.
    fn better_than(&self, other: &Candidate) -> bool {
        let key = |c: &Candidate| (c.tracks, c.demos_held.min(ENOUGH_HELD), c.on);
        key(self)
            .cmp(&key(other))
            .then(other.spread_n.total_cmp(&self.spread_n))
            .then(self.trial_key().cmp(&other.trial_key()))
            .then(other.displacement.total_cmp(&self.displacement))
            .is_gt()
    }
}

/// Runs [`ROBUSTNESS_DEMOS`] demonstrations of `grasp` from `key` and returns how many held
/// and the spread of their recorded forces (see [`Candidate::spread_n`]). The world's pre-shape
/// of `grasp` is `key` afterwards.
fn robustness(world: &mut World, grasp: &str, key: &synergrasp_env::scene::Keyframe) -> (u64, f64) {
    world.set_preshape(grasp, key).expect("afforded");
    let cfg = synergrasp_policies::DemoConfig::default();
    let held: Vec<Vec<[f64; NUM_CHANNELS]>> = (0..ROBUSTNESS_DEMOS)
        .map(|i| synergrasp_policies::demonstrate(world, grasp, robustness_seed(i), &cfg).expect("afforded, valid config"))
        .filter(|d| d.held)
        .map(|d| d.forces_n)
        .collect();
    (held.len() as u64, synergrasp_policies::demonstrator::force_spread(&held))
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
        let mut holding: Vec<Candidate> = Vec::new();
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
                    if world.touch().iter().any(|&f| f > START_FORCE_FACTOR * args.target_force) {
                        return (false, false, false, f64::INFINITY);
                    }
                    let t = world.hold_trial_from_here(g, args.target_force).expect("afforded");
                    (t.held, t.held && t.tracks(), t.held && t.on_pattern(), t.displacement)
                })
                .collect();
            let n_held = trials.iter().filter(|t| t.0).count();
            let n_on = trials.iter().filter(|t| t.2).count();
            summary.push(format!("{n_held} ({n_on} on pattern) of {} round the {name} place", offsets.len()));
            for (i, &(h, tracks, on, d)) in trials.iter().enumerate() {
                let support = calibration_neighbours(i).into_iter().filter(|&j| trials[j].0).count();
                if h {
                    holding.push(Candidate { offset: offsets[i], tracks, on, support, displacement: d, demos_held: 0, spread_n: f64::INFINITY });
                }
            }
        }
        // the best candidates by the single trial get demonstrations (a stable sort: on a tie
        // the earlier candidate stays first)
        holding.sort_by(|a, b| b.trial_key().cmp(&a.trial_key()).then(a.displacement.total_cmp(&b.displacement)));
        holding.truncate(ROBUSTNESS_CANDIDATES);
        let original = world.keyframes[world.keyframe_of(g).expect("afforded")].clone();
        for c in &mut holding {
            let key = world.preshape_with_offset(g, c.offset).expect("afforded");
            (c.demos_held, c.spread_n) = robustness(&mut world, g, &key);
        }
        world.set_preshape(g, &original).expect("afforded");
        let mut best: Option<Candidate> = None;
        for c in holding {
            if best.as_ref().is_none_or(|b| c.better_than(b)) {
                best = Some(c);
            }
        }
        let result = best.map(|c| {
            let line = format!(
                "{object:<12} {g:<20} held from {}; offset {:?} m ({}{}{} holding neighbours), displacement {:.1} mm, {} of {ROBUSTNESS_DEMOS} demonstrations held, spread {:.2} N",
                summary.join(", "),
                c.offset,
                if c.tracks { "tracks, " } else { "" },
                if c.on { "on pattern, " } else { "" },
                c.support,
                1e3 * c.displacement,
                c.demos_held,
                c.spread_n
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
        Candidate { offset: [0.0; 3], tracks, on, support, displacement, demos_held: 0, spread_n: f64::INFINITY }
    }

    fn d(demos_held: u64, spread_n: f64, support: usize) -> Candidate {
        Candidate { demos_held, spread_n, ..c(true, true, support, 0.005) }
    }

    #[test]
    fn candidates_rank_tracking_then_demonstrations_then_pattern_then_spread_then_the_single_trial() {
        // tracking beats a well-supported offset that does not track, even with more held demonstrations
        assert!(c(true, false, 0, 0.009).better_than(&Candidate { demos_held: 8, spread_n: 0.5, ..c(false, true, 6, 0.001) }));
        // then more held demonstrations, whatever the pattern and the lattice support, up to
        // ENOUGH_HELD: beyond it more do not count, and the pattern and the spread decide
        assert!(Candidate { demos_held: ENOUGH_HELD, ..c(true, false, 0, 0.009) }.better_than(&Candidate { demos_held: ENOUGH_HELD - 1, spread_n: 0.5, ..c(true, true, 6, 0.001) }));
        assert!(Candidate { demos_held: ENOUGH_HELD, ..c(true, true, 0, 0.009) }.better_than(&Candidate { demos_held: 8, ..c(true, false, 6, 0.001) }));
        assert!(d(ENOUGH_HELD, 1.0, 0).better_than(&d(8, 1.5, 6)));
        assert!(d(8, 1.0, 0).better_than(&d(ENOUGH_HELD, 1.5, 6)));
        // then on pattern
        assert!(Candidate { demos_held: 8, spread_n: 2.0, ..c(true, true, 0, 0.009) }.better_than(&Candidate { demos_held: 8, spread_n: 0.5, ..c(true, false, 6, 0.001) }));
        // then the smaller spread, whatever the lattice support
        assert!(d(8, 1.0, 0).better_than(&d(8, 1.5, 6)));
        // without demonstrations (or on a tie of theirs): the single trial's order, tracking,
        // not a knife edge, on pattern, more support, then the smaller displacement
        assert!(c(true, false, 2, 0.009).better_than(&c(true, false, 1, 0.001)));
        assert!(c(true, true, 3, 0.009).better_than(&c(true, true, 2, 0.001)));
        assert!(c(true, true, 3, 0.002).better_than(&c(true, true, 3, 0.004)));
        // a tie keeps the earlier candidate
        assert!(!c(true, true, 3, 0.002).better_than(&c(true, true, 3, 0.002)));
        assert!(!d(8, 1.0, 3).better_than(&d(8, 1.0, 3)));
    }
}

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
    /// copied from the table the library embeds. Default: every object (in parallel: 3 min 18 s on 2 cores).
    #[arg(long = "object", value_name = "NAME")]
    pub objects: Vec<String>,
}

/// Runs the subcommand: for every (object, grasp type), the hold trial from each candidate
/// offset of [`calibration_grid`]. Among the offsets whose trial holds, the winner is, in this
/// order: one that is not a knife edge (at least [`MIN_SUPPORT`] holding lattice neighbours:
/// an offset that holds alone is one that the demonstrator's variation of object mass and
/// friction, force levels and timing falls off); one that holds on the grasp's own pattern
/// (`HoldTrial::on_pattern`: the loaded channels in contact track within 10 % and under 10 % of
/// the force lands on channels without a target; an offset that holds by pressing with
/// phalanges the grasp type does not load records forces off its pattern); the one with the
/// most holding neighbours; the smallest displacement; the first. The rule-based place
/// (offset 0) is kept when none holds.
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
        // per offset: held, on its own pattern (see `HoldTrial::on_pattern`), displacement
        let trials: Vec<(bool, bool, f64)> = grid
            .iter()
            .map(|&offset| {
                let key = world.preshape_with_offset(g, offset).expect("afforded");
                world.set_state(&key);
                let t = world.hold_trial_from_here(g, args.force).expect("afforded");
                (t.held, t.held && t.on_pattern(), t.displacement)
            })
            .collect();
        // among the held offsets: not a knife edge (at least MIN_SUPPORT holding neighbours)
        // first, then on pattern, then the most holding neighbours, then the smallest
        // displacement
        let mut best: Option<(usize, bool, usize, f64)> = None;
        for (i, &(h, on, d)) in trials.iter().enumerate() {
            let support = calibration_neighbours(i).into_iter().filter(|&j| trials[j].0).count();
            let key = |on: bool, s: usize| (s >= MIN_SUPPORT, on, s);
            let better = |(_, bon, s, bd): (usize, bool, usize, f64)| key(on, support).cmp(&key(bon, s)).then(bd.total_cmp(&d)).is_gt();
            if h && best.is_none_or(better) {
                best = Some((i, on, support, d));
            }
        }
        let result = best.map(|(i, on, support, d)| {
            let offset = grid[i];
            let n_held = trials.iter().filter(|t| t.0).count();
            let n_on = trials.iter().filter(|t| t.1).count();
            let line = format!(
                "{object:<12} {g:<20} held from {n_held} of {} offsets ({n_on} on pattern); offset {offset:?} m ({}{support} holding neighbours), displacement {:.1} mm",
                grid.len(),
                if on { "on pattern, " } else { "" },
                1e3 * d
            );
            (offset, line)
        });
        out.push(Calibrated { key: format!("{object}/{g}"), result });
    }
    out
}

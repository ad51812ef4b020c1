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
    /// Calibrate only this object's grasps (repeat for several); the other objects' entries are
    /// copied from the table the library embeds. Default: every object (about 8 minutes).
    #[arg(long = "object", value_name = "NAME")]
    pub objects: Vec<String>,
}

/// Runs the subcommand: for every (object, grasp type), the hold trial from each candidate
/// offset of [`calibration_grid`]. Among the offsets whose trial holds, the one with the most
/// holding lattice neighbours wins, then the smallest displacement, then the first: an offset
/// that holds alone is a knife edge that the demonstrator's variation (object mass and friction,
/// force levels, timing) falls off. The rule-based place (offset 0) is kept when none holds.
pub fn run(args: &CalibrateArgs) -> ExitCode {
    let mut table = BTreeMap::new();
    let grid = calibration_grid();
    let (mut held, mut total) = (0, 0);
    for name in &args.objects {
        if let Err(e) = synergrasp_env::world::find_object(name) {
            eprintln!("synergrasp calibrate: {e}");
            return ExitCode::from(2);
        }
    }
    for o in objects() {
        if !args.objects.is_empty() && !args.objects.iter().any(|n| n == o.name) {
            for (g, _) in &o.affordances {
                let offset = calibrated_offset(o.name, g);
                if offset != [0.0; 3] {
                    table.insert(format!("{}/{g}", o.name), offset);
                }
            }
            continue;
        }
        let mut world = World::new(&HandSpec::default(), o.name).expect("every object builds");
        world.control.extensors = args.extensors;
        for (g, _) in &o.affordances {
            let trials: Vec<(bool, f64)> = grid
                .iter()
                .map(|&offset| {
                    let key = world.preshape_with_offset(g, offset).expect("afforded");
                    world.set_state(&key);
                    let t = world.hold_trial_from_here(g, args.force).expect("afforded");
                    (t.held, t.displacement)
                })
                .collect();
            let mut best: Option<(usize, usize, f64)> = None;
            for (i, &(h, d)) in trials.iter().enumerate() {
                let support = calibration_neighbours(i).into_iter().filter(|&j| trials[j].0).count();
                if h && best.is_none_or(|(_, s, bd)| support > s || (support == s && d < bd)) {
                    best = Some((i, support, d));
                }
            }
            total += 1;
            match best {
                Some((i, support, d)) => {
                    held += 1;
                    let offset = grid[i];
                    let n_held = trials.iter().filter(|t| t.0).count();
                    eprintln!(
                        "{:<12} {:<20} held from {n_held} of {} offsets; offset {offset:?} m ({support} holding neighbours), displacement {:.1} mm",
                        o.name,
                        g,
                        grid.len(),
                        1e3 * d
                    );
                    if offset != [0.0; 3] {
                        table.insert(format!("{}/{g}", o.name), offset);
                    }
                }
                None => eprintln!("{:<12} {:<20} no candidate holds", o.name, g),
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

//! `synergrasp calibrate --out FILE.json`: choose each pre-shape's palm offset by simulation.
use std::collections::BTreeMap;
use std::process::ExitCode;

use synergrasp_env::World;
use synergrasp_env::hand::HandSpec;
use synergrasp_env::objects::objects;
use synergrasp_env::preshape::calibration_grid;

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
}

/// Runs the subcommand: for every (object, grasp type), the hold trial from each candidate
/// offset of [`calibration_grid`]; the first offset whose trial holds with the smallest
/// displacement wins, and the rule-based place (offset 0) is kept when none holds.
pub fn run(args: &CalibrateArgs) -> ExitCode {
    let mut table = BTreeMap::new();
    let grid = calibration_grid();
    let (mut held, mut total) = (0, 0);
    for o in objects() {
        let mut world = World::new(&HandSpec::default(), o.name).expect("every object builds");
        world.control.extensors = args.extensors;
        for (g, _) in &o.affordances {
            let mut best: Option<([f64; 3], f64)> = None;
            for &offset in &grid {
                let key = world.preshape_with_offset(g, offset).expect("afforded");
                world.set_state(&key);
                let t = world.hold_trial_from_here(g, args.force).expect("afforded");
                if t.held && best.is_none_or(|(_, d)| t.displacement < d) {
                    best = Some((offset, t.displacement));
                }
            }
            total += 1;
            match best {
                Some((offset, d)) => {
                    held += 1;
                    eprintln!("{:<12} {:<20} held, offset {:?} m, displacement {:.1} mm", o.name, g, offset, 1e3 * d);
                    if offset != [0.0; 3] {
                        table.insert(format!("{}/{g}", o.name), offset);
                    }
                }
                None => eprintln!("{:<12} {:<20} no candidate holds", o.name, g),
            }
        }
    }
    eprintln!("{held} of {total} grasps hold with their calibrated pre-shape");
    match std::fs::write(&args.out, serde_json::to_string_pretty(&table).expect("plain values") + "\n") {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("synergrasp calibrate: cannot write {}: {e}", args.out.display());
            ExitCode::FAILURE
        }
    }
}

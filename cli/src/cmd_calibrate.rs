//! `synergrasp calibrate --out FILE.json`: choose each pre-shape's palm offset by simulation
//! ([`synergrasp_policies::calibrate`]).
use std::collections::BTreeMap;
use std::process::ExitCode;

use synergrasp_env::calibration::calibrated_offset;
use synergrasp_env::objects::objects;
use synergrasp_policies::calibrate::{Calibrated, CalibrationSettings, ChosenOffset, calibrate_object};

/// Arguments of `synergrasp calibrate`.
#[derive(clap::Args, Debug)]
pub struct CalibrateArgs {
    /// Output table (`env/assets/preshapes.json` is the one the library embeds).
    #[arg(long)]
    pub out: std::path::PathBuf,
    /// Target force of the hold trial on every loaded channel, N (the power disk's palm pads
    /// get half, see `trial_pattern`).
    #[arg(long, default_value_t = synergrasp_env::trials::TRIAL_FORCE_N)]
    pub target_force: f64,
    /// Overwrite --out if it exists (as regenerating `env/assets/preshapes.json` does).
    #[arg(long)]
    pub force: bool,
    /// Use the tendon actuators both ways (flexor-extensor pairs), see ForceControlConfig.
    #[arg(long)]
    pub extensors: bool,
    /// In which grasps the tendons of a loaded digit co-activate (pull together as the digit's
    /// balance needs) instead of only the loaded channels' tendons pulling, see
    /// ForceControlConfig: `pad-grasps` (pinches, tripod, prismatic grasps, parallel extension;
    /// not the grasps that wrap, hook or cup the object), `always` or `never`. Ignored with
    /// `--extensors`.
    #[arg(long, value_parser = crate::coactivation_values(), default_value = "pad-grasps")]
    pub coactivation: synergrasp_env::control::Coactivation,
    /// Calibrate only this object's grasps (repeat for several); the other objects' entries are
    /// copied from the table the library embeds. Default: every object (in parallel: 29 min on 2 cores).
    #[arg(long = "object", value_name = "NAME")]
    pub objects: Vec<String>,
}

/// Runs the subcommand: calibrates the chosen objects in parallel (one world per object) and
/// writes the table, the other objects' entries copied from the embedded one.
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
    let settings = CalibrationSettings { target_force: args.target_force, extensors: args.extensors, coactivation: args.coactivation };
    let per_object: Result<Vec<Vec<Calibrated>>, _> =
        objects().par_iter().filter(|o| chosen(o.name)).map(|o| calibrate_object(&settings, o.name)).collect();
    let per_object = match per_object {
        Ok(p) => p,
        Err(e) => {
            eprintln!("synergrasp calibrate: {e}");
            return ExitCode::FAILURE;
        }
    };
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
            Some(ChosenOffset { offset, report }) => {
                held += 1;
                eprintln!("{report}");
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

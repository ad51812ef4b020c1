//! `synergrasp check`: the world check (every scene, every pre-shape, closing and lifting).
use std::io::Write;
use std::process::ExitCode;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use synergrasp_env::World;
use synergrasp_env::hand::HandSpec;
use synergrasp_env::objects::objects;
use synergrasp_synergies::CHANNELS;

/// Arguments of `synergrasp check`.
#[derive(clap::Args, Debug)]
pub struct CheckArgs {
    /// Target normal force on every loaded channel, N (the power disk's palm pads get half,
    /// see `trial_pattern`).
    #[arg(long, default_value_t = synergrasp_env::trials::TRIAL_FORCE_N)]
    pub target_force: f64,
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
    /// Hold trials per (object, grasp type): the pre-shape itself, then `starts - 1` starts with
    /// the hand's pose jittered as the environment's reset does (`--start-noise`; start k draws
    /// from seed k). The table gives each pair's holds out of its starts.
    #[arg(long, default_value_t = 1)]
    pub starts: usize,
    /// The jittered starts' noise: each hand joint +- this (rad; the palm pads +- a tenth of it,
    /// m), the hand +- a tenth of it per axis (m) [default: the environment's
    /// reset_noise_scale].
    #[arg(long, default_value_t = synergrasp_env::EnvConfig::default().reset_noise_scale)]
    pub start_noise: f64,
    /// Only this object (default: all).
    #[arg(long)]
    pub object: Option<String>,
    /// Also write the table as JSON to this file.
    #[arg(long)]
    pub save_json: Option<std::path::PathBuf>,
    /// Overwrite the --save-json file if it exists.
    #[arg(long)]
    pub force: bool,
    /// Instead of the hold trials, measure force tracking on the fixed object (welded in
    /// place): the steady-state error of every loaded channel in contact after a step of
    /// `--target-force` N, per (object, grasp type).
    #[arg(long)]
    pub tracking: bool,
}

/// Runs the subcommand.
pub fn run(args: &CheckArgs) -> ExitCode {
    if let Some(name) = &args.object
        && let Err(e) = synergrasp_env::world::find_object(name)
    {
        eprintln!("synergrasp check: {e}");
        return ExitCode::from(2);
    }
    if args.starts == 0 || !(args.start_noise.is_finite() && (0.0..=0.2).contains(&args.start_noise)) {
        eprintln!("synergrasp check: --starts must be at least 1 and --start-noise in 0..0.2, got {} and {}", args.starts, args.start_noise);
        return ExitCode::from(2);
    }
    if let Err(e) = crate::output::Policy::new(args.force).maybe_file("--save-json", args.save_json.as_ref()) {
        eprintln!("synergrasp check: {e}");
        return ExitCode::from(2);
    }
    match execute(args, &mut std::io::stdout()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("synergrasp check: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Runs the trials of `args` (the table goes to `w`) and writes `--save-json`.
pub fn execute(args: &CheckArgs, w: &mut dyn Write) -> Result<(), String> {
    let io = |e: std::io::Error| format!("cannot print: {e}");
    let mut trials = Vec::new();
    // the jittered starts' trials
    let mut starts = Vec::new();
    for o in objects().iter().filter(|o| args.object.as_deref().is_none_or(|n| n == o.name)) {
        let mut world = World::new(&HandSpec::default(), o.name).map_err(|e| e.to_string())?;
        world.control.extensors = args.extensors;
        world.control.coactivation = args.coactivation;
        if args.tracking {
            let (mut n, mut within) = (0, 0);
            for (g, _) in &o.affordances {
                let t = world.tracking_trial(g, args.target_force).expect("afforded grasp");
                let errs = t.tracking_errors();
                n += errs.len();
                within += errs.iter().filter(|(_, e)| e.abs() < 0.10).count();
                let row: Vec<String> = errs.iter().map(|(c, e)| format!("{} {:+.0}%", CHANNELS[*c].name, 100.0 * e)).collect();
                writeln!(w, "{:<12} {:<20} {}", o.name, g, row.join(", ")).map_err(io)?;
            }
            writeln!(w, "{:<12} {within} of {n} channels in contact track within 10 %", o.name).map_err(io)?;
            continue;
        }
        for (g, _) in &o.affordances {
            let mut held = 0;
            for start in 1..args.starts {
                world.reset_to(g).map_err(|e| e.to_string())?;
                let mut rng = ChaCha8Rng::seed_from_u64(start as u64);
                world.jitter_hand_pose(&world.hand_joints(), args.start_noise, &mut rng);
                world.data.forward();
                let t = world.hold_trial_from_here(g, args.target_force).map_err(|e| e.to_string())?;
                held += t.held as usize;
                starts.push(t);
            }
            let t = world.hold_trial(g, args.target_force).expect("afforded grasp");
            held += t.held as usize;
            let starts_held = if args.starts > 1 { format!("  {held} of {} starts held", args.starts) } else { String::new() };
            let worst = t
                .tracking_error()
                .map(|(c, e)| format!("{} {:+.0}%", CHANNELS[c].name, 100.0 * e))
                .unwrap_or_else(|| "-".into());
            let eps = t.quality.map_or("-".into(), |q| format!("{:.4}", q.epsilon));
            let missing = if t.missing_contacts.is_empty() { "-".to_string() } else { t.missing_contacts.join(", ") };
            writeln!(
                w,
                "{:<12} {:<20} {:<5} displacement {:>6.1} mm  lift {:>6.1} mm  epsilon {:<7} worst tracking {:<22} outside zones {:>3.0} %  required, not carried: {missing}{starts_held}",
                t.object, t.grasp, if t.held { "held" } else { "FAIL" }, 1e3 * t.displacement, 1e3 * t.lift, eps, worst, 100.0 * t.outside_zones_share
            )
            .map_err(io)?;
            trials.push(t);
        }
    }
    if args.tracking {
        return Ok(());
    }
    let held = trials.iter().filter(|t| t.held).count();
    writeln!(w, "{held} of {} grasps held the object for 2 s after a 10 cm lift", trials.len()).map_err(io)?;
    if args.starts > 1 {
        let all = held + starts.iter().filter(|t| t.held).count();
        writeln!(w, "{all} of {} trials held over {} starts per grasp (start noise {})", trials.len() * args.starts, args.starts, args.start_noise).map_err(io)?;
    }
    if let Some(path) = &args.save_json {
        // the pre-shapes' trials, then (with --starts) the jittered ones, pair by pair
        let json = if args.starts > 1 { serde_json::json!({ "preshape": trials, "jittered": starts }) } else { serde_json::to_value(&trials).expect("plain values") };
        std::fs::write(path, serde_json::to_string_pretty(&json).expect("plain values")).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    }
    Ok(())
}

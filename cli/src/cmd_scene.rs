//! `synergrasp scene --object NAME --grasp NAME --out FILE.xml`.
use std::process::ExitCode;

use synergrasp_env::World;
use synergrasp_env::hand::HandSpec;

/// Arguments of `synergrasp scene`.
#[derive(clap::Args, Debug)]
pub struct SceneArgs {
    /// Object name (see `synergrasp list objects`).
    #[arg(long)]
    pub object: String,
    /// Grasp type name (see `synergrasp list grasps`); it must be one the object affords.
    #[arg(long)]
    pub grasp: String,
    /// Output MJCF file; the `mujoco` Python package loads it as it is.
    #[arg(long)]
    pub out: std::path::PathBuf,
    /// Body height of the MMM hand model in m (hand length = 0.108 x this).
    #[arg(long, default_value_t = 1.75)]
    pub body_height: f64,
    /// Overwrite --out if it exists.
    #[arg(long)]
    pub force: bool,
}

/// Runs the subcommand.
pub fn run(args: &SceneArgs) -> ExitCode {
    let hand = HandSpec { body_height: args.body_height, ..HandSpec::default() };
    let xml = World::new(&hand, &args.object).and_then(|w| w.scene_xml_for(&args.grasp));
    let xml = xml.map_err(|e| e.to_string()).and_then(|xml| crate::output::Policy::new(args.force).file("--out", &args.out).map(|()| xml));
    match xml {
        Ok(xml) => match std::fs::write(&args.out, xml) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("synergrasp scene: cannot write {}: {e}", args.out.display());
                ExitCode::FAILURE
            }
        },
        Err(e) => {
            eprintln!("synergrasp scene: {e}");
            ExitCode::from(2)
        }
    }
}

//! `synergrasp assets --out DIR`: write the hand, object and scene MJCF files.
use std::process::ExitCode;

use synergrasp_env::hand::HandSpec;
use synergrasp_env::assets::asset_files;

/// Arguments of `synergrasp assets`.
#[derive(clap::Args, Debug)]
pub struct AssetsArgs {
    /// Folder to write `hand/`, `objects/` and `scenes/` into (the repository keeps them in
    /// `env/assets`).
    #[arg(long)]
    pub out: std::path::PathBuf,
    /// Write into --out even when it is not empty (files of the same names are replaced; this
    /// is how `env/assets` is regenerated).
    #[arg(long)]
    pub force: bool,
}

/// Runs the subcommand.
pub fn run(args: &AssetsArgs) -> ExitCode {
    // writing the shipped assets is this command's job
    let outputs = crate::output::Policy { force: args.force, into_assets: true };
    if let Err(e) = outputs.folder("--out", &args.out) {
        eprintln!("synergrasp assets: {e}");
        return ExitCode::from(2);
    }
    let files = match asset_files(&HandSpec::default()) {
        Ok(f) => f,
        Err(e) => {
            eprintln!("synergrasp assets: {e}");
            return ExitCode::FAILURE;
        }
    };
    for (rel, content) in files {
        let path = args.out.join(&rel);
        let written = path.parent().map_or(Ok(()), std::fs::create_dir_all).and_then(|()| std::fs::write(&path, content));
        if let Err(e) = written {
            eprintln!("synergrasp assets: cannot write {}: {e}", path.display());
            return ExitCode::FAILURE;
        }
    }
    ExitCode::SUCCESS
}

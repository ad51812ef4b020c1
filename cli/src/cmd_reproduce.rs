//! `synergrasp reproduce --out DIR [--quick]`: the whole pipeline, stage by stage, into one
//! folder with a report: the world check, the demonstrations, the static and the dynamic
//! synergies, their evaluation (the paper's figures), the ablation over the action spaces, the
//! speed figures, and `REPORT.md`.
//!
//! Each stage runs this same binary's subcommand; a stage whose command line and input files
//! have not changed since its last run (`DIR/stages.json` keeps a sha256 of both per stage) and
//! whose outputs exist is skipped.
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::Instant;

use sha2::{Digest, Sha256};

/// Arguments of `synergrasp reproduce`.
#[derive(clap::Args, Debug)]
pub struct ReproduceArgs {
    /// Output folder (created): the stages' JSON, models, plots and REPORT.md.
    #[arg(long, default_value = "results")]
    pub out: PathBuf,
    /// Try it in a few minutes: 100 + 100 training epochs instead of the paper's 1500 + 1500, 5
    /// episodes per ablation cell instead of 20, a shorter benchmark.
    #[arg(long)]
    pub quick: bool,
    /// Run every stage even when its inputs have not changed.
    #[arg(long)]
    pub force: bool,
    /// Also replace the results section of this README (between its results markers; the
    /// project's README.md: `synergrasp reproduce --update-readme README.md`) with the report's
    /// tables, so that its figures are the run's and none is copied by hand. The rest of the
    /// file is kept; a file without the markers is refused.
    #[arg(long)]
    pub update_readme: Option<PathBuf>,
}

struct Stage {
    name: &'static str,
    args: Vec<String>,
    inputs: Vec<PathBuf>,
    outputs: Vec<PathBuf>,
    /// Where the stage's stdout goes, when it is the stage's result (JSON).
    stdout: Option<PathBuf>,
}

fn file_sha(p: &Path) -> Result<String, String> {
    let b = std::fs::read(p).map_err(|e| format!("cannot read {}: {e}", p.display()))?;
    Ok(format!("{:x}", Sha256::digest(&b)))
}

fn stage_key(s: &Stage) -> Result<String, String> {
    let mut h = Sha256::new();
    h.update(env!("CARGO_PKG_VERSION"));
    for a in &s.args {
        h.update(a.as_bytes());
        h.update([0]);
    }
    for i in &s.inputs {
        h.update(file_sha(i)?.as_bytes());
    }
    // the binary itself: a rebuilt synergrasp may compute other results
    if let Ok(exe) = std::env::current_exe() {
        h.update(file_sha(&exe)?.as_bytes());
    }
    Ok(format!("{:x}", h.finalize()))
}

/// Runs the subcommand.
pub fn run(args: &ReproduceArgs) -> ExitCode {
    match reproduce(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("synergrasp reproduce: {e}");
            ExitCode::from(2)
        }
    }
}

fn reproduce(args: &ReproduceArgs) -> Result<(), String> {
    let out = &args.out;
    // the folder is reproduce's own (its stages.json says so): it replaces its stages' outputs
    // there; any other non-empty folder is refused
    crate::output::Policy::new(out.join("stages.json").is_file()).folder("--out", out).map_err(|e| {
        if e.contains("not empty") { format!("--out {}: the folder is not empty and is not a reproduce folder (no stages.json); choose a new or empty folder", out.display()) } else { e }
    })?;
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let p = |name: &str| out.join(name);
    let s = |p: PathBuf| p.display().to_string();
    let (epochs, episodes, bench_episodes) = if args.quick { (100, 5, 5) } else { (1500, 20, 30) };
    let stages = vec![
        Stage { name: "world check", args: vec!["check".into(), "--save-json".into(), s(p("world_check.json"))], inputs: vec![], outputs: vec![p("world_check.json")], stdout: None },
        Stage {
            name: "demonstrations",
            args: vec!["demos".into(), "--out".into(), s(p("demos.npz")), "--save-summary".into(), s(p("demos_summary.json"))],
            inputs: vec![],
            outputs: vec![p("demos.npz"), p("demos_summary.json")],
            stdout: None,
        },
        Stage {
            name: "dynamic synergies",
            args: vec![
                "train-dynamic".into(),
                "--data".into(),
                s(p("demos.npz")),
                "--out".into(),
                s(p("dynamic.safetensors")),
                "--save-temporal".into(),
                s(p("dynamic_temporal.safetensors")),
                "--epochs-pretrain".into(),
                epochs.to_string(),
                "--epochs-full".into(),
                epochs.to_string(),
                "--save-json".into(),
                s(p("dynamic.json")),
            ],
            inputs: vec![p("demos.npz")],
            outputs: vec![p("dynamic.safetensors"), p("dynamic_temporal.safetensors"), p("dynamic.json")],
            stdout: None,
        },
        Stage {
            name: "evaluation",
            args: vec![
                "evaluate".into(),
                "--data".into(),
                s(p("demos.npz")),
                "--out".into(),
                s(p("evaluate.json")),
                "--save-plots".into(),
                s(p("plots")),
                "--save-static-model".into(),
                s(p("static.safetensors")),
                "--dynamic".into(),
                s(p("dynamic.safetensors")),
                "--dynamic-temporal".into(),
                s(p("dynamic_temporal.safetensors")),
            ],
            inputs: vec![p("demos.npz"), p("dynamic.safetensors"), p("dynamic_temporal.safetensors")],
            outputs: vec![p("evaluate.json"), p("static.safetensors")],
            stdout: None,
        },
        Stage {
            name: "ablation",
            args: vec!["ablate".into(), "--config".into(), s(p("ablation.toml")), "--out".into(), s(p("ablation"))],
            inputs: vec![p("ablation.toml"), p("demos.npz"), p("static.safetensors"), p("dynamic.safetensors"), p("dynamic_temporal.safetensors")],
            outputs: vec![p("ablation/ablation.json")],
            stdout: None,
        },
        Stage {
            name: "speed",
            args: vec!["bench".into(), "--json".into(), "--episodes".into(), bench_episodes.to_string()],
            inputs: vec![],
            outputs: vec![p("bench.json")],
            stdout: Some(p("bench.json")),
        },
    ];
    // the ablation runs on the models just made
    let mut abl = crate::cmd_ablate::load_config(None)?;
    abl.episodes = episodes;
    abl.data = p("demos.npz");
    abl.env.static_model = Some(p("static.safetensors"));
    abl.env.dynamic_model = Some(p("dynamic.safetensors"));
    abl.env.dynamic_temporal = Some(p("dynamic_temporal.safetensors"));
    let text = format!("# written by `synergrasp reproduce`{}\n{}", if args.quick { " --quick" } else { "" }, toml::to_string(&abl).map_err(|e| e.to_string())?);
    if std::fs::read_to_string(p("ablation.toml")).ok().as_deref() != Some(text.as_str()) {
        std::fs::write(p("ablation.toml"), &text).map_err(|e| format!("cannot write ablation.toml: {e}"))?;
    }
    let manifest_path = p("stages.json");
    let mut manifest: BTreeMap<String, String> = std::fs::read_to_string(&manifest_path).ok().and_then(|t| serde_json::from_str(&t).ok()).unwrap_or_default();
    let exe = std::env::current_exe().map_err(|e| format!("cannot find this program: {e}"))?;
    let mut timings: Vec<(String, f64, bool)> = Vec::new();
    let total = Instant::now();
    for (i, st) in stages.iter().enumerate() {
        let key = stage_key(st)?;
        let fresh = st.outputs.iter().all(|o| o.exists()) && manifest.get(st.name) == Some(&key);
        if fresh && !args.force {
            eprintln!("[{}/{}] {}: up to date", i + 1, stages.len(), st.name);
            timings.push((st.name.into(), 0.0, true));
            continue;
        }
        eprintln!("[{}/{}] {}: synergrasp {}", i + 1, stages.len(), st.name, st.args.join(" "));
        let t = Instant::now();
        let mut cmd = Command::new(&exe);
        cmd.args(&st.args);
        if st.stdout.is_none() {
            cmd.arg("--force"); // its outputs are this folder's, made by the last run of the stage
        }
        let status = if let Some(path) = &st.stdout {
            let o = cmd.stderr(std::process::Stdio::inherit()).output().map_err(|e| format!("{}: {e}", st.name))?;
            std::fs::write(path, &o.stdout).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
            o.status
        } else {
            // the stage's table goes to stderr too: stdout stays the report's
            cmd.stdout(std::process::Stdio::from(std::io::stderr())).status().map_err(|e| format!("{}: {e}", st.name))?
        };
        if !status.success() {
            return Err(format!("stage '{}' failed ({status}); its output is above", st.name));
        }
        manifest.insert(st.name.into(), stage_key(st)?);
        std::fs::write(&manifest_path, serde_json::to_string_pretty(&manifest).expect("strings")).map_err(|e| format!("cannot write {}: {e}", manifest_path.display()))?;
        timings.push((st.name.into(), t.elapsed().as_secs_f64(), false));
    }
    let report = crate::report::write(out, args.quick, &timings, total.elapsed().as_secs_f64())?;
    if let Some(readme) = &args.update_readme {
        let text = std::fs::read_to_string(readme).map_err(|e| format!("cannot read {}: {e}", readme.display()))?;
        let section = crate::report::readme_section(&std::fs::read_to_string(&report).map_err(|e| format!("cannot read {}: {e}", report.display()))?);
        let spliced = crate::report::splice_readme(&text, &section).map_err(|e| format!("{}: {e}", readme.display()))?;
        std::fs::write(readme, spliced).map_err(|e| format!("cannot write {}: {e}", readme.display()))?;
        eprintln!("results written into {}", readme.display());
    }
    println!("{}", report.display());
    Ok(())
}

//! The stages of a reproduction run (`synergrasp reproduce`), skipped when up to date: a stage
//! whose command line, input files and program have not changed since its last run (the folder's
//! `stages.json` keeps a sha256 of them per stage) and whose outputs exist is not run again.
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use sha2::{Digest, Sha256};

use crate::report::StageTiming;

/// One stage: what it reads and writes, and the function that runs it.
pub struct Stage<'a> {
    /// Its name (the key in `stages.json`, the report's timing table).
    pub name: &'static str,
    /// The command line that does the same, program first (printed, and part of the key).
    pub command: Vec<String>,
    /// The files it reads (their contents are part of the key).
    pub inputs: Vec<PathBuf>,
    /// The files it writes (all must exist for it to be skipped).
    pub outputs: Vec<PathBuf>,
    /// Runs it.
    pub run: Box<dyn FnMut() -> Result<(), String> + 'a>,
}

fn file_sha(p: &Path) -> Result<String, String> {
    let b = std::fs::read(p).map_err(|e| format!("cannot read {}: {e}", p.display()))?;
    Ok(format!("{:x}", Sha256::digest(&b)))
}

/// The stage's key: `version`, its command line, its inputs' and `program`'s sha256 (a rebuilt
/// program may compute other results).
fn stage_key(s: &Stage<'_>, version: &str, program: Option<&Path>) -> Result<String, String> {
    let mut h = Sha256::new();
    h.update(version);
    for a in &s.command {
        h.update(a.as_bytes());
        h.update([0]);
    }
    for i in &s.inputs {
        h.update(file_sha(i)?.as_bytes());
    }
    if let Some(exe) = program {
        h.update(file_sha(exe)?.as_bytes());
    }
    Ok(format!("{:x}", h.finalize()))
}

/// Runs the stages in order into the folder `out` (its `stages.json` records each finished
/// stage's key), skipping the up-to-date ones unless `force`; the progress lines go to `log`.
/// Returns each stage's timing.
pub fn run_stages(out: &Path, stages: &mut [Stage<'_>], force: bool, version: &str, program: Option<&Path>, log: &mut dyn Write) -> Result<Vec<StageTiming>, String> {
    let manifest_path = out.join("stages.json");
    let mut manifest: BTreeMap<String, String> = std::fs::read_to_string(&manifest_path).ok().and_then(|t| serde_json::from_str(&t).ok()).unwrap_or_default();
    let mut timings = Vec::new();
    let n = stages.len();
    for (i, st) in stages.iter_mut().enumerate() {
        let key = stage_key(st, version, program)?;
        let fresh = st.outputs.iter().all(|o| o.exists()) && manifest.get(st.name) == Some(&key);
        if fresh && !force {
            writeln!(log, "[{}/{n}] {}: up to date", i + 1, st.name).ok();
            timings.push(StageTiming { name: st.name.into(), seconds: 0.0, skipped: true });
            continue;
        }
        writeln!(log, "[{}/{n}] {}: {}", i + 1, st.name, st.command.join(" ")).ok();
        let t = Instant::now();
        (st.run)().map_err(|e| format!("stage '{}' failed: {e}", st.name))?;
        manifest.insert(st.name.into(), stage_key(st, version, program)?);
        std::fs::write(&manifest_path, serde_json::to_string_pretty(&manifest).expect("strings")).map_err(|e| format!("cannot write {}: {e}", manifest_path.display()))?;
        timings.push(StageTiming { name: st.name.into(), seconds: t.elapsed().as_secs_f64(), skipped: false });
    }
    Ok(timings)
}

#[cfg(test)]
mod tests {
    use std::cell::Cell;

    use super::*;

    #[test]
    fn a_stage_runs_again_only_when_its_inputs_change_or_its_outputs_are_missing_or_forced() {
        let dir = std::env::temp_dir().join(format!("synergrasp-stages-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (input, output) = (dir.join("in.txt"), dir.join("out.txt"));
        std::fs::write(&input, "a").unwrap();
        let runs = Cell::new(0);
        let go = |force: bool| {
            let mut stages = vec![Stage {
                name: "copy",
                command: vec!["copy".into()],
                inputs: vec![input.clone()],
                outputs: vec![output.clone()],
                run: Box::new(|| {
                    runs.set(runs.get() + 1);
                    std::fs::copy(&input, &output).map(|_| ()).map_err(|e| e.to_string())
                }),
            }];
            run_stages(&dir, &mut stages, force, "0", None, &mut std::io::sink()).unwrap()
        };
        assert!(!go(false)[0].skipped);
        let t = go(false);
        assert!(t[0].skipped && t[0].seconds == 0.0 && runs.get() == 1, "up to date: skipped");
        std::fs::write(&input, "b").unwrap();
        go(false);
        assert_eq!(runs.get(), 2, "a changed input runs it again");
        std::fs::remove_file(&output).unwrap();
        go(false);
        assert_eq!(runs.get(), 3, "a missing output runs it again");
        go(true);
        assert_eq!(runs.get(), 4, "--force runs it again");
        let manifest: BTreeMap<String, String> = serde_json::from_str(&std::fs::read_to_string(dir.join("stages.json")).unwrap()).unwrap();
        assert!(manifest.contains_key("copy"));
        std::fs::remove_dir_all(&dir).ok();
    }
}

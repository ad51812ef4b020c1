//! Replays the inputs that fuzzing found bugs with (`fuzz/regressions/<target>/*`, and the open
//! findings `fuzz/findings/<target>/*`) through the same checks as the fuzz targets
//! ([`synergrasp_tests::fault_checks`]).

use std::path::{Path, PathBuf};

use synergrasp_tests::fault_checks as check;
use synergrasp_tests::passes_under_memory_limit;

fn replay(folder: &str) -> usize {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fuzz").join(folder);
    let mut n = 0;
    for (target, f) in check::TARGETS {
        let Ok(dir) = std::fs::read_dir(root.join(target)) else { continue };
        let mut files: Vec<PathBuf> = dir.filter_map(|e| e.ok().map(|e| e.path())).filter(|p| p.is_file()).collect();
        files.sort();
        for p in files {
            let bytes = std::fs::read(&p).unwrap();
            let r = std::panic::catch_unwind(|| f(&bytes));
            assert!(r.is_ok(), "{target}: {} fails its check", p.display());
            n += 1;
        }
    }
    n
}

/// Every input under `fuzz/regressions/<target>/` (inputs the fuzzer found bugs with that are
/// fixed, as the final bytes given to the loader) passes its target's checks.
#[test]
fn fuzz_regressions_replay_clean() {
    eprintln!("{} fuzz regressions replayed", replay("regressions"));
}

/// The open findings, `fuzz/findings/<target>/`: none at present (every finding so far is
/// fixed and its inputs are under `fuzz/regressions/`), so this replays nothing. An input added
/// there fails here until its fix (docs/robustness.md) is in: add it together with an
/// `#[ignore = "..."]` on this test naming the finding, then move it to `fuzz/regressions/`
/// with the fix.
#[test]
fn fuzz_findings_replay_clean() {
    eprintln!("{} fuzz findings replayed", replay("findings"));
}

/// The former `epsilon_cone` findings (docs/robustness.md, findings 1 and 5: gigabytes and an
/// abort after 14-33 s, or 2.8 s for the overflowing normal) replayed in a child process under
/// a 1 GiB address-space limit, each within 20 s (about 1.1-1.4 s and 120-150 MB each with the
/// facet budget on the machine that measured it).
#[test]
fn the_fixed_quality_findings_run_in_bounded_memory_and_time() {
    assert!(passes_under_memory_limit("replay_the_fixed_quality_findings", 1024), "the child failed (see its output above)");
}

#[test]
#[ignore = "run by the_fixed_quality_findings_run_in_bounded_memory_and_time under a memory limit"]
fn replay_the_fixed_quality_findings() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fuzz/regressions/quality_problem");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir).unwrap().filter_map(|e| e.ok().map(|e| e.path())).collect();
    files.sort();
    for name in ["epsilon-cone-oom.json", "epsilon-cone-oom-force-ratio-1e6.json", "epsilon-cone-oom-tiny-forces.json", "normal-length-overflow.json"] {
        assert!(files.iter().any(|p| p.ends_with(name)), "{name} is not in {}", dir.display());
    }
    for p in files {
        let t0 = std::time::Instant::now();
        check::quality_problem(&std::fs::read(&p).unwrap());
        let t = t0.elapsed();
        eprintln!("{}: {t:?}", p.display());
        assert!(t.as_secs_f64() < 20.0, "{} took {t:?}", p.display());
    }
}

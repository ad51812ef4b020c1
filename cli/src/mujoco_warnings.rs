//! MuJoCo's warnings during a command: collected by the handler of
//! [`synergrasp_env::mujoco_warnings`] (installed before the command's first MuJoCo call) and
//! summed up on stderr when it ends, not printed one by one.

pub use synergrasp_env::mujoco_warnings::{collected, install};

/// Prints the collected warnings on stderr, if there were any.
pub fn report() {
    let seen = collected();
    if seen.is_empty() {
        return;
    }
    let total: usize = seen.iter().map(|s| s.1).sum();
    eprintln!(
        "MuJoCo warned {total} time{} (unstable physics: MuJoCo reset the state, and the demonstrations or episodes it happened in were dropped or ended, as reported above):",
        if total == 1 { "" } else { "s" }
    );
    for (k, n) in seen {
        eprintln!("  {n} x {k}");
    }
}


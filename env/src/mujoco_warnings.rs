//! MuJoCo's warnings, collected by kind instead of printed one by one: the handler that the
//! command line (`synergrasp`, which sums them up when a command ends) and the Python module
//! (`synergrasp.mujoco_warnings()`) install, and that every [`World`](crate::World) installs
//! when the program has set none ([`install_unless_set`]).
//!
//! MuJoCo's default handler prints every warning to stdout and appends it to `MUJOCO_LOG.TXT` in
//! the working directory. When a demonstration's or an episode's physics goes unstable, MuJoCo
//! warns and resets the state; synergrasp sees that in `mjData.warning` and drops the
//! demonstration (`synergrasp demos` counts them) or ends the episode (`info.sim_unstable`), so
//! the messages are expected, and many: the default recording raises 6, earlier recordings up
//! to 25, each flooding the progress bar and leaving the log file behind. This handler counts
//! them per kind instead ([`collected`]); where they came from in past recordings (light pinched
//! objects that had already left the hand): `docs/decisions/mujoco-warnings.md`.

use std::collections::BTreeMap;
use std::ffi::{CStr, c_char};
use std::sync::Mutex;

static SEEN: Mutex<BTreeMap<String, usize>> = Mutex::new(BTreeMap::new());

/// The kind of a warning: its text without the simulation time, which differs every time.
fn kind(text: &str) -> &str {
    text.split(" Time = ").next().unwrap_or_default().trim()
}

unsafe extern "C" fn on_warning(msg: *const c_char) {
    // nothing may unwind into MuJoCo's C code
    let _ = std::panic::catch_unwind(|| {
        // SAFETY: MuJoCo passes a NUL-terminated message (or null, handled)
        let text = if msg.is_null() { std::borrow::Cow::Borrowed("") } else { unsafe { CStr::from_ptr(msg) }.to_string_lossy() };
        // a kind seen before is counted without allocating: a warning ends an episode inside
        // `step`, which allocates nothing after reset
        let mut seen = SEEN.lock().unwrap_or_else(|e| e.into_inner());
        match seen.get_mut(kind(&text)) {
            Some(n) => *n += 1,
            None => {
                seen.insert(kind(&text).to_string(), 1);
            }
        }
    });
}

/// Installs the collecting handler, for the whole process (MuJoCo has one handler). Best before
/// the first MuJoCo call: warnings before it went to MuJoCo's default handler.
pub fn install() {
    // SAFETY: one pointer-sized store into the static that MuJoCo reads when it warns; the
    // handler is thread-safe and never unwinds
    unsafe {
        mujoco_rs::mujoco_c::mju_user_warning = Some(on_warning);
    }
}

/// Installs the collecting handler unless a handler is set already (by the program, before its
/// first world): every [`World`](crate::World) calls this when it is built, so that a Rust
/// program's warnings are collected as the command line's and the Python module's are, instead
/// of flooding stdout and leaving `MUJOCO_LOG.TXT` in the working directory (the test suite
/// left one in `env/` and `tests/`, and printed 15 warnings). Looks once per process.
pub fn install_unless_set() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // SAFETY: a pointer-sized read of the static that MuJoCo reads when it warns
        if unsafe { *std::ptr::addr_of!(mujoco_rs::mujoco_c::mju_user_warning) }.is_none() {
            install();
        }
    });
}

/// The warnings collected so far: (kind, count), most frequent first.
pub fn collected() -> Vec<(String, usize)> {
    let mut v: Vec<(String, usize)> = SEEN.lock().unwrap_or_else(|e| e.into_inner()).iter().map(|(k, &n)| (k.clone(), n)).collect();
    v.sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn warnings_are_collected_by_kind_and_not_written_to_a_log_file() {
        install();
        let dir = std::env::current_dir().unwrap();
        let log = dir.join("MUJOCO_LOG.TXT");
        let before = std::fs::metadata(&log).ok().map(|m| m.len());
        for t in ["0.5000", "1.2500"] {
            let msg = std::ffi::CString::new(format!("Nan, Inf or huge value in QACC at DOF 34. The simulation is unstable. Time = {t}.")).unwrap();
            // SAFETY: a NUL-terminated message with no format directives
            unsafe { mujoco_rs::mujoco_c::mju_warning(msg.as_ptr()) };
        }
        let seen = collected();
        assert!(seen.contains(&("Nan, Inf or huge value in QACC at DOF 34. The simulation is unstable.".to_string(), 2)), "{seen:?}");
        // MuJoCo's default handler would have appended to the log in the working directory
        assert_eq!(std::fs::metadata(&log).ok().map(|m| m.len()), before);
    }

    #[test]
    fn a_world_installs_the_collecting_handler() {
        crate::World::new(&crate::hand::HandSpec::default(), "marker").unwrap();
        // SAFETY: a pointer-sized read of the static MuJoCo reads when it warns
        let handler = unsafe { *std::ptr::addr_of!(mujoco_rs::mujoco_c::mju_user_warning) };
        assert_eq!(handler.map(|f| f as *const () as usize), Some(on_warning as *const () as usize));
    }
}

//! A program's own MuJoCo warning handler, set before its first world, stays in place (a
//! binary of its own: the handler is one per process).

use synergrasp_env::World;
use synergrasp_env::hand::HandSpec;

unsafe extern "C" fn mine(_msg: *const std::ffi::c_char) {}

#[test]
fn a_world_keeps_the_programs_own_warning_handler() {
    // SAFETY: set before this binary's first MuJoCo call; the handler does nothing
    unsafe { mujoco_rs::mujoco_c::mju_user_warning = Some(mine) };
    World::new(&HandSpec::default(), "marker").unwrap();
    // SAFETY: a pointer-sized read of the static MuJoCo reads when it warns
    let handler = unsafe { *std::ptr::addr_of!(mujoco_rs::mujoco_c::mju_user_warning) };
    assert_eq!(handler.map(|f| f as *const () as usize), Some(mine as *const () as usize));
}

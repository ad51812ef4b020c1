//! MuJoCo links and steps (checks the set-up: library path and rpath).
use mujoco_rs::prelude::*;

#[test]
fn mujoco_steps_a_falling_box() {
    let model = MjModel::from_xml_string(
        r#"<mujoco><worldbody><body pos="0 0 1"><freejoint/><geom type="box" size=".1 .1 .1"/></body></worldbody></mujoco>"#,
    )
    .unwrap();
    let mut data = model.make_data();
    for _ in 0..100 {
        data.step();
    }
    let z = data.qpos()[2];
    // free fall for 0.2 s (timestep 2 ms): z = 1 - g t^2 / 2 within semi-implicit Euler error
    assert!((z - (1.0 - 0.5 * 9.81 * 0.04)).abs() < 0.01, "z = {z}");
}

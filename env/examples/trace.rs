//! Traces one hold trial (development aid).
use synergrasp_env::control::ForceController;
fn main() {
    let o = std::env::args().nth(1).unwrap();
    let g = std::env::args().nth(2).unwrap();
    let mut w = synergrasp_env::World::new(&Default::default(), &o).unwrap();
    w.reset_to(&g).unwrap();
    let gt = synergrasp_synergies::taxonomy::grasp_by_name(&g).unwrap();
    let target: [f64; 18] = std::array::from_fn(|i| if gt.channels.contains(i) { 5.0 } else { 0.0 });
    let mut ctl = ForceController::new(w.data.model(), synergrasp_env::control::ForceControlConfig { extensors: std::env::var("EXT").is_ok(), ..Default::default() });
    let n: usize = std::env::args().nth(3).map(|s| s.parse().unwrap()).unwrap_or(400);
    for step in 0..n {
        ctl.apply(&mut w.data, &target);
        w.data.step();
        if step % 20 == 0 {
            let z = w.data.xipos()[w.ids.object_body][2];
            let mind = w.data.contact().iter().map(|c| c.dist).fold(0.0, f64::min);
            let tf: Vec<String> = ctl.tendon_force.iter().map(|t| format!("{t:.0}")).collect();
            let touch: Vec<String> = w.touch().iter().map(|t| format!("{t:.1}")).collect();
            let pp = w.data.xpos()[w.ids.palm_body]; let mp = w.data.mocap_pos()[0];
            if step % 100 == 0 || step < 60 { println!("{step} palm=[{:.3} {:.3} {:.3}] mocap=[{:.3} {:.3} {:.3}] z={z:.4}", pp[0], pp[1], pp[2], mp[0], mp[1], mp[2]); println!("{step} z={z:.4} ncon={} mind={mind:.4} T=[{}] touch=[{}]", w.data.ffi().ncon, tf.join(" "), touch.join(" ")); }
        }
    }
    let q: Vec<String> = w.data.qpos().iter().map(|v| v.to_string()).collect();
    let mp = w.data.mocap_pos()[0];
    let mq = w.data.mocap_quat()[0];
    std::fs::write("/tmp/dev/state.txt", format!("{}\n{} {} {}\n{} {} {} {}\n", q.join(" "), mp[0], mp[1], mp[2], mq[0], mq[1], mq[2], mq[3])).unwrap();
}

//! Hold trials for every (object, grasp) pair (development aid).
fn main() {
    let only: Option<String> = std::env::args().nth(1).filter(|s| s != "all");
    let force: f64 = std::env::args().nth(2).map(|s| s.parse().unwrap()).unwrap_or(3.0);
    for o in synergrasp_env::objects::objects() {
        if only.as_deref().is_some_and(|n| n != o.name) { continue; }
        let mut w = synergrasp_env::World::new(&Default::default(), o.name).unwrap();
        w.control.extensors = std::env::var("EXT").is_ok();
        for (g, _) in o.affordances.clone() {
            let t = w.hold_trial(g, force).unwrap();
            let err: Vec<String> = (0..18).filter(|&i| t.target[i] > 0.0).map(|i| format!("{:.1}", t.measured[i])).collect();
            println!("{:12} {:20} held={} disp={:.4} lift={:.3} warn={} meas=[{}]", t.object, t.grasp, t.held, t.displacement, t.lift, t.warnings, err.join(" "));
        }
    }
}

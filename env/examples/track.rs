//! Force tracking on fixed objects (development aid).
fn main() {
    for o in synergrasp_env::objects::objects() {
        let mut w = synergrasp_env::World::new(&Default::default(), o.name).unwrap();
        w.control.extensors = std::env::var("EXT").is_ok();
        for (g, _) in o.affordances.clone() {
            let t = w.tracking_trial(g, 5.0).unwrap();
            let e: Vec<String> = t.tracking_errors().iter().map(|(c, e)| format!("{}:{:+.0}%", synergrasp_synergies::CHANNELS[*c].name, 100.0 * e)).collect();
            println!("{:12} {:20} {}", o.name, g, e.join(" "));
        }
    }
}

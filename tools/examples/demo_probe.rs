//! Prints one demonstration's recorded forces per channel (a measurement tool).
use synergrasp_env::World;
use synergrasp_env::hand::HandSpec;
use synergrasp_policies::{DemoConfig, demonstrate};
use synergrasp_synergies::CHANNELS;

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let mut w = World::new(&HandSpec::default(), &a[0]).unwrap();
    let d = demonstrate(&mut w, &a[1], a.get(2).map_or(0, |s| s.parse().unwrap()), &DemoConfig::default()).unwrap();
    println!("held {} grip {:.2} gfo {:?} plan {} mass {:.3} mu {:.2}", d.held, d.grip_n, d.gfo_total_n, d.plan_step, d.mass_kg, d.friction);
    for (c, ch) in CHANNELS.iter().enumerate() {
        let s: Vec<String> = (0..46).step_by(3).map(|i| format!("{:5.1}/{:<4.1}", d.forces_n[i][c], d.targets_n[i][c])).collect();
        println!("{:<18} {}", ch.name, s.join(" "));
    }
}

use synergrasp_env::World;
use synergrasp_env::hand::HandSpec;
use synergrasp_policies::{DemoConfig, demonstrate};
use synergrasp_synergies::CHANNELS;
fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let n: u64 = a[2].parse().unwrap();
    let mut w = World::new(&HandSpec::default(), &a[0]).unwrap();
    for s in 0..n {
        let d = demonstrate(&mut w, &a[1], 1000 + s, &DemoConfig::default()).unwrap();
        let last = d.forces_n[45];
        let f: Vec<String> = (0..18).filter(|&c| last[c] > 0.2 || d.targets_n[45][c] > 0.0).map(|c| format!("{}={:.1}/{:.1}", CHANNELS[c].name, last[c], d.targets_n[45][c])).collect();
        println!("seed {} held {} disp {:.1}mm level {:.1} mass {:.3} | {}", s, d.held, 1e3 * d.displacement_m, d.level_n, d.mass_kg, f.join(" "));
    }
}

//! Hold rate of the demonstrator per (object, grasp) pair over grip factors (a measurement
//! tool: `cargo run --release -p synergrasp-tools --example demo_sweep -- [seeds] [margins..]`).
use synergrasp_env::World;
use synergrasp_env::hand::HandSpec;
use synergrasp_env::objects::objects;
use synergrasp_policies::{DemoConfig, demonstrate};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let seeds: u64 = args.first().and_then(|s| s.parse().ok()).unwrap_or(3);
    let margins: Vec<f64> = if args.len() > 1 { args[1..].iter().map(|s| s.parse().unwrap()).collect() } else { vec![1.3, 1.9, 2.5] };
    let t = std::time::Instant::now();
    let mut n = 0;
    for o in objects() {
        let mut w = World::new(&HandSpec::default(), o.name).unwrap();
        for (g, _) in &o.affordances {
            let mut line = format!("{:<12} {:<20}", o.name, g);
            for &f in &margins {
                let cfg = DemoConfig { margin: (f, f), ..DemoConfig::default() };
                let mut held = 0;
                let mut maxf: f64 = 0.0;
                for s in 0..seeds {
                    let d = demonstrate(&mut w, g, s, &cfg).unwrap();
                    n += 1;
                    held += d.held as u32;
                    maxf = maxf.max(d.forces_n.iter().flatten().fold(0.0, |a: f64, &b| a.max(b)));
                }
                line += &format!("  x{f:>3.1} {held}/{seeds} (max {maxf:>5.1})");
            }
            println!("{line}");
        }
    }
    let e = t.elapsed().as_secs_f64();
    eprintln!("{n} episodes in {e:.1} s ({:.1} ms each)", 1e3 * e / n as f64);
}

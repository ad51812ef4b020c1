//! Hold rate of the demonstrator per (object, grasp type) pair under three onset tables: the
//! default ([`DIGIT_ONSET`]), twice its windows (the table before) and all digits together (a
//! measurement tool: `cargo run --release -p synergrasp-tools --example onset_sweep -- [seeds]`,
//! default 8 seeds per pair, 1000 onwards, on 2 threads).
use synergrasp_env::World;
use synergrasp_env::hand::HandSpec;
use synergrasp_env::objects::objects;
use synergrasp_policies::demonstrator::DIGIT_ONSET;
use synergrasp_policies::{DemoConfig, demonstrate};

fn main() {
    let seeds: u64 = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(8);
    let tables = [("default", DIGIT_ONSET), ("twice", DIGIT_ONSET.map(|(a, b)| (2.0 * a, 2.0 * b))), ("together", [DIGIT_ONSET[0]; 6])];
    let objs = objects();
    let lines: Vec<String> = std::thread::scope(|sc| {
        let workers: Vec<_> = (0..2)
            .map(|t| {
                let (objs, tables) = (&objs, &tables);
                sc.spawn(move || {
                    let mut out = Vec::new();
                    for o in objs.iter().skip(t).step_by(2) {
                        let mut w = World::new(&HandSpec::default(), o.name).unwrap();
                        for (g, _) in &o.affordances {
                            let mut line = format!("{:<12} {:<20}", o.name, g);
                            for (_, table) in tables {
                                let cfg = DemoConfig { digit_onset: *table, ..DemoConfig::default() };
                                let held = (0..seeds).filter(|&s| demonstrate(&mut w, g, 1000 + s, &cfg).unwrap().held).count();
                                line += &format!(" {held:>8}");
                            }
                            out.push(line);
                        }
                    }
                    out
                })
            })
            .collect();
        workers.into_iter().flat_map(|h| h.join().unwrap()).collect()
    });
    println!("held of {seeds} per pair\n{:<33} {}", "pair", tables.map(|t| format!("{:>8}", t.0)).join(" "));
    for l in lines {
        println!("{l}");
    }
}

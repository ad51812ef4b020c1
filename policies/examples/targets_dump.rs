//! A diagnostic: re-runs the demonstrations of a data set (same object, grasp type and seed:
//! the recording is deterministic, so the forces come out bitwise the same) and writes their
//! commanded targets next to the recorded forces, both divided by `max_force_n`, as raw
//! little-endian f32 arrays [N, 46, 18] (`forces.f32`, `targets.f32`), and whether each was held
//! (`held.u8`). With `--coactivation` or `--extensors` the same demonstrations run under that
//! control mode instead. Read with `numpy.fromfile(path, dtype=numpy.float32).reshape(-1, 46, 18)`.
//!
//! `cargo run --release -p synergrasp-policies --example targets_dump -- DEMOS.npz OUTDIR [--coactivation | --extensors]`
use rayon::prelude::*;
use synergrasp_env::World;
use synergrasp_env::hand::HandSpec;
use synergrasp_env::objects::objects;
use synergrasp_policies::{DemoConfig, demonstrate};
use synergrasp_synergies::dataset::Dataset;
use synergrasp_synergies::taxonomy::GRASP_TYPES;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let ds = Dataset::load(&a[1]).unwrap();
    let out = std::path::PathBuf::from(&a[2]);
    let seeds = ds.seed.clone().unwrap();
    let objs = objects();
    let n = ds.forces.len();
    let rows: Vec<(Vec<f32>, Vec<f32>, bool)> = (0..n)
        .into_par_iter()
        .map(|i| {
            let o = objs[ds.object_id[i] as usize].name;
            let g = GRASP_TYPES.iter().find(|g| g.feix_id == ds.grasp_type[i]).unwrap().name;
            let mut w = World::new(&HandSpec::default(), o).unwrap();
            w.control.coactivation = a.iter().any(|s| s == "--coactivation");
            w.control.extensors = a.iter().any(|s| s == "--extensors");
            let d = demonstrate(&mut w, g, seeds[i] as u64, &DemoConfig::default()).unwrap();
            let f: Vec<f32> = d.forces_n.iter().flatten().map(|&v| (v / ds.max_force_n) as f32).collect();
            let t: Vec<f32> = d.targets_n.iter().flatten().map(|&v| (v / ds.max_force_n) as f32).collect();
            (f, t, d.held)
        })
        .collect();
    let write = |name: &str, k: usize| {
        let bytes: Vec<u8> = rows.iter().flat_map(|r| if k == 0 { &r.0 } else { &r.1 }).flat_map(|v| v.to_le_bytes()).collect();
        std::fs::write(out.join(name), bytes).unwrap();
    };
    write("forces.f32", 0);
    write("targets.f32", 1);
    let held: Vec<u8> = rows.iter().map(|r| r.2 as u8).collect();
    std::fs::write(out.join("held.u8"), held).unwrap();
}

//! A diagnostic: records a data set's demonstrations again (same object, grasp type and seed)
//! and saves the ones that held as a new data set, with their commanded `targets`, so that
//! `synergrasp evaluate --data OUT.npz` reports them (its `recording` block compares forces and
//! targets). With `--coactivation always|never` or `--extensors` they run under that control mode; without,
//! the recording is deterministic and the example checks that every held demonstration's forces
//! come out bitwise the same as in DEMOS.npz.
//!
//! `cargo run --release -p synergrasp-tools --example replay_demos -- DEMOS.npz OUT.npz [--coactivation always|never | --extensors]`
use rayon::prelude::*;
use synergrasp_env::World;
use synergrasp_env::control::Coactivation;
use synergrasp_env::hand::HandSpec;
use synergrasp_env::objects::objects;
use synergrasp_policies::record::dataset_of;
use synergrasp_policies::{DemoConfig, demonstrate};
use synergrasp_synergies::Dataset;
use synergrasp_synergies::taxonomy::grasp_by_feix_id;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let coactivation = a.iter().position(|s| s == "--coactivation").map_or(Ok(Coactivation::default()), |i| a[i + 1].parse()).unwrap();
    let extensors = a.iter().any(|s| s == "--extensors");
    let ds = Dataset::load(&a[1]).unwrap_or_else(|e| panic!("{e}"));
    let seeds = ds.seed.clone().expect("a data set recorded by `synergrasp demos` (it has seeds)");
    let objs = objects();
    let demos: Vec<_> = (0..ds.len())
        .into_par_iter()
        .map(|i| {
            let mut w = World::new(&HandSpec::default(), objs[ds.object_id[i]].name).unwrap();
            w.control.coactivation = coactivation;
            w.control.extensors = extensors;
            let grasp = grasp_by_feix_id(ds.grasp_type[i]).expect("a Feix id").name;
            demonstrate(&mut w, grasp, seeds[i] as u64, &DemoConfig::default()).unwrap()
        })
        .collect();
    let held: Vec<_> = demos.iter().filter(|d| d.held).collect();
    let default_mode = coactivation == Coactivation::default() && !extensors;
    let out = dataset_of(&held, default_mode.then_some(ds.max_force_n)).unwrap();
    if default_mode {
        assert_eq!(held.len(), ds.len(), "every recorded demonstration holds again");
        assert!(out.forces == ds.forces, "the recording is not reproduced bitwise");
    }
    out.save(&a[2]).unwrap_or_else(|e| panic!("{e}"));
    eprintln!("{} of {} demonstrations held again; written to {} (max_force_n {:.3} N)", held.len(), ds.len(), a[2], out.max_force_n);
}

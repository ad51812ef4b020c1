//! Robustness of each calibration candidate offset of one (object, grasp) pair under the
//! demonstrator's variation (a measurement tool: `offset_sweep OBJECT GRASP [DEMOS]`): for every
//! offset of the calibration's lattices whose 5 N hold trial holds, DEMOS demonstrations from
//! it; prints how many hold and how much their recorded forces spread (RMS distance from their
//! mean pattern over the 46 x 18 values, N, `force_spread`).
use rayon::prelude::*;
use synergrasp_env::World;
use synergrasp_env::hand::HandSpec;
use synergrasp_env::calibration::{calibrated_offset, calibration_grid};
use synergrasp_policies::demonstrator::force_spread;
use synergrasp_policies::{DemoConfig, demonstrate};

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let (object, grasp) = (a[0].as_str(), a[1].as_str());
    let demos: u64 = a.get(2).map_or(8, |s| s.parse().unwrap());
    let w = World::new(&HandSpec::default(), object).unwrap();
    let ik = w.ik_place(grasp).unwrap();
    let current = calibrated_offset(object, grasp);
    let mut offsets: Vec<[f64; 3]> = calibration_grid();
    if ik != [0.0; 3] {
        offsets.extend(calibration_grid().iter().map(|o| [ik[0] + o[0], ik[1] + o[1], ik[2] + o[2]]));
    }
    let rows: Vec<Option<String>> = offsets
        .par_iter()
        .map_init(
            || World::new(&HandSpec::default(), object).unwrap(),
            |w, &off| {
                let key = w.preshape_with_offset(grasp, off).unwrap();
                w.set_state(&key);
                let t = w.hold_trial_from_here(grasp, synergrasp_env::trials::TRIAL_FORCE_N).unwrap();
                if !t.held {
                    return None;
                }
                w.set_preshape(grasp, &key).unwrap();
                let held: Vec<Vec<[f64; 18]>> = (0..demos)
                    .map(|s| demonstrate(w, grasp, 1000 + s, &DemoConfig::default()).unwrap())
                    .filter(|d| d.held)
                    .map(|d| d.forces_n)
                    .collect();
                let n = held.len();
                let spread = force_spread(&held);
                let mark = if off == current { " <- calibrated" } else { "" };
                Some(format!(
                    "[{:6.3} {:6.3} {:6.3}] tracks {} on {} held {n}/{demos} spread {spread:.3} N{mark}",
                    off[0],
                    off[1],
                    off[2],
                    t.tracks() as u8,
                    t.on_pattern() as u8
                ))
            },
        )
        .collect();
    for r in rows.into_iter().flatten() {
        println!("{r}");
    }
}

//! Calibration candidates for one object (development aid).
fn main() {
    let o = std::env::args().nth(1).unwrap();
    let mut w = synergrasp_env::World::new(&Default::default(), &o).unwrap();
    for (g, _) in w.object.affordances.clone() {
        for off in synergrasp_env::preshape::calibration_grid() {
            let k = w.preshape_with_offset(g, off).unwrap();
            w.set_state(&k);
            let t = w.hold_trial_from_here(g, 5.0).unwrap();
            println!("{g} {off:?} held={} disp={:.3} lift={:.3}", t.held, t.displacement, t.lift);
        }
    }
}

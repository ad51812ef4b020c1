//! The hand's distance from the object at every pre-shape (the least signed distance between a
//! hand geom and an object geom, up to 1 cm), the largest starting touch reading, and the hand
//! geoms inside the object (a measurement tool).
use mujoco_rs::wrappers::mj_model::MjtObjBase as MjtObj;
use synergrasp_env::World;
use synergrasp_env::hand::HandSpec;
use synergrasp_env::objects::objects;

fn main() {
    for o in objects() {
        let mut w = World::new(&HandSpec::default(), o.name).unwrap();
        for (g, _) in &o.affordances {
            w.reset_to(g).unwrap();
            let touch: f64 = w.touch().iter().copied().fold(0.0, f64::max);
            let ids = w.ids.clone();
            let (mut least, mut inside) = (0.01f64, Vec::new());
            for &a in ids.digit_geoms.iter().flatten().chain(&ids.palm_geoms) {
                for &b in &ids.object_geoms {
                    let d = w.data.geom_distance(a, b, 0.01, None);
                    least = least.min(d);
                    if d < 0.0 {
                        inside.push(format!("{}:{:.1}", w.model().id_to_name(MjtObj::mjOBJ_GEOM, a).unwrap_or("?"), 1e3 * d));
                    }
                }
            }
            println!("{:<12} {:<20} {:6.2} mm  touch {:6.2} N {}", o.name, g, 1e3 * least, touch, inside.join(" "));
        }
    }
}

//! A diagnostic: where the force that no touch zone counts lands. For each (object, grasp type)
//! pair, or the one given, after the world check's hold trial (5 N): every contact of the hand
//! on the object outside every zone, with its body, its normal force and its place on the
//! segment, as the angle round the segment's axis (0 palmar, +90 radial, 180 dorsal, -90 ulnar)
//! and its distance along the axis.
//!
//! `cargo run --release -p synergrasp-tools --example zone_misses -- [OBJECT [GRASP]]`
use mujoco_rs::wrappers::mj_model::MjtObjBase as MjtObj;
use synergrasp_env::World;
use synergrasp_env::contacts::{object_contacts, touch_channels};
use synergrasp_env::hand::HandSpec;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let objects: Vec<String> = match a.get(1) {
        Some(o) => vec![o.clone()],
        None => synergrasp_env::objects::objects().iter().map(|o| o.name.to_string()).collect(),
    };
    for object in objects {
        let mut w = World::new(&HandSpec::default(), &object).unwrap();
        let grasps: Vec<String> = match a.get(2) {
            Some(g) => vec![g.clone()],
            None => w.object.affordances.iter().map(|(g, _)| g.to_string()).collect(),
        };
        for grasp in grasps {
            let trial = w.hold_trial(&grasp, 5.0).unwrap();
            let mut hand = Vec::new();
            object_contacts(&w.data, w.ids.object_body, &w.ids.hand_bodies, &mut hand);
            let channels = touch_channels(&w.data, &w.ids, &hand);
            let total: f64 = hand.iter().map(|h| h.contact.force).sum();
            println!("{object} {grasp}: held {}, {:.1} N on the object, {:.0} % outside the zones", trial.held, total, 100.0 * trial.outside_zones_share);
            let m = w.model();
            for (h, _) in hand.iter().zip(&channels).filter(|(h, c)| c.is_none() && h.contact.force > 0.05) {
                let b = h.hand_body;
                let (p, r) = (w.data.xpos()[b], w.data.xmat()[b]);
                let d: Vec<f64> = (0..3).map(|k| h.contact.position[k] - p[k]).collect();
                // body coordinates: R^T d (xmat is row-major world-from-body)
                let local: Vec<f64> = (0..3).map(|j| (0..3).map(|k| r[3 * k + j] * d[k]).sum()).collect();
                let angle = local[1].atan2(-local[2]).to_degrees();
                let name = m.id_to_name(MjtObj::mjOBJ_BODY, b).unwrap_or("?");
                println!("  {name:22} {:6.2} N  at {angle:5.0} deg, {:5.1} mm along", h.contact.force, 1e3 * local[0]);
            }
        }
    }
}

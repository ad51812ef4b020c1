//! The object set: the 14 objects' parts, masses, frictions and grasp targets.

use super::part::Part;
use super::spec::{GraspTarget, ObjectSpec};
use super::vec3::{DOWN, NX, UP, X};

fn cyl(r: f64, h: f64) -> Part {
    Part::Cylinder { center: [0.0, 0.0, h / 2.0], radius: r, half_height: h / 2.0 }
}

/// A side grasp of a vertical cylinder part: the palm comes from -x, the thumb up.
fn side_wrap(z: f64, r: f64) -> GraspTarget {
    GraspTarget::Wrap { center: [0.0, 0.0, z], axis: UP, radius: r, approach: X }
}

/// A pinch from above: thumb at +y, fingers at -y, palm facing down.
fn top_pinch(z: f64, width: f64) -> GraspTarget {
    GraspTarget::Pinch { center: [0.0, 0.0, z], opposition: [0.0, -1.0, 0.0], width, approach: DOWN }
}

/// A conical wall from radius `r0` at height `z0` out to `r1` at `z1`, `thick` thick, as `n` flat
/// plates round the axis, each as wide as the wall's rim needs so that neighbours meet (a closed
/// wall: the bowl's 16 capsule staves of 8 mm had 2.2 cm gaps at the rim, wide enough for a
/// finger, and its grasps' fingers went between them).
fn bowl_wall(r0: f64, z0: f64, r1: f64, z1: f64, thick: f64, n: usize) -> Vec<Part> {
    let (dr, dz) = (r1 - r0, z1 - z0);
    // the plate's mid-surface runs from (r0, z0) to (r1, z1); its centre is half a thickness out
    let slant = (dr * dr + dz * dz).sqrt();
    let tilt = -dr.atan2(dz);
    let out = [dz / slant * thick / 2.0, -dr / slant * thick / 2.0];
    let half_width = 1.1 * (r1 + thick) * (std::f64::consts::PI / n as f64).tan();
    let (rho, z) = ((r0 + r1) / 2.0 + out[0], (z0 + z1) / 2.0 + out[1]);
    (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            Part::Box { center: [rho * a.cos(), rho * a.sin(), z], half: [half_width, thick / 2.0, slant / 2.0], yaw: a - std::f64::consts::FRAC_PI_2, tilt }
        })
        .collect()
}

/// A handle of three capsules at +x of a body of radius `r`, from height z0 to z1.
fn handle(r: f64, z0: f64, z1: f64, reach: f64, thick: f64) -> [Part; 3] {
    let x = r + reach;
    [
        Part::Capsule { from: [r - 0.004, 0.0, z0], to: [x, 0.0, z0], radius: thick },
        Part::Capsule { from: [x, 0.0, z0], to: [x, 0.0, z1], radius: thick },
        Part::Capsule { from: [r - 0.004, 0.0, z1], to: [x, 0.0, z1], radius: thick },
    ]
}

/// The object set, in index order.
pub fn objects() -> Vec<ObjectSpec> {
    let mut v = vec![
        ObjectSpec {
            index: 0, name: "marker", description: "whiteboard marker standing on its cap, 1.8 cm x 12 cm",
            mass: 0.016, friction: 0.6, parts: vec![cyl(0.009, 0.12)], rest_xy: [0.0, 0.0], stand: None,
            affordances: vec![
                ("small_diameter", side_wrap(0.07, 0.009)),
                ("palmar_pinch", top_pinch(0.105, 0.018)),
                ("tip_pinch", top_pinch(0.11, 0.018)),
                ("tripod", top_pinch(0.105, 0.018)),
                ("prismatic_2_finger", top_pinch(0.10, 0.018)),
            ],
        },
        ObjectSpec {
            index: 0, name: "pitcher", description: "plastic pitcher with a handle (YCB-like), 12 cm x 18 cm",
            mass: 0.3, friction: 0.6,
            parts: {
                let mut p = vec![cyl(0.06, 0.18)];
                p.extend(handle(0.06, 0.05, 0.15, 0.035, 0.011));
                p
            },
            rest_xy: [0.0, 0.0], stand: None,
            affordances: vec![
                ("small_diameter", GraspTarget::Wrap { center: [0.095, 0.0, 0.10], axis: UP, radius: 0.011, approach: NX }),
                ("fixed_hook", GraspTarget::Wrap { center: [0.095, 0.0, 0.10], axis: UP, radius: 0.011, approach: NX }),
                ("large_diameter", side_wrap(0.09, 0.06)),
            ],
        },
        ObjectSpec {
            index: 0, name: "bowl", description: "bowl, 16 cm across, 5.5 cm high: a base and a wall of 32 plates",
            mass: 0.15, friction: 0.5,
            parts: {
                let mut p = vec![Part::Cylinder { center: [0.0, 0.0, 0.004], radius: 0.045, half_height: 0.004 }];
                p.extend(bowl_wall(0.045, 0.006, 0.076, 0.052, 0.005, 32));
                p
            },
            rest_xy: [0.0, 0.0], stand: None,
            affordances: vec![
                ("parallel_extension", GraspTarget::Pinch { center: [-0.0743, 0.0, 0.045], opposition: [1.0, 0.0, 0.0], width: 0.006, approach: DOWN }),
                ("precision_disk", GraspTarget::Around { center: [0.0, 0.0, 0.04], radius: 0.08, half_height: 0.015, approach: DOWN }),
                // the fingers hooked over the rim from inside, the palm over the bowl: the rim's
                // top edge carries the weight on the fingers and the tipping presses the wall below
                // it into the curled fingertips outside. The rim pinches (thumb and fingers on
                // either side of a wall 34 degrees off vertical, steeper than friction 0.5 holds)
                // and the precision disk round the 16 cm rim hold from none of the calibration's
                // offsets; this holds from 5 of 75 (`synergrasp calibrate --object bowl`)
                ("fixed_hook", GraspTarget::Wrap { center: [-0.0781, 0.0, 0.0506], axis: [0.0, -1.0, 0.0], radius: 0.003, approach: DOWN }),
            ],
        },
        ObjectSpec {
            index: 0, name: "bottle", description: "plastic bottle, 7 cm x 26 cm with a 2.8 cm x 9 cm neck",
            mass: 0.25, friction: 0.5,
            parts: vec![cyl(0.035, 0.17), Part::Cylinder { center: [0.0, 0.0, 0.215], radius: 0.014, half_height: 0.045 }],
            rest_xy: [0.0, 0.0], stand: None,
            affordances: vec![
                ("medium_wrap", side_wrap(0.09, 0.035)),
                ("large_diameter", side_wrap(0.09, 0.035)),
                // round the neck (z 0.17 to 0.26), the hand's centre half way up it, so that its
                // ulnar and radial sides (3.6 cm either side of the centre) clear the shoulder and
                // the top: on a shorter neck the index stood above its top and the middle finger
                // at its edge (docs/decisions/bottle-neck.md)
                ("small_diameter", side_wrap(0.215, 0.014)),
            ],
        },
        ObjectSpec {
            index: 0, name: "mug", description: "ceramic mug with a handle, 8 cm x 9.5 cm",
            mass: 0.3, friction: 0.5,
            parts: {
                let mut p = vec![cyl(0.04, 0.095)];
                p.extend(handle(0.04, 0.025, 0.075, 0.03, 0.007));
                p
            },
            rest_xy: [0.0, 0.0], stand: None,
            affordances: vec![
                ("medium_wrap", side_wrap(0.05, 0.04)),
                ("prismatic_4_finger", top_pinch(0.08, 0.08)),
                // from above, the finger pads round the rim (as the can's and the jar lid's)
                ("precision_disk", GraspTarget::Around { center: [0.0, 0.0, 0.08], radius: 0.04, half_height: 0.015, approach: DOWN }),
            ],
        },
        ObjectSpec {
            index: 0, name: "tennis_ball", description: "tennis ball, 6.6 cm",
            mass: 0.058, friction: 0.9, parts: vec![Part::Sphere { center: [0.0, 0.0, 0.033], radius: 0.033 }],
            rest_xy: [0.0, 0.0], stand: None,
            affordances: vec![
                ("power_sphere", GraspTarget::Around { center: [0.0, 0.0, 0.033], radius: 0.033, half_height: 0.033, approach: DOWN }),
                ("precision_sphere", GraspTarget::Around { center: [0.0, 0.0, 0.033], radius: 0.033, half_height: 0.033, approach: DOWN }),
                ("tripod", top_pinch(0.033, 0.066)),
                ("prismatic_3_finger", top_pinch(0.033, 0.066)),
            ],
        },
        ObjectSpec {
            index: 0, name: "can", description: "soup can, 6.6 cm x 10 cm",
            mass: 0.35, friction: 0.5, parts: vec![cyl(0.033, 0.10)], rest_xy: [0.0, 0.0], stand: None,
            affordances: vec![
                ("medium_wrap", side_wrap(0.05, 0.033)),
                ("large_diameter", side_wrap(0.05, 0.033)),
                ("prismatic_4_finger", top_pinch(0.075, 0.066)),
                ("prismatic_3_finger", top_pinch(0.075, 0.066)),
                ("precision_disk", GraspTarget::Around { center: [0.0, 0.0, 0.085], radius: 0.033, half_height: 0.015, approach: DOWN }),
            ],
        },
        ObjectSpec {
            index: 0, name: "screwdriver", description: "screwdriver standing on its handle: 3 cm x 10 cm handle, 10 cm shaft",
            mass: 0.09, friction: 0.7,
            parts: vec![cyl(0.015, 0.10), Part::Cylinder { center: [0.0, 0.0, 0.15], radius: 0.003, half_height: 0.05 }],
            rest_xy: [0.0, 0.0], stand: None,
            affordances: vec![
                ("small_diameter", side_wrap(0.05, 0.015)),
                ("prismatic_2_finger", top_pinch(0.085, 0.03)),
            ],
        },
        ObjectSpec {
            index: 0, name: "hammer", description: "hammer standing on its handle: 2.8 cm x 25 cm handle, 10 cm head",
            mass: 0.45, friction: 0.7,
            parts: vec![cyl(0.014, 0.25), Part::Box { center: [0.0, 0.0, 0.265], half: [0.05, 0.013, 0.015], yaw: 0.0, tilt: 0.0 }],
            rest_xy: [0.0, 0.0], stand: None,
            affordances: vec![("small_diameter", side_wrap(0.11, 0.014)), ("medium_wrap", side_wrap(0.09, 0.014))],
        },
        ObjectSpec {
            index: 0, name: "box", description: "gelatin-like box on its long edge, 9 x 3.5 x 7 cm",
            mass: 0.1, friction: 0.6,
            parts: vec![Part::Box { center: [0.0, 0.0, 0.035], half: [0.045, 0.0175, 0.035], yaw: 0.0, tilt: 0.0 }],
            rest_xy: [0.0, 0.0], stand: None,
            affordances: vec![
                ("parallel_extension", top_pinch(0.045, 0.035)),
                ("prismatic_4_finger", top_pinch(0.045, 0.035)),
                ("prismatic_3_finger", top_pinch(0.045, 0.035)),
                ("palmar_pinch", top_pinch(0.035, 0.035)),
            ],
        },
        ObjectSpec {
            index: 0, name: "jar_lid", description: "jar lid, 10 cm x 2.5 cm, on its jar (9 cm high, fixed)",
            mass: 0.08, friction: 0.7, parts: vec![cyl(0.05, 0.025)], rest_xy: [0.0, 0.0], stand: Some((0.045, 0.09)),
            affordances: vec![
                ("power_disk", GraspTarget::Around { center: [0.0, 0.0, 0.0125], radius: 0.05, half_height: 0.0125, approach: DOWN }),
                ("precision_disk", GraspTarget::Around { center: [0.0, 0.0, 0.0125], radius: 0.05, half_height: 0.0125, approach: DOWN }),
            ],
        },
        ObjectSpec {
            index: 0, name: "card", description: "stiff card 5.4 x 8.6 x 0.4 cm overhanging the table edge",
            mass: 0.012, friction: 0.6,
            parts: vec![Part::Box { center: [0.0, 0.0, 0.002], half: [0.043, 0.027, 0.002], yaw: 0.0, tilt: 0.0 }],
            rest_xy: [TABLE_EDGE_X, 0.0], stand: None,
            affordances: vec![
                ("lateral", GraspTarget::Pinch { center: [0.025, 0.0, 0.002], opposition: DOWN, width: 0.004, approach: NX }),
            ],
        },
        ObjectSpec {
            index: 0, name: "apple", description: "apple, 7.6 cm",
            mass: 0.15, friction: 0.6, parts: vec![Part::Sphere { center: [0.0, 0.0, 0.038], radius: 0.038 }],
            rest_xy: [0.0, 0.0], stand: None,
            affordances: vec![
                ("power_sphere", GraspTarget::Around { center: [0.0, 0.0, 0.038], radius: 0.038, half_height: 0.038, approach: DOWN }),
                ("precision_sphere", GraspTarget::Around { center: [0.0, 0.0, 0.038], radius: 0.038, half_height: 0.038, approach: DOWN }),
                ("tripod", top_pinch(0.04, 0.076)),
            ],
        },
        ObjectSpec {
            index: 0, name: "wood_block", description: "wooden cube, 5 cm",
            mass: 0.08, friction: 0.6,
            parts: vec![Part::Box { center: [0.0, 0.0, 0.025], half: [0.025, 0.025, 0.025], yaw: 0.0, tilt: 0.0 }],
            rest_xy: [0.0, 0.0], stand: None,
            affordances: vec![
                ("tripod", top_pinch(0.025, 0.05)),
                ("prismatic_3_finger", top_pinch(0.025, 0.05)),
                ("prismatic_2_finger", top_pinch(0.025, 0.05)),
                ("palmar_pinch", top_pinch(0.025, 0.05)),
                ("tip_pinch", top_pinch(0.03, 0.05)),
            ],
        },
    ];
    for (i, o) in v.iter_mut().enumerate() {
        o.index = i;
    }
    v
}

/// x of the table's edge (m): the table spans x in [-0.3, this].
pub const TABLE_EDGE_X: f64 = 0.25;

/// Look an object up by name.
pub fn object_by_name(name: &str) -> Option<ObjectSpec> {
    objects().into_iter().find(|o| o.name == name)
}

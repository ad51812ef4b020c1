//! Scenes: the hand, one object and the table in one MJCF model, with a named keyframe per
//! grasp pre-shape.
//!
//! Physics settings that a prototype of this world showed to hold a grasp while lifting:
//! elliptic friction cones, `impratio` 10, a 2 ms step and the implicitfast integrator (pyramidal
//! cones or impratio 1 let objects slip). Objects carry geom priority 1, so a contact with the
//! skin takes the object's friction. The hand does not collide with itself (fingers may overlap,
//! as a simplification; a touch sensor thus sees object and table contacts only).

use std::fmt::Write;

use crate::hand::{HandSpec, f};
use crate::objects::{ObjectSpec, TABLE_EDGE_X};

/// A keyframe: full state of the scene at a pre-shape.
#[derive(Clone, Debug, PartialEq)]
pub struct Keyframe {
    /// Name (the grasp type's).
    pub name: String,
    /// Joint positions (nq).
    pub qpos: Vec<f64>,
    /// Mount target position.
    pub mocap_pos: [f64; 3],
    /// Mount target orientation (w, x, y, z).
    pub mocap_quat: [f64; 4],
    /// Actuator controls (nu): the posture servos' targets, zero tendon forces.
    pub ctrl: Vec<f64>,
}

/// The MJCF of a scene with the given keyframes.
pub fn scene_xml(hand: &HandSpec, object: &ObjectSpec, keyframes: &[Keyframe]) -> String {
    let h = hand.mjcf();
    let mut x = String::new();
    let w = &mut x;
    writeln!(w, r#"<mujoco model="synergrasp_{}">"#, object.name).unwrap();
    writeln!(w, r#"  <compiler angle="degree" autolimits="true"/>"#).unwrap();
    writeln!(w, r#"  <option timestep="0.002" cone="elliptic" impratio="10" integrator="implicitfast"/>"#).unwrap();
    writeln!(w, r#"  <visual><global offwidth="640" offheight="480"/></visual>"#).unwrap();
    writeln!(w, "  <default>").unwrap();
    w.push_str(&h.default);
    writeln!(w, r#"    <default class="object">"#).unwrap();
    writeln!(w, r#"      <geom contype="1" conaffinity="1" condim="4" priority="1" friction="{} 0.01 0.0001" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001"/>"#, f(object.friction)).unwrap();
    writeln!(w, "    </default>").unwrap();
    writeln!(w, "  </default>").unwrap();
    writeln!(w, "  <worldbody>").unwrap();
    writeln!(w, r#"    <light name="top" pos="0 0 1.5" dir="0 0 -1" directional="true"/>"#).unwrap();
    writeln!(w, r#"    <camera name="front" pos="0.45 -0.45 0.35" xyaxes="0.707 0.707 0 -0.3 0.3 0.9"/>"#).unwrap();
    // the table: top at z = 0, edge at x = TABLE_EDGE_X
    let (x0, x1) = (-0.3, TABLE_EDGE_X);
    writeln!(w, r#"    <geom name="table" type="box" pos="{} 0 -0.05" size="{} 0.3 0.05" contype="1" conaffinity="1" friction="0.5 0.005 0.0001" rgba="0.6 0.5 0.4 1"/>"#,
        f((x0 + x1) / 2.0), f((x1 - x0) / 2.0)).unwrap();
    writeln!(w, r#"    <geom name="floor" type="plane" pos="0 0 -0.75" size="2 2 0.1" rgba="0.3 0.3 0.3 1"/>"#).unwrap();
    w.push_str(&h.body.replace(r#"<body name="rh_"#, r#"<body gravcomp="1" name="rh_"#)
        .replace(r#"<body gravcomp="1" name="rh_mount""#, r#"<body name="rh_mount""#));
    w.push_str(&object.mjcf());
    writeln!(w, "  </worldbody>").unwrap();
    w.push_str(&h.rest);
    if !keyframes.is_empty() {
        writeln!(w, "  <keyframe>").unwrap();
        for k in keyframes {
            // shortest round-trip form: the compiled keyframe is bitwise the computed one
            let join = |v: &[f64]| v.iter().map(|a| a.to_string()).collect::<Vec<_>>().join(" ");
            writeln!(w, r#"    <key name="{}" qpos="{}" mpos="{}" mquat="{}" ctrl="{}"/>"#,
                k.name, join(&k.qpos), join(&k.mocap_pos), join(&k.mocap_quat), join(&k.ctrl)).unwrap();
        }
        writeln!(w, "  </keyframe>").unwrap();
    }
    writeln!(w, "</mujoco>").unwrap();
    x
}

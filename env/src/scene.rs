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

/// The hand's MJCF sections (defaults, bodies, tendons, mount weld, actuators, sensors), to
/// sit at the top level of a `<mujoco>` element.
fn hand_sections(hand: &HandSpec) -> String {
    let h = hand.mjcf();
    let mut w = String::new();
    writeln!(w, "  <default>").unwrap();
    w.push_str(&h.default);
    writeln!(w, "  </default>").unwrap();
    writeln!(w, "  <worldbody>").unwrap();
    w.push_str(&h.body.replace(r#"<body name="rh_"#, r#"<body gravcomp="1" name="rh_"#)
        .replace(r#"<body gravcomp="1" name="rh_mount""#, r#"<body name="rh_mount""#));
    writeln!(w, "  </worldbody>").unwrap();
    w.push_str(&h.rest);
    w
}

/// The object's MJCF section (its body), to sit at the top level of a `<mujoco>` element.
fn object_sections(object: &ObjectSpec) -> String {
    format!("  <worldbody>\n{}  </worldbody>\n", object.mjcf())
}

/// A complete MJCF file around top-level sections.
fn file(model: &str, sections: &str) -> String {
    format!("<mujoco model=\"{model}\">\n{sections}</mujoco>\n")
}

/// `env/assets/hand/rh_hand.xml`: the hand alone, a complete model.
pub fn hand_file(hand: &HandSpec) -> String {
    file("rh_hand", &hand_sections(hand))
}

/// `env/assets/objects/<name>.xml`: the object alone, a complete model.
pub fn object_file(object: &ObjectSpec) -> String {
    file(&format!("object_{}", object.name), &object_sections(object))
}

/// `env/assets/scenes/scene_<name>.xml`: the scene, including the hand and object files.
pub fn scene_file(object: &ObjectSpec, keyframes: &[Keyframe]) -> String {
    let parts = format!(
        "  <include file=\"../hand/rh_hand.xml\"/>\n  <include file=\"../objects/{}.xml\"/>\n",
        object.name
    );
    file(&format!("scene_{}", object.name), &scene_sections(object, &parts, keyframes))
}

/// The MJCF of a scene with the given keyframes, self-contained: the same model as
/// [`scene_file`] with the hand and the object written in place of their includes.
pub fn scene_xml(hand: &HandSpec, object: &ObjectSpec, keyframes: &[Keyframe]) -> String {
    let parts = hand_sections(hand) + &object_sections(object);
    file(&format!("scene_{}", object.name), &scene_sections(object, &parts, keyframes))
}

/// The grasp views' cameras stand this far (m) from the object's rest place, right or left, in
/// front of it and above the table: close enough that the hand and the object fill the frame.
const GRASP_VIEW_M: f64 = 0.25;

/// The scene around the hand and object `parts`: physics options, table, floor, the object's
/// fixing weld (off; for force-tracking measurements) and the keyframes.
fn scene_sections(object: &ObjectSpec, parts: &str, keyframes: &[Keyframe]) -> String {
    let mut x = String::new();
    let w = &mut x;
    writeln!(w, r#"  <option timestep="0.002" cone="elliptic" impratio="10" integrator="implicitfast"/>"#).unwrap();
    writeln!(w, r#"  <visual><global offwidth="640" offheight="480"/></visual>"#).unwrap();
    w.push_str(parts);
    writeln!(w, "  <worldbody>").unwrap();
    writeln!(w, r#"    <light name="top" pos="0 0 1.5" dir="0 0 -1" directional="true"/>"#).unwrap();
    writeln!(w, r#"    <camera name="front" pos="0.45 -0.45 0.35" xyaxes="0.707 0.707 0 -0.3 0.3 0.9"/>"#).unwrap();
    // close views of the grasp from the front right and the front left, turned to the centre of
    // mass of the hand, which holds the grasp in the middle of the frame as it lifts (the
    // pictures of `synergrasp.grasp_pictures`)
    let [ox, oy] = object.rest_xy;
    for (name, dx) in [("grasp_right", GRASP_VIEW_M), ("grasp_left", -GRASP_VIEW_M)] {
        writeln!(w, r#"    <camera name="{name}" mode="targetbodycom" target="{}" pos="{} {} {}"/>"#, crate::names::part("palm"), f(ox + dx), f(oy - GRASP_VIEW_M), f(GRASP_VIEW_M)).unwrap();
    }
    // the table: top at z = 0, edge at x = TABLE_EDGE_X; a floor below catches what falls
    let (x0, x1) = (-0.3, TABLE_EDGE_X);
    writeln!(w, r#"    <geom name="table" type="box" pos="{} 0 -0.05" size="{} 0.3 0.05" contype="1" conaffinity="1" friction="0.5 0.005 0.0001" rgba="0.6 0.5 0.4 1"/>"#,
        f((x0 + x1) / 2.0), f((x1 - x0) / 2.0)).unwrap();
    writeln!(w, r#"    <geom name="floor" type="plane" pos="0 0 -0.75" size="2 2 0.1" rgba="0.3 0.3 0.3 1"/>"#).unwrap();
    if let Some((r, h)) = object.stand {
        writeln!(w, r#"    <geom name="stand" type="cylinder" pos="{} {} {}" size="{} {}" contype="1" conaffinity="1" rgba="0.5 0.6 0.5 1"/>"#,
            f(object.rest_xy[0]), f(object.rest_xy[1]), f(h / 2.0), f(r), f(h / 2.0)).unwrap();
    }
    writeln!(w, "  </worldbody>").unwrap();
    writeln!(w, "  <equality>").unwrap();
    writeln!(w, r#"    <weld name="object_fix" body1="object" active="false"/>"#).unwrap();
    writeln!(w, "  </equality>").unwrap();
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
    x
}


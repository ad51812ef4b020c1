//! The MuJoCo contact adapter (`synergrasp_env::contacts`): the contacts MuJoCo reports, read
//! as the grasp-quality crate's contacts, carry what statics says they must.
use mujoco_rs::prelude::*;
use synergrasp_env::contacts::object_contacts;
use synergrasp_quality::gfo::{force_closure, optimal_forces, weight_wrench};
use synergrasp_quality::{Contact, QualityParams, QualitySolver};

const G: [f64; 3] = [0.0, 0.0, -9.81];

/// A 0.5 kg box resting on a plane: the plane's contacts with it carry its weight.
#[test]
fn mujoco_contacts_of_a_box_on_a_plane_carry_its_weight() {
    let model = MjModel::from_xml_string(
        r#"<mujoco>
  <option timestep="0.002" cone="elliptic"/>
  <worldbody>
    <geom name="floor" type="plane" size="1 1 0.1" friction="0.7"/>
    <body name="box" pos="0 0 0.05">
      <freejoint/>
      <geom type="box" size="0.04 0.03 0.02" mass="0.5" friction="0.4"/>
    </body>
  </worldbody>
</mujoco>"#,
    )
    .unwrap();
    let mut data = model.make_data();
    for _ in 0..1000 {
        data.step();
    }
    data.forward();
    let mut out = Vec::new();
    object_contacts(&data, 1, &[0], &mut out);
    assert!(out.len() >= 3, "{} contacts", out.len());
    let total: f64 = out.iter().map(|c| c.contact.force).sum();
    assert!((total - 0.5 * 9.81).abs() < 0.01 * 0.5 * 9.81, "normal force sum {total}");
    for c in &out {
        // The floor pushes the box up; MuJoCo combines friction by the maximum.
        assert!((c.contact.normal[2] - 1.0).abs() < 1e-9, "{:?}", c.contact.normal);
        assert!((c.friction - 0.7).abs() < 1e-12);
        assert!(c.contact.position[2].abs() < 1e-3);
        assert_eq!(c.hand_body, 0);
    }
    // Resting on a table is not force closure (the table cannot pull), but it holds the weight.
    let contacts: Vec<Contact> = out.iter().map(|c| c.contact).collect();
    let mut s = QualitySolver::new();
    let com = data.xipos()[1];
    let params = QualityParams { friction: 0.7, cone_edges: 8, center: com, torque_scale: 20.0 };
    assert!(!force_closure(&mut s, &contacts, &params).unwrap());
    let f = optimal_forces(&contacts, 0.7, com, weight_wrench(0.5, com, com, G)).unwrap();
    assert!((f.total_normal - 0.5 * 9.81).abs() < 1e-6 * 5.0, "{}", f.total_normal);
    // The object as geom1 and the hand as geom2 flips the normal: the box is body 1 either way.
    let mut other = Vec::new();
    object_contacts(&data, 0, &[1], &mut other);
    assert_eq!(other.len(), out.len());
    assert!((other[0].contact.normal[2] + 1.0).abs() < 1e-9);
}

//! Grasp-force optimisation against closed forms, and contacts read from MuJoCo.
use mujoco_rs::prelude::*;
use synergrasp_env::quality::gfo::{optimal_forces, weight_wrench};
use synergrasp_env::quality::mujoco::object_contacts;
use synergrasp_env::quality::{Contact, QualityError, QualityParams, QualitySolver};

const G: [f64; 3] = [0.0, 0.0, -9.81];

#[test]
fn two_antipodal_contacts_hold_a_weight_with_mg_over_2mu_each() {
    let (m, mu) = (0.3, 0.4);
    let contacts = [
        Contact { position: [0.03, 0.0, 0.0], normal: [-1.0, 0.0, 0.0], force: 0.0 },
        Contact { position: [-0.03, 0.0, 0.0], normal: [1.0, 0.0, 0.0], force: 0.0 },
    ];
    let w = weight_wrench(m, [0.0; 3], [0.0; 3], G);
    let f = optimal_forces(&contacts, mu, [0.0; 3], w).unwrap();
    let want = m * 9.81 / (2.0 * mu);
    for (i, fi) in f.normal.iter().enumerate() {
        assert!((fi - want).abs() <= 1e-6 * want, "contact {i}: {fi} vs {want}");
        // each carries half the weight upwards
        assert!((f.force[i][2] - m * 9.81 / 2.0).abs() <= 1e-6 * m * 9.81);
    }
    assert!((f.total_normal - m * 9.81 / mu).abs() <= 1e-6 * m * 9.81 / mu);
}

#[test]
fn a_single_side_contact_cannot_hold_a_weight() {
    let contacts = [Contact { position: [0.03, 0.0, 0.0], normal: [-1.0, 0.0, 0.0], force: 0.0 }];
    let r = optimal_forces(&contacts, 0.5, [0.0; 3], weight_wrench(0.3, [0.0; 3], [0.0; 3], G));
    assert!(matches!(r, Err(QualityError::Infeasible(_))), "{r:?}");
    let r = optimal_forces(&contacts, -1.0, [0.0; 3], [0.0; 6]);
    assert!(matches!(r, Err(QualityError::InvalidInput { .. })), "{r:?}");
}

#[test]
fn three_contacts_under_the_centre_of_mass_carry_it_without_friction() {
    // A tripod under an offset centre of mass: the normal forces are fixed by statics alone.
    let contacts = [
        Contact { position: [0.0, 0.0, 0.0], normal: [0.0, 0.0, 1.0], force: 0.0 },
        Contact { position: [1.0, 0.0, 0.0], normal: [0.0, 0.0, 1.0], force: 0.0 },
        Contact { position: [0.0, 1.0, 0.0], normal: [0.0, 0.0, 1.0], force: 0.0 },
    ];
    let com = [0.2, 0.3, 0.5];
    let f = optimal_forces(&contacts, 0.0, [0.0; 3], weight_wrench(1.0, com, [0.0; 3], G)).unwrap();
    let want = [9.81 * (1.0 - 0.2 - 0.3), 9.81 * 0.2, 9.81 * 0.3];
    for i in 0..3 {
        assert!((f.normal[i] - want[i]).abs() < 1e-6 * 9.81, "{:?} vs {want:?}", f.normal);
    }
}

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
    assert!(!synergrasp_env::quality::gfo::force_closure(&mut s, &contacts, &params).unwrap());
    let f = optimal_forces(&contacts, 0.7, com, weight_wrench(0.5, com, com, G)).unwrap();
    assert!((f.total_normal - 0.5 * 9.81).abs() < 1e-6 * 5.0, "{}", f.total_normal);
    // The object as geom1 and the hand as geom2 flips the normal: the box is body 1 either way.
    let mut other = Vec::new();
    object_contacts(&data, 0, &[1], &mut other);
    assert_eq!(other.len(), out.len());
    assert!((other[0].contact.normal[2] + 1.0).abs() < 1e-9);
}

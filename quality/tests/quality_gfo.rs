//! Grasp-force optimisation against closed forms.
use synergrasp_quality::gfo::{optimal_forces, weight_wrench};
use synergrasp_quality::{Contact, QualityError};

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

//! The Simox mode against the reference table of `reference/simox-epsilon-and-hand.md`
//! (cylinder r = 30 mm, h = 120 mm, 32 sides, contacts on its side).
use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use synergrasp_quality::simox::{SimoxObject, SimoxParams, SurfaceSample, centroid_offset};
use synergrasp_quality::{Contact, QualitySolver};

const R: f64 = 0.03;
const H: f64 = 0.12;
const SIDES: usize = 32;

/// The 32-sided cylinder's mesh: rim vertices (and the two cap centres) and one sample per
/// triangle (centroid, outward face normal): 2 per side quad, a fan of 32 per cap.
fn cylinder() -> (Vec<[f64; 3]>, Vec<SurfaceSample>) {
    let ang = |k: usize| 2.0 * std::f64::consts::PI * k as f64 / SIDES as f64;
    let rim = |k: usize, z: f64| [R * ang(k).cos(), R * ang(k).sin(), z];
    let mut v = vec![[0.0, 0.0, -H / 2.0], [0.0, 0.0, H / 2.0]];
    for k in 0..SIDES {
        v.push(rim(k, -H / 2.0));
        v.push(rim(k, H / 2.0));
    }
    let mut s = Vec::new();
    let centroid = |a: [f64; 3], b: [f64; 3], c: [f64; 3]| -> [f64; 3] { std::array::from_fn(|i| (a[i] + b[i] + c[i]) / 3.0) };
    for k in 0..SIDES {
        let mid = (ang(k) + ang(k + 1)) / 2.0;
        let n = [mid.cos(), mid.sin(), 0.0];
        let (a, b, c, d) = (rim(k, -H / 2.0), rim(k + 1, -H / 2.0), rim(k + 1, H / 2.0), rim(k, H / 2.0));
        s.push(SurfaceSample { point: centroid(a, b, c), normal: n });
        s.push(SurfaceSample { point: centroid(a, c, d), normal: n });
        s.push(SurfaceSample { point: centroid([0.0, 0.0, H / 2.0], d, c), normal: [0.0, 0.0, 1.0] });
        s.push(SurfaceSample { point: centroid([0.0, 0.0, -H / 2.0], b, a), normal: [0.0, 0.0, -1.0] });
    }
    (v, s)
}

/// Contacts on the side at mid height, at the given angles (degrees), pushing radially inward.
fn side_contacts(deg: &[f64]) -> Vec<Contact> {
    deg.iter()
        .map(|d| {
            let a = d.to_radians();
            Contact { position: [R * a.cos(), R * a.sin(), 0.0], normal: [-a.cos(), -a.sin(), 0.0], force: 1.0 }
        })
        .collect()
}

/// The table's values are given to 3 decimals: agreement means equal after rounding.
fn close3(got: f64, table: f64) -> bool {
    (got - table).abs() <= 0.0005
}

#[test]
fn reproduces_the_reference_table_where_the_setup_is_specified() {
    let (v, s) = cylinder();
    let mut solver = QualitySolver::new();
    // (quirk, OWS, 3 at 120 deg: eps_simox, classic)
    for (quirk, ows, eps3, classic3) in [(true, 0.362, 0.600, 0.217), (false, 0.179, 0.507, 0.091)] {
        let obj = SimoxObject::new(&mut solver, &v, &s, SimoxParams { quirk, ..SimoxParams::default() }).unwrap();
        assert!((obj.torque_factor - 2.0 / H).abs() < 1e-12);
        assert!(close3(obj.ows, ows), "quirk {quirk}: OWS {} vs {ows}", obj.ows);
        let q = obj.quality(&mut solver, &side_contacts(&[0.0, 120.0, 240.0])).unwrap();
        assert!(close3(q.epsilon, eps3), "quirk {quirk}: 3 at 120: {} vs {eps3}", q.epsilon);
        assert!(close3(q.classic, classic3), "quirk {quirk}: classic {} vs {classic3}", q.classic);
        assert!(q.force_closure);
        // Two antipodal contacts span 5 dimensions only: 0 in every column.
        let q = obj.quality(&mut solver, &side_contacts(&[0.0, 180.0])).unwrap();
        assert_eq!((q.epsilon, q.classic, q.force_closure), (0.0, 0.0, false));
        // The force only switches a contact on: other positive forces, same value.
        let mut heavy = side_contacts(&[0.0, 120.0, 240.0]);
        heavy[1].force = 7.5;
        assert_eq!(obj.quality(&mut solver, &heavy).unwrap().epsilon, obj.quality(&mut solver, &side_contacts(&[0.0, 120.0, 240.0])).unwrap().epsilon);
    }
}

#[test]
fn vertex_centroid_offset_of_a_shifted_cube_is_measured_from_its_centre() {
    // Simox measures from the mean of the hull vertices: a cube [0, 2]^6 with interior points
    // added has vertex mean (1, .., 1) and offset 1, while the origin is on its boundary.
    let mut pts: Vec<[f64; 6]> = (0..64).map(|b| std::array::from_fn(|k| if b >> k & 1 == 1 { 2.0 } else { 0.0 })).collect();
    pts.push([0.5, 0.5, 1.5, 1.0, 1.0, 1.2]);
    pts.push([1.9, 0.1, 1.5, 1.0, 0.3, 1.2]);
    let mut solver = QualitySolver::new();
    let (off, classic) = centroid_offset(&mut solver, &pts).unwrap();
    assert!((off - 1.0).abs() < 1e-12, "{off}");
    assert_eq!(classic, 0.0);
}

#[test]
fn vertex_centroid_ignores_thousands_of_interior_and_boundary_points() {
    // The cube [0, 2]^6 again, its 64 vertices among 3,000 points that are not vertices: strictly
    // inside, or on a face (one coordinate at 0 or 2), in a shuffled order. Only the vertices may
    // count: their mean is (1, .., 1), 1 from every facet. (The constraint generation of the
    // vertex test meets here many LPs whose working set must grow before they decide.)
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut pts: Vec<[f64; 6]> = (0..64).map(|b| std::array::from_fn(|k| if b >> k & 1 == 1 { 2.0 } else { 0.0 })).collect();
    for i in 0..3000 {
        let mut p: [f64; 6] = std::array::from_fn(|_| 0.05 + 1.9 * rng.random::<f64>());
        if i % 3 == 0 {
            p[i % 6] = if i % 2 == 0 { 0.0 } else { 2.0 };
        }
        pts.push(p);
    }
    pts.shuffle(&mut rng);
    let mut solver = QualitySolver::new();
    let (off, classic) = centroid_offset(&mut solver, &pts).unwrap();
    assert!((off - 1.0).abs() < 1e-9, "{off}");
    assert_eq!(classic, 0.0);
}

//! Closed-form cases, invariances, bounds, degenerate and bad input of the epsilon metrics.
mod quality_common;
use proptest::prelude::*;
use quality_common::*;
use synergrasp_quality::{Contact, QualityError, QualityParams, QualitySolver, tangent_basis};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1e-300)
}

#[test]
fn polytopes_with_known_inradius() {
    let mut s = QualitySolver::new();
    // Hypercube [-1, 1]^6: distance 1.
    let cube: Vec<[f64; 6]> = (0..64).map(|b| std::array::from_fn(|k| if b >> k & 1 == 1 { 1.0 } else { -1.0 })).collect();
    assert!(rel(s.hull_epsilon(&cube).unwrap(), 1.0) < 1e-14);
    // Cross-polytope conv{+-e_k}: facets x . (+-1, ..)/sqrt 6 = 1/sqrt 6.
    let cross: Vec<[f64; 6]> = (0..12).map(|i| std::array::from_fn(|k| if k == i / 2 { if i % 2 == 0 { 1.0 } else { -1.0 } } else { 0.0 })).collect();
    assert!(rel(s.hull_epsilon(&cross).unwrap(), 1.0 / 6f64.sqrt()) < 1e-14);
    // The same shifted by 0.1 along e_0: the nearest facets come 0.1/sqrt 6 closer.
    let shifted: Vec<[f64; 6]> = cross.iter().map(|p| { let mut q = *p; q[0] += 0.1; q }).collect();
    assert!(rel(s.hull_epsilon(&shifted).unwrap(), 0.9 / 6f64.sqrt()) < 1e-14);
    // Shifted out of the hull: 0.
    let outside: Vec<[f64; 6]> = cross.iter().map(|p| { let mut q = *p; q[0] += 1.5; q }).collect();
    assert_eq!(s.hull_epsilon(&outside).unwrap(), 0.0);
    // The cube with many interior and boundary points added: still 1.
    let mut rng = rng(1);
    let mut many = cube.clone();
    for _ in 0..500 {
        let u = unit(&mut rng);
        many.push([u[0], u[1], u[2], 0.5 * u[0], 1.0, -0.3]); // on the facet x_4 = 1 or inside
    }
    assert!(rel(s.hull_epsilon(&many).unwrap(), 1.0) < 1e-14);
}

#[test]
fn tangent_basis_follows_the_contract() {
    // n = +z: the smallest |n . e| is a tie between x and y; the first (x) wins: t1 = z x x = y.
    let (t1, t2) = tangent_basis(&[0.0, 0.0, 1.0]);
    assert_eq!(t1, [0.0, 1.0, 0.0]);
    assert_eq!(t2, [-1.0, 0.0, 0.0]);
    let mut rng = rng(2);
    for _ in 0..100 {
        let n = unit(&mut rng);
        let (t1, t2) = tangent_basis(&n);
        let d = |a: &[f64; 3], b: &[f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        assert!(d(&t1, &n).abs() < 1e-15 && d(&t2, &n).abs() < 1e-15 && d(&t1, &t2).abs() < 1e-15);
        assert!((d(&t1, &t1) - 1.0).abs() < 1e-15 && (d(&t2, &t2) - 1.0).abs() < 1e-15);
    }
}

#[test]
fn wrench_points_follow_the_contract() {
    let mut s = QualitySolver::new();
    let c = Contact { position: [1.0, 2.0, 3.0], normal: [0.0, 0.0, -2.0], force: 3.0 };
    let p = QualityParams { friction: 0.5, cone_edges: 4, center: [1.0, 2.0, 2.0], torque_scale: 2.0 };
    let w = s.wrench_points(&[c], &p, false).unwrap();
    // n = -z, e = x (tie, first), t1 = -z x x = -y, t2 = n x t1 = -z x -y = -x; r = (0, 0, 1).
    let f0 = [3.0 * 0.0, 3.0 * -0.5, -3.0]; // d_0 = n + mu t1
    let t0 = [2.0 * (0.0 * f0[2] - 1.0 * f0[1]), 2.0 * (1.0 * f0[0] - 0.0 * f0[2]), 0.0];
    let want = [f0[0], f0[1], f0[2], t0[0], t0[1], t0[2]];
    for k in 0..6 {
        assert!((w[0][k] - want[k]).abs() < 1e-15, "{:?} vs {want:?}", w[0]);
    }
    assert_eq!(w.len(), 4);
}

/// Six contacts at the face centres of a cube of half-side `a`, inward normals, force `f`.
fn cube_faces(a: f64, f: f64) -> Vec<Contact> {
    (0..6)
        .map(|i| {
            let mut p = [0.0; 3];
            p[i / 2] = if i % 2 == 0 { a } else { -a };
            Contact { position: p, normal: [-p[0], -p[1], -p[2]], force: f }
        })
        .collect()
}

#[test]
fn symmetric_cube_grasp_is_in_force_closure_and_symmetric() {
    let mut s = QualitySolver::new();
    let p = QualityParams { friction: 0.5, cone_edges: 8, center: [0.0; 3], torque_scale: 1.0 };
    let e = s.evaluate(&cube_faces(1.0, 1.0), &p).unwrap();
    assert!(e.force_closure && e.epsilon > 0.0 && e.epsilon_cone >= e.epsilon);
    // Permuting the contacts changes nothing but rounding: the vertex ids, and so the order in
    // which the final facet's plane is recomputed from its vertices, follow the input order.
    // (Bitwise equality held with the sequential 6-term dot product only by luck of this grasp;
    // the even/odd-paired one, 4% fewer instructions per call, gives 0.4082482904638631 vs
    // 0.40824829046386296 here: 1 ulp. Hence a tight relative tolerance, not equality.)
    let mut rev = cube_faces(1.0, 1.0);
    rev.reverse();
    let er = s.epsilon(&rev, &p).unwrap();
    assert!(rel(er, e.epsilon) <= 1e-12, "{er} vs {}", e.epsilon);
    // Frictionless point contacts through the centre exert no torque: the wrench space is 3-D.
    let p0 = QualityParams { friction: 0.0, ..p };
    assert_eq!(s.epsilon(&cube_faces(1.0, 1.0), &p0).unwrap(), 0.0);
    assert_eq!(s.epsilon_cone(&cube_faces(1.0, 1.0), &p0).unwrap(), 0.0);
}

#[test]
fn exact_cone_lies_between_inscribed_and_circumscribed_pyramids() {
    let mut rng = rng(3);
    let mut s = QualitySolver::new();
    let mut tested = 0;
    for _ in 0..60 {
        let (contacts, params) = random_problem(&mut rng);
        let cone = s.epsilon_cone(&contacts, &params).unwrap();
        let gap = s.last_stats().gap;
        assert!(gap <= 1e-8, "gap {gap}");
        let inner = s.epsilon(&contacts, &params).unwrap();
        // The m-edge pyramid with friction mu / cos(pi / m) contains the exact cone.
        let outer_params = QualityParams { friction: params.friction / (std::f64::consts::PI / params.cone_edges as f64).cos(), ..params };
        let outer = s.epsilon(&contacts, &outer_params).unwrap();
        assert!(cone >= inner * (1.0 - 1e-12), "cone {cone} < inscribed {inner}");
        assert!(cone <= outer * (1.0 + 1e-12), "cone {cone} > circumscribed {outer}");
        if inner > 0.0 {
            tested += 1;
        }
        // With many edges the inscribed pyramid converges to the cone from below.
        let fine = s.epsilon(&contacts, &QualityParams { cone_edges: 256, ..params }).unwrap();
        assert!(fine <= cone * (1.0 + 1e-12) && fine >= cone * (1.0 - 1e-3), "m=256 {fine} vs cone {cone}");
    }
    assert!(tested > 40);
}

#[test]
fn degenerate_contact_sets_give_zero() {
    let mut s = QualitySolver::new();
    let p = QualityParams::default();
    let one = [Contact { position: [0.0, 0.0, -0.05], normal: [0.0, 0.0, 1.0], force: 1.0 }];
    let two = [one[0], Contact { position: [0.0, 0.0, 0.05], normal: [0.0, 0.0, -1.0], force: 2.0 }];
    // Coplanar: contacts in the plane z = 0 with in-plane normals and no friction.
    let coplanar: Vec<Contact> = (0..8)
        .map(|k| {
            let a = k as f64 * 0.8;
            Contact { position: [a.cos(), a.sin(), 0.0], normal: [-(a + 0.3).cos(), -(a + 0.3).sin(), 0.0], force: 1.0 }
        })
        .collect();
    let zero: Vec<Contact> = cube_faces(1.0, 0.0);
    let cases: [(&str, &[Contact], QualityParams); 6] = [
        ("none", &[], p),
        ("one", &one, p),
        ("two antipodal", &two, p),
        ("coplanar frictionless", &coplanar, QualityParams { friction: 0.0, ..p }),
        ("all forces zero", &zero, p),
        ("one of six loaded", &[cube_faces(1.0, 0.0), vec![one[0]]].concat(), p),
    ];
    for (name, c, params) in cases {
        let q = s.evaluate(c, &params).unwrap();
        assert_eq!((q.epsilon, q.epsilon_unit, q.epsilon_cone, q.force_closure), (0.0, 0.0, 0.0, false), "{name}");
    }
}

#[test]
fn bad_input_is_an_error_naming_the_field() {
    let mut s = QualitySolver::new();
    let good = cube_faces(1.0, 1.0);
    let p = QualityParams::default();
    let with = |i: usize, f: &dyn Fn(&mut Contact)| {
        let mut c = good.clone();
        f(&mut c[i]);
        c
    };
    let field = |r: Result<f64, QualityError>| match r {
        Err(QualityError::InvalidInput { field, .. }) => field,
        other => panic!("expected an input error, got {other:?}"),
    };
    assert_eq!(field(s.epsilon(&with(2, &|c| c.position[1] = f64::NAN), &p)), "contacts[2].position");
    assert_eq!(field(s.epsilon(&with(3, &|c| c.normal = [0.0; 3]), &p)), "contacts[3].normal");
    assert_eq!(field(s.epsilon(&with(0, &|c| c.normal[0] = f64::INFINITY), &p)), "contacts[0].normal");
    assert_eq!(field(s.epsilon(&with(1, &|c| c.force = -1.0), &p)), "contacts[1].force");
    assert_eq!(field(s.epsilon_cone(&with(1, &|c| c.force = f64::NAN), &p)), "contacts[1].force");
    assert_eq!(field(s.epsilon(&good, &QualityParams { cone_edges: 2, ..p })), "cone_edges");
    assert_eq!(field(s.epsilon(&good, &QualityParams { friction: -0.1, ..p })), "friction");
    // Bounded (docs/robustness.md, finding 1): 100 is accepted, anything above is not.
    assert!(s.epsilon(&good, &QualityParams { friction: 100.0, ..p }).is_ok());
    assert_eq!(field(s.epsilon_cone(&good, &QualityParams { friction: 100.5, ..p })), "friction");
    // A position whose torque could overflow (finding 5), also when only p - c is huge.
    assert_eq!(field(s.epsilon(&with(4, &|c| c.position[2] = 1e200), &p)), "contacts[4].position");
    assert_eq!(field(s.epsilon(&with(0, &|c| c.position[0] = 1.7e308), &QualityParams { center: [-1.7e308, 0.0, 0.0], ..p })), "contacts[0].position");
    assert_eq!(field(s.epsilon(&good, &QualityParams { torque_scale: 0.0, ..p })), "torque_scale");
    assert_eq!(field(s.epsilon_unit(&good, &QualityParams { center: [0.0, f64::NAN, 0.0], ..p })), "center");
    assert_eq!(field(s.hull_epsilon(&[[0.0, 0.0, 0.0, 0.0, 0.0, f64::NAN]])), "points[0]");
}

fn rotation(rng: &mut rand_chacha::ChaCha8Rng) -> [[f64; 3]; 3] {
    let a = unit(rng);
    let mut b = unit(rng);
    let d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    for k in 0..3 {
        b[k] -= d * a[k];
    }
    let l = (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]).sqrt();
    let b = [b[0] / l, b[1] / l, b[2] / l];
    let c = [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
    [a, b, c]
}

fn rot(r: &[[f64; 3]; 3], v: &[f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2])
}

/// `epsilon_cone` of a random problem (of `seed`) and of the same problem turned: each is an
/// upper bound of the same exact value, certified to within its relative gap (`CONE_GAP` =
/// 1e-8, more where the search hit a cap), so the two intervals [v (1 - gap), v] overlap; and at
/// least one of the two searches converges. Returns the two searches' gaps.
fn rotated_cone_epsilons(seed: u64) -> Result<(f64, f64), String> {
    let mut rng = rng(seed);
    let (contacts, params) = random_problem(&mut rng);
    let r = rotation(&mut rng);
    let turned: Vec<Contact> = contacts.iter().map(|c| Contact { position: rot(&r, &c.position), normal: rot(&r, &c.normal), force: c.force }).collect();
    let tp = QualityParams { center: rot(&r, &params.center), ..params };
    let mut s = QualitySolver::new();
    let a = s.epsilon_cone(&contacts, &params).unwrap();
    let ga = s.last_stats().gap;
    let b = s.epsilon_cone(&turned, &tp).unwrap();
    let gb = s.last_stats().gap;
    let slack = 1e-12 * a.max(b);
    if !(a >= b * (1.0 - gb) - slack && b >= a * (1.0 - ga) - slack) {
        return Err(format!("seed {seed}: {a} (gap {ga}) vs {b} (gap {gb})"));
    }
    if !(ga.min(gb) <= 1e-8 + 1e-12 || a.max(b) < 1e-12) {
        return Err(format!("seed {seed}: neither search converged, gaps {ga} and {gb}"));
    }
    Ok((ga, gb))
}

#[test]
fn rotation_leaves_epsilon_cone_unchanged_where_a_search_hits_its_cap() {
    // A case that CI drew: unturned, the search spent its facet budget (531,893 facets) with a
    // gap of 6.6, its upper bound 2e-8 (relative) above the turned problem's, which converged
    // with 2,045 facets. With the two values compared to 1e-8 alone, this failed.
    let (unturned_gap, _) = rotated_cone_epsilons(8746112188725738291).unwrap();
    assert!(unturned_gap > 1.0, "the unturned search no longer hits its cap: gap {unturned_gap}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn translation_leaves_epsilon_unchanged(seed in any::<u64>(), t in prop::array::uniform3(-5.0f64..5.0)) {
        let mut rng = rng(seed);
        let (contacts, params) = random_problem(&mut rng);
        let moved: Vec<Contact> = contacts.iter().map(|c| Contact { position: [c.position[0] + t[0], c.position[1] + t[1], c.position[2] + t[2]], ..*c }).collect();
        let mp = QualityParams { center: [params.center[0] + t[0], params.center[1] + t[1], params.center[2] + t[2]], ..params };
        let mut s = QualitySolver::new();
        let (a, b) = (s.epsilon(&contacts, &params).unwrap(), s.epsilon(&moved, &mp).unwrap());
        // Only the rounding of p - c differs (positions up to 5 m, contacts ~5 cm from c).
        prop_assert!(rel(a, b) < 1e-9 || a.max(b) < 1e-12, "{} vs {}", a, b);
    }

    #[test]
    fn rotation_leaves_epsilon_cone_unchanged(seed in any::<u64>()) {
        let r = rotated_cone_epsilons(seed);
        prop_assert!(r.is_ok(), "{}", r.unwrap_err());
    }

    #[test]
    fn scaling_forces_scales_epsilon(seed in any::<u64>(), k in 0.01f64..100.0) {
        let mut rng = rng(seed);
        let (contacts, params) = random_problem(&mut rng);
        let scaled: Vec<Contact> = contacts.iter().map(|c| Contact { force: k * c.force, ..*c }).collect();
        let mut s = QualitySolver::new();
        let (a, b) = (s.epsilon(&contacts, &params).unwrap(), s.epsilon(&scaled, &params).unwrap());
        prop_assert!(rel(k * a, b) < 1e-10 || (a == 0.0 && b == 0.0), "{} * {} vs {}", k, a, b);
        let (ua, ub) = (s.epsilon_unit(&contacts, &params).unwrap(), s.epsilon_unit(&scaled, &params).unwrap());
        prop_assert_eq!(ua, ub);
    }
}

//! Shared by the quality tests and the benchmark: random grasp-like problems and the qhull
//! full-hull reference.
#![allow(dead_code)]

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use synergrasp_quality::{Contact, QualityParams};

/// Seeded generator, so that every run tests the same problems.
pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// A uniformly random unit vector.
pub fn unit(rng: &mut ChaCha8Rng) -> [f64; 3] {
    loop {
        let v: [f64; 3] = [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)];
        let l: f64 = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        if l > 0.1 && l <= 1.0 {
            return [v[0] / l, v[1] / l, v[2] / l];
        }
    }
}

/// `n` contacts on a sphere of radius `radius` about `center`, normals inward (tilted by up to
/// `tilt` radians at random), forces uniform in `forces`.
pub fn sphere_contacts(
    rng: &mut ChaCha8Rng,
    n: usize,
    center: [f64; 3],
    radius: f64,
    tilt: f64,
    forces: (f64, f64),
) -> Vec<Contact> {
    (0..n)
        .map(|_| {
            let u = unit(rng);
            let t = unit(rng);
            let k = rng.random_range(0.0..tilt.max(1e-300));
            let normal = [-u[0] + k * t[0], -u[1] + k * t[1], -u[2] + k * t[2]];
            Contact {
                position: [center[0] + radius * u[0], center[1] + radius * u[1], center[2] + radius * u[2]],
                normal,
                force: rng.random_range(forces.0..forces.1),
            }
        })
        .collect()
}

/// `n` contacts on the side of a cylinder (axis z, radius `r`, half height `hh`) about `center`,
/// normals inward and radial, forces in `forces`: what a wrap grasp gives.
pub fn cylinder_contacts(rng: &mut ChaCha8Rng, n: usize, center: [f64; 3], r: f64, hh: f64, forces: (f64, f64)) -> Vec<Contact> {
    (0..n)
        .map(|_| {
            let a: f64 = rng.random_range(0.0..std::f64::consts::TAU);
            let z = rng.random_range(-hh..hh);
            Contact {
                position: [center[0] + r * a.cos(), center[1] + r * a.sin(), center[2] + z],
                normal: [-a.cos(), -a.sin(), 0.0],
                force: rng.random_range(forces.0..forces.1),
            }
        })
        .collect()
}

/// A random full-dimensional problem of the test range: 3 to 24 contacts, 4 to 12 edges.
pub fn random_problem(rng: &mut ChaCha8Rng) -> (Vec<Contact>, QualityParams) {
    let n = rng.random_range(3..=24);
    let m = rng.random_range(4..=12);
    let center = [rng.random_range(-0.5..0.5), rng.random_range(-0.5..0.5), rng.random_range(-0.5..0.5)];
    let radius = rng.random_range(0.02..0.1);
    let contacts = sphere_contacts(rng, n, center, radius, 0.5, (0.2, 10.0));
    let params = QualityParams {
        friction: rng.random_range(0.2..1.0),
        cone_edges: m,
        center,
        torque_scale: 1.0 / radius,
    };
    (contacts, params)
}

/// Epsilon from qhull's full hull: min over facets of the distance from the origin to the facet
/// plane, 0 when some facet leaves the origin outside (or on it). None when qhull fails.
pub fn qhull_epsilon(points: &[[f64; 6]]) -> Option<f64> {
    let qh = qhull::Qh::builder().compute(true).build_from_iter(points.iter().map(|p| p.to_vec())).ok()?;
    let mut best = f64::INFINITY;
    for f in qh.facets() {
        let n = f.normal()?;
        // qhull's hyperplane: n . x + offset = 0, n outward unit: distance of the origin = -offset.
        let d = -f.offset();
        let _ = n;
        best = best.min(d);
    }
    Some(if best > 0.0 { best } else { 0.0 })
}

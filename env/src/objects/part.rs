//! The primitive parts objects are built from: their volume, centroid, surface samples,
//! nearest surface point and MJCF geom.

use std::fmt::Write;

use super::vec3::{add, basis, dist, dot, lerp, normalize, scale, sub};
use crate::hand::f;

/// A primitive part of an object, in the object frame (m, rad).
#[derive(Clone, Copy, Debug, PartialEq)]
#[allow(missing_docs)] // the fields are named after the MJCF attributes they become
pub enum Part {
    /// Box with centre, half sizes and orientation: turned by `tilt` about its own x axis, then
    /// by `yaw` about z (rad).
    Box { center: [f64; 3], half: [f64; 3], yaw: f64, tilt: f64 },
    /// Cylinder along z with centre, radius and half height.
    Cylinder { center: [f64; 3], radius: f64, half_height: f64 },
    /// Sphere.
    Sphere { center: [f64; 3], radius: f64 },
    /// Capsule between two points.
    Capsule { from: [f64; 3], to: [f64; 3], radius: f64 },
}

impl Part {
    /// Volume in m^3.
    pub fn volume(&self) -> f64 {
        use std::f64::consts::PI;
        match *self {
            Part::Box { half, .. } => 8.0 * half[0] * half[1] * half[2],
            Part::Cylinder { radius, half_height, .. } => PI * radius * radius * 2.0 * half_height,
            Part::Sphere { radius, .. } => 4.0 / 3.0 * PI * radius.powi(3),
            Part::Capsule { from, to, radius } => {
                PI * radius * radius * dist(from, to) + 4.0 / 3.0 * PI * radius.powi(3)
            }
        }
    }

    /// Centroid.
    pub fn centroid(&self) -> [f64; 3] {
        match *self {
            Part::Box { center, .. } | Part::Cylinder { center, .. } | Part::Sphere { center, .. } => center,
            Part::Capsule { from, to, .. } => lerp(from, to, 0.5),
        }
    }

    /// Points on the surface with their outward normals, on a regular grid of about `n` points
    /// (deterministic: the same `n` gives the same samples).
    pub fn surface_samples(&self, n: usize, out: &mut Vec<([f64; 3], [f64; 3])>) {
        use std::f64::consts::TAU;
        let k = ((n as f64).sqrt().ceil() as usize).max(4);
        match *self {
            Part::Sphere { center, radius } => {
                for i in 0..k {
                    let z = -1.0 + (2.0 * i as f64 + 1.0) / k as f64;
                    let rho = (1.0 - z * z).sqrt();
                    for j in 0..k {
                        let a = TAU * j as f64 / k as f64 + i as f64 * 0.5;
                        let nrm = [rho * a.cos(), rho * a.sin(), z];
                        out.push((add(center, scale(nrm, radius)), nrm));
                    }
                }
            }
            Part::Cylinder { center, radius, half_height } => {
                for i in 0..k {
                    let z = -half_height + (2.0 * i as f64 + 1.0) / k as f64 * half_height;
                    for j in 0..k {
                        let a = TAU * j as f64 / k as f64;
                        let nrm = [a.cos(), a.sin(), 0.0];
                        out.push((add(center, [radius * nrm[0], radius * nrm[1], z]), nrm));
                    }
                }
                for s in [-1.0, 1.0] {
                    for i in 0..k / 2 {
                        let rr = radius * (i as f64 + 0.5) / (k / 2) as f64;
                        for j in 0..k / 2 {
                            let a = TAU * j as f64 / (k / 2) as f64;
                            out.push((add(center, [rr * a.cos(), rr * a.sin(), s * half_height]), [0.0, 0.0, s]));
                        }
                    }
                }
            }
            Part::Box { center, half, yaw, tilt } => {
                let rot = |v| box_to_object(yaw, tilt, v);
                let m = (k / 2).max(2);
                for axis in 0..3 {
                    for sign in [-1.0, 1.0] {
                        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
                        for i in 0..m {
                            for j in 0..m {
                                let mut p = [0.0; 3];
                                p[axis] = sign * half[axis];
                                p[u] = half[u] * (-1.0 + (2.0 * i as f64 + 1.0) / m as f64);
                                p[v] = half[v] * (-1.0 + (2.0 * j as f64 + 1.0) / m as f64);
                                let mut nrm = [0.0; 3];
                                nrm[axis] = sign;
                                out.push((add(center, rot(p)), rot(nrm)));
                            }
                        }
                    }
                }
            }
            Part::Capsule { from, to, radius } => {
                let axis = normalize(sub(to, from));
                let (t1, t2) = basis(axis);
                for i in 0..k {
                    let p0 = lerp(from, to, (i as f64 + 0.5) / k as f64);
                    for j in 0..k {
                        let a = TAU * j as f64 / k as f64;
                        let nrm = add(scale(t1, a.cos()), scale(t2, a.sin()));
                        out.push((add(p0, scale(nrm, radius)), nrm));
                    }
                }
                for (end, dir) in [(from, scale(axis, -1.0)), (to, axis)] {
                    for j in 0..k {
                        let a = TAU * j as f64 / k as f64;
                        let nrm = normalize(add(scale(dir, 0.7), scale(add(scale(t1, a.cos()), scale(t2, a.sin())), 0.7)));
                        out.push((add(end, scale(nrm, radius)), nrm));
                    }
                }
            }
        }
    }

    /// The point of the part's surface nearest to `p` (in the object frame), with the outward
    /// normal there.
    pub fn nearest_surface_point(&self, p: [f64; 3]) -> ([f64; 3], [f64; 3]) {
        match *self {
            Part::Sphere { center, radius } => {
                let n = normalize(sub(p, center));
                (add(center, scale(n, radius)), n)
            }
            Part::Capsule { from, to, radius } => {
                let axis = sub(to, from);
                let t = (dot(sub(p, from), axis) / dot(axis, axis)).clamp(0.0, 1.0);
                let c = lerp(from, to, t);
                let n = normalize(sub(p, c));
                (add(c, scale(n, radius)), n)
            }
            Part::Cylinder { center, radius, half_height } => {
                let d = sub(p, center);
                let rho = (d[0] * d[0] + d[1] * d[1]).sqrt().max(1e-12);
                let radial = [d[0] / rho, d[1] / rho, 0.0];
                let s = if d[2] < 0.0 { -1.0 } else { 1.0 };
                let (beside, beyond) = (rho > radius, d[2].abs() > half_height);
                if beside || beyond {
                    // outside: the solid's point nearest to p, on the side, a cap or their edge
                    // (the side's point was taken for a point beyond a cap, 3 mm from the cap
                    // and 1 mm inside the radius: `object_parts_agree_with_their_mujoco_geoms`)
                    let k = (radius / rho).min(1.0);
                    let q = [d[0] * k, d[1] * k, d[2].clamp(-half_height, half_height)];
                    let n = match (beside, beyond) {
                        (true, false) => radial,
                        (false, _) => [0.0, 0.0, s],
                        (true, true) => normalize(sub(d, q)),
                    };
                    (add(center, q), n)
                } else if radius - rho <= half_height - d[2].abs() {
                    // inside, nearer the side
                    (add(center, [radial[0] * radius, radial[1] * radius, d[2]]), radial)
                } else {
                    (add(center, [d[0], d[1], s * half_height]), [0.0, 0.0, s])
                }
            }
            Part::Box { center, half, yaw, tilt } => {
                let l = object_to_box(yaw, tilt, sub(p, center));
                let mut q: [f64; 3] = std::array::from_fn(|a| l[a].clamp(-half[a], half[a]));
                if q != l {
                    // outside: the box's point nearest to p, on a face, an edge or a corner (the
                    // nearest face plane was taken, also for a point 3 mm off a thin plate's
                    // face near its end: `object_parts_agree_with_their_mujoco_geoms`)
                    return (add(center, box_to_object(yaw, tilt, q)), box_to_object(yaw, tilt, normalize(sub(l, q))));
                }
                // inside (q is p): the nearest face
                let mut best = (f64::INFINITY, 0, 1.0);
                for a in 0..3 {
                    for sign in [-1.0, 1.0] {
                        let gap = (l[a] - sign * half[a]).abs();
                        if gap < best.0 {
                            best = (gap, a, sign);
                        }
                    }
                }
                let (_, a, sign) = best;
                q[a] = sign * half[a];
                let mut n = [0.0; 3];
                n[a] = sign;
                (add(center, box_to_object(yaw, tilt, q)), box_to_object(yaw, tilt, n))
            }
        }
    }

    /// Writes the part as a geom `name` of `mass` (kg) and skin `friction` into `w`.
    pub(super) fn mjcf(&self, name: &str, mass: f64, friction: f64, w: &mut String) {
        let friction = format!(r#"friction="{} 0.01 0.0001""#, f(friction));
        let v = |p: [f64; 3]| format!("{} {} {}", f(p[0]), f(p[1]), f(p[2]));
        let common = format!(r#"name="{name}" mass="{}" {friction} {OBJECT_GEOM}"#, f(mass));
        match *self {
            Part::Box { center, half, yaw, tilt: 0.0 } => writeln!(w,
                r#"      <geom {common} type="box" pos="{}" size="{}" euler="0 0 {}"/>"#,
                v(center), v(half), f(yaw.to_degrees())),
            Part::Box { center, half, yaw, tilt } => {
                // z(yaw) x(tilt): the quaternion of the yaw times that of the tilt
                let (cy, sy, ct, st) = ((yaw / 2.0).cos(), (yaw / 2.0).sin(), (tilt / 2.0).cos(), (tilt / 2.0).sin());
                writeln!(w, r#"      <geom {common} type="box" pos="{}" size="{}" quat="{} {} {} {}"/>"#,
                    v(center), v(half), f(cy * ct), f(cy * st), f(sy * st), f(sy * ct))
            }
            Part::Cylinder { center, radius, half_height } => writeln!(w,
                r#"      <geom {common} type="cylinder" pos="{}" size="{} {}"/>"#,
                v(center), f(radius), f(half_height)),
            Part::Sphere { center, radius } => writeln!(w,
                r#"      <geom {common} type="sphere" pos="{}" size="{}"/>"#, v(center), f(radius)),
            Part::Capsule { from, to, radius } => writeln!(w,
                r#"      <geom {common} type="capsule" fromto="{} {}" size="{}"/>"#, v(from), v(to), f(radius)),
        }
        .unwrap();
    }
}

/// A box part's direction `v` in the object frame: turned by `tilt` about x, then `yaw` about z.
fn box_to_object(yaw: f64, tilt: f64, v: [f64; 3]) -> [f64; 3] {
    let (cy, sy, ct, st) = (yaw.cos(), yaw.sin(), tilt.cos(), tilt.sin());
    let t = [v[0], ct * v[1] - st * v[2], st * v[1] + ct * v[2]];
    [cy * t[0] - sy * t[1], sy * t[0] + cy * t[1], t[2]]
}

/// The inverse of [`box_to_object`].
fn object_to_box(yaw: f64, tilt: f64, v: [f64; 3]) -> [f64; 3] {
    let (cy, sy, ct, st) = (yaw.cos(), yaw.sin(), tilt.cos(), tilt.sin());
    let t = [cy * v[0] + sy * v[1], -sy * v[0] + cy * v[1], v[2]];
    [t[0], ct * t[1] + st * t[2], -st * t[1] + ct * t[2]]
}

/// Contact and look of every object geom. Priority 1: a contact with the skin takes the
/// object's friction; condim 4: torsional friction (0.01 m) stands for the finger pad's contact
/// area, without which a two-finger pinch lets the object spin about the pinch axis.
const OBJECT_GEOM: &str = r#"contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001""#;

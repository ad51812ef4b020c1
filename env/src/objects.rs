//! The 14 everyday objects of the grasp study, built from MuJoCo primitives.
//!
//! Sizes and masses follow the YCB object set where it has the object (marker, pitcher, bowl,
//! mug, tennis ball, soup can, wood block, ...). Concave shapes are compound bodies: a bowl is a
//! base and a closed wall of tilted plates, a mug and a pitcher carry a handle of three capsules.
//!
//! Object frame: the origin is on the support surface under the object, z up; an object rests
//! there as built. Each object declares its centre of mass and its characteristic radius (the
//! largest distance from the centre of mass to its surface: the torque scale of the grasp
//! quality is its inverse) and, per grasp type it affords, a [`GraspTarget`]: the part of the
//! object that grasp takes and how the hand opposes it.

use std::fmt::Write;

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

    fn mjcf(&self, name: &str, mass: f64, friction: f64, w: &mut String) {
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

/// How a grasp type takes an object: the part to grasp and the direction of opposition.
/// All vectors are in the object frame.
#[derive(Clone, Copy, Debug, PartialEq)]
#[allow(missing_docs)] // each variant's doc names its fields
pub enum GraspTarget {
    /// Wrap the fingers around a cylinder-like part with this axis (unit, the thumb side
    /// first), centre and radius; the palm comes from `approach` (unit, from the hand to the
    /// object, perpendicular to the axis).
    Wrap { center: [f64; 3], axis: [f64; 3], radius: f64, approach: [f64; 3] },
    /// Hand over a round part (a sphere or a disk's rim): palm from `approach`, fingers spread
    /// around the `radius`; `half_height` is the part's extent from its centre towards the
    /// palm (a sphere's radius, half a disk's thickness).
    Around { center: [f64; 3], radius: f64, half_height: f64, approach: [f64; 3] },
    /// Pads: the thumb pad and the finger pads close on `center` along `opposition` (unit, from
    /// the thumb to the fingers) across a `width`; the hand comes from `approach`.
    Pinch { center: [f64; 3], opposition: [f64; 3], width: f64, approach: [f64; 3] },
}

/// One object of the set.
#[derive(Clone, Debug)]
pub struct ObjectSpec {
    /// Index in [`objects`] (the order of `synergrasp list objects`).
    pub index: usize,
    /// snake_case name.
    pub name: &'static str,
    /// In words.
    pub description: &'static str,
    /// Mass in kg.
    pub mass: f64,
    /// Coulomb friction with skin.
    pub friction: f64,
    /// Primitive parts.
    pub parts: Vec<Part>,
    /// Position of the object frame on the support surface (x, y), m: the card overhangs the
    /// table edge, everything else stands at the origin.
    pub rest_xy: [f64; 2],
    /// A fixed support the object rests on, a cylinder (radius, height) in m standing on the
    /// table under the object's origin: the jar under its lid. Without one the object rests
    /// on the table (a lid on the table cannot be taken in a power disk: the fingers would have
    /// to pass below the table top).
    pub stand: Option<(f64, f64)>,
    /// The grasp types it affords (names of the taxonomy), each with its target.
    pub affordances: Vec<(&'static str, GraspTarget)>,
}

impl ObjectSpec {
    /// Centre of mass in the object frame (uniform density over the parts, as MuJoCo computes
    /// it from the geoms' masses).
    pub fn center_of_mass(&self) -> [f64; 3] {
        let total: f64 = self.parts.iter().map(Part::volume).sum();
        self.parts.iter().fold([0.0; 3], |acc, p| add(acc, scale(p.centroid(), p.volume() / total)))
    }

    /// Surface samples (point, outward normal) of all parts, about `per_part` each. Points
    /// inside another part are kept: they matter only for the Simox object wrench space, which
    /// Simox too builds from every face of the mesh.
    pub fn surface_samples(&self, per_part: usize) -> Vec<([f64; 3], [f64; 3])> {
        let mut out = Vec::new();
        for p in &self.parts {
            p.surface_samples(per_part, &mut out);
        }
        out
    }

    /// The characteristic radius: the largest distance from the centre of mass to the surface
    /// (from dense surface samples).
    pub fn characteristic_radius(&self) -> f64 {
        let c = self.center_of_mass();
        self.surface_samples(2000).iter().map(|(p, _)| dist(*p, c)).fold(0.0, f64::max)
    }

    /// The largest side of the axis-aligned bounding box (Simox's torque scale is 2 / this).
    pub fn bounding_box_max_side(&self) -> f64 {
        let s = self.surface_samples(2000);
        (0..3)
            .map(|a| {
                let (lo, hi) = s.iter().fold((f64::MAX, f64::MIN), |(lo, hi), (p, _)| (lo.min(p[a]), hi.max(p[a])));
                hi - lo
            })
            .fold(0.0, f64::max)
    }

    /// The point of the object's surface nearest to `p` (object frame) and its outward normal.
    pub fn nearest_surface_point(&self, p: [f64; 3]) -> ([f64; 3], [f64; 3]) {
        self.parts
            .iter()
            .map(|part| part.nearest_surface_point(p))
            .min_by(|a, b| dist(a.0, p).total_cmp(&dist(b.0, p)))
            .expect("an object has parts")
    }

    /// The object as Simox's epsilon sees it (centre and bounding box of a dense surface
    /// sampling, which stands for Simox's mesh vertices; the object wrench space from
    /// `per_part` surface samples per part, which stand for its sampled triangles).
    /// Building the object wrench space costs one small LP per sample point: cache the result.
    pub fn simox_object(
        &self,
        solver: &mut synergrasp_quality::QualitySolver,
        per_part: usize,
        params: synergrasp_quality::simox::SimoxParams,
    ) -> synergrasp_quality::Result<synergrasp_quality::simox::SimoxObject> {
        let samples: Vec<synergrasp_quality::simox::SurfaceSample> = self
            .surface_samples(per_part)
            .into_iter()
            .map(|(point, normal)| synergrasp_quality::simox::SurfaceSample { point, normal })
            .collect();
        // centre and bounding box from a dense sampling (a sparse one misses the extremes)
        let vertices: Vec<[f64; 3]> = self.surface_samples(2000).into_iter().map(|(p, _)| p).collect();
        synergrasp_quality::simox::SimoxObject::new(solver, &vertices, &samples, params)
    }

    /// The target of a grasp type on this object, if it affords it.
    pub fn target(&self, grasp: &str) -> Option<&GraspTarget> {
        self.affordances.iter().find(|(g, _)| *g == grasp).map(|(_, t)| t)
    }

    /// The object body as MJCF (inside `<worldbody>`), placed at its rest position.
    pub fn mjcf(&self) -> String {
        let total: f64 = self.parts.iter().map(Part::volume).sum();
        let mut w = String::new();
        let z = self.stand.map_or(0.0, |(_, h)| h);
        writeln!(w, r#"    <body name="object" pos="{} {} {}">"#, f(self.rest_xy[0]), f(self.rest_xy[1]), f(z)).unwrap();
        writeln!(w, r#"      <freejoint name="object_root"/>"#).unwrap();
        for (i, p) in self.parts.iter().enumerate() {
            p.mjcf(&format!("object_{i}"), self.mass * p.volume() / total, self.friction, &mut w);
        }
        let c = self.center_of_mass();
        writeln!(w, r#"      <site name="object_com" pos="{} {} {}" size="0.003" rgba="1 0 0 1"/>"#, f(c[0]), f(c[1]), f(c[2])).unwrap();
        writeln!(w, "    </body>").unwrap();
        w
    }
}

const UP: [f64; 3] = [0.0, 0.0, 1.0];
const DOWN: [f64; 3] = [0.0, 0.0, -1.0];
const X: [f64; 3] = [1.0, 0.0, 0.0];
const NX: [f64; 3] = [-1.0, 0.0, 0.0];
const Y: [f64; 3] = [0.0, 1.0, 0.0];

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

pub(crate) fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
pub(crate) fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
pub(crate) fn scale(a: [f64; 3], s: f64) -> [f64; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}
pub(crate) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
pub(crate) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
pub(crate) fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    dot(sub(a, b), sub(a, b)).sqrt()
}
pub(crate) fn normalize(a: [f64; 3]) -> [f64; 3] {
    scale(a, 1.0 / dot(a, a).sqrt())
}
fn lerp(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    add(a, scale(sub(b, a), t))
}
fn basis(n: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let e = if n[0].abs() < 0.9 { X } else { Y };
    let t1 = normalize(cross(n, e));
    (t1, cross(n, t1))
}

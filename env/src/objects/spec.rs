//! An object of the set ([`ObjectSpec`]) and how a grasp type takes it ([`GraspTarget`]).

use std::fmt::Write;

use super::part::Part;
use super::vec3::{add, dist, scale};
use crate::hand::f;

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
    /// Index in [`objects`](super::objects) (the order of `synergrasp list objects`).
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

//! Grasp pre-shapes: the palm pose and the joint posture just before first contact, for a
//! grasp type on an object.
//!
//! A pre-shape is computed, not tabulated, so that it follows the object's size. [`compute`]
//! goes in five steps:
//! 1. the grasp type's family gives an open and a closed posture of every digit (a digit that
//!    the type does not load is tucked away; `postures.rs`);
//! 2. the palm is placed from the object's [`GraspTarget`]: for a wrap, the palm faces the
//!    part's axis at its radius; for a round part, the palm lies on it (power) or above it
//!    (precision); for a pinch, the hand is turned so that the thumb-to-fingers direction of the
//!    closed posture is the target's opposition axis and the pads' meeting point is its centre
//!    (the calibration also tries the place where the pads miss their targets least,
//!    [`ik_place`]);
//! 3. the open hand backs off along the palm normal until it is [`GAP`] clear;
//! 4. where the type puts pads on contact targets (pinches, spheres, disks, the large diameter's
//!    thumb), inverse kinematics gives those digits' closed postures (`ik.rs`);
//! 5. each digit closes from open towards closed (bisection) until its geoms come within
//!    [`GAP`] of the object or the table.
//!
//! The result is a keyframe: hand base and mount target at the palm pose, the posture, and the
//! posture servos' targets at their joints' values.

mod ik;
mod postures;

use mujoco_rs::prelude::*;
use mujoco_rs::wrappers::mj_model::MjtObjBase as MjtObj;
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use synergrasp_synergies::taxonomy::{Family, GraspClass, GraspType};

use crate::error::Result;
use crate::hand::{HandSpec, POSTURE_SERVOS};
use crate::ids::{DIGITS, Ids};
use crate::names;
use crate::objects::{GraspTarget, ObjectSpec};
use crate::optimise::nelder_mead;
use crate::scene::Keyframe;
use ik::{frame, pad_ik, qpos_adr};
use postures::{Posture, digit_loaded, posture, tucked};

/// Clearance (m) between every digit and the object (or the table) in a pre-shape.
pub const GAP: f64 = 0.002;

/// Turn of the hand in the lateral grasp about the index's middle phalanx, degrees, the outer
/// side of the curled index up: level, the stiff card rests on two knuckles and the thumb loads the
/// middle phalanx with only its lever's share (`docs/decisions/preshape-postures.md`).
pub const LATERAL_TILT_DEG: f64 = 15.0;

/// How deep (m) a digit placed by inverse kinematics may start inside the object: closing it
/// from open instead would move its pad off the target (`docs/decisions/preshape-postures.md`).
pub const IK_PENETRATION_M: f64 = 0.003;

/// How far (degrees) every thumb posture of a pre-shape stays inside the thumb joints' ranges,
/// tabulated or found by inverse kinematics: a human grasp does not start at the end of a range.
pub const THUMB_LIMIT_MARGIN_DEG: f64 = 5.0;

/// A large diameter's thumb goal: turned this far (degrees) from the cylinder's wrist side away
/// from the palm, the smallest inverse-kinematics miss among the goals that hold.
pub const THUMB_WRAP_TURN_DEG: f64 = 20.0;

/// Computes the pre-shape of grasp type `g` on the object of the (keyframe-less) `model`, with
/// the summed inverse-kinematics cost of the digits whose pads it puts on contact targets (0
/// where there are none): how far the pads miss their targets (see [`ik_place`]).
///
/// `offset` shifts the palm from its rule-based place, in the hand frame (m): the calibration
/// (`synergrasp calibrate`, stored in `env/assets/preshapes.json`) picks it per object and grasp
/// type by simulation.
#[allow(clippy::too_many_arguments)]
pub fn compute(
    model: &MjModel,
    ids: &Ids,
    hand: &HandSpec,
    object: &ObjectSpec,
    g: &GraspType,
    target: &GraspTarget,
    offset: [f64; 3],
) -> Result<(Keyframe, f64)> {
    let mut s = Shaper::new(model, ids, object, g);
    // 1. the closed posture with the base at the origin: positions in the hand frame
    s.set_base([0.0; 3], [1.0, 0.0, 0.0, 0.0]);
    for d in 0..5 {
        s.set_digit(d, 1.0);
    }
    s.data.forward_kinematics();
    // 2. the palm pose: rotation r (hand -> world) and the world position of a hand-frame point
    let (r, local, world) = s.palm_pose(hand, target);
    let quat = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
    let q4 = [quat.w, quat.i, quat.j, quat.k];
    let pos = world - r * (local - Vector3::from(offset));
    s.set_base(pos.into(), q4);
    // 3. the open hand must be clear of the object and the table
    for d in 0..5 {
        s.set_digit(d, 0.0);
    }
    let pos = s.back_off(pos, r);
    // 4. for pad grasps, the closed posture of each loaded digit puts its pad onto its contact
    //    target by inverse kinematics
    if let GraspTarget::Pinch { center, opposition, width, .. } = *target {
        s.pinch_pads(hand, r, center, opposition, width);
    }
    if let GraspTarget::Around { center, radius, approach, .. } = *target {
        if s.precision_disk() {
            s.disk_rim_pads(center, radius, approach);
        }
        if (g.family == Family::Sphere || s.precision_disk()) && s.p.digits[0].iter().any(|(_, o, c)| o != c) {
            s.sphere_thumb(center, radius, approach);
        }
    }
    if let GraspTarget::Wrap { center, axis, radius, .. } = *target
        && g.family == Family::Wrap
    {
        s.wrap_thumb(r, center, axis, radius);
    }
    // 5. every digit closes from open towards closed until just before contact
    for d in 0..5 {
        s.close_digit(d);
    }
    s.data.forward_kinematics();
    let ctrl: Vec<f64> = {
        let mut c = vec![0.0; model.ffi().nu as usize];
        debug_assert_eq!(POSTURE_SERVOS.len(), ids.posture.len());
        for servo in &ids.posture {
            c[servo.actuator] = s.data.qpos()[servo.qpos];
        }
        c
    };
    Ok((
        Keyframe { name: g.name.to_string(), qpos: s.data.qpos().to_vec(), mocap_pos: [pos.x, pos.y, pos.z], mocap_quat: q4, ctrl },
        s.ik_cost,
    ))
}

/// The state of one pre-shape computation: the model's data at the pose reached so far and the
/// posture, whose closed angles the inverse kinematics may replace.
struct Shaper<'m> {
    model: &'m MjModel,
    ids: &'m Ids,
    object: &'m ObjectSpec,
    g: &'m GraspType,
    data: MjData<&'m MjModel>,
    p: Posture,
    /// The object's rest position in the world: the targets are given relative to it.
    rest: Vector3<f64>,
    /// The object's and the support's geoms.
    obstacles: Vec<usize>,
    /// The clearance each digit keeps when it closes: [`GAP`], or `-IK_PENETRATION_M` once the
    /// inverse kinematics has placed it (closing it from open by bisection would move the pad
    /// off its target).
    need: [f64; 5],
    /// The summed inverse-kinematics cost of the pads placed so far.
    ik_cost: f64,
}

impl<'m> Shaper<'m> {
    fn new(model: &'m MjModel, ids: &'m Ids, object: &'m ObjectSpec, g: &'m GraspType) -> Self {
        let mut data = MjData::new(model);
        let p = posture(g);
        for (j, v) in &p.fixed {
            data.qpos_mut()[qpos_adr(model, j)] = v.to_radians();
        }
        let q = data.qpos();
        let o = ids.object_root_qpos;
        let rest = Vector3::new(q[o], q[o + 1], q[o + 2]);
        let obstacles = ids.object_geoms.iter().chain(&ids.support_geoms).copied().collect();
        Self { model, ids, object, g, data, p, rest, obstacles, need: [GAP; 5], ik_cost: 0.0 }
    }

    fn precision_disk(&self) -> bool {
        self.g.family == Family::Disk && self.g.class == GraspClass::Precision
    }

    /// Puts the hand base at `pos` with orientation `quat` (w, x, y, z).
    fn set_base(&mut self, pos: [f64; 3], quat: [f64; 4]) {
        let root = self.ids.hand_root_qpos;
        self.data.qpos_mut()[root..root + 3].copy_from_slice(&pos);
        self.data.qpos_mut()[root + 3..root + 7].copy_from_slice(&quat);
    }

    /// Sets digit `d`'s joints `alpha` of the way from open (0) to closed (1).
    fn set_digit(&mut self, d: usize, alpha: f64) {
        for (j, open, closed) in &self.p.digits[d] {
            let a = qpos_adr(self.model, &format!("{}_{j}", DIGITS[d]));
            self.data.qpos_mut()[a] = (open + alpha * (closed - open)).to_radians();
        }
    }

    fn site(&self, name: &str) -> Vector3<f64> {
        let s = self.model.name_to_id(MjtObj::mjOBJ_SITE, name).unwrap_or_else(|| panic!("site {name}"));
        Vector3::from(self.data.site_xpos()[s])
    }

    fn body(&self, name: &str) -> (Vector3<f64>, [f64; 9]) {
        let b = self.model.name_to_id(MjtObj::mjOBJ_BODY, name).unwrap_or_else(|| panic!("body {name}"));
        (Vector3::from(self.data.xpos()[b]), self.data.xmat()[b])
    }

    /// The smallest distance (capped at 5 cm) between `geoms` and the obstacles, after forward
    /// kinematics.
    fn clearance(&mut self, geoms: &[usize]) -> f64 {
        self.data.forward_kinematics();
        let mut m = f64::INFINITY;
        for &a in geoms {
            for &b in &self.obstacles {
                m = m.min(self.data.geom_distance(a, b, 0.05, None));
            }
        }
        m
    }

    /// Step 2: the palm's rotation (hand -> world), a hand-frame point and the world position it
    /// goes to, from the grasp target; the closed posture must be in `data`.
    fn palm_pose(&self, hand: &HandSpec, target: &GraspTarget) -> (Matrix3<f64>, Vector3<f64>, Vector3<f64>) {
        let g = self.g;
        let dims = hand.dims();
        let palm_surface = dims.palm_half_thickness + 0.03 * dims.hand_length;
        let v3 = Vector3::from;
        let rest = self.rest;
        match *target {
            GraspTarget::Wrap { center, axis, radius, approach } => {
                let (y, n) = (v3(axis).normalize(), v3(approach).normalize());
                // palm normal -z = approach, thumb side y = axis
                let r = frame(Vector3::y(), -Vector3::z(), y, n);
                if g.family == Family::Hook {
                    // the handle in the crook of the closed fingers: under their proximal
                    // phalanges, before their middle ones, a finger's radius and the handle's
                    // from the PIP
                    let pips: Vec<Vector3<f64>> = (1..5).filter(|&d| digit_loaded(g, d)).map(|d| self.body(&names::part(&format!("{}_mp", DIGITS[d]))).0).collect();
                    let pip = pips.iter().sum::<Vector3<f64>>() / pips.len() as f64;
                    let reach = 0.047 * dims.hand_length + radius + GAP;
                    (r, pip - Vector3::new(reach, 0.0, reach), v3(center) + rest)
                } else {
                    // a large diameter lies at the knuckles, so that the thumb's base stands
                    // clear of its wrist side
                    let along = if g.name == "large_diameter" { 1.0 } else { 0.80 };
                    let local = Vector3::new(along * dims.palm_length, 0.0, -palm_surface);
                    (r, local, v3(center) + rest - n * (radius + GAP))
                }
            }
            GraspTarget::Around { center, radius, half_height, approach } => {
                let n = v3(approach).normalize();
                let r = frame(-Vector3::z(), Vector3::x(), n, Vector3::x());
                let precision = g.class == GraspClass::Precision;
                let clearance = if precision { 0.45 * 0.27 * dims.hand_length } else { GAP };
                // a power disk: the knuckles 2.5 cm past the far rim, so that the hooked fingers
                // reach down past the rim and close under its edge, not on the face; a sphere:
                // under the middle of the palm
                let x = if g.family == Family::Disk && !precision { dims.palm_length - radius - 0.025 } else { 0.55 * dims.palm_length };
                let local = Vector3::new(x, 0.0, -palm_surface);
                (r, local, v3(center) + rest - n * (half_height + clearance))
            }
            GraspTarget::Pinch { center, opposition, width, approach } if g.family == Family::Lateral => {
                // key grip: the index curled, its radial side up under the object, the palm
                // facing sideways, turned [`LATERAL_TILT_DEG`] about the index's middle phalanx
                // so that the outer side of the curl rises; the thumb pad will press from above
                let up = -v3(opposition).normalize();
                let ((pip, m), (dip, _), (mcp, _)) = (self.body(&names::part("index_mp")), self.body(&names::part("index_dp")), self.body(&names::part("index_pp")));
                let along = (dip - pip).normalize();
                // the middle phalanx's y (its radial side) and the direction away from the curl
                let radial = Vector3::new(m[1], m[4], m[7]);
                let mut outward = along.cross(&radial).normalize();
                if outward.dot(&((pip + dip) / 2.0 - mcp)) < 0.0 {
                    outward = -outward;
                }
                let t = LATERAL_TILT_DEG.to_radians();
                let side = radial * t.cos() + outward * t.sin();
                let r = frame(side, Vector3::x(), up, v3(approach));
                let index_mp = self.site(&names::channel_site("index_mp"));
                let radius = 0.95 * 0.047 * dims.hand_length;
                (r, index_mp + side * radius, v3(center) + rest - up * (width / 2.0 + GAP))
            }
            GraspTarget::Pinch { center, opposition, width: _, approach } => {
                let thumb = self.site(&names::channel_site("thumb_dp"));
                let fingers: Vec<Vector3<f64>> = (1..5)
                    .filter(|&d| digit_loaded(g, d))
                    .map(|d| {
                        let part = if g.family == Family::Lateral { "mp" } else { "dp" };
                        self.site(&names::channel_site(&format!("{}_{part}", DIGITS[d])))
                    })
                    .collect();
                let fmean = fingers.iter().sum::<Vector3<f64>>() / fingers.len() as f64;
                // the palm faces along the approach; the thumb-to-fingers direction turns onto
                // the opposition axis as far as that allows. With the thumb abducted against a
                // row of three or four fingertips (the prismatic 3 and 4 finger) the palm's long
                // axis does instead, so that the row of knuckles lies along the face the pads go
                // onto; the parallel extension (thumb adducted) keeps the thumb-to-fingers
                // frame, in which its thumb carries its target
                let along = if fingers.len() >= 3 && g.thumb_abducted { Vector3::x() } else { fmean - thumb };
                let r = frame(-Vector3::z(), along, v3(approach), v3(opposition));
                (r, (thumb + fmean) / 2.0, v3(center) + rest)
            }
        }
    }

    /// Step 3: backs the open hand off along the palm normal `r * z` from `pos` until it is
    /// [`GAP`] clear of the object and the table (at most 40 moves); returns the base position.
    fn back_off(&mut self, mut pos: Vector3<f64>, r: Matrix3<f64>) -> Vector3<f64> {
        let all: Vec<usize> = self.ids.palm_geoms.iter().chain(self.ids.digit_geoms.iter().flatten()).copied().collect();
        let back = -r * Vector3::z(); // palm normal in the world
        let root = self.ids.hand_root_qpos;
        for _ in 0..40 {
            let c = self.clearance(&all);
            if c >= GAP {
                break;
            }
            pos -= back * (GAP - c).max(0.001);
            self.data.qpos_mut()[root..root + 3].copy_from_slice(pos.as_slice());
        }
        pos
    }

    /// Puts digit `d`'s pad onto `goal` (a surface point, the pad to face along `normal`) by
    /// inverse kinematics: the result is the digit's closed posture, which may then start up to
    /// [`IK_PENETRATION_M`] inside the object. With `keep_clear` the digit's other geoms must
    /// stay clear of the object and its support.
    fn place_pad(&mut self, d: usize, goal: Vector3<f64>, normal: Vector3<f64>, keep_clear: bool) {
        let obstacles: &[usize] = if keep_clear { &self.obstacles } else { &[] };
        let (x, cost) = pad_ik(self.model, &mut self.data, &self.p.digits[d], d, goal, normal, GAP, (&self.ids.digit_geoms[d], obstacles));
        self.ik_cost += cost;
        for (joint, v) in self.p.digits[d].iter_mut().zip(x) {
            joint.2 = v.to_degrees();
        }
        self.need[d] = -IK_PENETRATION_M;
    }

    /// The object's surface point nearest to `nominal` (world), [`GAP`] out along the surface
    /// normal, and the direction a pad there faces (into the surface).
    fn pad_goal(&self, nominal: Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let (q, n) = self.object.nearest_surface_point((nominal - self.rest).into());
        let n = Vector3::from(n);
        (Vector3::from(q) + self.rest + n * GAP, -n)
    }

    /// Step 4a, a pinch: the thumb pad onto one side of the opposition axis and each loaded
    /// finger's pad onto the other, spread across it (a lateral grasp's index is the anvil: only
    /// the thumb reaches).
    fn pinch_pads(&mut self, hand: &HandSpec, r: Matrix3<f64>, center: [f64; 3], opposition: [f64; 3], width: f64) {
        let c = Vector3::from(center) + self.rest;
        let o = Vector3::from(opposition).normalize();
        let across = (r * -Vector3::z()).cross(&o).normalize();
        let fingers: Vec<usize> = (1..5).filter(|&d| self.p.digits[d] != tucked()).collect();
        let spacing = 0.9 * 0.19 * hand.hand_length() / 2.0;
        let (tg, tn) = self.pad_goal(c - o * (width / 2.0));
        let mut goals: Vec<(usize, Vector3<f64>, Vector3<f64>)> = vec![(0, tg, tn)];
        if self.g.family != Family::Lateral {
            for (k, &d) in fingers.iter().enumerate() {
                let off = (k as f64 - (fingers.len() as f64 - 1.0) / 2.0) * spacing;
                let (fg, fnrm) = self.pad_goal(c + o * (width / 2.0) + across * off);
                goals.push((d, fg, fnrm));
            }
        }
        for (d, goal, normal) in goals {
            // In a two-digit pinch nothing but the pads may touch, or the object ends up between
            // the wrong phalanges; with more digits the IK keeps to the pads alone (a clearance
            // term loses the 3- and 4-finger holds)
            self.place_pad(d, goal, normal, fingers.len() <= 2);
        }
    }

    /// The loaded fingers' distal pad sites in their closed posture (the state is restored).
    fn closed_finger_pads(&mut self) -> Vec<(usize, Vector3<f64>)> {
        let saved = self.data.qpos().to_vec();
        for d in 1..5 {
            for (j, _, closed) in &self.p.digits[d] {
                let a = qpos_adr(self.model, &format!("{}_{j}", DIGITS[d]));
                self.data.qpos_mut()[a] = closed.to_radians();
            }
        }
        self.data.forward_kinematics();
        let pads = (1..5).filter(|&d| self.p.digits[d] != tucked()).map(|d| (d, self.site(&names::channel_site(&format!("{}_dp", DIGITS[d]))))).collect();
        self.data.qpos_mut().copy_from_slice(&saved);
        self.data.forward_kinematics();
        pads
    }

    /// The mean of the loaded fingers' closed pad sites.
    fn closed_finger_mean(&mut self) -> Vector3<f64> {
        let fingers: Vec<Vector3<f64>> = self.closed_finger_pads().into_iter().map(|(_, s)| s).collect();
        fingers.iter().sum::<Vector3<f64>>() / fingers.len().max(1) as f64
    }

    /// Step 4b, a precision disk: each loaded finger's pad onto the rim, level with the disk's
    /// middle, facing its axis (the thumb then opposes them, 4c). Closing a fixed posture the
    /// fingertips reach past a low rim onto what the disk lies on; the rest of each finger keeps
    /// clear of the object and its support.
    fn disk_rim_pads(&mut self, center: [f64; 3], radius: f64, approach: [f64; 3]) {
        let c = Vector3::from(center) + self.rest;
        let a = Vector3::from(approach).normalize();
        for (d, s) in self.closed_finger_pads() {
            let out = s - c;
            let u = (out - a * a.dot(&out)).normalize();
            let (goal, normal) = self.pad_goal(c + u * 1.5 * radius);
            self.place_pad(d, goal, normal, true);
        }
    }

    /// Step 4c, a sphere (or a precision disk): the thumb opposes the fingers, its pad onto the
    /// object's surface on the far side from the fingers' pads, level with the centre (closing a
    /// fixed posture it misses the ball, and the fingers push it away).
    fn sphere_thumb(&mut self, center: [f64; 3], radius: f64, approach: [f64; 3]) {
        let c = Vector3::from(center) + self.rest;
        let a = Vector3::from(approach).normalize();
        let away = c - self.closed_finger_mean();
        let u = (away - a * a.dot(&away)).normalize();
        let (goal, normal) = self.pad_goal(c + u * 1.5 * radius);
        self.place_pad(0, goal, normal, true);
    }

    /// Step 4d, a wrap: the thumb pad onto the cylinder's wrist side, turned
    /// [`THUMB_WRAP_TURN_DEG`] from it away from the palm, level with the index's closed pad:
    /// thumb and index encircle the cylinder side by side, as in the taxonomy's wraps.
    fn wrap_thumb(&mut self, r: Matrix3<f64>, center: [f64; 3], axis: [f64; 3], radius: f64) {
        let ax = Vector3::from(axis).normalize();
        let fmean = self.closed_finger_pads().into_iter().find(|(d, _)| *d == 1).map_or_else(|| self.closed_finger_mean(), |(_, s)| s);
        let on_axis = Vector3::from(center) + self.rest;
        let c = on_axis + ax * ax.dot(&(fmean - on_axis));
        let turn = (-THUMB_WRAP_TURN_DEG).to_radians();
        let u = (r * -Vector3::x() * turn.cos() + r * Vector3::z() * turn.sin()).normalize();
        let (goal, normal) = self.pad_goal(c + u * 1.5 * radius);
        self.place_pad(0, goal, normal, true);
    }

    /// Step 5: closes digit `d` from open towards closed (bisection, 14 halvings) until it comes
    /// within its clearance of the object or the table.
    fn close_digit(&mut self, d: usize) {
        let geoms = self.ids.digit_geoms[d].clone();
        self.set_digit(d, 1.0);
        if self.clearance(&geoms) >= self.need[d] {
            return;
        }
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..14 {
            let mid = 0.5 * (lo + hi);
            self.set_digit(d, mid);
            if self.clearance(&geoms) >= self.need[d] { lo = mid } else { hi = mid }
        }
        self.set_digit(d, lo);
    }
}

/// The palm offset (hand frame, m) at which the pads that [`compute`] puts on contact targets
/// miss them least (summed inverse-kinematics cost, Nelder-Mead from the rule-based place, within
/// 4 cm of it); `[0; 3]` for a grasp type without such targets. The rule-based place puts the
/// pads' meeting point of the closed posture at the target's centre, which a finger whose pad
/// moves only in its flexion plane may not reach.
pub fn ik_place(model: &MjModel, ids: &Ids, hand: &HandSpec, object: &ObjectSpec, g: &GraspType, target: &GraspTarget) -> Result<[f64; 3]> {
    let score = |x: &[f64]| -> f64 {
        let o = [x[0].clamp(-0.04, 0.04), x[1].clamp(-0.04, 0.04), x[2].clamp(-0.04, 0.04)];
        compute(model, ids, hand, object, g, target, o).map_or(f64::INFINITY, |(_, c)| c)
    };
    if score(&[0.0; 3]) == 0.0 {
        return Ok([0.0; 3]);
    }
    let (_, x) = nelder_mead(score, vec![0.0; 3], 0.01, 60);
    // to the millimetre: the calibration's lattice steps are 5 to 15 mm
    Ok(std::array::from_fn(|i| (x[i].clamp(-0.04, 0.04) * 1e3).round() / 1e3))
}

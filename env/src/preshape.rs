//! Grasp pre-shapes: the palm pose and the joint posture just before first contact, for a
//! grasp type on an object.
//!
//! A pre-shape is computed, not tabulated, so that it follows the object's size:
//! 1. the grasp type's family gives an open and a closed posture of every digit (a digit that
//!    the type does not load is tucked away);
//! 2. the palm is placed from the object's [`GraspTarget`]: for a wrap, the palm faces the
//!    part's axis at its radius; for a round part, the palm lies on it (power) or above it
//!    (precision); for a pinch, the hand is turned so that the thumb-to-fingers direction of the
//!    closed posture is the target's opposition axis and the pads' meeting point is its centre
//!    (the calibration also tries the place where the pads miss their targets least,
//!    [`ik_place`]);
//! 3. each digit closes from open towards closed (bisection) until its geoms come within
//!    [`GAP`] of the object or the table.
//!
//! The result is a keyframe: hand base and mount target at the palm pose, the posture, and the
//! posture servos' targets at their joints' values.

use mujoco_rs::prelude::*;
use mujoco_rs::wrappers::mj_model::MjtObjBase as MjtObj;
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use synergrasp_synergies::taxonomy::{Family, GraspType};

use crate::error::Result;
use crate::hand::{HandSpec, POSTURE_SERVOS};
use crate::objects::{GraspTarget, ObjectSpec};
use crate::scene::Keyframe;
use crate::world::{DIGITS, Ids};

/// Clearance (m) between every digit and the object (or the table) in a pre-shape.
pub const GAP: f64 = 0.002;

/// Turn of the hand in the lateral grasp about the index's middle phalanx, degrees, the outer
/// side of the curled index up. Level (0), the stiff card rests on the proximal phalanx's end at
/// the PIP knuckle (its radius 5 % larger) and on the middle phalanx's DIP end, and the thumb
/// pressing between them loads the middle phalanx with only its lever's share (1.4 of 5 N,
/// `synergrasp check`). Turned 15 degrees, the calibrated card holds with both loaded channels
/// in contact within 10 % (3 holding neighbours); 5, 10, 20, 25 and 30 degrees found no such
/// offset (`synergrasp calibrate --object card` per turn, a development build).
pub const LATERAL_TILT_DEG: f64 = 15.0;

/// Joint angles of one digit, open and closed, in degrees: (joint suffix, open, closed).
type DigitPosture = Vec<(&'static str, f64, f64)>;

fn finger(mcp: (f64, f64), pip: (f64, f64), dip: (f64, f64)) -> DigitPosture {
    vec![("mcp", mcp.0, mcp.1), ("pip", pip.0, pip.1), ("dip", dip.0, dip.1)]
}

/// A finger that the grasp type does not load: held nearly straight, slightly raised, out of
/// the object's and the table's way (curling it into the palm would sweep through the object
/// that sits under the palm in a pad grasp).
fn tucked() -> DigitPosture {
    finger((-10.0, -10.0), (10.0, 10.0), (5.0, 5.0))
}

/// The posture of each digit (thumb..little) and the fixed joints (spread, opposition, arch).
struct Posture {
    digits: [DigitPosture; 5],
    fixed: Vec<(String, f64)>,
}

/// Thumb posture (open, closed) over its five joints (CMC abduction, flexion, rotation, MCP, IP).
/// The closed postures were found by minimising, over the thumb's joint ranges, the distance
/// between the thumb pad and the pad it opposes in the closed finger posture plus the
/// misalignment of their normals (a development script; the values are kept here, not
/// recomputed). They were found on the CMC's earlier axes (see `hand`) and are given here as
/// their equivalents on the present ones: the same metacarpal orientation (solved by least
/// squares to a residual under 1e-11, written to 0.01 degrees).
fn thumb(open: [f64; 5], closed: [f64; 5]) -> DigitPosture {
    ["cmc_abd", "cmc_flex", "cmc_rot", "mcp", "ip"].iter().zip(open.iter().zip(closed)).map(|(j, (o, c))| (*j, *o, c)).collect()
}

/// Whether grasp type `g` loads a channel of digit `d` (0 thumb, 1..4 index..little).
fn digit_loaded(g: &GraspType, d: usize) -> bool {
    match d {
        0 => g.channels.contains(0) || g.channels.contains(1),
        d => (0..3).any(|k| g.channels.contains(2 + 3 * (d - 1) + k)),
    }
}

fn posture(g: &GraspType) -> Posture {
    use synergrasp_synergies::taxonomy::GraspClass;
    let loaded = |d: usize| digit_loaded(g, d);
    let mut fixed: Vec<(String, f64)> = Vec::new();
    let mut set = |j: &str, v: f64| fixed.push((j.to_string(), v));
    // thumb pad onto the index's middle phalanx (lateral, and closed over the fingers in a wrap)
    let over_closed = [0.0, 50.0, 21.0, 53.0, 27.0];
    let thumb_over = thumb([21.67, -2.98, 56.69, 0.0, 0.0], over_closed);
    // thumb pad against the index pad in a pinch
    let thumb_pinch = thumb([19.27, -4.57, 31.43, 0.0, -10.0], [24.83, 38.43, 13.79, 29.0, 0.0]);
    // thumb tip against the index tip
    let thumb_tip = thumb([31.96, 3.99, 30.12, -6.0, -15.0], [38.16, 31.29, 10.41, -6.0, -15.0]);
    let thumb_around = thumb([29.79, 0.61, 44.47, 0.0, 0.0], [39.34, 38.40, 17.84, 20.0, 10.0]);
    let thumb_away = thumb([0.0, -15.0, 0.0, 0.0, 0.0], [0.0, -15.0, 0.0, 0.0, 0.0]);
    let (thumb, fingers): (DigitPosture, DigitPosture) = match g.family {
        // a large diameter: the thumb closes abducted out of the palm, round the cylinder's
        // wrist side opposite the fingers (its closed posture by inverse kinematics, step 4d),
        // from open in the palm plane, as in the other wraps: opened 45 degrees out of the palm
        // it stood in the bottle and the pitcher, their palms were backed off 4.2 and 5.9 cm,
        // and the calibration found holds from 19, 12 and 4 of its 150 offsets on the can, the
        // bottle and the pitcher, from 26, 87 and 23 with this
        Family::Wrap if g.name == "large_diameter" => (thumb([0.0, -15.0, 0.0, 0.0, 0.0], [45.0, 0.0, 0.0, 40.0, 20.0]), finger((0.0, 90.0), (0.0, 100.0), (0.0, 80.0))),
        // a wrap's thumb opens in the palm plane, spread radially, and closes over the fingers
        // as `thumb_over`: opened as `thumb_over` (its metacarpal 22 degrees out of the palm)
        // it stood in the object, 22 mm deep in the bottle and 20 mm in the hammer's handle, and
        // the palm was backed off 2 to 2.4 cm, so that only the fingertips reached the object
        // and pushed it out of the hand (measured at the rule-based place; with it the hammer's
        // two wraps hold from 34 and 43 of the calibration's 75 offsets, none before)
        Family::Wrap => (thumb([0.0, -20.0, 21.0, 0.0, 0.0], over_closed), finger((0.0, 90.0), (0.0, 100.0), (0.0, 80.0))),
        // a hook: the knuckles stay nearly straight and the middle and distal joints curl round
        // the handle, placed in their crook (step 2). Closing the knuckles to 60 degrees, with
        // the handle at the knuckles as in a wrap, drove the fingertips through the pitcher
        // handle's 2.4 cm gap onto its body, which tipped away, and the handle slipped out of
        // the hand: no calibration offset held. With this the pitcher's hook holds on its own
        // pattern (2 of the calibration's 75 offsets) and 16 of 16 demonstrations hold
        // (`demo_probe pitcher fixed_hook` with seeds 1 to 16)
        Family::Hook => (thumb_away.clone(), finger((0.0, 5.0), (0.0, 95.0), (0.0, 70.0))),
        Family::Sphere | Family::Disk => {
            for (f, a) in [("index", 12.0), ("middle", 3.0), ("ring", -6.0), ("little", -15.0)] {
                set(&format!("{f}_mcp_abd"), a);
            }
            let power_disk = g.family == Family::Disk && g.class == GraspClass::Power;
            let fingers = if power_disk {
                // hooks: the fingers swing down at the knuckle with the middle joint bent, so
                // that past the rim their tips catch its lower edge; curled as for a sphere
                // they wedged between the rim and what the disk lies on (the jar lid's jar)
                finger((-5.0, 50.0), (30.0, 30.0), (25.0, 5.0))
            } else if g.class == GraspClass::Power {
                finger((0.0, 80.0), (10.0, 100.0), (5.0, 80.0))
            } else {
                finger((-10.0, 60.0), (0.0, 60.0), (0.0, 30.0))
            };
            // a power disk: the open thumb lies in the palm plane, so that the palm can come
            // down onto the disk's face (hanging below the palm it held the palm 2 cm above the
            // jar lid); closing, it comes down onto the face (it cannot reach round the rim of
            // the 10 cm lid)
            if power_disk {
                (thumb([0.0, -15.0, -10.0, 0.0, 0.0], [39.34, 38.40, 17.84, 20.0, 10.0]), fingers)
            } else {
                (thumb_around, fingers)
            }
        }
        Family::Pad => match g.name {
            "parallel_extension" => (thumb_tip, finger((-10.0, 50.0), (0.0, 10.0), (0.0, 0.0))),
            "tip_pinch" => (thumb_tip, finger((0.0, 40.0), (20.0, 60.0), (10.0, 40.0))),
            // pulp to pulp: the thumb abducted in front of the palm, turned and nearly straight,
            // its pad on the index pad (which the index's pad twist turns towards it), the
            // index spread towards the ulnar side; closed: the pads opposed 3.5 cm apart (a
            // development search over both digits' joints within a human pinch's index range,
            // 5 degrees off the joint limits where it could)
            "palmar_pinch" => {
                set("index_mcp_abd", -15.0);
                (thumb([34.13, 5.01, 110.87, -10.0, -15.0], [34.57, 9.97, 107.46, -4.0, -4.0]), finger((20.0, 54.0), (10.0, 29.0), (10.0, 32.0)))
            }
            _ => (thumb_pinch, finger((0.0, 50.0), (10.0, 60.0), (0.0, 30.0))),
        },
        Family::Lateral => (thumb_over, finger((70.0, 70.0), (80.0, 80.0), (60.0, 60.0))),
    };
    set("palm_arch", if matches!(g.family, Family::Wrap | Family::Sphere | Family::Hook) { 10.0 } else { 0.0 });
    let digits = std::array::from_fn(|d| match d {
        0 if loaded(0) => thumb.clone(),
        0 => thumb_away.clone(),
        _ if loaded(d) => fingers.clone(),
        // key grip: the other fingers curl into a fist under the index
        _ if g.family == Family::Lateral => finger((80.0, 80.0), (95.0, 95.0), (70.0, 70.0)),
        _ => tucked(),
    });
    Posture { digits, fixed }
}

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
    let mut ik_cost = 0.0;
    let mut data = MjData::new(model);
    let qadr = |name: &str| -> usize {
        let j = model.name_to_id(MjtObj::mjOBJ_JOINT, &format!("rh_{name}")).unwrap_or_else(|| panic!("joint rh_{name}"));
        unsafe { *model.ffi().jnt_qposadr.add(j) as usize }
    };
    let p = posture(g);
    let set_digit = |data: &mut MjData<&MjModel>, d: usize, alpha: f64| {
        for (j, open, closed) in &p.digits[d] {
            let a = qadr(&format!("{}_{j}", DIGITS[d]));
            data.qpos_mut()[a] = (open + alpha * (closed - open)).to_radians();
        }
    };
    for (j, v) in &p.fixed {
        let a = qadr(j);
        data.qpos_mut()[a] = v.to_radians();
    }
    // 1. the closed posture with the base at the origin: positions in the hand frame
    let root = ids.hand_root_qpos;
    data.qpos_mut()[root..root + 7].copy_from_slice(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
    for d in 0..5 {
        set_digit(&mut data, d, 1.0);
    }
    data.forward_kinematics();
    let site = |data: &MjData<&MjModel>, name: &str| -> Vector3<f64> {
        let s = model.name_to_id(MjtObj::mjOBJ_SITE, name).unwrap_or_else(|| panic!("site {name}"));
        Vector3::from(data.site_xpos()[s])
    };
    let dims = hand.dims();
    let palm_surface = dims.palm_half_thickness + 0.03 * dims.hand_length;
    let v3 = Vector3::from;
    let rest = {
        let q = data.qpos();
        let o = ids.object_root_qpos;
        Vector3::new(q[o], q[o + 1], q[o + 2])
    };
    // 2. the palm pose: rotation r (hand -> world) and the world position of a hand-frame point
    let (r, local, world): (Matrix3<f64>, Vector3<f64>, Vector3<f64>) = match *target {
        GraspTarget::Wrap { center, axis, radius, approach } => {
            let (y, n) = (v3(axis).normalize(), v3(approach).normalize());
            // palm normal -z = approach, thumb side y = axis
            let r = frame(Vector3::y(), -Vector3::z(), y, n);
            if g.family == Family::Hook {
                // the handle in the crook of the closed fingers: under their proximal phalanges,
                // before their middle ones, a finger's radius and the handle's from the PIP
                let pips: Vec<Vector3<f64>> = (1..5)
                    .filter(|&d| digit_loaded(g, d))
                    .map(|d| {
                        let b = model.name_to_id(MjtObj::mjOBJ_BODY, &format!("rh_{}_mp", DIGITS[d])).unwrap_or_else(|| panic!("body rh_{}_mp", DIGITS[d]));
                        Vector3::from(data.xpos()[b])
                    })
                    .collect();
                let pip = pips.iter().sum::<Vector3<f64>>() / pips.len() as f64;
                let reach = 0.047 * dims.hand_length + radius + GAP;
                (r, pip - Vector3::new(reach, 0.0, reach), v3(center) + rest)
            } else {
                // a large diameter lies at the knuckles, so that the thumb's base stands clear of
                // its wrist side (on the can, 0.8 palm lengths held with no thumb goal in a first
                // trial of the present axes, 0.9 to 1.1 with every goal tried, see step 4d)
                let along = if g.name == "large_diameter" { 1.0 } else { 0.80 };
                let local = Vector3::new(along * dims.palm_length, 0.0, -palm_surface);
                (r, local, v3(center) + rest - n * (radius + GAP))
            }
        }
        GraspTarget::Around { center, radius, half_height, approach } => {
            let n = v3(approach).normalize();
            let r = frame(-Vector3::z(), Vector3::x(), n, Vector3::x());
            let precision = g.class == synergrasp_synergies::taxonomy::GraspClass::Precision;
            let clearance = if precision { 0.45 * 0.27 * dims.hand_length } else { GAP };
            // a power disk: the knuckles 2.5 cm past the far rim, so that the hooked fingers
            // reach down past the rim and close under its edge, not on the face (measured on the
            // jar lid with the hold trial's `trial_pattern`: with the knuckles 1.5 to 4 cm past
            // the rim the lid holds, 1 cm and less it does not); a sphere: under the middle of
            // the palm
            let x = if g.family == Family::Disk && !precision {
                dims.palm_length - radius - 0.025
            } else {
                0.55 * dims.palm_length
            };
            let local = Vector3::new(x, 0.0, -palm_surface);
            (r, local, v3(center) + rest - n * (half_height + clearance))
        }
        GraspTarget::Pinch { center, opposition, width, approach } if g.family == Family::Lateral => {
            // key grip: the index curled, its radial side up under the object, the palm facing
            // sideways, turned [`LATERAL_TILT_DEG`] about the index's middle phalanx so that the
            // outer side of the curl rises; the thumb pad will press from above
            let up = -v3(opposition).normalize();
            let body = |name: &str| {
                let b = model.name_to_id(MjtObj::mjOBJ_BODY, name).unwrap_or_else(|| panic!("body {name}"));
                (Vector3::from(data.xpos()[b]), data.xmat()[b])
            };
            let ((pip, m), (dip, _), (mcp, _)) = (body("rh_index_mp"), body("rh_index_dp"), body("rh_index_pp"));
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
            let index_mp = site(&data, "rh_index_mp_site");
            let radius = 0.95 * 0.047 * dims.hand_length;
            (r, index_mp + side * radius, v3(center) + rest - up * (width / 2.0 + GAP))
        }
        GraspTarget::Pinch { center, opposition, width: _, approach } => {
            let thumb = site(&data, "rh_thumb_dp_site");
            let fingers: Vec<Vector3<f64>> = (1..5)
                .filter(|&d| digit_loaded(g, d))
                .map(|d| {
                    let part = if g.family == Family::Lateral { "mp" } else { "dp" };
                    site(&data, &format!("rh_{}_{part}_site", DIGITS[d]))
                })
                .collect();
            let fmean = fingers.iter().sum::<Vector3<f64>>() / fingers.len() as f64;
            // the palm faces along the approach; the thumb-to-fingers direction turns onto the
            // opposition axis as far as that allows. With the thumb abducted against a row of
            // three or four fingertips (the prismatic 3 and 4 finger), the palm's long axis does
            // instead, so that the row of knuckles lies across the opposition, along the face the
            // pads go onto: turned by the thumb-to-fingers direction, the box's row lay 38 degrees
            // off its face, the ring and little pads in the air, and its prismatic 4 finger held
            // on the middle finger's proximal phalanx (the recording's static k = 8 error 1.558 %
            // of F_max, 11 components for 95 %; with this, the parallel extension turned too,
            // 1.332 % and 10). The parallel extension (thumb adducted) keeps the old frame:
            // turned so, its four pads reached the box but the thumb carried 20 % of its target,
            // and its grasps' error rose from 0.70 to 1.15 %
            let along = if fingers.len() >= 3 && g.thumb_abducted { Vector3::x() } else { fmean - thumb };
            let r = frame(-Vector3::z(), along, v3(approach), v3(opposition));
            (r, (thumb + fmean) / 2.0, v3(center) + rest)
        }
    };
    let quat = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
    let pos = world - r * (local - Vector3::from(offset));
    let q4 = [quat.w, quat.i, quat.j, quat.k];
    data.qpos_mut()[root..root + 3].copy_from_slice(pos.as_slice());
    data.qpos_mut()[root + 3..root + 7].copy_from_slice(&q4);
    let obstacles: Vec<usize> = ids.object_geoms.iter().chain(&ids.support_geoms).copied().collect();
    let clearance = |data: &mut MjData<&MjModel>, geoms: &[usize]| -> f64 {
        data.forward_kinematics();
        let mut m = f64::INFINITY;
        for &a in geoms {
            for &b in &obstacles {
                m = m.min(data.geom_distance(a, b, 0.05, None));
            }
        }
        m
    };
    // 3. the open hand must be clear of the object and the table: back it off along the
    //    approach (and up, away from the table) until it is
    for d in 0..5 {
        set_digit(&mut data, d, 0.0);
    }
    let all: Vec<usize> = ids.palm_geoms.iter().chain(ids.digit_geoms.iter().flatten()).copied().collect();
    let back = -r * Vector3::z(); // palm normal in the world
    let mut pos = pos;
    for _ in 0..40 {
        let c = clearance(&mut data, &all);
        if c >= GAP {
            break;
        }
        pos -= back * (GAP - c).max(0.001);
        data.qpos_mut()[root..root + 3].copy_from_slice(pos.as_slice());
    }
    // 4. for pad grasps, the closed posture of each loaded digit puts its pad onto its contact
    //    target by inverse kinematics; 5. every digit then closes from open towards closed
    //    until just before contact
    let mut p = p;
    // an inverse-kinematics posture is kept unless it penetrates more than 3 mm: closing it
    // from open by bisection would move the pad off its target. So (measured before the
    // thumb's CMC axes changed) 15 of the 42 pre-shapes start with a digit 3 mm inside the
    // object, reading up to 5.7 N (`start_clearance`, an example of the policies crate), and 123
    // of the 466 recorded grasps read over 0.5 N at their first step (up to 7 N). Closing those
    // digits too until GAP short of the object (every start clear, 15 grasps over 0.5 N, none
    // over 1.7 N), recalibrated: 31 pairs still hold, but 22 instead of 25 track, 208 instead of
    // 150 attempts drop the object (8 of them unstable), and the static error stays (0.597 N
    // instead of 0.590 N). Not taken.
    let mut need = [GAP; 5];
    // puts digit d's pad onto a goal (its surface point and the normal the pad is to face) by
    // inverse kinematics: the result is the digit's closed posture, which may then start up to
    // 3 mm inside the object (see above); `keep_clear`: what the digit's other geoms must not touch
    let mut place_pad = |data: &mut MjData<&MjModel>, p: &mut Posture, d: usize, goal: Vector3<f64>, normal: Vector3<f64>, keep_clear: &[usize]| {
        let (x, cost) = pad_ik(model, data, &p.digits[d], d, goal, normal, &qadr, (&ids.digit_geoms[d], keep_clear));
        ik_cost += cost;
        for (joint, v) in p.digits[d].iter_mut().zip(x) {
            joint.2 = v.to_degrees();
        }
        need[d] = -0.003;
    };
    if let GraspTarget::Pinch { center, opposition, width, .. } = *target {
        let c = v3(center) + rest;
        let o = v3(opposition).normalize();
        let across = (r * -Vector3::z()).cross(&o).normalize();
        let fingers: Vec<usize> = (1..5).filter(|&d| p.digits[d] != tucked()).collect();
        let spacing = 0.9 * 0.19 * hand.hand_length() / 2.0;
        // each pad's goal: the object's surface point nearest to its nominal place, GAP out
        // along the surface normal, the pad facing into the surface
        let on_surface = |nominal: Vector3<f64>| {
            let (q, n) = object.nearest_surface_point((nominal - rest).into());
            let n = v3(n);
            (v3(q) + rest + n * GAP, -n)
        };
        let (tg, tn) = on_surface(c - o * (width / 2.0));
        let mut goals: Vec<(usize, Vector3<f64>, Vector3<f64>)> = vec![(0, tg, tn)];
        // lateral: the index is the anvil, only the thumb reaches
        if g.family != Family::Lateral {
            for (k, &d) in fingers.iter().enumerate() {
                let off = (k as f64 - (fingers.len() as f64 - 1.0) / 2.0) * spacing;
                let (fg, fnrm) = on_surface(c + o * (width / 2.0) + across * off);
                goals.push((d, fg, fnrm));
            }
        }
        for (d, goal, normal) in goals {
            // In a two-digit pinch nothing but the pads may touch, or the object ends up
            // between the wrong phalanges; with more digits the IK keeps to the pads alone
            // (measured: the clearance term loses the 3- and 4-finger holds).
            let keep_clear: &[usize] = if fingers.len() <= 2 { &obstacles } else { &[] };
            place_pad(&mut data, &mut p, d, goal, normal, keep_clear);
        }
    }
    // the loaded fingers' distal pad sites in their closed posture (the state is restored)
    let closed_finger_pads = |data: &mut MjData<&MjModel>, p: &Posture| -> Vec<(usize, Vector3<f64>)> {
        let saved = data.qpos().to_vec();
        for d in 1..5 {
            for (j, _, closed) in &p.digits[d] {
                data.qpos_mut()[qadr(&format!("{}_{j}", DIGITS[d]))] = closed.to_radians();
            }
        }
        data.forward_kinematics();
        let pads = (1..5).filter(|&d| p.digits[d] != tucked()).map(|d| (d, site(data, &format!("rh_{}_dp_site", DIGITS[d])))).collect();
        data.qpos_mut().copy_from_slice(&saved);
        data.forward_kinematics();
        pads
    };
    // 4b. a precision disk: each loaded finger's pad onto the rim, level with the disk's
    //     middle, facing its axis, by inverse kinematics; the thumb then opposes them (4c).
    //     Closing the fixed posture, the fingertips reached down past the jar lid's 2.5 cm rim
    //     onto the jar and the can's precision disk held from none of the calibration's offsets;
    //     with this the can's and the jar lid's hold (`synergrasp check`: 29 of 41 held instead
    //     of 28; the bowl's, which held with one phalanx off its pattern, no longer does).
    //     The rest of each finger keeps clear of the object and its support: reaching a pad
    //     onto the rim, the ring finger's proximal phalanx pressed the jar lid's rim with 8 to
    //     13 N that no target asked for (precision disk grasps' static error 2.07 % of F_max,
    //     1.30 % with this; both recordings with the parallel extension turned as the prismatic
    //     grasps, see the pinch frame)
    let precision_disk = g.family == Family::Disk && g.class == synergrasp_synergies::taxonomy::GraspClass::Precision;
    if let GraspTarget::Around { center, radius, approach, .. } = *target
        && precision_disk
    {
        let c = v3(center) + rest;
        let a = v3(approach).normalize();
        for (d, s) in closed_finger_pads(&mut data, &p) {
            let out = s - c;
            let u = (out - a * a.dot(&out)).normalize();
            let (q, n) = object.nearest_surface_point((c + u * 1.5 * radius - rest).into());
            let n = v3(n);
            place_pad(&mut data, &mut p, d, v3(q) + rest + n * GAP, -n, &obstacles);
        }
    }
    // 4c. a sphere grasp: the thumb opposes the fingers, its pad onto the object's surface on
    //     the far side from the fingers' pads, level with the centre, by inverse kinematics
    //     (closing the fixed "around" posture it missed the ball, and the fingers alone pushed
    //     it out of the hand: the tennis ball's precision sphere held from none of the
    //     calibration's offsets, with this from 6 of 75; its power sphere then holds on its
    //     own pattern)
    if let GraspTarget::Around { center, radius, approach, .. } = *target
        && (g.family == Family::Sphere || precision_disk)
        && p.digits[0].iter().any(|(_, o, c)| o != c)
    {
        let c = v3(center) + rest;
        let a = v3(approach).normalize();
        let fingers: Vec<Vector3<f64>> = closed_finger_pads(&mut data, &p).into_iter().map(|(_, s)| s).collect();
        let fmean = fingers.iter().sum::<Vector3<f64>>() / fingers.len().max(1) as f64;
        let away = c - fmean;
        let u = (away - a * a.dot(&away)).normalize();
        let (q, n) = object.nearest_surface_point((c + u * 1.5 * radius - rest).into());
        let n = v3(n);
        let goal = v3(q) + rest + n * GAP;
        place_pad(&mut data, &mut p, 0, goal, -n, &obstacles);
    }
    // 4d. a large diameter: the thumb pad onto the cylinder's wrist side, turned 20 degrees
    //     from it away from the palm, level with the fingers' closed pads, by inverse
    //     kinematics. On the can (`synergrasp check`, the thumb then opening 45 degrees out
    //     of the palm), every goal from 0 to 45 degrees away held with the knuckles at 0.9 to
    //     1.1 palm lengths; 20 degrees at 1.0 had the smallest inverse-kinematics miss among
    //     the holds (0.35) in a first trial of the thumb's present axes (the abduction then
    //     after the flexion).
    if let GraspTarget::Wrap { center, axis, radius, .. } = *target
        && g.name == "large_diameter"
    {
        let ax = v3(axis).normalize();
        let fingers: Vec<Vector3<f64>> = closed_finger_pads(&mut data, &p).into_iter().map(|(_, s)| s).collect();
        let fmean = fingers.iter().sum::<Vector3<f64>>() / fingers.len().max(1) as f64;
        let on_axis = v3(center) + rest;
        let c = on_axis + ax * ax.dot(&(fmean - on_axis));
        let turn = (-20f64).to_radians();
        let u = (r * -Vector3::x() * turn.cos() + r * Vector3::z() * turn.sin()).normalize();
        let (q, n) = object.nearest_surface_point((c + u * 1.5 * radius - rest).into());
        let n = v3(n);
        place_pad(&mut data, &mut p, 0, v3(q) + rest + n * GAP, -n, &obstacles);
    }
    for d in 0..5 {
        let (mut lo, mut hi) = (0.0, 1.0);
        let set_digit = |data: &mut MjData<&MjModel>, alpha: f64| {
            for (j, open, closed) in &p.digits[d] {
                let a = qadr(&format!("{}_{j}", DIGITS[d]));
                data.qpos_mut()[a] = (open + alpha * (closed - open)).to_radians();
            }
        };
        set_digit(&mut data, 1.0);
        if clearance(&mut data, &ids.digit_geoms[d]) >= need[d] {
            continue;
        }
        for _ in 0..14 {
            let mid = 0.5 * (lo + hi);
            set_digit(&mut data, mid);
            if clearance(&mut data, &ids.digit_geoms[d]) >= need[d] { lo = mid } else { hi = mid }
        }
        set_digit(&mut data, lo);
    }
    data.forward_kinematics();
    let ctrl: Vec<f64> = {
        let mut c = vec![0.0; model.ffi().nu as usize];
        debug_assert_eq!(POSTURE_SERVOS.len(), ids.posture.len());
        for (a, qa) in &ids.posture {
            c[*a] = data.qpos()[*qa];
        }
        c
    };
    Ok((
        Keyframe { name: g.name.to_string(), qpos: data.qpos().to_vec(), mocap_pos: [pos.x, pos.y, pos.z], mocap_quat: q4, ctrl },
        ik_cost,
    ))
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

/// The rotation that maps hand-frame direction `a` onto world direction `wa` exactly and
/// hand-frame direction `b` as close as possible onto `wb`.
fn frame(a: Vector3<f64>, b: Vector3<f64>, wa: Vector3<f64>, wb: Vector3<f64>) -> Matrix3<f64> {
    let ortho = |a: Vector3<f64>, b: Vector3<f64>| {
        let a = a.normalize();
        let b = (b - a * a.dot(&b)).normalize();
        Matrix3::from_columns(&[a, b, a.cross(&b)])
    };
    ortho(wa, wb) * ortho(a, b).transpose()
}

/// Moves digit `d`'s distal pad (the skin point under its distal touch site) onto `goal` with
/// its normal along `normal`, over the joints of its posture (Nelder-Mead within the joint
/// ranges, started from the closed and the open posture). Returns the joint angles and their
/// cost: the squared miss in cm², plus 0.3 x (1 - cos) of the normals' angle, plus penalties
/// for leaving the joint ranges and for proximal phalanges within [`GAP`] of `obstacles`.
#[allow(clippy::too_many_arguments)]
fn pad_ik(
    model: &MjModel,
    data: &mut MjData<&MjModel>,
    posture: &DigitPosture,
    d: usize,
    goal: Vector3<f64>,
    normal: Vector3<f64>,
    qadr: &dyn Fn(&str) -> usize,
    (geoms, obstacles): (&[usize], &[usize]),
) -> (Vec<f64>, f64) {
    let f = model.ffi();
    let joints: Vec<(usize, f64, f64)> = posture
        .iter()
        .map(|(j, _, _)| {
            let name = format!("rh_{}_{j}", DIGITS[d]);
            let id = model.name_to_id(MjtObj::mjOBJ_JOINT, &name).unwrap_or_else(|| panic!("joint {name}"));
            let (lo, hi) = unsafe { (*f.jnt_range.add(2 * id), *f.jnt_range.add(2 * id + 1)) };
            (qadr(&format!("{}_{j}", DIGITS[d])), lo, hi)
        })
        .collect();
    let site = model.name_to_id(MjtObj::mjOBJ_SITE, &format!("rh_{}_dp_site", DIGITS[d])).expect("distal site");
    let body = unsafe { *f.site_bodyid.add(site) } as usize;
    let geom = model.name_to_id(MjtObj::mjOBJ_GEOM, &format!("rh_{}_dp", DIGITS[d])).expect("distal geom");
    let radius = unsafe { *f.geom_size.add(3 * geom) };
    let cost = |data: &mut MjData<&MjModel>, x: &[f64]| -> f64 {
        for (k, &(a, lo, hi)) in joints.iter().enumerate() {
            data.qpos_mut()[a] = x[k].clamp(lo, hi);
        }
        data.forward_kinematics();
        let b = data.xmat()[body];
        let n = Vector3::new(-b[2], -b[5], -b[8]);
        let pad = Vector3::from(data.site_xpos()[site]) + n * radius;
        let out: f64 = x.iter().zip(&joints).map(|(v, &(_, lo, hi))| (lo - v).max(0.0) + (v - hi).max(0.0)).sum();
        // no proximal part of the digit may touch the object or the table in the pre-shape
        let mut overlap = 0.0;
        for &a in geoms {
            for &b in obstacles {
                overlap += (GAP - data.geom_distance(a, b, 0.01, None)).max(0.0);
            }
        }
        (pad - goal).norm_squared() / 1e-4 + 0.3 * (1.0 - n.dot(&normal)) + 10.0 * out + 1e3 * overlap
    };
    let starts: Vec<Vec<f64>> = [true, false]
        .iter()
        .map(|&closed| posture.iter().map(|(_, o, c)| if closed { c } else { o }.to_radians()).collect())
        .collect();
    let mut best = (f64::INFINITY, starts[0].clone());
    for x0 in starts {
        let (fx, x) = nelder_mead(|x| cost(data, x), x0, 0.3, 600);
        if fx < best.0 {
            best = (fx, x);
        }
    }
    (best.1.iter().zip(&joints).map(|(v, &(_, lo, hi))| v.clamp(lo, hi)).collect(), best.0)
}

/// Minimises `f` from `x0` by the Nelder-Mead simplex method (initial step `step`, at most
/// `iters` iterations). Small and deterministic: pre-shapes need a few joints at a time.
fn nelder_mead(mut f: impl FnMut(&[f64]) -> f64, x0: Vec<f64>, step: f64, iters: usize) -> (f64, Vec<f64>) {
    let n = x0.len();
    let mut simplex: Vec<(f64, Vec<f64>)> = (0..=n)
        .map(|i| {
            let mut x = x0.clone();
            if i > 0 {
                x[i - 1] += step;
            }
            (f(&x), x)
        })
        .collect();
    for _ in 0..iters {
        simplex.sort_by(|a, b| a.0.total_cmp(&b.0));
        if simplex[n].0 - simplex[0].0 < 1e-10 {
            break;
        }
        let centroid: Vec<f64> = (0..n).map(|k| simplex[..n].iter().map(|s| s.1[k]).sum::<f64>() / n as f64).collect();
        let along = |t: f64, worst: &[f64]| -> Vec<f64> { (0..n).map(|k| centroid[k] + t * (worst[k] - centroid[k])).collect() };
        let worst = simplex[n].1.clone();
        let xr = along(-1.0, &worst);
        let fr = f(&xr);
        if fr < simplex[0].0 {
            let xe = along(-2.0, &worst);
            let fe = f(&xe);
            simplex[n] = if fe < fr { (fe, xe) } else { (fr, xr) };
        } else if fr < simplex[n - 1].0 {
            simplex[n] = (fr, xr);
        } else {
            let xc = along(0.5, &worst);
            let fc = f(&xc);
            if fc < simplex[n].0 {
                simplex[n] = (fc, xc);
            } else {
                let best = simplex[0].1.clone();
                for s in simplex.iter_mut().skip(1) {
                    s.1 = (0..n).map(|k| best[k] + 0.5 * (s.1[k] - best[k])).collect();
                    s.0 = f(&s.1);
                }
            }
        }
    }
    simplex.sort_by(|a, b| a.0.total_cmp(&b.0));
    simplex.swap_remove(0)
}

/// The calibrated palm offsets, embedded from `env/assets/preshapes.json`: a JSON object
/// `{"<object>/<grasp>": [x, y, z], ...}` in the hand frame (m). Pairs not in it use no offset.
pub fn calibrated_offset(object: &str, grasp: &str) -> [f64; 3] {
    static TABLE: std::sync::OnceLock<std::collections::HashMap<String, [f64; 3]>> = std::sync::OnceLock::new();
    let table = TABLE.get_or_init(|| {
        serde_json::from_str(include_str!("../assets/preshapes.json")).expect("env/assets/preshapes.json is valid JSON")
    });
    table.get(&format!("{object}/{grasp}")).copied().unwrap_or([0.0; 3])
}

/// The candidate palm offsets of the calibration (hand frame, m): a lattice of the palm up to
/// 3 cm further along or back along the fingers (x), up to 2 cm towards either side (y), and
/// from 5 mm closer to 1 cm further from the object (z). (It was 3 x 3 x 2 points up to 1.5 /
/// 1 / 1 cm; a scan of this wider lattice over all 41 pairs found holds that the narrow one
/// missed: apple tripod, marker tripod, screwdriver prismatic 2 finger.)
pub const CALIBRATION_AXES: [&[f64]; 3] = [&[-0.03, -0.015, 0.0, 0.015, 0.03], &[-0.02, -0.01, 0.0, 0.01, 0.02], &[-0.005, 0.0, 0.01]];

/// The lattice of [`CALIBRATION_AXES`], x slowest and z fastest.
pub fn calibration_grid() -> Vec<[f64; 3]> {
    let [xs, ys, zs] = CALIBRATION_AXES;
    xs.iter().flat_map(|&x| ys.iter().flat_map(move |&y| zs.iter().map(move |&z| [x, y, z]))).collect()
}

/// The indices (into [`calibration_grid`]) of the lattice neighbours of point `i`: one step
/// along one axis, either way (up to 6).
pub fn calibration_neighbours(i: usize) -> Vec<usize> {
    let n = CALIBRATION_AXES.map(|a| a.len());
    let idx = [i / (n[1] * n[2]), i / n[2] % n[1], i % n[2]];
    let mut out = Vec::new();
    for axis in 0..3 {
        for step in [-1i64, 1] {
            let mut k = idx.map(|v| v as i64);
            k[axis] += step;
            if (0..3).all(|a| k[a] >= 0 && k[a] < n[a] as i64) {
                out.push(((k[0] as usize) * n[1] + k[1] as usize) * n[2] + k[2] as usize);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn calibration_neighbours_are_one_lattice_step_apart_and_symmetric() {
        let grid = calibration_grid();
        let n = CALIBRATION_AXES.map(|a| a.len());
        assert_eq!(grid.len(), n[0] * n[1] * n[2]);
        for i in 0..grid.len() {
            let nb = calibration_neighbours(i);
            for &j in &nb {
                // exactly one coordinate differs, by one step of its axis
                let differ: Vec<usize> = (0..3).filter(|&a| grid[i][a] != grid[j][a]).collect();
                assert_eq!(differ.len(), 1, "{:?} {:?}", grid[i], grid[j]);
                let a = differ[0];
                let pos = |v: f64| CALIBRATION_AXES[a].iter().position(|&x| x == v).unwrap();
                assert_eq!(pos(grid[i][a]).abs_diff(pos(grid[j][a])), 1);
                assert!(calibration_neighbours(j).contains(&i));
            }
            // 2 per axis inside, fewer on the lattice's boundary
            let expected: usize = (0..3).map(|a| {
                let p = CALIBRATION_AXES[a].iter().position(|&x| x == grid[i][a]).unwrap();
                (p > 0) as usize + (p + 1 < n[a]) as usize
            }).sum();
            assert_eq!(nb.len(), expected);
        }
        // the rule-based place is on the lattice
        assert!(grid.contains(&[0.0; 3]));
    }
}

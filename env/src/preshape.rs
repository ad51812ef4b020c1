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
use crate::ids::{DIGITS, Ids};
use crate::names;
use crate::optimise::nelder_mead;

/// Clearance (m) between every digit and the object (or the table) in a pre-shape.
pub const GAP: f64 = 0.002;

/// Turn of the hand in the lateral grasp about the index's middle phalanx, degrees, the outer
/// side of the curled index up: level, the stiff card rests on two knuckles and the thumb loads the
/// middle phalanx with only its lever's share (`docs/decisions/preshape-postures.md`).
pub const LATERAL_TILT_DEG: f64 = 15.0;

/// How deep (m) a digit placed by inverse kinematics may start inside the object: closing it
/// from open instead would move its pad off the target (`docs/decisions/preshape-postures.md`).
pub const IK_PENETRATION_M: f64 = 0.003;

/// A large diameter's thumb goal: turned this far (degrees) from the cylinder's wrist side away
/// from the palm, the smallest inverse-kinematics miss among the goals that hold.
pub const THUMB_WRAP_TURN_DEG: f64 = 20.0;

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
        // from open in the palm plane (opened out of the palm it stands in the object)
        Family::Wrap if g.name == "large_diameter" => (thumb([0.0, -15.0, 0.0, 0.0, 0.0], [45.0, 0.0, 0.0, 40.0, 20.0]), finger((0.0, 90.0), (0.0, 100.0), (0.0, 80.0))),
        // a wrap's thumb opens in the palm plane, spread radially, and closes over the fingers
        // as `thumb_over` (opened as `thumb_over` it stands in the object and backs the palm off)
        Family::Wrap => (thumb([0.0, -20.0, 21.0, 0.0, 0.0], over_closed), finger((0.0, 90.0), (0.0, 100.0), (0.0, 80.0))),
        // a hook: the knuckles stay nearly straight and the middle and distal joints curl round
        // the handle, placed in their crook (step 2); closed knuckles drive the fingertips
        // through the handle's gap onto the body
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
        let j = model.name_to_id(MjtObj::mjOBJ_JOINT, &names::part(name)).unwrap_or_else(|| panic!("joint {}", names::part(name)));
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
                        let b = model.name_to_id(MjtObj::mjOBJ_BODY, &names::part(&format!("{}_mp", DIGITS[d]))).unwrap_or_else(|| panic!("body of {}_mp", DIGITS[d]));
                        Vector3::from(data.xpos()[b])
                    })
                    .collect();
                let pip = pips.iter().sum::<Vector3<f64>>() / pips.len() as f64;
                let reach = 0.047 * dims.hand_length + radius + GAP;
                (r, pip - Vector3::new(reach, 0.0, reach), v3(center) + rest)
            } else {
                // a large diameter lies at the knuckles, so that the thumb's base stands clear of
                // its wrist side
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
            // reach down past the rim and close under its edge, not on the face; a sphere: under
            // the middle of the palm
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
            let ((pip, m), (dip, _), (mcp, _)) = (body(&names::part("index_mp")), body(&names::part("index_dp")), body(&names::part("index_pp")));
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
            let index_mp = site(&data, &names::touch_site("index_mp"));
            let radius = 0.95 * 0.047 * dims.hand_length;
            (r, index_mp + side * radius, v3(center) + rest - up * (width / 2.0 + GAP))
        }
        GraspTarget::Pinch { center, opposition, width: _, approach } => {
            let thumb = site(&data, &names::touch_site("thumb_dp"));
            let fingers: Vec<Vector3<f64>> = (1..5)
                .filter(|&d| digit_loaded(g, d))
                .map(|d| {
                    let part = if g.family == Family::Lateral { "mp" } else { "dp" };
                    site(&data, &names::touch_site(&format!("{}_{part}", DIGITS[d])))
                })
                .collect();
            let fmean = fingers.iter().sum::<Vector3<f64>>() / fingers.len() as f64;
            // the palm faces along the approach; the thumb-to-fingers direction turns onto the
            // opposition axis as far as that allows. With the thumb abducted against a row of
            // three or four fingertips (the prismatic 3 and 4 finger) the palm's long axis does
            // instead, so that the row of knuckles lies along the face the pads go onto; the
            // parallel extension (thumb adducted) keeps the thumb-to-fingers frame, in which its
            // thumb carries its target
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
    // an inverse-kinematics posture is kept unless it penetrates more than IK_PENETRATION_M:
    // closing it from open by bisection would move the pad off its target
    let mut need = [GAP; 5];
    // puts digit d's pad onto a goal (its surface point and the normal the pad is to face) by
    // inverse kinematics: the result is the digit's closed posture, which may then start up to
    // IK_PENETRATION_M inside the object; `keep_clear`: what the digit's other geoms must not touch
    let mut place_pad = |data: &mut MjData<&MjModel>, p: &mut Posture, d: usize, goal: Vector3<f64>, normal: Vector3<f64>, keep_clear: &[usize]| {
        let (x, cost) = pad_ik(model, data, &p.digits[d], d, goal, normal, &qadr, (&ids.digit_geoms[d], keep_clear));
        ik_cost += cost;
        for (joint, v) in p.digits[d].iter_mut().zip(x) {
            joint.2 = v.to_degrees();
        }
        need[d] = -IK_PENETRATION_M;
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
            // between the wrong phalanges; with more digits the IK keeps to the pads alone (a
            // clearance term loses the 3- and 4-finger holds)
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
        let pads = (1..5).filter(|&d| p.digits[d] != tucked()).map(|d| (d, site(data, &names::touch_site(&format!("{}_dp", DIGITS[d]))))).collect();
        data.qpos_mut().copy_from_slice(&saved);
        data.forward_kinematics();
        pads
    };
    // 4b. a precision disk: each loaded finger's pad onto the rim, level with the disk's
    //     middle, facing its axis, by inverse kinematics; the thumb then opposes them (4c).
    //     Closing a fixed posture the fingertips reach past a low rim onto what the disk lies
    //     on; the rest of each finger keeps clear of the object and its support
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
    //     (closing a fixed posture it misses the ball, and the fingers push it away)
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
    // 4d. a large diameter: the thumb pad onto the cylinder's wrist side, turned
    //     THUMB_WRAP_TURN_DEG from it away from the palm, level with the fingers' closed pads,
    //     by inverse kinematics
    if let GraspTarget::Wrap { center, axis, radius, .. } = *target
        && g.name == "large_diameter"
    {
        let ax = v3(axis).normalize();
        let fingers: Vec<Vector3<f64>> = closed_finger_pads(&mut data, &p).into_iter().map(|(_, s)| s).collect();
        let fmean = fingers.iter().sum::<Vector3<f64>>() / fingers.len().max(1) as f64;
        let on_axis = v3(center) + rest;
        let c = on_axis + ax * ax.dot(&(fmean - on_axis));
        let turn = (-THUMB_WRAP_TURN_DEG).to_radians();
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
        for servo in &ids.posture {
            c[servo.actuator] = data.qpos()[servo.qpos];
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
            let name = names::part(&format!("{}_{j}", DIGITS[d]));
            let id = model.name_to_id(MjtObj::mjOBJ_JOINT, &name).unwrap_or_else(|| panic!("joint {name}"));
            let (lo, hi) = unsafe { (*f.jnt_range.add(2 * id), *f.jnt_range.add(2 * id + 1)) };
            (qadr(&format!("{}_{j}", DIGITS[d])), lo, hi)
        })
        .collect();
    let site = model.name_to_id(MjtObj::mjOBJ_SITE, &names::touch_site(&format!("{}_dp", DIGITS[d]))).expect("distal site");
    let body = unsafe { *f.site_bodyid.add(site) } as usize;
    let geom = model.name_to_id(MjtObj::mjOBJ_GEOM, &names::part(&format!("{}_dp", DIGITS[d]))).expect("distal geom");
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


//! Grasp pre-shapes: the palm pose and the joint posture just before first contact, for a
//! grasp type on an object.
//!
//! A pre-shape is computed, not tabulated, so that it follows the object's size:
//! 1. the grasp type's family gives an open and a closed posture of every digit (a digit that
//!    the type does not load is tucked away);
//! 2. the palm is placed from the object's [`GraspTarget`]: for a wrap, the palm faces the
//!    part's axis at its radius; for a round part, the palm lies on it (power) or above it
//!    (precision); for a pinch, the hand is turned so that the thumb-to-fingers direction of the
//!    closed posture is the target's opposition axis and the pads' meeting point is its centre;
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
use crate::objects::GraspTarget;
use crate::scene::Keyframe;
use crate::world::{DIGITS, Ids};

/// Clearance (m) between every digit and the object (or the table) in a pre-shape.
pub const GAP: f64 = 0.002;

/// Joint angles of one digit, open and closed, in degrees: (joint suffix, open, closed).
type DigitPosture = Vec<(&'static str, f64, f64)>;

fn finger(mcp: (f64, f64), pip: (f64, f64), dip: (f64, f64)) -> DigitPosture {
    vec![("mcp", mcp.0, mcp.1), ("pip", pip.0, pip.1), ("dip", dip.0, dip.1)]
}

fn tucked() -> DigitPosture {
    finger((20.0, 80.0), (30.0, 95.0), (20.0, 70.0))
}

/// The posture of each digit (thumb..little) and the fixed joints (spread, opposition, arch).
struct Posture {
    digits: [DigitPosture; 5],
    fixed: Vec<(String, f64)>,
}

fn posture(g: &GraspType) -> Posture {
    let loaded = |d: usize| match d {
        0 => g.channels.contains(0) || g.channels.contains(1),
        d => (0..3).any(|k| g.channels.contains(2 + 3 * (d - 1) + k)),
    };
    let mut fixed: Vec<(String, f64)> = Vec::new();
    let mut set = |j: &str, v: f64| fixed.push((j.to_string(), v));
    let thumb_opposed = |abd: f64, rot: f64| {
        (vec![("cmc_flex", -20.0, 45.0), ("mcp", 0.0, 45.0), ("ip", 0.0, 50.0)], abd, rot)
    };
    let (thumb, abd, rot, fingers): (DigitPosture, f64, f64, DigitPosture) = match g.family {
        Family::Wrap => {
            let (t, a, r) = thumb_opposed(60.0, 40.0);
            (t, a, r, finger((0.0, 90.0), (0.0, 100.0), (0.0, 80.0)))
        }
        Family::Hook => (
            vec![("cmc_flex", -15.0, -15.0), ("mcp", 0.0, 0.0), ("ip", 0.0, 0.0)],
            0.0,
            0.0,
            finger((0.0, 60.0), (0.0, 100.0), (0.0, 80.0)),
        ),
        Family::Sphere | Family::Disk => {
            for (f, a) in [("index", 12.0), ("middle", 3.0), ("ring", -6.0), ("little", -15.0)] {
                set(&format!("{f}_mcp_abd"), a);
            }
            let (t, a, r) = thumb_opposed(70.0, 45.0);
            let fingers = if g.class == synergrasp_synergies::taxonomy::GraspClass::Power {
                finger((0.0, 80.0), (10.0, 100.0), (5.0, 80.0))
            } else {
                finger((-10.0, 60.0), (0.0, 60.0), (0.0, 30.0))
            };
            (t, a, r, fingers)
        }
        Family::Pad => match g.name {
            "parallel_extension" => (
                vec![("cmc_flex", -20.0, 35.0), ("mcp", 0.0, 20.0), ("ip", 0.0, 10.0)],
                35.0,
                30.0,
                finger((-10.0, 70.0), (0.0, 0.0), (0.0, 0.0)),
            ),
            "tip_pinch" => {
                let (t, a, r) = thumb_opposed(60.0, 50.0);
                (t, a, r, finger((0.0, 50.0), (0.0, 80.0), (0.0, 60.0)))
            }
            _ => {
                let (t, a, r) = thumb_opposed(60.0, 50.0);
                (t, a, r, finger((-10.0, 55.0), (0.0, 45.0), (0.0, 20.0)))
            }
        },
        Family::Lateral => (
            vec![("cmc_flex", -20.0, 25.0), ("mcp", 0.0, 30.0), ("ip", 0.0, 20.0)],
            10.0,
            10.0,
            finger((40.0, 40.0), (60.0, 60.0), (30.0, 30.0)),
        ),
    };
    set("thumb_cmc_abd", abd);
    set("thumb_cmc_rot", rot);
    set("palm_arch", if matches!(g.family, Family::Wrap | Family::Sphere | Family::Hook) { 10.0 } else { 0.0 });
    let digits = std::array::from_fn(|d| match d {
        0 => if loaded(0) { thumb.clone() } else { vec![("cmc_flex", -15.0, -15.0), ("mcp", 0.0, 0.0), ("ip", 0.0, 0.0)] },
        // lateral: the index is the anvil, the other fingers curl out of the way
        _ if loaded(d) => fingers.clone(),
        _ => tucked(),
    });
    Posture { digits, fixed }
}

/// Computes the pre-shape of grasp type `g` on the object of the (keyframe-less) `model`.
pub fn compute(model: &MjModel, ids: &Ids, hand: &HandSpec, g: &GraspType, target: &GraspTarget) -> Result<Keyframe> {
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
        Vector3::new(q[o], q[o + 1], 0.0)
    };
    // 2. the palm pose: rotation r (hand -> world) and the world position of a hand-frame point
    let (r, local, world): (Matrix3<f64>, Vector3<f64>, Vector3<f64>) = match *target {
        GraspTarget::Wrap { center, axis, radius, approach } => {
            let (y, n) = (v3(axis).normalize(), v3(approach).normalize());
            // palm normal -z = approach, thumb side y = axis
            let r = frame(Vector3::y(), -Vector3::z(), y, n);
            let local = Vector3::new(0.80 * dims.palm_length, 0.0, -palm_surface);
            (r, local, v3(center) + rest - n * (radius + GAP))
        }
        GraspTarget::Around { center, radius: _, half_height, approach } => {
            let n = v3(approach).normalize();
            let r = frame(-Vector3::z(), Vector3::x(), n, Vector3::x());
            let precision = g.class == synergrasp_synergies::taxonomy::GraspClass::Precision;
            let clearance = if precision { 0.45 * 0.27 * dims.hand_length } else { GAP };
            let local = Vector3::new(0.55 * dims.palm_length, 0.0, -palm_surface);
            (r, local, v3(center) + rest - n * (half_height + clearance))
        }
        GraspTarget::Pinch { center, opposition, width: _, approach } => {
            let thumb = site(&data, "rh_thumb_dp_site");
            let fingers: Vec<Vector3<f64>> = (1..5)
                .filter(|&d| (0..3).any(|k| g.channels.contains(2 + 3 * (d - 1) + k)))
                .map(|d| {
                    let part = if g.family == Family::Lateral { "mp" } else { "dp" };
                    site(&data, &format!("rh_{}_{part}_site", DIGITS[d]))
                })
                .collect();
            let fmean = fingers.iter().sum::<Vector3<f64>>() / fingers.len() as f64;
            let r = frame(fmean - thumb, -Vector3::z(), v3(opposition), v3(approach));
            (r, (thumb + fmean) / 2.0, v3(center) + rest)
        }
    };
    let quat = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
    let pos = world - r * local;
    let q4 = [quat.w, quat.i, quat.j, quat.k];
    data.qpos_mut()[root..root + 3].copy_from_slice(pos.as_slice());
    data.qpos_mut()[root + 3..root + 7].copy_from_slice(&q4);
    // 3. close each digit until just before contact
    let obstacles: Vec<usize> = ids.object_geoms.iter().copied().chain([ids.table_geom]).collect();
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
    for d in 0..5 {
        let (mut lo, mut hi) = (0.0, 1.0);
        set_digit(&mut data, d, 1.0);
        if clearance(&mut data, &ids.digit_geoms[d]) >= GAP {
            continue;
        }
        for _ in 0..14 {
            let mid = 0.5 * (lo + hi);
            set_digit(&mut data, d, mid);
            if clearance(&mut data, &ids.digit_geoms[d]) >= GAP { lo = mid } else { hi = mid }
        }
        set_digit(&mut data, d, lo);
    }
    data.forward_kinematics();
    let ctrl: Vec<f64> = {
        let mut c = vec![0.0; model.ffi().nu as usize];
        for (i, (a, qa)) in ids.posture.iter().enumerate() {
            debug_assert_eq!(POSTURE_SERVOS.len(), ids.posture.len());
            c[*a] = data.qpos()[*qa];
            let _ = i;
        }
        c
    };
    Ok(Keyframe {
        name: g.name.to_string(),
        qpos: data.qpos().to_vec(),
        mocap_pos: [pos.x, pos.y, pos.z],
        mocap_quat: q4,
        ctrl,
    })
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

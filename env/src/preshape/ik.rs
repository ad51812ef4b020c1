//! The geometry of a pre-shape: the palm frame from two directions and the inverse kinematics
//! that puts a digit's distal pad onto a goal.

use mujoco_rs::prelude::*;
use mujoco_rs::wrappers::mj_model::MjtObjBase as MjtObj;
use nalgebra::{Matrix3, Vector3};

use super::postures::DigitPosture;
use crate::ids::DIGITS;
use crate::names;
use crate::optimise::nelder_mead;

/// The rotation that maps hand-frame direction `a` onto world direction `wa` exactly and
/// hand-frame direction `b` as close as possible onto `wb`.
pub(super) fn frame(a: Vector3<f64>, b: Vector3<f64>, wa: Vector3<f64>, wb: Vector3<f64>) -> Matrix3<f64> {
    let ortho = |a: Vector3<f64>, b: Vector3<f64>| {
        let a = a.normalize();
        let b = (b - a * a.dot(&b)).normalize();
        Matrix3::from_columns(&[a, b, a.cross(&b)])
    };
    ortho(wa, wb) * ortho(a, b).transpose()
}

/// Moves digit `d`'s distal pad (the skin point under its distal touch site) onto `goal` with
/// its normal along `normal`, over the joints of its posture (Nelder-Mead within the joint
/// ranges, the thumb's [`THUMB_LIMIT_MARGIN_DEG`](super::THUMB_LIMIT_MARGIN_DEG) inside them,
/// started from the closed and the open posture). Returns the joint angles and their
/// cost: the squared miss in cm², plus 0.3 x (1 - cos) of the normals' angle, plus penalties
/// for leaving the joint ranges and for proximal phalanges within `gap` of `obstacles`.
#[allow(clippy::too_many_arguments)]
pub(super) fn pad_ik(
    model: &MjModel,
    data: &mut MjData<&MjModel>,
    posture: &DigitPosture,
    d: usize,
    goal: Vector3<f64>,
    normal: Vector3<f64>,
    gap: f64,
    (geoms, obstacles): (&[usize], &[usize]),
) -> (Vec<f64>, f64) {
    let f = model.ffi();
    let joints: Vec<(usize, f64, f64)> = posture
        .iter()
        .map(|(j, _, _)| {
            let name = names::part(&format!("{}_{j}", DIGITS[d]));
            let id = model.name_to_id(MjtObj::mjOBJ_JOINT, &name).unwrap_or_else(|| panic!("joint {name}"));
            let (lo, hi) = unsafe { (*f.jnt_range.add(2 * id), *f.jnt_range.add(2 * id + 1)) };
            let margin = if d == 0 { super::THUMB_LIMIT_MARGIN_DEG.to_radians() } else { 0.0 };
            let (lo, hi) = (lo + margin, hi - margin);
            (qpos_adr(model, &format!("{}_{j}", DIGITS[d])), lo, hi)
        })
        .collect();
    let site = model.name_to_id(MjtObj::mjOBJ_SITE, &names::channel_site(&format!("{}_dp", DIGITS[d]))).expect("distal site");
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
                overlap += (gap - data.geom_distance(a, b, 0.01, None)).max(0.0);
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


/// The qpos address of the hand joint `name` (without the model's prefix).
pub(super) fn qpos_adr(model: &MjModel, name: &str) -> usize {
    let j = model.name_to_id(MjtObj::mjOBJ_JOINT, &names::part(name)).unwrap_or_else(|| panic!("joint {}", names::part(name)));
    unsafe { *model.ffi().jnt_qposadr.add(j) as usize }
}

//! Contact frames, linearised friction cones and wrench points (the contract of the crate docs).

use super::{Contact, QualityError, QualityParams};

/// A point of wrench space: (force, scaled torque).
pub(crate) type W6 = [f64; 6];

/// A contact after validation: position relative to the centre, unit inward normal, force.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Prepared {
    /// p_i - c
    pub r: [f64; 3],
    /// unit inward normal n_i
    pub n: [f64; 3],
    /// tangent t1 of the contract
    pub t1: [f64; 3],
    /// tangent t2 = n x t1
    pub t2: [f64; 3],
    /// normal force f_i > 0 (contacts with f_i = 0 are never prepared)
    pub f: f64,
}

#[inline]
pub(crate) fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

#[inline]
pub(crate) fn dot3(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline]
pub(crate) fn norm3(a: &[f64; 3]) -> f64 {
    dot3(a, a).sqrt()
}

/// The tangent basis of the contract: t1 = normalize(n x e) with e the coordinate axis of the
/// smallest |n . e| (the first such axis on a tie), t2 = n x t1. `n` must be a unit vector.
pub fn tangent_basis(n: &[f64; 3]) -> ([f64; 3], [f64; 3]) {
    let (ax, ay, az) = (n[0].abs(), n[1].abs(), n[2].abs());
    // "first on a tie": x wins ties with y and z, y wins ties with z.
    let e = if ax <= ay && ax <= az {
        [1.0, 0.0, 0.0]
    } else if ay <= az {
        [0.0, 1.0, 0.0]
    } else {
        [0.0, 0.0, 1.0]
    };
    let c = cross(n, &e);
    let l = norm3(&c);
    let t1 = [c[0] / l, c[1] / l, c[2] / l];
    let t2 = cross(n, &t1);
    (t1, t2)
}

fn finite3(v: &[f64; 3]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// The largest friction coefficient accepted.
pub(crate) const MAX_FRICTION: f64 = 100.0;
/// The largest distance |p - c| of a contact from the centre accepted: far beyond any object,
/// and far enough below the square root of f64::MAX that the torques r x F cannot overflow for
/// any force whose own wrench is finite.
pub(crate) const MAX_ARM: f64 = 1e150;

/// A contact normal shorter than this carries no direction; it is also what a zeroed MuJoCo
/// contact frame gives.
const MIN_NORMAL_LENGTH: f64 = 1e-12;

/// Checks the parameters; the error names the field.
pub(crate) fn validate_params(params: &QualityParams) -> Result<(), QualityError> {
    // Above 100 (no material pair comes near: rubber on rubber is about 1-2) the cones are
    // all but half-spaces, which only makes the exact-cone search badly conditioned (a friction
    // of 1e119 took 37 s; docs/robustness.md, finding 1).
    if !(params.friction >= 0.0 && params.friction <= MAX_FRICTION) {
        return Err(QualityError::invalid(
            "friction",
            format!("must be a number in [0, {MAX_FRICTION}], got {}", params.friction),
        ));
    }
    if params.cone_edges < 3 {
        return Err(QualityError::invalid("cone_edges", format!("must be at least 3, got {}", params.cone_edges)));
    }
    if !finite3(&params.center) {
        return Err(QualityError::invalid("center", "must be three finite numbers"));
    }
    if !params.torque_scale.is_finite() || params.torque_scale <= 0.0 {
        return Err(QualityError::invalid(
            "torque_scale",
            format!("must be a finite number > 0, got {}", params.torque_scale),
        ));
    }
    Ok(())
}

/// Validates the contacts and writes the prepared ones (f > 0 only, unit normals) into `out`.
/// `unit` replaces every positive force by 1 (`epsilon_unit`).
pub(crate) fn prepare(
    contacts: &[Contact],
    center: &[f64; 3],
    unit: bool,
    out: &mut Vec<Prepared>,
) -> Result<(), QualityError> {
    out.clear();
    for (i, c) in contacts.iter().enumerate() {
        if !finite3(&c.position) {
            return Err(QualityError::invalid(format!("contacts[{i}].position"), "must be three finite numbers"));
        }
        let r = [c.position[0] - center[0], c.position[1] - center[1], c.position[2] - center[2]];
        // The torque lambda r x F must not overflow (r itself may: two finite values 1e308 apart).
        let arm = r.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if !(arm <= MAX_ARM) {
            return Err(QualityError::invalid(
                format!("contacts[{i}].position"),
                format!("its distance from center must be at most {MAX_ARM:e} in every coordinate, got {arm:e}"),
            ));
        }
        if !finite3(&c.normal) {
            return Err(QualityError::invalid(format!("contacts[{i}].normal"), "must be three finite numbers"));
        }
        // Normalised with a scale: the length of a normal with a component beyond ~1e154
        // overflows (and one below ~1e-154 underflows), so divide by the largest |component|
        // first; any finite non-zero normal then keeps its direction.
        let s = c.normal.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let u = if s > 0.0 { c.normal.map(|x| x / s) } else { c.normal };
        let lu = norm3(&u);
        // (s lu is its length, to rounding; inf for a huge one, which passes.)
        if !(s * lu > MIN_NORMAL_LENGTH) {
            return Err(QualityError::invalid(format!("contacts[{i}].normal"), "must not be the zero vector"));
        }
        if !c.force.is_finite() || c.force < 0.0 {
            return Err(QualityError::invalid(
                format!("contacts[{i}].force"),
                format!("must be a finite number >= 0, got {}", c.force),
            ));
        }
        if c.force == 0.0 {
            continue;
        }
        let n = [u[0] / lu, u[1] / lu, u[2] / lu];
        let (t1, t2) = tangent_basis(&n);
        out.push(Prepared { r, n, t1, t2, f: if unit { 1.0 } else { c.force } });
    }
    Ok(())
}

/// The wrench of a contact force `force` applied at `r` (relative to the centre), torque scaled by `lambda`.
#[inline]
pub(crate) fn wrench(r: &[f64; 3], force: &[f64; 3], lambda: f64) -> W6 {
    let t = cross(r, force);
    [force[0], force[1], force[2], lambda * t[0], lambda * t[1], lambda * t[2]]
}

/// cos and sin of 2 pi j / m, j = 0..m-1 (cached by the solver per m).
pub(crate) fn edge_angles(m: usize, out: &mut Vec<(f64, f64)>) {
    out.clear();
    for j in 0..m {
        let a = 2.0 * std::f64::consts::PI * j as f64 / m as f64;
        out.push((a.cos(), a.sin()));
    }
}

/// Appends the m wrench points w_ij = (f d_ij, lambda r x f d_ij), d_ij = n + mu (cos t1 + sin t2).
pub(crate) fn push_edge_wrenches(c: &Prepared, mu: f64, lambda: f64, angles: &[(f64, f64)], out: &mut Vec<W6>) {
    for &(co, si) in angles {
        let d = [
            c.f * (c.n[0] + mu * (co * c.t1[0] + si * c.t2[0])),
            c.f * (c.n[1] + mu * (co * c.t1[1] + si * c.t2[1])),
            c.f * (c.n[2] + mu * (co * c.t1[2] + si * c.t2[2])),
        ];
        out.push(wrench(&c.r, &d, lambda));
    }
}

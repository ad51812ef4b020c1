//! The support function of the exact Coulomb cones (no linearisation).
//!
//! For u = (u_f, u_t) and contact i, every wrench of the rim {f_i (n_i + mu t) : t unit, t . n_i = 0}
//! has u . w = F . v_i with v_i = u_f + lambda u_t x r_i; the maximum over the rim is
//! f_i (v_i . n_i + mu |v_i - (v_i . n_i) n_i|), reached at t = the unit tangential part of v_i.

use super::epa::Support;
use super::wrench::{Prepared, W6, cross, dot3, norm3, wrench};

pub(crate) struct Cones<'a> {
    pub contacts: &'a [Prepared],
    pub mu: f64,
    pub lambda: f64,
}

impl Support for Cones<'_> {
    fn support(&self, dir: &W6, point: &mut W6) -> (f64, Option<usize>) {
        let uf = [dir[0], dir[1], dir[2]];
        let ut = [self.lambda * dir[3], self.lambda * dir[4], self.lambda * dir[5]];
        let mut best = f64::NEG_INFINITY;
        let mut arg = 0;
        let mut arg_t = [0.0; 3];
        for (i, c) in self.contacts.iter().enumerate() {
            let x = cross(&ut, &c.r);
            let v = [uf[0] + x[0], uf[1] + x[1], uf[2] + x[2]];
            let vn = dot3(&v, &c.n);
            let vt = [v[0] - vn * c.n[0], v[1] - vn * c.n[1], v[2] - vn * c.n[2]];
            let l = norm3(&vt);
            let s = c.f * (vn + self.mu * l);
            if s > best {
                best = s;
                arg = i;
                // With no tangential part every rim point is a maximiser; take t1.
                arg_t = if l > 0.0 { [vt[0] / l, vt[1] / l, vt[2] / l] } else { c.t1 };
            }
        }
        let c = &self.contacts[arg];
        let force = [
            c.f * (c.n[0] + self.mu * arg_t[0]),
            c.f * (c.n[1] + self.mu * arg_t[1]),
            c.f * (c.n[2] + self.mu * arg_t[2]),
        ];
        *point = wrench(&c.r, &force, self.lambda);
        (best, None)
    }
}

//! Contacts from MuJoCo: the contacts of the hand with the object in a simulation state, as
//! the [`Contact`] list of the contract.
//!
//! For every active contact (`exclude == 0`) between a geom of the object's body and a geom of
//! one of the hand's bodies:
//! * position: MuJoCo's contact point (`contact.pos`, midway between the surfaces), world frame;
//! * normal: the first row of `contact.frame`, which points from geom1 to geom2; the force of
//!   geom1 on geom2 acts along it, so the inward normal (the hand pushing on the object) is the
//!   frame normal when the object is geom2 and its opposite when the object is geom1;
//! * force: the normal component of `mj_contactForce` (the contact frame's first entry), clamped at
//!   0 (a soft contact can report a tiny pull while it separates); valid after `mj_forward` or
//!   `mj_step`;
//! * friction: `contact.friction[0]`, the sliding coefficient MuJoCo combined from the two
//!   geoms (the maximum by default).
//!
//! The world frame is kept: pass the object's centre (e.g. its `xipos`) as
//! `QualityParams::center`. The grasp-quality figures themselves are the `synergrasp-quality`
//! crate's, which knows nothing of MuJoCo.

use mujoco_rs::prelude::*;
use mujoco_rs::wrappers::mj_model::traits::ModelType;
use serde::{Deserialize, Serialize};

use synergrasp_quality::Contact;

use crate::ids::Ids;

/// One contact of the hand on the object, with what MuJoCo knows about it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HandContact {
    /// Position, inward normal (unit) and normal force (N).
    pub contact: Contact,
    /// Tangential force components in MuJoCo's contact frame (N).
    pub tangential: [f64; 2],
    /// Sliding friction coefficient of the contact.
    pub friction: f64,
    /// The hand's geom in the contact.
    pub hand_geom: usize,
    /// The hand's body in the contact.
    pub hand_body: usize,
    /// Index of the contact in `data.contact()`.
    pub index: usize,
}

/// Writes into `out` (cleared first; no allocation once it has grown) every active contact
/// between a geom of body `object_body` and a geom of a body in `hand_bodies`.
pub fn object_contacts<M: ModelType>(data: &MjData<M>, object_body: usize, hand_bodies: &[usize], out: &mut Vec<HandContact>) {
    out.clear();
    let geom_body = data.model().geom_bodyid();
    for (i, c) in data.contact().iter().enumerate() {
        if c.exclude != 0 || c.geom1 < 0 || c.geom2 < 0 {
            continue;
        }
        let (g1, g2) = (c.geom1 as usize, c.geom2 as usize);
        let (b1, b2) = (geom_body[g1] as usize, geom_body[g2] as usize);
        let (sign, hand_geom, hand_body) = if b2 == object_body && hand_bodies.contains(&b1) {
            (1.0, g1, b1)
        } else if b1 == object_body && hand_bodies.contains(&b2) {
            (-1.0, g2, b2)
        } else {
            continue;
        };
        let Ok(f) = data.try_contact_force(i) else { continue };
        let n = [sign * c.frame[0], sign * c.frame[1], sign * c.frame[2]];
        out.push(HandContact {
            contact: Contact { position: c.pos, normal: n, force: f[0].max(0.0) },
            tangential: [f[1], f[2]],
            friction: c.friction[0],
            hand_geom,
            hand_body,
            index: i,
        });
    }
}

/// Just the [`Contact`]s of [`object_contacts`] (allocates; use `object_contacts` in loops).
pub fn contacts<M: ModelType>(data: &MjData<M>, object_body: usize, hand_bodies: &[usize]) -> Vec<Contact> {
    let mut v = Vec::new();
    object_contacts(data, object_body, hand_bodies, &mut v);
    v.into_iter().map(|h| h.contact).collect()
}

/// The force channel whose touch sensor counts each of `contacts` (of `data`'s current state,
/// as [`object_contacts`] lists them), `None` for a contact that no touch sensor counts.
///
/// This is MuJoCo's own touch-sensor rule (`mj_sensorAcc`, `mjSENS_TOUCH`), applied per contact
/// and zone ([`Ids::touch_zones`]): a contact counts for a zone's sensor when it is active
/// (`efc_address >= 0`), one of its geoms belongs to the body of the zone's site, its normal
/// force from `mj_contactForce` is positive, and the ray from the contact point along the
/// contact normal (flipped when the site's body is the contact's second body) meets the site's
/// volume (`mju_rayGeom`; always true when the point lies inside it: MuJoCo's re-projection of
/// soft contacts that sank through the zone). The zones of one body do not overlap, so a contact
/// has at most one channel; contacts on the palm base, on a segment's back and outside every
/// zone have none. The sum of the normal forces of a channel's contacts is then its touch
/// reading, less the contacts of its bodies with other things than the object (the table).
pub fn touch_channels<M: ModelType>(data: &MjData<M>, ids: &Ids, contacts: &[HandContact]) -> Vec<Option<u8>> {
    use mujoco_rs::wrappers::fun::mju_ray_geom;
    let (m, d) = (data.model(), data);
    let (site_body, site_type, site_size) = (m.site_bodyid(), m.site_type(), m.site_size());
    let (site_xpos, site_xmat) = (d.site_xpos(), d.site_xmat());
    let geom_body = m.geom_bodyid();
    let all = d.contact();
    contacts
        .iter()
        .map(|h| {
            let con = all.get(h.index)?;
            if con.efc_address < 0 || con.geom1 < 0 || con.geom2 < 0 {
                return None;
            }
            let f = d.try_contact_force(h.index).ok()?;
            if f[0] <= 0.0 {
                return None;
            }
            let (b1, b2) = (geom_body[con.geom1 as usize], geom_body[con.geom2 as usize]);
            let len = (con.frame[0] * con.frame[0] + con.frame[1] * con.frame[1] + con.frame[2] * con.frame[2]).sqrt();
            ids.touch_zones.iter().find_map(|z| {
                let s = z.site;
                let b = site_body[s];
                if b != b1 && b != b2 {
                    return None;
                }
                let sign = if b == b2 { -1.0 } else { 1.0 };
                let ray = [sign * con.frame[0] / len, sign * con.frame[1] / len, sign * con.frame[2] / len];
                (mju_ray_geom(&site_xpos[s], &site_xmat[s], &site_size[s], &con.pos, &ray, site_type[s], None) >= 0.0).then_some(z.channel as u8)
            })
        })
        .collect()
}

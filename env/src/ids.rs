//! The ids the crate looks up once per compiled model, by the naming scheme of [`crate::names`].

use mujoco_rs::prelude::*;
use mujoco_rs::wrappers::mj_model::MjtObjBase as MjtObj;
use synergrasp_synergies::{CHANNELS, NUM_CHANNELS};

use crate::error::{EnvError, Result};
use crate::hand::{EXTRA_TOUCH_ZONES, POSTURE_SERVOS};
use crate::names;

/// Digits of the hand, for grouping geoms and joints.
pub const DIGITS: [&str; 5] = ["thumb", "index", "middle", "ring", "little"];

/// A posture servo: its actuator and its joint's qpos address.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PostureServo {
    /// Actuator id.
    pub actuator: usize,
    /// qpos address of the joint it holds.
    pub qpos: usize,
}

/// A touch zone: the site whose volume its sensor counts, and the channel it reports to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TouchZone {
    /// The channel (index into `CHANNELS`) whose reading the zone adds to.
    pub channel: usize,
    /// The zone's site.
    pub site: usize,
    /// The sensordata address of its touch sensor.
    pub sensor_adr: usize,
}

/// Ids in the compiled model.
#[derive(Clone, Debug)]
pub struct Ids {
    /// The touch zones: each channel's own (in channel order), then the extra ones
    /// ([`EXTRA_TOUCH_ZONES`]). A channel's reading is the sum of its zones'.
    pub touch_zones: Vec<TouchZone>,
    /// The reference site of each channel ([`names::channel_site`]).
    pub channel_site: [usize; NUM_CHANNELS],
    /// Actuator id of each channel's tendon motor.
    pub tendon_actuator: [usize; NUM_CHANNELS],
    /// Tendon id of each channel.
    pub tendon: [usize; NUM_CHANNELS],
    /// The channel of each geom of the model ([`names::channel_of_geom`]), `None` for the rest.
    pub geom_channel: Vec<Option<u8>>,
    /// Posture servos, in [`POSTURE_SERVOS`] order.
    pub posture: Vec<PostureServo>,
    /// Hand base body.
    pub palm_body: usize,
    /// Palm centre site (palmar surface).
    pub palm_site: usize,
    /// Object body.
    pub object_body: usize,
    /// Object geoms.
    pub object_geoms: Vec<usize>,
    /// Support geoms: the table, and the object's stand if it has one.
    pub support_geoms: Vec<usize>,
    /// qpos address of the hand's free joint.
    pub hand_root_qpos: usize,
    /// qpos address of the object's free joint.
    pub object_root_qpos: usize,
    /// Hand geoms per digit (thumb..little).
    pub digit_geoms: [Vec<usize>; 5],
    /// Palm geoms (palm, pads, ulnar palm).
    pub palm_geoms: Vec<usize>,
    /// Every body of the hand (`rh_*` but the mount).
    pub hand_bodies: Vec<usize>,
}

impl Ids {
    /// Looks the ids up in a model made by the scene builder, with an error naming the first
    /// element that is missing.
    pub fn lookup(m: &MjModel) -> Result<Ids> {
        let id = |t: MjtObj, n: &str| {
            m.name_to_id(t, n).ok_or_else(|| EnvError::InvalidValue {
                field: "model".into(),
                message: format!("the scene has no {t:?} named '{n}'"),
            })
        };
        let mut channel_site = [0; NUM_CHANNELS];
        let mut tendon_actuator = [0; NUM_CHANNELS];
        let mut tendon = [0; NUM_CHANNELS];
        let f = m.ffi();
        for (i, c) in CHANNELS.iter().enumerate() {
            channel_site[i] = id(MjtObj::mjOBJ_SITE, &names::channel_site(c.name))?;
            tendon_actuator[i] = id(MjtObj::mjOBJ_ACTUATOR, &names::tendon_motor(c.name))?;
            tendon[i] = id(MjtObj::mjOBJ_TENDON, &names::tendon(c.name))?;
        }
        let own = CHANNELS.iter().enumerate().map(|(i, c)| (c.name, i));
        let extra = EXTRA_TOUCH_ZONES.iter().map(|(z, c)| (*z, CHANNELS.iter().position(|k| k.name == *c).expect("an extra zone's channel")));
        let touch_zones = own
            .chain(extra)
            .map(|(zone, channel)| {
                let sensor = id(MjtObj::mjOBJ_SENSOR, &names::touch_sensor(zone))?;
                Ok(TouchZone { channel, site: id(MjtObj::mjOBJ_SITE, &names::touch_zone(zone))?, sensor_adr: unsafe { *f.sensor_adr.add(sensor) } as usize })
            })
            .collect::<Result<Vec<_>>>()?;
        let jnt_qposadr = |j: usize| unsafe { *f.jnt_qposadr.add(j) } as usize;
        let mut posture = Vec::new();
        for (joint, _) in POSTURE_SERVOS {
            let actuator = id(MjtObj::mjOBJ_ACTUATOR, &names::posture_servo(joint))?;
            let j = id(MjtObj::mjOBJ_JOINT, &names::part(joint))?;
            posture.push(PostureServo { actuator, qpos: jnt_qposadr(j) });
        }
        let geom_channel = (0..f.ngeom as usize)
            .map(|g| m.id_to_name(MjtObj::mjOBJ_GEOM, g).and_then(names::channel_of_geom).map(|c| c as u8))
            .collect();
        let object_body = id(MjtObj::mjOBJ_BODY, "object")?;
        let mut object_geoms = Vec::new();
        let mut digit_geoms: [Vec<usize>; 5] = Default::default();
        let mut palm_geoms = Vec::new();
        for g in 0..f.ngeom as usize {
            let b = unsafe { *f.geom_bodyid.add(g) } as usize;
            if b == object_body {
                object_geoms.push(g);
                continue;
            }
            let Some(body) = m.id_to_name(MjtObj::mjOBJ_BODY, b) else { continue };
            if let Some(rest) = body.strip_prefix(names::PREFIX) {
                match DIGITS.iter().position(|d| rest.starts_with(d)) {
                    Some(d) => digit_geoms[d].push(g),
                    None => palm_geoms.push(g),
                }
            }
        }
        let hand_bodies = (0..f.nbody as usize)
            .filter(|&b| {
                m.id_to_name(MjtObj::mjOBJ_BODY, b).is_some_and(|n| n.starts_with(names::PREFIX) && n != names::MOUNT)
            })
            .collect();
        Ok(Ids {
            hand_bodies,
            touch_zones,
            channel_site,
            tendon_actuator,
            tendon,
            geom_channel,
            posture,
            palm_body: id(MjtObj::mjOBJ_BODY, names::PALM)?,
            palm_site: id(MjtObj::mjOBJ_SITE, names::PALM_CENTER)?,
            object_body,
            object_geoms,
            support_geoms: ["table", "stand"].iter().filter_map(|n| m.name_to_id(MjtObj::mjOBJ_GEOM, n)).collect(),
            hand_root_qpos: jnt_qposadr(id(MjtObj::mjOBJ_JOINT, names::ROOT)?),
            object_root_qpos: jnt_qposadr(id(MjtObj::mjOBJ_JOINT, "object_root")?),
            digit_geoms,
            palm_geoms,
        })
    }

    /// The channels' touch readings from `sensordata` (N): each channel's zones summed.
    pub fn touch(&self, sensordata: &[f64]) -> [f64; NUM_CHANNELS] {
        touch_readings(&self.touch_zones, sensordata)
    }
}

/// The channels' touch readings (N) of `zones` from `sensordata`: each channel's zones summed.
pub fn touch_readings(zones: &[TouchZone], sensordata: &[f64]) -> [f64; NUM_CHANNELS] {
    let mut t = [0.0; NUM_CHANNELS];
    for z in zones {
        t[z.channel] += sensordata[z.sensor_adr];
    }
    t
}

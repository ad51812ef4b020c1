//! The MMM-like right hand, generated as MJCF from its proportions.
//!
//! Proportions follow the Master Motor Map reference model: hand length (wrist to the tip of the
//! middle finger) = 0.108 x body height, phalanx lengths as fractions of the hand length
//! (Buchholz et al. 1992). Everything else (widths, radii, moment arms) is a fraction of the hand
//! length too, so the whole hand scales with [`HandSpec::body_height`].
//!
//! Frame of the hand base `rh_palm` (the wrist centre): x distal (towards the finger tips), y
//! radial (towards the thumb), z dorsal; the palm faces -z. Flexion is a positive rotation about
//! each phalanx's y axis, which turns the finger towards -z.
//!
//! Actuation: 18 tendon motors `rh_A_<channel>`, one per force channel (see the model card in
//! `env/assets/hand/README.md` for the routing), plus 7 posture servos `rh_P_<joint>` outside the
//! force channels (thumb opposition, finger spread, palm arch). The base is a free body welded to
//! the mocap body `rh_mount`: the 6-DoF position-controlled mount. A mocap body alone would
//! teleport the hand and could not lift anything by friction; the weld makes the solver see the
//! hand move.

use std::fmt::Write;

use synergrasp_synergies::CHANNELS;

use crate::names;

/// Parameters of the generated hand.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HandSpec {
    /// Body height of the MMM model in m (default 1.75); the hand length is 0.108 x this.
    pub body_height: f64,
    /// Largest tendon force in N (default 120): every `rh_A_*` control range is
    /// [-this, this]. A channel's actuator is the net of a flexor and its extensor on one
    /// path, so it can hold a phalanx back as well as press it (without extensors a finger
    /// pressing with its tip alone curls until another phalanx touches).
    pub max_tendon_force: f64,
    /// Coulomb friction of the skin (default 1.0). Objects carry a higher geom priority, so a
    /// contact takes the object's friction; the skin's value applies to the table only.
    pub skin_friction: f64,
}

impl Default for HandSpec {
    fn default() -> Self {
        HandSpec { body_height: 1.75, max_tendon_force: 120.0, skin_friction: 1.0 }
    }
}

/// MMM hand length as a fraction of body height.
pub const HAND_LENGTH_PER_BODY_HEIGHT: f64 = 0.108;

/// One long finger (index to little): name, MCP position (fractions of palm length and half
/// width), phalanx lengths (fractions of hand length, Buchholz) and radius (fraction of hand
/// length).
struct FingerGeom {
    name: &'static str,
    mcp_x: f64,
    mcp_y: f64,
    pp: f64,
    mp: f64,
    dp: f64,
    radius: f64,
    /// Whether it sits on the ulnar half of the palm (moves with the palm arch).
    ulnar: bool,
    /// Turn of the distal phalanx about its long axis, degrees towards the thumb (the pad then
    /// faces the thumb partly), with the DIP still flexing about the middle phalanx's axis.
    pad_twist: f64,
}

const FINGERS: [FingerGeom; 4] = [
    FingerGeom { name: "index", mcp_x: 1.00, mcp_y: 0.70, pp: 0.245, mp: 0.143, dp: 0.097, radius: 0.047, ulnar: false, pad_twist: INDEX_PAD_TWIST },
    FingerGeom { name: "middle", mcp_x: 1.02, mcp_y: 0.23, pp: 0.266, mp: 0.170, dp: 0.108, radius: 0.048, ulnar: false, pad_twist: 0.0 },
    FingerGeom { name: "ring", mcp_x: 0.98, mcp_y: -0.23, pp: 0.244, mp: 0.165, dp: 0.107, radius: 0.045, ulnar: true, pad_twist: 0.0 },
    FingerGeom { name: "little", mcp_x: 0.90, mcp_y: -0.68, pp: 0.204, mp: 0.117, dp: 0.093, radius: 0.040, ulnar: true, pad_twist: 0.0 },
];

/// The index pad's turn towards the thumb (degrees, see `FingerGeom::pad_twist`). The human
/// index pulp meets the thumb's in a pinch because the flexed index pronates and its pulp wraps
/// round the tip. Without it no thumb posture could oppose its pad to the index pad in a
/// human-like pinch posture (index MCP up to 60, PIP up to 70, DIP up to 40 degrees): the best
/// pad normals made 121 to 129 degrees at 1.8 to 5 cm apart (the thumb pad faces back towards
/// its base when it curls, and the untwisted index pad faces that base too); with 20 degrees
/// 153 to 156, with 35 and 50 degrees they oppose exactly (a search over the thumb's and the
/// index's joints: `tools/pinch_opposition.py` prints the table).
pub const INDEX_PAD_TWIST: f64 = 50.0;

/// Thumb lengths (fractions of hand length): metacarpal, proximal, distal phalanx.
const THUMB_MC: f64 = 0.251;
const THUMB_PP: f64 = 0.196;
const THUMB_DP: f64 = 0.158;
const THUMB_RADIUS: f64 = 0.052;
/// Palm length (wrist to the middle MCP) as a fraction of hand length: 1 - middle PP, MP, DP.
const PALM_LENGTH: f64 = 1.0 - 0.266 - 0.170 - 0.108;
const PALM_HALF_WIDTH: f64 = 0.22;
const PALM_HALF_THICKNESS: f64 = 0.065;
/// Height of the finger MCPs over the palm's mid-plane, a fraction of its half thickness.
const MCP_HEIGHT: f64 = -0.25;

/// Moment arms of the flexor tendons at the knuckle (MCP/CMC), middle (PIP/MCP) and distal
/// (DIP/IP) joint, as fractions of hand length (about 10, 8 and 6 mm for a 1.75 m body).
const ARM_PROXIMAL: f64 = 0.053;
const ARM_MIDDLE: f64 = 0.042;
const ARM_DISTAL: f64 = 0.032;

/// Travel of the palm pads along the palm normal (m, fraction of hand length): they rest
/// mid-travel, so they can yield to and press on an object.
const PAD_TRAVEL: f64 = 0.03;

/// How far a touch zone reaches beyond its segment's surface (m): MuJoCo's contact point lies
/// midway between the surfaces, inside a soft contact's penetration.
const ZONE_MARGIN: f64 = 0.003;

/// The touch zones besides each channel's own, as (zone, channel): the radial side of the
/// index's phalanges, which the thumb presses in the lateral grasp; the thumb metacarpal's
/// palmar side (the thenar eminence), which a glove's thenar sensor covers with the palm's;
/// and the palm's own palmar face round the pads, edges included, in the quarters of the four
/// palm channels (a glove's palm sensors cover the whole palm; the pads stand for the palm's
/// soft tissue, and the wraps and hooks press the palm's ulnar edge beside them).
pub const EXTRA_TOUCH_ZONES: [(&str, &str); 8] = [
    ("index_pp_radial", "index_pp"),
    ("index_mp_radial", "index_mp"),
    ("index_dp_radial", "index_dp"),
    ("thumb_mc", "palm_thenar"),
    ("palm_radial_proximal", "palm_thenar"),
    ("palm_radial_distal", "palm_distal_radial"),
    ("palm_ulnar_proximal", "palm_hypothenar"),
    ("palm_ulnar_distal", "palm_distal_ulnar"),
];

/// Where the palm's proximal and distal quarters meet, as a fraction of the palm length:
/// between the proximal pads (0.1 to 0.5) and the distal ones (0.58 to 0.98).
const PALM_ZONE_SPLIT: f64 = 0.54;

/// Joint passive stiffness (N m / rad) and damping (N m s / rad) that open the hand, per
/// degree of hand length^3 scaling kept simple: values for the default hand.
const JOINT_STIFFNESS: f64 = 0.03;
const JOINT_DAMPING: f64 = 0.02;

/// The generated model's fixed numbers that other modules need (distances in m).
#[derive(Clone, Debug)]
pub struct HandDims {
    /// Hand length, wrist to middle finger tip.
    pub hand_length: f64,
    /// Palm length, wrist to middle MCP.
    pub palm_length: f64,
    /// Half the palm width.
    pub palm_half_width: f64,
    /// Half the palm thickness: the palmar skin is at z = -this in the palm frame.
    pub palm_half_thickness: f64,
}

impl HandSpec {
    /// Checks every field against its valid range.
    pub fn validate(&self) -> crate::Result<()> {
        let check = |field: &str, v: f64, lo: f64, hi: f64, unit: &str| {
            if v.is_finite() && (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err(crate::EnvError::InvalidValue {
                    field: format!("hand.{field}"),
                    message: format!("{v} is out of range; valid: {lo} to {hi} {unit}"),
                })
            }
        };
        // MMM's proportions are for adults; the pre-shapes and the tendon gains are set for them
        check("body_height", self.body_height, 1.4, 2.1, "m")?;
        check("max_tendon_force", self.max_tendon_force, 1.0, 1000.0, "N")?;
        check("skin_friction", self.skin_friction, 0.0, 5.0, "")
    }

    /// Hand length in m.
    pub fn hand_length(&self) -> f64 {
        HAND_LENGTH_PER_BODY_HEIGHT * self.body_height
    }

    /// The fixed dimensions of the generated hand.
    pub fn dims(&self) -> HandDims {
        let l = self.hand_length();
        HandDims {
            hand_length: l,
            palm_length: PALM_LENGTH * l,
            palm_half_width: PALM_HALF_WIDTH * l,
            palm_half_thickness: PALM_HALF_THICKNESS * l,
        }
    }

    /// The MJCF fragments of the hand: `(default, worldbody, rest)` where `rest` holds the
    /// tendons, equality, actuators and sensors. The scene builder puts them into one model.
    pub fn mjcf(&self) -> HandMjcf {
        let l = self.hand_length();
        let d = self.dims();
        let mut body = String::new();
        let w = &mut body;
        let (pl, hw, ht) = (d.palm_length, d.palm_half_width, d.palm_half_thickness);

        // mocap target of the mount, and the hand base welded to it
        writeln!(w, r#"    <body name="rh_mount" mocap="true"/>"#).unwrap();
        writeln!(w, r#"    <body name="rh_palm" childclass="rh_hand">"#).unwrap();
        writeln!(w, r#"      <freejoint name="rh_root"/>"#).unwrap();
        // the palm's geometry: the radial half (index, middle, thumb) is the base itself
        writeln!(w, r#"      <geom name="rh_palm_radial" type="box" pos="{} {} 0" size="{} {} {}"/>"#,
            f(pl / 2.0), f(hw / 2.0), f(pl / 2.0), f(hw / 2.0), f(ht)).unwrap();
        writeln!(w, r#"      <site name="rh_palm_center" pos="{} 0 {}" size="0.004" rgba="1 1 0 1"/>"#,
            f(pl / 2.0), f(-ht)).unwrap();
        palm_zones(w, "      ", "palm_radial", 1.0, pl, hw, ht);
        palm_pad(w, "palm_thenar", 0.30 * pl, 0.5 * hw, pl, hw, ht, l);
        palm_pad(w, "palm_distal_radial", 0.78 * pl, 0.5 * hw, pl, hw, ht, l);
        thumb(w, l, pl, hw, ht);
        for fg in FINGERS.iter().filter(|fg| !fg.ulnar) {
            finger(w, fg, l, pl, hw, ht, "      ");
        }
        // the ulnar half of the palm, on the palm arch hinge along the palm's long axis
        writeln!(w, r#"      <body name="rh_palm_ulnar">"#).unwrap();
        writeln!(w, r#"        <joint name="rh_palm_arch" axis="1 0 0" range="0 20"/>"#).unwrap();
        writeln!(w, r#"        <geom name="rh_palm_ulnar" type="box" pos="{} {} 0" size="{} {} {}"/>"#,
            f(0.97 * pl / 2.0), f(-hw / 2.0), f(0.97 * pl / 2.0), f(hw / 2.0), f(ht)).unwrap();
        palm_zones(w, "        ", "palm_ulnar", -1.0, pl, hw, ht);
        palm_pad(w, "palm_hypothenar", 0.30 * pl, -0.5 * hw, pl, hw, ht, l);
        palm_pad(w, "palm_distal_ulnar", 0.76 * pl, -0.5 * hw, pl, hw, ht, l);
        for fg in FINGERS.iter().filter(|fg| fg.ulnar) {
            finger(w, fg, l, pl, hw, ht, "        ");
        }
        writeln!(w, "      </body>").unwrap();
        writeln!(w, "    </body>").unwrap();

        let default = format!(
            r#"    <default class="rh_hand">
      <geom type="capsule" rgba="0.87 0.72 0.6 1" density="1100" contype="1" conaffinity="0" condim="3" friction="{fr} 0.005 0.0001" solref="0.01 1" solimp="0.9 0.97 0.001" margin="0.001"/>
      <joint type="hinge" axis="0 1 0" stiffness="{k}" damping="{c}" armature="0.0002" limited="true"/>
      <site type="capsule" group="3" rgba="0.2 0.6 1 0.3"/>
      <default class="rh_pad">
        <geom type="box" rgba="0.8 0.55 0.5 1"/>
        <joint type="slide" axis="0 0 -1" stiffness="{kpad}" damping="2" armature="0.01"/>
        <site type="box"/>
      </default>
    </default>
"#,
            fr = f(self.skin_friction),
            k = f(JOINT_STIFFNESS),
            c = f(JOINT_DAMPING),
            kpad = f(50.0),
        );

        let mut rest = String::new();
        let w = &mut rest;
        writeln!(w, "  <tendon>").unwrap();
        for (ch, joints) in tendon_routes(l) {
            writeln!(w, r#"    <fixed name="{}">"#, names::tendon(ch)).unwrap();
            for (joint, coef) in joints {
                writeln!(w, r#"      <joint joint="{}" coef="{}"/>"#, names::part(&joint), f(coef)).unwrap();
            }
            writeln!(w, "    </fixed>").unwrap();
        }
        writeln!(w, "  </tendon>").unwrap();
        writeln!(w, "  <equality>").unwrap();
        writeln!(w, r#"    <weld name="rh_mount_weld" body1="rh_mount" body2="rh_palm" solref="0.01 1"/>"#).unwrap();
        writeln!(w, "  </equality>").unwrap();
        writeln!(w, "  <actuator>").unwrap();
        for c in CHANNELS.iter() {
            writeln!(w, r#"    <motor name="{}" tendon="{}" ctrllimited="true" ctrlrange="{} {}"/>"#,
                names::tendon_motor(c.name), names::tendon(c.name), f(-self.max_tendon_force), f(self.max_tendon_force)).unwrap();
        }
        for (joint, kp) in POSTURE_SERVOS {
            writeln!(w, r#"    <position name="{}" joint="{}" kp="{}" dampratio="1" inheritrange="1"/>"#,
                names::posture_servo(joint), names::part(joint), f(kp)).unwrap();
        }
        writeln!(w, "  </actuator>").unwrap();
        writeln!(w, "  <sensor>").unwrap();
        for zone in CHANNELS.iter().map(|c| c.name).chain(EXTRA_TOUCH_ZONES.iter().map(|(z, _)| *z)) {
            writeln!(w, r#"    <touch name="{}" site="{}"/>"#, names::touch_sensor(zone), names::touch_zone(zone)).unwrap();
        }
        writeln!(w, "  </sensor>").unwrap();
        HandMjcf { default, body, rest }
    }
}

/// The posture servos outside the force channels, with their stiffness (N m / rad).
pub const POSTURE_SERVOS: [(&str, f64); 7] = [
    ("thumb_cmc_abd", 8.0),
    ("thumb_cmc_flex", 8.0),
    ("index_mcp_abd", 1.0),
    ("middle_mcp_abd", 1.0),
    ("ring_mcp_abd", 1.0),
    ("little_mcp_abd", 1.0),
    ("palm_arch", 2.0),
];

/// Which joints each channel's tendon crosses, with its moment arm in m (the coefficient of the
/// fixed tendon) for a hand of length `l`.
///
/// Long fingers: the distal tendon (like the FDP) crosses MCP, PIP and DIP; the middle tendon
/// (like the FDS) MCP and PIP; the proximal tendon (like the interossei/lumbricals) the MCP only.
/// The 3 x 3 moment-arm matrix of a finger is thus triangular and any joint torque with the
/// right sign pattern has exactly one tendon force vector. Thumb: the distal tendon (FPL) crosses
/// IP, MCP and CMC flexion, the proximal one (FPB) MCP and CMC flexion. Palm: each pad sits on
/// a slide along the palm normal; its "tendon" is that slide (coefficient 1), so the actuator
/// force is the pad force (it stands for the arm's approach force and the palm's intrinsic
/// muscles).
pub fn tendon_routes(l: f64) -> Vec<(&'static str, Vec<(String, f64)>)> {
    CHANNELS
        .iter()
        .map(|c| {
            let (digit, part) = c.name.split_once('_').unwrap();
            let joints: Vec<(String, f64)> = match (digit, part) {
                ("palm", _) => vec![(format!("{}_slide", c.name), 1.0)],
                ("thumb", "dp") => arms(digit, &[("cmc_flex", ARM_PROXIMAL), ("mcp", ARM_MIDDLE), ("ip", ARM_DISTAL)], l),
                ("thumb", "pp") => arms(digit, &[("cmc_flex", ARM_PROXIMAL), ("mcp", ARM_MIDDLE)], l),
                (_, "dp") => arms(digit, &[("mcp", ARM_PROXIMAL), ("pip", ARM_MIDDLE), ("dip", ARM_DISTAL)], l),
                (_, "mp") => arms(digit, &[("mcp", ARM_PROXIMAL), ("pip", ARM_MIDDLE)], l),
                (_, "pp") => arms(digit, &[("mcp", ARM_PROXIMAL)], l),
                _ => unreachable!("channel {}", c.name),
            };
            (c.name, joints)
        })
        .collect()
}

fn arms(digit: &str, joints: &[(&str, f64)], l: f64) -> Vec<(String, f64)> {
    joints.iter().map(|(j, a)| (format!("{digit}_{j}"), a * l)).collect()
}

/// The hand as MJCF fragments.
#[derive(Clone, Debug)]
pub struct HandMjcf {
    /// `<default>` classes (inside `<default>`).
    pub default: String,
    /// Bodies (inside `<worldbody>`).
    pub body: String,
    /// `<tendon>`, `<equality>`, `<actuator>` and `<sensor>` sections.
    pub rest: String,
}

/// A number for MJCF: short, round-trippable enough (1e-6 m).
pub(crate) fn f(x: f64) -> String {
    let s = format!("{:.6}", x);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.to_string() }
}

/// The proximal and distal zones `<half>_proximal`, `<half>_distal` of one half of the palm
/// (`side` +1 radial, -1 ulnar): its palmar half, out past its outer edge.
fn palm_zones(w: &mut String, ind: &str, half: &str, side: f64, pl: f64, hw: f64, ht: f64) {
    let m = ZONE_MARGIN;
    let y = if side > 0.0 { [-m, hw + m] } else { [-hw - m, m] };
    let split = PALM_ZONE_SPLIT * pl;
    zone_box(w, ind, &format!("{half}_proximal"), [-m, split], y, [-ht - m, 0.0]);
    zone_box(w, ind, &format!("{half}_distal"), [split, pl + m], y, [-ht - m, 0.0]);
}

#[allow(clippy::too_many_arguments)]
fn palm_pad(w: &mut String, ch: &str, x: f64, y: f64, pl: f64, hw: f64, ht: f64, l: f64) {
    let (sx, sy, sz) = (0.2 * pl, 0.42 * hw, 0.015 * l);
    let travel = PAD_TRAVEL * l;
    writeln!(w, r#"      <body name="rh_{ch}" pos="{} {} {}" childclass="rh_pad">"#, f(x), f(y), f(-ht)).unwrap();
    writeln!(w, r#"        <joint name="rh_{ch}_slide" range="{} {}"/>"#, f(-travel / 2.0), f(travel / 2.0)).unwrap();
    writeln!(w, r#"        <geom name="rh_{ch}" size="{} {} {}" pos="0 0 {}"/>"#, f(sx), f(sy), f(sz), f(-sz)).unwrap();
    writeln!(w, r#"        <site name="{}" size="{} {} {}" pos="0 0 {}"/>"#, names::channel_site(ch),
        f(sx + 0.002), f(sy + 0.002), f(sz + 0.003), f(-sz)).unwrap();
    // the pad's zone: all of it (its back lies against the palm)
    writeln!(w, r#"        <site name="{}" size="{} {} {}" pos="0 0 {}"/>"#, names::touch_zone(ch),
        f(sx + 0.002), f(sy + 0.002), f(sz + 0.003), f(-sz)).unwrap();
    writeln!(w, "      </body>").unwrap();
}

/// A phalanx: capsule from the joint to the next joint, and its touch site. `tip` makes the
/// capsule end at the finger tip (length includes the rounded cap) and adds a pad.
fn phalanx(w: &mut String, ind: &str, name: &str, len: f64, r: f64, channel: Option<&str>, tip: bool) {
    let reach = if tip { len - r } else { len };
    writeln!(w, r#"{ind}<geom name="rh_{name}" fromto="0 0 0 {} 0 0" size="{}"/>"#, f(reach), f(r)).unwrap();
    if tip {
        writeln!(w, r#"{ind}<geom name="rh_{name}_pad" type="ellipsoid" pos="{} 0 {}" size="{} {} {}"/>"#,
            f(0.55 * reach), f(-0.35 * r), f(0.5 * len), f(0.8 * r), f(0.7 * r)).unwrap();
    }
    if let Some(ch) = channel {
        // the reference site: the pad's centre, where inverse kinematics puts it. A distal
        // site starts 12 % in, so that its centre lies over the pad.
        let a = if tip { 0.12 * len } else { 0.0 };
        writeln!(w, r#"{ind}<site name="{}" fromto="{} 0 0 {} 0 0" size="{}"/>"#, names::channel_site(ch),
            f(a), f(reach), f(r + 0.003 + a)).unwrap();
        // the touch zone, as a glove's sensor: the palmar half (-z) of the segment from one
        // end cap to the other, the knuckles' palmar side included (the can's large diameter
        // loads the middle's PIP knuckle); the index's phalanges also sense their radial side
        let (x0, x1) = (-r - ZONE_MARGIN, reach + r + ZONE_MARGIN);
        let (side, deep) = (r + ZONE_MARGIN, PAD_DEPTH * r + ZONE_MARGIN);
        zone_box(w, ind, ch, [x0, x1], [-side, side], [-deep, 0.0]);
        if EXTRA_TOUCH_ZONES.iter().any(|(z, _)| *z == format!("{ch}_radial")) {
            zone_box(w, ind, &format!("{ch}_radial"), [x0, x1], [0.0, side], [0.0, side]);
        }
    }
}

/// How far below a phalanx's axis its palmar surface reaches, in radii: the distal pad's
/// ellipsoid (centred 0.35 r below the axis, 0.7 r deep) reaches 1.05 r.
const PAD_DEPTH: f64 = 1.05;

/// A box touch zone `rh_<zone>_zone` spanning [lo, hi] on each axis of its body's frame.
fn zone_box(w: &mut String, ind: &str, zone: &str, x: [f64; 2], y: [f64; 2], z: [f64; 2]) {
    let c = |a: [f64; 2]| f((a[0] + a[1]) / 2.0);
    let h = |a: [f64; 2]| f((a[1] - a[0]) / 2.0);
    writeln!(w, r#"{ind}<site name="{}" type="box" pos="{} {} {}" size="{} {} {}"/>"#, names::touch_zone(zone), c(x), c(y), c(z), h(x), h(y), h(z)).unwrap();
}

#[allow(clippy::too_many_arguments)]
fn finger(w: &mut String, fg: &FingerGeom, l: f64, pl: f64, hw: f64, ht: f64, ind: &str) {
    let n = fg.name;
    let r = fg.radius * l;
    let (lpp, lmp, ldp) = (fg.pp * l, fg.mp * l, fg.dp * l);
    let i2 = format!("{ind}  ");
    let i3 = format!("{ind}    ");
    let i4 = format!("{ind}      ");
    writeln!(w, r#"{ind}<body name="rh_{n}_pp" pos="{} {} {}">"#, f(fg.mcp_x * pl), f(fg.mcp_y * hw), f(MCP_HEIGHT * ht)).unwrap();
    writeln!(w, r#"{i2}<joint name="rh_{n}_mcp_abd" axis="0 0 1" range="-20 20"/>"#).unwrap();
    writeln!(w, r#"{i2}<joint name="rh_{n}_mcp" range="-10 90"/>"#).unwrap();
    phalanx(w, &i2, &format!("{n}_pp"), lpp, r, Some(&format!("{n}_pp")), false);
    writeln!(w, r#"{i2}<body name="rh_{n}_mp" pos="{} 0 0">"#, f(lpp)).unwrap();
    writeln!(w, r#"{i3}<joint name="rh_{n}_pip" range="0 100"/>"#).unwrap();
    phalanx(w, &i3, &format!("{n}_mp"), lmp, 0.95 * r, Some(&format!("{n}_mp")), false);
    if fg.pad_twist == 0.0 {
        writeln!(w, r#"{i3}<body name="rh_{n}_dp" pos="{} 0 0">"#, f(lmp)).unwrap();
        writeln!(w, r#"{i4}<joint name="rh_{n}_dip" range="0 80"/>"#).unwrap();
    } else {
        // turned about x (towards the thumb, +y, the pad is at -z); the DIP axis is the middle
        // phalanx's y written in the turned frame
        let t = fg.pad_twist.to_radians();
        writeln!(w, r#"{i3}<body name="rh_{n}_dp" pos="{} 0 0" quat="{} {} 0 0">"#, f(lmp), f((t / 2.0).cos()), f((t / 2.0).sin())).unwrap();
        writeln!(w, r#"{i4}<joint name="rh_{n}_dip" axis="0 {} {}" range="0 80"/>"#, f(t.cos()), f(-t.sin())).unwrap();
    }
    phalanx(w, &i4, &format!("{n}_dp"), ldp, 0.9 * r, Some(&format!("{n}_dp")), true);
    writeln!(w, r#"{i4}<site name="rh_{n}_tip" pos="{} 0 0" size="0.002" type="sphere"/>"#, f(ldp)).unwrap();
    writeln!(w, "{i3}</body>").unwrap();
    writeln!(w, "{i2}</body>").unwrap();
    writeln!(w, "{ind}</body>").unwrap();
}

/// The thumb's geometry from the MyoHand model (myosuite 3.0.0,
/// `envs/myo/assets/hand/assets/myohand_body.xml`, Apache-2.0; derived from the ARMS /
/// Holzbaur upper-limb models), in its hand frame: x radial, y proximal, z dorsal, origin at
/// the lunate, in m. Joint axes as MyoHand gives them; their ranges in degrees.
mod myohand {
    /// The CMC: the `firstmc` body's origin (lunate + capitate + trapezium + firstmc offsets).
    pub const CMC: [f64; 3] = [0.026485, -0.025023, -0.010481];
    /// The middle finger's MCP (`proxph3`'s origin): with the lunate it fixes the palm's axis.
    pub const MIDDLE_MCP: [f64; 3] = [0.004709, -0.080583, 0.011482];
    /// Metacarpal, proximal and distal phalanx at rest (`proximal_thumb`, `distal_thumb`, `THtip`).
    pub const SEGMENTS: [[f64; 3]; 3] = [[0.0165, -0.0292, -0.0127], [0.014, -0.0259, -0.0101], [0.010, -0.020, -0.008]];
    /// `cmc_abduction`, `cmc_flexion`, `mp_flexion`, `ip_flexion`, and their ranges.
    pub const CMC_ABDUCTION: ([f64; 3], [f64; 2]) = ([-0.042399, -0.665286, 0.745384], [-28.65, 44.69]);
    pub const CMC_FLEXION: ([f64; 3], [f64; 2]) = ([0.495557, 0.731736, 0.467959], [-44.69, 40.11]);
    pub const MP_FLEXION: ([f64; 3], [f64; 2]) = ([-0.084295, -0.203488, 0.975442], [-45.0, 40.0]);
    pub const IP_FLEXION: ([f64; 3], [f64; 2]) = ([-0.050102, -0.479623, 0.876043], [-75.0, 25.0]);
}

/// A MyoHand vector in the palm frame: x distal (-y there), y radial (x there), z dorsal, turned
/// about y so that the wrist-to-middle-MCP axis is the palm's x axis (MyoHand's metacarpals rise
/// 8 degrees dorsally from its forearm frame; ours lie along the palm).
fn from_myohand(v: [f64; 3]) -> nalgebra::Vector3<f64> {
    use nalgebra::{Rotation3, Vector3};
    let ours = |v: [f64; 3]| Vector3::new(-v[1], v[0], v[2]);
    let mcp = ours(myohand::MIDDLE_MCP);
    let tilt = Rotation3::rotation_between(&mcp, &Vector3::new(mcp.norm(), 0.0, 0.0)).expect("not opposite");
    tilt * ours(v)
}

fn thumb(w: &mut String, l: f64, pl: f64, hw: f64, ht: f64) {
    use nalgebra::{Rotation3, UnitQuaternion, Vector3};
    let r = THUMB_RADIUS * l;
    let lengths = [THUMB_MC * l, THUMB_PP * l, THUMB_DP * l];
    // the CMC where MyoHand has it relative to the middle finger's MCP, scaled by the palms'
    // lengths; the segments' rest directions and the joint axes are MyoHand's, the lengths MMM's
    let middle = &FINGERS[1];
    let mcp = Vector3::new(middle.mcp_x * pl, middle.mcp_y * hw, MCP_HEIGHT * ht);
    let scale = pl / from_myohand(myohand::MIDDLE_MCP).norm();
    let cmc = mcp + scale * (from_myohand(myohand::CMC) - from_myohand(myohand::MIDDLE_MCP));
    let dirs = myohand::SEGMENTS.map(|s| from_myohand(s).normalize());
    // MyoHand flexes the MP and IP by negative angles and moves the metacarpal across the palm
    // by negative `cmc_abduction`: our axes are signed so that flexion (towards the pad, and the
    // metacarpal across the palm) is positive; `cmc_flexion` moves the metacarpal out of the
    // palm plane, our palmar abduction `cmc_abd`
    let axis = |(a, range): ([f64; 3], [f64; 2]), sign: f64| (sign * from_myohand(a).normalize(), if sign > 0.0 { range } else { [-range[1], -range[0]] });
    let cmc_abd = axis(myohand::CMC_FLEXION, 1.0);
    let cmc_flex = axis(myohand::CMC_ABDUCTION, -1.0);
    let mp = axis(myohand::MP_FLEXION, -1.0);
    let ip = axis(myohand::IP_FLEXION, -1.0);
    // each segment's frame: x along it, the pad (-z) where its distal joint's flexion moves it
    // (the metacarpal's palmar side faces as the proximal phalanx's pad)
    let frame = |x: Vector3<f64>, flex: Vector3<f64>| {
        let z = -flex.cross(&x);
        let z = (z - x * x.dot(&z)).normalize();
        Rotation3::from_basis_unchecked(&[x, z.cross(&x), z])
    };
    let frames = [frame(dirs[0], mp.0), frame(dirs[1], mp.0), frame(dirs[2], ip.0)];
    let quat = |parent: &Rotation3<f64>, child: &Rotation3<f64>| {
        let q = UnitQuaternion::from_rotation_matrix(&(parent.inverse() * child));
        format!("{} {} {} {}", f(q.w), f(q.i), f(q.j), f(q.k))
    };
    let joint = |w: &mut String, ind: &str, name: &str, frame: &Rotation3<f64>, (a, range): (Vector3<f64>, [f64; 2])| {
        let a = frame.inverse() * a;
        writeln!(w, r#"{ind}<joint name="rh_thumb_{name}" axis="{} {} {}" range="{} {}"/>"#, f(a.x), f(a.y), f(a.z), f(range[0]), f(range[1])).unwrap();
    };
    let id = Rotation3::identity();
    writeln!(w, r#"      <body name="rh_thumb_mc" pos="{} {} {}" quat="{}">"#, f(cmc.x), f(cmc.y), f(cmc.z), quat(&id, &frames[0])).unwrap();
    joint(w, "        ", "cmc_abd", &frames[0], cmc_abd);
    joint(w, "        ", "cmc_flex", &frames[0], cmc_flex);
    writeln!(w, r#"        <geom name="rh_thumb_mc" fromto="0 0 0 {} 0 0" size="{}"/>"#, f(lengths[0]), f(1.1 * r)).unwrap();
    let (mc_r, m) = (1.1 * r, ZONE_MARGIN);
    zone_box(w, "        ", "thumb_mc", [-mc_r - m, lengths[0] + mc_r + m], [-mc_r - m, mc_r + m], [-mc_r - m, 0.0]);
    writeln!(w, r#"        <body name="rh_thumb_pp" pos="{} 0 0" quat="{}">"#, f(lengths[0]), quat(&frames[0], &frames[1])).unwrap();
    joint(w, "          ", "mcp", &frames[1], mp);
    phalanx(w, "          ", "thumb_pp", lengths[1], r, Some("thumb_pp"), false);
    writeln!(w, r#"          <body name="rh_thumb_dp" pos="{} 0 0" quat="{}">"#, f(lengths[1]), quat(&frames[1], &frames[2])).unwrap();
    joint(w, "            ", "ip", &frames[2], ip);
    phalanx(w, "            ", "thumb_dp", lengths[2], 0.95 * r, Some("thumb_dp"), true);
    writeln!(w, r#"            <site name="rh_thumb_tip" pos="{} 0 0" size="0.002" type="sphere"/>"#, f(lengths[2])).unwrap();
    writeln!(w, "          </body>").unwrap();
    writeln!(w, "        </body>").unwrap();
    writeln!(w, "      </body>").unwrap();
}

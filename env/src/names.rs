//! The hand model's naming scheme.
//!
//! The hand builder ([`crate::hand`]) writes these names and everything else finds elements by
//! them ([`crate::ids`] once per model), so the scheme is stated once, here: every element of
//! the hand starts with `rh_`; a force channel `<c>` (a
//! [`CHANNELS`](synergrasp_synergies::CHANNELS) name) has the pad geom `rh_<c>` (a phalanx's capsule, or a palm
//! pad with its `rh_<c>_pad` box), the reference site `rh_<c>_site` (its pad's centre), the
//! touch zones `rh_<z>_zone` with their sensors `rh_<z>_touch` (zone `<c>` and the extra zones
//! of [`crate::hand::EXTRA_TOUCH_ZONES`]), the fixed tendon `rh_T_<c>` and its motor `rh_A_<c>`; a hand joint `<j>` is `rh_<j>` and its
//! posture servo, where it has one, `rh_P_<j>`.

/// The prefix of every element of the hand.
pub const PREFIX: &str = "rh_";
/// The mocap body that carries the hand (not part of the hand).
pub const MOUNT: &str = "rh_mount";
/// The hand's base body (the wrist centre).
pub const PALM: &str = "rh_palm";
/// The site at the centre of the palmar surface.
pub const PALM_CENTER: &str = "rh_palm_center";
/// The hand's free joint.
pub const ROOT: &str = "rh_root";

/// A hand part (body or geom) or joint: `rh_<part>`.
pub fn part(part: &str) -> String {
    format!("{PREFIX}{part}")
}
/// The reference site of channel `c`: the centre of its pad, where inverse kinematics places
/// it and where the controller pushes while it touches nothing.
pub fn channel_site(c: &str) -> String {
    format!("{PREFIX}{c}_site")
}
/// The site of touch zone `z` (a channel's own zone has the channel's name).
pub fn touch_zone(z: &str) -> String {
    format!("{PREFIX}{z}_zone")
}
/// The touch sensor of zone `z`.
pub fn touch_sensor(z: &str) -> String {
    format!("{PREFIX}{z}_touch")
}
/// The fixed tendon of channel `c`.
pub fn tendon(c: &str) -> String {
    format!("{PREFIX}T_{c}")
}
/// The motor on channel `c`'s tendon.
pub fn tendon_motor(c: &str) -> String {
    format!("{PREFIX}A_{c}")
}
/// The posture servo of joint `j`.
pub fn posture_servo(j: &str) -> String {
    format!("{PREFIX}P_{j}")
}
/// The force channel that a hand geom's contacts press (its name `rh_<c>` or
/// `rh_<c>_pad`), if any: the one geom -> channel rule.
pub fn channel_of_geom(geom: &str) -> Option<usize> {
    let base = geom.strip_prefix(PREFIX)?.trim_end_matches("_pad");
    synergrasp_synergies::CHANNELS.iter().position(|c| c.name == base)
}

//! The grasp types of the GRASP taxonomy (Feix et al., IEEE THMS 46(1), 2016) that synergrasp
//! models: the 7 types the paper analyses and 9 further ones, 16 in all as in the study.
//!
//! Each type records the taxonomy's properties and the force channels it loads, read from the
//! opposition type and virtual fingers: a palm opposition loads the palm and every phalanx of the
//! fingers of virtual finger 2; a pad opposition loads the distal pads of the thumb and of the
//! fingers of virtual finger 2; a side opposition loads the thumb pad against the radial side of
//! the index.

use crate::channels::{CHANNELS, ChannelSet, Region};

/// Power, intermediate or precision grasp.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum GraspClass {
    /// Power grasp: the palm takes part.
    Power,
    /// Intermediate grasp.
    Intermediate,
    /// Precision grasp: the finger pads only.
    Precision,
}

/// Opposition type of the taxonomy.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Opposition {
    /// Palm opposition.
    Palm,
    /// Pad opposition.
    Pad,
    /// Side opposition.
    Side,
}

/// Shape family of a grasp, which decides how the hand is placed around an object.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Family {
    /// Fingers wrapped around a cylinder-like part lying across the palm.
    Wrap,
    /// Hand over a sphere-like object, fingers spread around it, palm on top.
    Sphere,
    /// Hand over a disk-like object, fingers spread around its rim, palm on top.
    Disk,
    /// Finger pads opposing the thumb pad across the object (precision, pad opposition).
    Pad,
    /// Fingers hooked under a handle, thumb not used.
    Hook,
    /// Thumb pad pressing a thin object on the radial side of the index finger.
    Lateral,
}

/// One grasp type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GraspType {
    /// Index in [`GRASP_TYPES`] (the order of `synergrasp list grasps`).
    pub index: usize,
    /// Feix id (1..=33).
    pub feix_id: u8,
    /// snake_case name, e.g. `palmar_pinch`.
    pub name: &'static str,
    /// Power / intermediate / precision.
    pub class: GraspClass,
    /// Opposition type.
    pub opposition: Opposition,
    /// Thumb abducted (true) or adducted (false).
    pub thumb_abducted: bool,
    /// How the hand is placed (drives the pre-shape).
    pub family: Family,
    /// The force channels the grasp type loads.
    pub channels: ChannelSet,
    /// One of the 7 types the paper analyses in detail.
    pub analysed: bool,
}

const ALL: ChannelSet = ChannelSet((1 << 18) - 1);
const TIPS5: ChannelSet = ChannelSet::from_indices(&[0, 2, 5, 8, 11]);

macro_rules! grasps {
    ($($idx:literal $id:literal $name:literal $class:ident $opp:ident $abd:literal $fam:ident $ch:expr, $an:literal;)*) => {
        /// The 16 grasp types, in index order.
        pub const GRASP_TYPES: [GraspType; 16] = [
            $(GraspType { index: $idx, feix_id: $id, name: $name, class: GraspClass::$class,
                opposition: Opposition::$opp, thumb_abducted: $abd, family: Family::$fam,
                channels: $ch, analysed: $an },)*
        ];
    };
}

grasps! {
    0 2 "small_diameter" Power Palm true Wrap ALL, true;
    1 14 "tripod" Precision Pad true Pad ChannelSet::from_indices(&[0, 2, 5]), true;
    2 22 "parallel_extension" Precision Pad false Pad ChannelSet::from_indices(&[0, 2, 3, 5, 6, 8, 9, 11, 12]), true;
    3 9 "palmar_pinch" Precision Pad true Pad ChannelSet::from_indices(&[0, 2]), true;
    4 7 "prismatic_3_finger" Precision Pad true Pad ChannelSet::from_indices(&[0, 2, 5, 8]), true;
    5 10 "power_disk" Power Palm true Disk ChannelSet::from_indices(&[0, 1, 2, 3, 5, 6, 8, 9, 11, 12, 14, 15, 16, 17]), true;
    6 16 "lateral" Intermediate Side false Lateral ChannelSet::from_indices(&[0, 2, 3]), true;
    7 1 "large_diameter" Power Palm true Wrap ALL, false;
    8 3 "medium_wrap" Power Palm true Wrap ALL, false;
    9 6 "prismatic_4_finger" Precision Pad true Pad TIPS5, false;
    10 8 "prismatic_2_finger" Precision Pad true Pad ChannelSet::from_indices(&[0, 2, 5]), false;
    11 11 "power_sphere" Power Palm true Sphere ALL, false;
    12 12 "precision_disk" Precision Pad true Disk TIPS5, false;
    13 13 "precision_sphere" Precision Pad true Sphere TIPS5, false;
    14 15 "fixed_hook" Power Palm false Hook ChannelSet::from_indices(&[2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 16, 17]), false;
    15 24 "tip_pinch" Precision Pad true Pad ChannelSet::from_indices(&[0, 2]), false;
}

/// The force (N) above which a required contact counts as carried: a press, not a graze.
pub const CARRIES_FORCE_N: f64 = 0.5;

/// The recorded steps at the end of a grasp over which a required contact's force is averaged
/// (the end of the hold, not one step's transient).
pub const FINAL_STEPS: usize = 10;

/// A part of the hand that a grasp type's taxonomy entry requires to press the object, with the
/// channels whose summed force it carries.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RequiredContact {
    /// In words: "thumb tip", "index tip", "middle finger", "palm", ...
    pub name: &'static str,
    /// The channels it is read from.
    pub channels: ChannelSet,
}

const FINGERS: [(Region, &str, &str); 4] =
    [(Region::Index, "index tip", "index finger"), (Region::Middle, "middle tip", "middle finger"), (Region::Ring, "ring tip", "ring finger"), (Region::Little, "little tip", "little finger")];

fn region_channels(region: Region) -> ChannelSet {
    ChannelSet(CHANNELS.iter().filter(|c| c.region == region).fold(0, |bits, c| bits | 1 << c.index))
}

impl GraspType {
    /// The contacts the taxonomy's definition of this type requires (GRASP taxonomy: opposition
    /// type, virtual fingers, thumb position). Virtual finger 2 is the fingers whose channels the
    /// type loads. Pad opposition: the thumb tip against the distal phalanx of every finger of
    /// virtual finger 2. Side opposition: the thumb tip against the side of the finger of virtual
    /// finger 2 (the index in the lateral grasp; any of its phalanges, the middle one in a key
    /// grip). Palm opposition: the palm and every finger of virtual finger 2 (any of its
    /// phalanges), and the thumb where it is abducted.
    pub fn required_contacts(&self) -> Vec<RequiredContact> {
        let vf2 = FINGERS.iter().filter(|(r, _, _)| region_channels(*r).0 & self.channels.0 != 0);
        let single = |i: usize| ChannelSet::from_indices(&[i]);
        match self.opposition {
            Opposition::Pad => std::iter::once(RequiredContact { name: "thumb tip", channels: single(0) })
                .chain(vf2.map(|(r, tip, _)| {
                    // a finger's channels run distal first
                    let distal = region_channels(*r).iter().next().expect("a finger has channels");
                    RequiredContact { name: tip, channels: single(distal) }
                }))
                .collect(),
            Opposition::Side => std::iter::once(RequiredContact { name: "thumb tip", channels: single(0) })
                .chain(vf2.map(|(r, _, finger)| RequiredContact { name: finger, channels: region_channels(*r) }))
                .collect(),
            Opposition::Palm => std::iter::once(RequiredContact { name: "palm", channels: region_channels(Region::Palm) })
                .chain(vf2.map(|(r, _, finger)| RequiredContact { name: finger, channels: region_channels(*r) }))
                .chain(self.thumb_abducted.then_some(RequiredContact { name: "thumb", channels: region_channels(Region::Thumb) }))
                .collect(),
        }
    }

    /// The required contacts (see [`Self::required_contacts`]) that `forces_n` (per channel, N)
    /// does not carry: their summed force is under [`CARRIES_FORCE_N`].
    pub fn missing_contacts(&self, forces_n: &[f64; crate::NUM_CHANNELS]) -> Vec<&'static str> {
        self.required_contacts().into_iter().filter(|r| r.channels.iter().map(|c| forces_n[c]).sum::<f64>() < CARRIES_FORCE_N).map(|r| r.name).collect()
    }

    /// The required contacts that a recorded grasp (per step, per channel, N) does not carry,
    /// its forces averaged over its last [`FINAL_STEPS`] steps (all of them when it has fewer).
    pub fn missing_contacts_at_end(&self, steps: &[[f64; crate::NUM_CHANNELS]]) -> Vec<&'static str> {
        let end = &steps[steps.len().saturating_sub(FINAL_STEPS)..];
        let mut f = [0.0; crate::NUM_CHANNELS];
        for step in end {
            for (a, v) in f.iter_mut().zip(step) {
                *a += v / end.len() as f64;
            }
        }
        self.missing_contacts(&f)
    }
}

/// Number of grasp types.
pub const NUM_GRASP_TYPES: usize = GRASP_TYPES.len();

/// Look a grasp type up by name.
pub fn grasp_by_name(name: &str) -> Option<&'static GraspType> {
    GRASP_TYPES.iter().find(|g| g.name == name)
}

/// Look a grasp type up by its Feix id.
pub fn grasp_by_feix_id(id: u8) -> Option<&'static GraspType> {
    GRASP_TYPES.iter().find(|g| g.feix_id == id)
}

/// The 7 analysed grasp types, in index order.
pub fn analysed_grasps() -> impl Iterator<Item = &'static GraspType> {
    GRASP_TYPES.iter().filter(|g| g.analysed)
}

/// Grasp type names, in index order.
pub fn grasp_names() -> Vec<&'static str> {
    GRASP_TYPES.iter().map(|g| g.name).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn required(name: &str) -> Vec<&'static str> {
        grasp_by_name(name).unwrap().required_contacts().iter().map(|r| r.name).collect()
    }

    #[test]
    fn required_contacts_follow_the_opposition_and_virtual_fingers() {
        assert_eq!(required("tripod"), ["thumb tip", "index tip", "middle tip"]);
        assert_eq!(required("prismatic_4_finger"), ["thumb tip", "index tip", "middle tip", "ring tip", "little tip"]);
        assert_eq!(required("lateral"), ["thumb tip", "index finger"]);
        assert_eq!(required("large_diameter"), ["palm", "index finger", "middle finger", "ring finger", "little finger", "thumb"]);
        // the hook's thumb is adducted: not required
        assert_eq!(required("fixed_hook"), ["palm", "index finger", "middle finger", "ring finger", "little finger"]);
        let g = grasp_by_name("tripod").unwrap();
        let mut f = [0.0; crate::NUM_CHANNELS];
        f[0] = 1.0;
        f[2] = 0.6;
        // the middle tip's 0.4 N is under the threshold; the index's mp does not stand for its tip
        f[5] = 0.4;
        f[3] = 5.0;
        assert_eq!(g.missing_contacts(&f), ["middle tip"]);
        f[5] = CARRIES_FORCE_N;
        assert!(g.missing_contacts(&f).is_empty());
        // a palm opposition's finger counts any of its phalanges
        let w = grasp_by_name("medium_wrap").unwrap();
        let mut f = [0.0; crate::NUM_CHANNELS];
        for c in [0, 4, 7, 10, 13, 15] {
            f[c] = 1.0;
        }
        assert!(w.missing_contacts(&f).is_empty(), "{:?}", w.missing_contacts(&f));
    }

    #[test]
    fn seven_analysed_types_of_the_paper() {
        let ids: Vec<u8> = analysed_grasps().map(|g| g.feix_id).collect();
        assert_eq!(ids, vec![2, 14, 22, 9, 7, 10, 16]);
    }

    #[test]
    fn indices_ids_names_unique() {
        for (i, g) in GRASP_TYPES.iter().enumerate() {
            assert_eq!(g.index, i);
            assert_eq!(grasp_by_name(g.name).unwrap().index, i);
            assert_eq!(grasp_by_feix_id(g.feix_id).unwrap().index, i);
            assert!(!g.channels.is_empty());
            // every grasp type but the hook loads the thumb pad
            assert_eq!(g.channels.contains(0), g.family != Family::Hook, "{}", g.name);
        }
    }
}

//! The grasp types of the GRASP taxonomy (Feix et al., IEEE THMS 46(1), 2016) that synergrasp
//! models: the 7 types the paper analyses and 9 further ones, 16 in all as in the study.
//!
//! Each type records the taxonomy's properties and the force channels it loads, read from the
//! opposition type and virtual fingers: a palm opposition loads the palm and every phalanx of the
//! fingers of virtual finger 2; a pad opposition loads the distal pads of the thumb and of the
//! fingers of virtual finger 2; a side opposition loads the thumb pad against the radial side of
//! the index.

use crate::channels::ChannelSet;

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

//! The 18 force channels of the glove: one normal-force sensor per hand region, in the order used
//! everywhere (data sets, decoders, touch sensors, tendon actuators). This is the only place that
//! order is written down.

/// Number of force channels.
pub const NUM_CHANNELS: usize = 18;

/// The hand region of a force channel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Region {
    /// Thumb (digit 1).
    Thumb,
    /// Index finger (digit 2).
    Index,
    /// Middle finger (digit 3).
    Middle,
    /// Ring finger (digit 4).
    Ring,
    /// Little finger (digit 5).
    Little,
    /// The palm.
    Palm,
}

/// One force channel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Channel {
    /// Index in the channel order (0..18).
    pub index: usize,
    /// Name, e.g. `index_dp`; the MuJoCo site, sensor and actuator names derive from it.
    pub name: &'static str,
    /// Hand region.
    pub region: Region,
    /// Where on the hand, in words.
    pub description: &'static str,
}

macro_rules! channels {
    ($($idx:literal $name:literal $region:ident $desc:literal;)*) => {
        /// All channels, in order.
        pub const CHANNELS: [Channel; NUM_CHANNELS] = [
            $(Channel { index: $idx, name: $name, region: Region::$region, description: $desc },)*
        ];
    };
}

channels! {
    0 "thumb_dp" Thumb "thumb distal phalanx";
    1 "thumb_pp" Thumb "thumb proximal phalanx";
    2 "index_dp" Index "index distal phalanx";
    3 "index_mp" Index "index middle phalanx";
    4 "index_pp" Index "index proximal phalanx";
    5 "middle_dp" Middle "middle distal phalanx";
    6 "middle_mp" Middle "middle middle phalanx";
    7 "middle_pp" Middle "middle proximal phalanx";
    8 "ring_dp" Ring "ring distal phalanx";
    9 "ring_mp" Ring "ring middle phalanx";
    10 "ring_pp" Ring "ring proximal phalanx";
    11 "little_dp" Little "little distal phalanx";
    12 "little_mp" Little "little middle phalanx";
    13 "little_pp" Little "little proximal phalanx";
    14 "palm_thenar" Palm "proximal radial palm (thumb ball)";
    15 "palm_hypothenar" Palm "proximal ulnar palm";
    16 "palm_distal_radial" Palm "palm under the index and middle knuckles";
    17 "palm_distal_ulnar" Palm "palm under the ring and little knuckles";
}

/// Channel names, in order.
pub fn channel_names() -> [&'static str; NUM_CHANNELS] {
    CHANNELS.map(|c| c.name)
}

/// The index of a channel by name.
pub fn channel_index(name: &str) -> Option<usize> {
    CHANNELS.iter().position(|c| c.name == name)
}

/// A set of channels as a bit mask (bit i = channel i).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct ChannelSet(pub u32);

impl ChannelSet {
    /// No channel.
    pub const EMPTY: ChannelSet = ChannelSet(0);

    /// The set of the named channels; panics on an unknown name (used for static tables only).
    pub const fn from_indices(indices: &[usize]) -> ChannelSet {
        let mut bits = 0u32;
        let mut i = 0;
        while i < indices.len() {
            bits |= 1 << indices[i];
            i += 1;
        }
        ChannelSet(bits)
    }

    /// Whether channel `i` is in the set.
    pub const fn contains(self, i: usize) -> bool {
        self.0 & (1 << i) != 0
    }

    /// Number of channels in the set.
    pub const fn len(self) -> usize {
        self.0.count_ones() as usize
    }

    /// Whether the set is empty.
    pub const fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The channel indices in the set, ascending.
    pub fn iter(self) -> impl Iterator<Item = usize> {
        (0..NUM_CHANNELS).filter(move |&i| self.contains(i))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indices_are_positions_and_names_unique() {
        for (i, c) in CHANNELS.iter().enumerate() {
            assert_eq!(c.index, i);
            assert_eq!(channel_index(c.name), Some(i));
        }
        assert_eq!(channel_index("nope"), None);
    }

    #[test]
    fn channel_set_roundtrip() {
        let s = ChannelSet::from_indices(&[0, 2, 17]);
        assert_eq!(s.iter().collect::<Vec<_>>(), vec![0, 2, 17]);
        assert_eq!(s.len(), 3);
        assert!(!s.contains(1));
    }
}

//! Whether the grasps of a data set make the contacts their types are named for: the required
//! contacts of the GRASP taxonomy ([`GraspType::required_contacts`]) carried at the end of each
//! grasp, how much of the commanded pattern is realised as touch, and how much contact force
//! lands outside every sensor zone.
use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use synergrasp_synergies::taxonomy::{GraspType, grasp_by_feix_id};
use synergrasp_synergies::{Dataset, NUM_CHANNELS, NUM_STEPS};

use crate::static_figures::type_name;

pub use synergrasp_synergies::taxonomy::FINAL_STEPS;

/// A step belongs to the plateau of a grasp when its summed commanded force is at least this
/// share of the grasp's largest.
pub const PLATEAU_SHARE: f64 = 0.9;

/// A channel-step counts as commanded above this force (N) ...
pub const COMMANDED_N: f64 = 1.0;

/// ... and as touching above this one (N).
pub const TOUCH_N: f64 = 0.2;

/// The contact figures of one grasp type.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TypeContacts {
    /// Grasps of the type.
    pub n: usize,
    /// The required contacts, in the taxonomy's order.
    pub required: Vec<String>,
    /// Share of the grasps in which every required contact carries at least
    /// [`CARRIES_FORCE_N`](synergrasp_synergies::taxonomy::CARRIES_FORCE_N) averaged over the last [`FINAL_STEPS`] recorded steps.
    pub all_required_share: f64,
    /// Per required contact, the grasps in which it does not.
    pub missing: BTreeMap<String, usize>,
    /// Of the plateau channel-steps commanded above [`COMMANDED_N`], the share recording above
    /// [`TOUCH_N`] (data sets with `targets`).
    pub commanded_touching_share: Option<f64>,
    /// Share of the final contacts' normal force on no sensor zone (data sets with final
    /// contacts).
    pub outside_zones_share: Option<f64>,
}

/// [`TypeContacts`] of every grasp type and over all grasps.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactsReport {
    /// Grasp types in which at least 90 % of the grasps carry every required contact.
    pub types_at_90pct: usize,
    /// Grasp types in the data set.
    pub types: usize,
    /// Over all grasps: [`TypeContacts::commanded_touching_share`].
    pub commanded_touching_share: Option<f64>,
    /// Over all grasps: [`TypeContacts::outside_zones_share`].
    pub outside_zones_share: Option<f64>,
    /// Per grasp type, by name.
    pub per_type: BTreeMap<String, TypeContacts>,
}

/// Sums for a share: (part, whole).
#[derive(Clone, Copy, Default)]
struct Share(f64, f64);

impl Share {
    fn add(&mut self, o: Share) {
        (self.0, self.1) = (self.0 + o.0, self.1 + o.1);
    }
    fn value(self) -> f64 {
        if self.1 > 0.0 { self.0 / self.1 } else { 0.0 }
    }
}

/// Grasp `i`'s mean force (N) per channel over its last [`FINAL_STEPS`] recorded steps.
fn final_forces(ds: &Dataset, i: usize) -> [f64; NUM_CHANNELS] {
    let mut f = [0.0; NUM_CHANNELS];
    for step in &ds.forces[i][NUM_STEPS - FINAL_STEPS..] {
        for (a, &v) in f.iter_mut().zip(step) {
            *a += v as f64 * ds.max_force_n / FINAL_STEPS as f64;
        }
    }
    f
}

/// (commanded-and-touching, commanded) plateau channel-steps of grasp `i`.
fn commanded_touching(ds: &Dataset, targets: &[synergrasp_synergies::Pattern], i: usize) -> Share {
    let (t, f, scale) = (&targets[i], &ds.forces[i], ds.max_force_n);
    let total = |s: &[f32; NUM_CHANNELS]| s.iter().map(|&v| v as f64).sum::<f64>();
    let peak = t.iter().map(total).fold(0.0, f64::max);
    let mut s = Share::default();
    for (ts, fs) in t.iter().zip(f).filter(|(ts, _)| peak > 0.0 && total(ts) >= PLATEAU_SHARE * peak) {
        for (&tc, &fc) in ts.iter().zip(fs) {
            if tc as f64 * scale > COMMANDED_N {
                s.add(Share(if fc as f64 * scale > TOUCH_N { 1.0 } else { 0.0 }, 1.0));
            }
        }
    }
    s
}

/// (normal force on no zone, all normal force) of grasp `i`'s final contacts.
fn outside_zones(ds: &Dataset, i: usize) -> Option<Share> {
    let (contacts, channels) = (ds.final_contacts.as_ref()?, ds.final_contact_channel.as_ref()?);
    let mut s = Share::default();
    for (c, ch) in contacts[i].iter().zip(&channels[i]) {
        s.add(Share(if ch.is_none() { c.force_n as f64 } else { 0.0 }, c.force_n as f64));
    }
    Some(s)
}

/// [`ContactsReport`] of the data set.
pub fn contacts_report(ds: &Dataset) -> ContactsReport {
    let mut per_type = BTreeMap::new();
    let (mut touching, mut outside) = (Share::default(), Share::default());
    for feix in ds.grasp_types_present() {
        let idx = ds.indices_of_type(feix);
        let Some(g) = grasp_by_feix_id(feix) else { continue };
        let t = type_contacts(ds, g, &idx, &mut touching, &mut outside);
        per_type.insert(type_name(feix), t);
    }
    ContactsReport {
        types_at_90pct: per_type.values().filter(|t| t.all_required_share >= 0.9).count(),
        types: per_type.len(),
        commanded_touching_share: ds.targets.as_ref().map(|_| touching.value()),
        outside_zones_share: ds.final_contacts.as_ref().map(|_| outside.value()),
        per_type,
    }
}

fn type_contacts(ds: &Dataset, g: &GraspType, idx: &[usize], touching_all: &mut Share, outside_all: &mut Share) -> TypeContacts {
    let required = g.required_contacts();
    let mut missing: BTreeMap<String, usize> = required.iter().map(|r| (r.name.to_string(), 0)).collect();
    let (mut complete, mut touching, mut outside) = (0, Share::default(), Share::default());
    for &i in idx {
        let lacking = g.missing_contacts(&final_forces(ds, i));
        complete += usize::from(lacking.is_empty());
        for name in lacking {
            *missing.get_mut(name).expect("a required contact") += 1;
        }
        if let Some(targets) = &ds.targets {
            touching.add(commanded_touching(ds, targets, i));
        }
        if let Some(s) = outside_zones(ds, i) {
            outside.add(s);
        }
    }
    touching_all.add(touching);
    outside_all.add(outside);
    TypeContacts {
        n: idx.len(),
        required: required.iter().map(|r| r.name.to_string()).collect(),
        all_required_share: if idx.is_empty() { 0.0 } else { complete as f64 / idx.len() as f64 },
        missing,
        commanded_touching_share: ds.targets.as_ref().map(|_| touching.value()),
        outside_zones_share: ds.final_contacts.as_ref().map(|_| outside.value()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use synergrasp_synergies::taxonomy::grasp_by_name;

    /// A data set of one tripod grasp holding `final_n` (N) on the channels given, from step 0.
    fn tripod(loaded: &[(usize, f32)]) -> Dataset {
        let mut ds = Dataset::new(10.0);
        let mut p = [[0.0f32; NUM_CHANNELS]; NUM_STEPS];
        for s in p.iter_mut() {
            for &(c, n) in loaded {
                s[c] = n / 10.0;
            }
        }
        ds.forces.push(p);
        ds.grasp_type.push(grasp_by_name("tripod").unwrap().feix_id);
        ds.object_id.push(0);
        ds
    }

    #[test]
    fn a_tripod_without_its_middle_tip_lacks_it_and_commanded_untouched_steps_count() {
        let r = contacts_report(&tripod(&[(0, 2.0), (2, 2.0), (5, 0.3)]));
        let t = &r.per_type["tripod"];
        assert_eq!(t.required, ["thumb tip", "index tip", "middle tip"]);
        assert_eq!((t.all_required_share, t.missing["middle tip"], t.missing["thumb tip"]), (0.0, 1, 0));
        assert_eq!((r.types_at_90pct, r.types), (0, 1));
        assert!(t.commanded_touching_share.is_none() && t.outside_zones_share.is_none());
        // commanded 2 N on all three tips, the middle records 0.3 N (> 0.2 N): all touch
        let mut ds = tripod(&[(0, 2.0), (2, 2.0), (5, 0.3)]);
        let mut target = [[0.0f32; NUM_CHANNELS]; NUM_STEPS];
        for s in target.iter_mut() {
            (s[0], s[2], s[5]) = (0.2, 0.2, 0.2);
        }
        ds.targets = Some(vec![target]);
        assert_eq!(contacts_report(&ds).commanded_touching_share, Some(1.0));
        // with the middle at 0.1 N, a third of the commanded channel-steps do not touch
        ds.forces[0].iter_mut().for_each(|s| s[5] = 0.01);
        let share = contacts_report(&ds).commanded_touching_share.unwrap();
        assert!((share - 2.0 / 3.0).abs() < 1e-12, "{share}");
        // all three carried: complete
        let r = contacts_report(&tripod(&[(0, 2.0), (2, 2.0), (5, 0.6)]));
        assert_eq!((r.per_type["tripod"].all_required_share, r.types_at_90pct), (1.0, 1));
    }
}

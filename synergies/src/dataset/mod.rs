//! The data set format: one `.npz` archive that `numpy.load` reads alone.
//!
//! | array | dtype | shape | meaning |
//! |---|---|---|---|
//! | `forces` | float32 | `[N, 46, 18]` | normal forces, normalised by `max_force_n`, in 0..1; channel order of [`crate::channels`] |
//! | `grasp_type` | int64 | `[N]` | Feix id of the grasp type ([`crate::taxonomy::GRASP_TYPES`]) |
//! | `object_id` | int64 | `[N]` | index into the object list (`synergrasp list objects`), 0..[`NUM_OBJECTS`] |
//! | `max_force_n` | float64 | `[] (0-d)` | the force in newtons that 1.0 stands for (a recording's: the 99th percentile of its grasps' peaks, readings above it saturating at 1) |
//! | `targets` | float32 | `[N, 46, 18]` | optional: the force targets commanded at each step (a demonstrator's, or a glove study's instructed levels), normalised by `max_force_n` like `forces`; finite and >= 0 (they may exceed 1) |
//! | `seed` | int64 | `[N]` | optional: seed (or subject id) of each demonstration |
//! | `duration_s` | float64 | `[N]` | optional: seconds from first contact to stable grasp |
//! | `object_scales` | float64 | `[N, 3]` | optional: the factors on the object's nominal mass, size and friction in each grasp (a simulated demonstration's variation; the mass factor includes the size's cube), finite and > 0 |
//! | `joint_angles` | float32 | `[N, 46, J]` | optional: hand joint angles in radians over the same 46 steps |
//! | `final_contact_count` | int64 | `[N]` | optional, with `final_contacts`: number of valid rows per grasp |
//! | `final_contacts` | float32 | `[N, C, 8]` | optional: the final contact set, rows (px, py, pz, nx, ny, nz, force_n, friction) in the object frame, metres, inward unit normal; rows past the count are zero |
//! | `final_contact_channel` | int64 | `[N, C]` | optional, only with `final_contacts` (same C): the force channel (0..18, order of [`crate::channels`]) whose touch sensor counts each final contact, -1 for a contact outside every sensor zone; rows past the count are -1 when written and ignored on load |
//!
//! `final_contact_channel` may be missing from a file with `final_contacts` (files written before it
//! existed load as before, with [`Dataset::final_contact_channel`] `None`); without `final_contacts`
//! it is an error, since its rows belong to theirs.
//!
//! Arrays with other names are ignored on load (numpy does the same), so a file can carry more.
//! The archive is written uncompressed, like `numpy.savez`, with fixed entry times, so that the same
//! data set gives the same bytes; `numpy.savez_compressed` files (deflate) load as well.
//! Arrays are read in C or Fortran order and either byte order, but with exactly the dtypes above.
//!
//! The npy entries are read and written with the `npyz` crate (without its `npz` feature, which
//! pulls in an old `zip` with C compression libraries); the archive is handled by the `zip` crate
//! with only its pure-Rust deflate.
//!
//! [`Dataset::content_hash`] is the SHA-256 of a canonical byte stream of the arrays (not of the
//! file's bytes, so compression or entry order do not change it): see its docs.

use std::collections::BTreeSet;
use std::fs::File;
use std::io::{BufReader, BufWriter, Write};
use std::path::Path;

use sha2::{Digest, Sha256};

use crate::channels::NUM_CHANNELS;
use crate::error::{Result, SynergiesError};
use crate::taxonomy::{GRASP_TYPES, grasp_by_feix_id};

mod npz;
use npz::{Array, Data, Reader, write_npy};

/// Number of time steps of a grasp pattern (first contact at step 0, stable grasp at step 45).
pub const NUM_STEPS: usize = 46;

/// Number of objects of the study and of the object list (`synergrasp list objects`); `object_id`
/// lies in `0..NUM_OBJECTS`.
pub const NUM_OBJECTS: usize = 14;

/// The largest force of the paper's data set, newtons.
pub const PAPER_MAX_FORCE_N: f64 = 32.4;

/// Columns of one row of `final_contacts`.
pub const CONTACT_COLUMNS: usize = 8;

/// One force frame: 18 normalised forces.
pub type Frame = [f32; NUM_CHANNELS];

/// One grasp: 46 frames.
pub type Pattern = [Frame; NUM_STEPS];

/// The normalised time of step `i` (0 at first contact, 1 at the stable grasp).
pub fn step_time(i: usize) -> f64 {
    i as f64 / (NUM_STEPS - 1) as f64
}

/// One contact of the final contact set, in the object frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Contact {
    /// Contact point, metres.
    pub position: [f32; 3],
    /// Inward unit normal (into the object).
    pub normal: [f32; 3],
    /// Normal force, newtons.
    pub force_n: f32,
    /// Friction coefficient.
    pub friction: f32,
}

/// Hand joint angles over the 46 steps of every grasp.
#[derive(Clone, Debug, PartialEq)]
pub struct JointAngles {
    /// Number of joints J.
    pub num_joints: usize,
    /// Radians, row-major [N, 46, J].
    pub values: Vec<f32>,
}

/// A data set of grasp demonstrations. The optional fields, where present, have one entry per grasp.
#[derive(Clone, Debug, PartialEq)]
pub struct Dataset {
    /// Normalised forces, one pattern per grasp, each value in 0..1.
    pub forces: Vec<Pattern>,
    /// Feix id of each grasp's type.
    pub grasp_type: Vec<u8>,
    /// Object index of each grasp, in `0..NUM_OBJECTS`.
    pub object_id: Vec<usize>,
    /// The force in newtons that 1.0 stands for.
    pub max_force_n: f64,
    /// The force targets commanded at each step, normalised like `forces` (>= 0, may exceed 1).
    pub targets: Option<Vec<Pattern>>,
    /// Seed or subject id of each grasp.
    pub seed: Option<Vec<i64>>,
    /// Seconds from first contact to stable grasp.
    pub duration_s: Option<Vec<f64>>,
    /// Per grasp, the factors on the object's nominal (mass, size, friction).
    pub object_scales: Option<Vec<[f64; 3]>>,
    /// Joint angles over time.
    pub joint_angles: Option<JointAngles>,
    /// Final contact set of each grasp.
    pub final_contacts: Option<Vec<Vec<Contact>>>,
    /// Per grasp and final contact (same lengths as `final_contacts`, which it needs): the force
    /// channel whose touch sensor counts the contact, `None` outside every sensor zone.
    pub final_contact_channel: Option<Vec<Vec<Option<u8>>>>,
}

/// The required arrays.
pub const REQUIRED_ARRAYS: [&str; 4] = ["forces", "grasp_type", "object_id", "max_force_n"];

/// A validation failure: which array, what is wrong.
type Invalid = (String, String);

impl Dataset {
    /// An empty data set with the given max force.
    pub fn new(max_force_n: f64) -> Dataset {
        Dataset {
            forces: Vec::new(),
            grasp_type: Vec::new(),
            object_id: Vec::new(),
            max_force_n,
            targets: None,
            seed: None,
            duration_s: None,
            object_scales: None,
            joint_angles: None,
            final_contacts: None,
            final_contact_channel: None,
        }
    }

    /// Number of grasps N.
    pub fn len(&self) -> usize {
        self.forces.len()
    }

    /// Whether the data set holds no grasp.
    pub fn is_empty(&self) -> bool {
        self.forces.is_empty()
    }

    /// The indices of the grasps of one grasp type (Feix id).
    pub fn indices_of_type(&self, feix_id: u8) -> Vec<usize> {
        (0..self.len()).filter(|&i| self.grasp_type[i] == feix_id).collect()
    }

    /// The Feix ids present, in the order of [`GRASP_TYPES`].
    pub fn grasp_types_present(&self) -> Vec<u8> {
        let present: BTreeSet<u8> = self.grasp_type.iter().copied().collect();
        GRASP_TYPES.iter().map(|g| g.feix_id).filter(|id| present.contains(id)).collect()
    }

    /// All force frames of all grasps (N x 46 frames).
    pub fn frames(&self) -> impl Iterator<Item = &Frame> {
        self.forces.iter().flat_map(|p| p.iter())
    }

    /// Checks every field: lengths, ranges, finiteness, known Feix ids, object ids in range.
    pub fn validate(&self) -> Result<()> {
        self.check().map_err(|(array, message)| SynergiesError::invalid(format!("data set `{array}`"), message))
    }

    fn check(&self) -> std::result::Result<(), Invalid> {
        let n = self.len();
        let err = |a: &str, m: String| Err((a.to_string(), m));
        if !(self.max_force_n.is_finite() && self.max_force_n > 0.0) {
            return err("max_force_n", format!("{} is not a positive finite force in newtons", self.max_force_n));
        }
        for (i, p) in self.forces.iter().enumerate() {
            for (s, f) in p.iter().enumerate() {
                for (c, &v) in f.iter().enumerate() {
                    if !(v.is_finite() && (0.0..=1.0).contains(&v)) {
                        return err(
                            "forces",
                            format!("element [{i}, {s}, {c}] = {v}; forces are normalised by max_force_n and must be finite and in 0..1"),
                        );
                    }
                }
            }
        }
        if self.grasp_type.len() != n {
            return err("grasp_type", format!("{} entries for {n} grasps", self.grasp_type.len()));
        }
        for (i, &g) in self.grasp_type.iter().enumerate() {
            if grasp_by_feix_id(g).is_none() {
                return err("grasp_type", format!("element {i} = {g} is not a Feix id of the taxonomy; valid: {}", valid_feix_ids()));
            }
        }
        if self.object_id.len() != n {
            return err("object_id", format!("{} entries for {n} grasps", self.object_id.len()));
        }
        for (i, &o) in self.object_id.iter().enumerate() {
            if o >= NUM_OBJECTS {
                return err("object_id", format!("element {i} = {o} is out of range; valid: 0..{NUM_OBJECTS} (indices into the object list)"));
            }
        }
        if let Some(t) = &self.targets {
            if t.len() != n {
                return err("targets", format!("{} patterns for {n} grasps", t.len()));
            }
            for (i, p) in t.iter().enumerate() {
                for (s, f) in p.iter().enumerate() {
                    if let Some((c, v)) = f.iter().enumerate().find(|(_, v)| !(v.is_finite() && **v >= 0.0)) {
                        return err("targets", format!("element [{i}, {s}, {c}] = {v}; targets are normalised by max_force_n and must be finite and >= 0"));
                    }
                }
            }
        }
        if let Some(seed) = &self.seed
            && seed.len() != n
        {
            return err("seed", format!("{} entries for {n} grasps", seed.len()));
        }
        if let Some(d) = &self.duration_s {
            if d.len() != n {
                return err("duration_s", format!("{} entries for {n} grasps", d.len()));
            }
            if let Some((i, v)) = d.iter().enumerate().find(|(_, v)| !(v.is_finite() && **v >= 0.0)) {
                return err("duration_s", format!("element {i} = {v}; durations must be finite and >= 0 seconds"));
            }
        }
        if let Some(o) = &self.object_scales {
            if o.len() != n {
                return err("object_scales", format!("{} rows for {n} grasps", o.len()));
            }
            if let Some((i, k, v)) = o.iter().enumerate().flat_map(|(i, r)| r.iter().enumerate().map(move |(k, v)| (i, k, *v))).find(|(_, _, v)| !(v.is_finite() && *v > 0.0)) {
                return err("object_scales", format!("element [{i}, {k}] = {v}; the (mass, size, friction) factors must be finite and > 0"));
            }
        }
        if let Some(j) = &self.joint_angles {
            if j.values.len() != n * NUM_STEPS * j.num_joints {
                return err(
                    "joint_angles",
                    format!("{} values; expected N x 46 x J = {n} x 46 x {} = {}", j.values.len(), j.num_joints, n * NUM_STEPS * j.num_joints),
                );
            }
            if let Some(i) = j.values.iter().position(|v| !v.is_finite()) {
                return err("joint_angles", format!("flat element {i} = {} is not finite", j.values[i]));
            }
        }
        if let Some(cs) = &self.final_contacts {
            if cs.len() != n {
                return err("final_contacts", format!("{} contact sets for {n} grasps", cs.len()));
            }
            for (i, set) in cs.iter().enumerate() {
                for (j, c) in set.iter().enumerate() {
                    let row = contact_row(c);
                    if row.iter().any(|v| !v.is_finite()) || c.force_n < 0.0 || c.friction < 0.0 {
                        return err(
                            "final_contacts",
                            format!("grasp {i}, contact {j} = {row:?}: values must be finite, force_n and friction >= 0"),
                        );
                    }
                }
            }
        }
        if let Some(ch) = &self.final_contact_channel {
            let Some(cs) = &self.final_contacts else {
                return err("final_contact_channel", "present without `final_contacts`: its rows are the channels of those contacts".into());
            };
            if ch.len() != n {
                return err("final_contact_channel", format!("{} channel lists for {n} grasps", ch.len()));
            }
            for (i, (row, set)) in ch.iter().zip(cs).enumerate() {
                if row.len() != set.len() {
                    return err("final_contact_channel", format!("grasp {i}: {} channels for its {} final contacts", row.len(), set.len()));
                }
                if let Some((j, c)) = row.iter().enumerate().find_map(|(j, c)| c.filter(|&c| c as usize >= NUM_CHANNELS).map(|c| (j, c))) {
                    return err("final_contact_channel", format!("element [{i}, {j}] = {c}; valid: -1 (no sensor zone) or a channel 0..{NUM_CHANNELS}"));
                }
            }
        }
        Ok(())
    }

    fn arrays(&self) -> Vec<Array> {
        let n = self.len() as u64;
        let mut out = vec![
            Array {
                name: "forces",
                shape: vec![n, NUM_STEPS as u64, NUM_CHANNELS as u64],
                data: Data::F32(self.frames().flat_map(|f| f.iter().copied()).collect()),
            },
            Array { name: "grasp_type", shape: vec![n], data: Data::I64(self.grasp_type.iter().map(|&g| g as i64).collect()) },
            Array { name: "object_id", shape: vec![n], data: Data::I64(self.object_id.iter().map(|&o| o as i64).collect()) },
            Array { name: "max_force_n", shape: vec![], data: Data::F64(vec![self.max_force_n]) },
        ];
        if let Some(t) = &self.targets {
            out.push(Array {
                name: "targets",
                shape: vec![n, NUM_STEPS as u64, NUM_CHANNELS as u64],
                data: Data::F32(t.iter().flat_map(|p| p.iter().flatten().copied()).collect()),
            });
        }
        if let Some(seed) = &self.seed {
            out.push(Array { name: "seed", shape: vec![n], data: Data::I64(seed.clone()) });
        }
        if let Some(d) = &self.duration_s {
            out.push(Array { name: "duration_s", shape: vec![n], data: Data::F64(d.clone()) });
        }
        if let Some(o) = &self.object_scales {
            out.push(Array { name: "object_scales", shape: vec![n, 3], data: Data::F64(o.iter().flatten().copied().collect()) });
        }
        if let Some(j) = &self.joint_angles {
            out.push(Array {
                name: "joint_angles",
                shape: vec![n, NUM_STEPS as u64, j.num_joints as u64],
                data: Data::F32(j.values.clone()),
            });
        }
        if let Some(cs) = &self.final_contacts {
            let c_max = cs.iter().map(Vec::len).max().unwrap_or(0);
            let mut flat = vec![0.0f32; cs.len() * c_max * CONTACT_COLUMNS];
            for (i, set) in cs.iter().enumerate() {
                for (j, c) in set.iter().enumerate() {
                    let at = (i * c_max + j) * CONTACT_COLUMNS;
                    flat[at..at + CONTACT_COLUMNS].copy_from_slice(&contact_row(c));
                }
            }
            out.push(Array {
                name: "final_contact_count",
                shape: vec![n],
                data: Data::I64(cs.iter().map(|s| s.len() as i64).collect()),
            });
            out.push(Array {
                name: "final_contacts",
                shape: vec![n, c_max as u64, CONTACT_COLUMNS as u64],
                data: Data::F32(flat),
            });
            if let Some(ch) = &self.final_contact_channel {
                let mut flat = vec![-1i64; cs.len() * c_max];
                for (i, row) in ch.iter().enumerate() {
                    for (j, c) in row.iter().enumerate() {
                        flat[i * c_max + j] = c.map_or(-1, |c| c as i64);
                    }
                }
                out.push(Array { name: "final_contact_channel", shape: vec![n, c_max as u64], data: Data::I64(flat) });
            }
        }
        out
    }

    /// SHA-256 of the data set's content, as `sha256:<64 hex digits>`, for model headers.
    ///
    /// The hashed stream is `synergrasp-dataset-v1\0`, then for every array present, in the order of
    /// the table in the module docs: its name, `\0`, its dtype (`<f4`, `<f8`, `<i8`), `\0`, the number
    /// of dimensions and each dimension as u64 little-endian, and its values little-endian in C order.
    /// It depends on the values only, not on compression, entry order or file times.
    pub fn content_hash(&self) -> String {
        let mut h = Sha256::new();
        h.update(b"synergrasp-dataset-v1\0");
        for a in self.arrays() {
            h.update(a.name.as_bytes());
            h.update([0]);
            h.update(a.descr().as_bytes());
            h.update([0]);
            h.update((a.shape.len() as u64).to_le_bytes());
            for d in &a.shape {
                h.update(d.to_le_bytes());
            }
            match &a.data {
                Data::F32(v) => v.iter().for_each(|x| h.update(x.to_le_bytes())),
                Data::F64(v) => v.iter().for_each(|x| h.update(x.to_le_bytes())),
                Data::I64(v) => v.iter().for_each(|x| h.update(x.to_le_bytes())),
            }
        }
        let digest = h.finalize();
        let mut s = String::with_capacity(71);
        s.push_str("sha256:");
        for b in digest {
            s.push_str(&format!("{b:02x}"));
        }
        s
    }

    /// Writes the data set as `.npz` (uncompressed, deterministic bytes). Validates first.
    pub fn save(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        self.check().map_err(|(array, message)| SynergiesError::Array {
            path: path.to_path_buf(),
            array,
            message: format!("refusing to write an invalid data set: {message}"),
        })?;
        let file = File::create(path).map_err(|e| SynergiesError::io(path, e))?;
        let mut zip = zip::ZipWriter::new(BufWriter::new(file));
        let options = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Stored)
            .last_modified_time(zip::DateTime::default())
            .large_file(self.len() * NUM_STEPS * NUM_CHANNELS * 4 > u32::MAX as usize / 2);
        let zerr = |e: zip::result::ZipError| SynergiesError::format(path, format!("cannot write the npz archive: {e}"));
        let ierr = |e: std::io::Error| SynergiesError::io(path, e);
        for a in self.arrays() {
            zip.start_file(format!("{}.npy", a.name), options).map_err(zerr)?;
            match &a.data {
                Data::F32(v) => write_npy(&mut zip, &a.shape, v).map_err(ierr)?,
                Data::F64(v) => write_npy(&mut zip, &a.shape, v).map_err(ierr)?,
                Data::I64(v) => write_npy(&mut zip, &a.shape, v).map_err(ierr)?,
            }
        }
        let mut w = zip.finish().map_err(zerr)?;
        w.flush().map_err(ierr)?;
        Ok(())
    }

    /// Reads and checks a `.npz` data set. Every error names the file, and the array where one is
    /// at fault, with what is wrong and what is valid.
    pub fn load(path: impl AsRef<Path>) -> Result<Dataset> {
        let path = path.as_ref();
        let file = File::open(path).map_err(|e| SynergiesError::io(path, e))?;
        let mut zip = zip::ZipArchive::new(BufReader::new(file)).map_err(|e| {
            SynergiesError::format(path, format!("not a readable npz (zip) archive ({e}); a data set is written by numpy.savez or `Dataset::save`"))
        })?;
        let names: BTreeSet<String> =
            zip.file_names().filter_map(|n| n.ok()).filter_map(|n| n.strip_suffix(".npy").map(str::to_string)).collect();
        let missing: Vec<&str> = REQUIRED_ARRAYS.iter().copied().filter(|a| !names.contains(*a)).collect();
        if !missing.is_empty() {
            return Err(SynergiesError::format(
                path,
                format!(
                    "missing array(s) {}; the file holds [{}]; a data set needs {}",
                    missing.join(", "),
                    names.iter().cloned().collect::<Vec<_>>().join(", "),
                    REQUIRED_ARRAYS.join(", ")
                ),
            ));
        }
        let mut r = Reader { path, zip: &mut zip };

        let (shape, forces) = r.f32("forces", &[None, Some(NUM_STEPS), Some(NUM_CHANNELS)], "(N, 46, 18)")?;
        let n = shape[0];
        let (_, grasp_type) = r.i64("grasp_type", &[Some(n)], "(N,) with N the number of grasps in `forces`")?;
        let (_, object_id) = r.i64("object_id", &[Some(n)], "(N,) with N the number of grasps in `forces`")?;
        let (_, max_force) = r.f64("max_force_n", &[], "() (a 0-d array, e.g. np.float64(32.4))")?;
        let targets = if names.contains("targets") {
            let (_, v) = r.f32("targets", &[Some(n), Some(NUM_STEPS), Some(NUM_CHANNELS)], "(N, 46, 18) with N the number of grasps in `forces`")?;
            Some(to_patterns(&v, n))
        } else {
            None
        };
        let seed = if names.contains("seed") { Some(r.i64("seed", &[Some(n)], "(N,)")?.1) } else { None };
        let duration_s = if names.contains("duration_s") { Some(r.f64("duration_s", &[Some(n)], "(N,)")?.1) } else { None };
        let object_scales = if names.contains("object_scales") {
            Some(r.f64("object_scales", &[Some(n), Some(3)], "(N, 3): mass, size and friction factors")?.1.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect())
        } else {
            None
        };
        let joint_angles = if names.contains("joint_angles") {
            let (s, v) = r.f32("joint_angles", &[Some(n), Some(NUM_STEPS), None], "(N, 46, J)")?;
            Some(JointAngles { num_joints: s[2], values: v })
        } else {
            None
        };
        let final_contacts = match (names.contains("final_contacts"), names.contains("final_contact_count")) {
            (false, false) if names.contains("final_contact_channel") => {
                return Err(r.array_err("final_contact_channel", "present without `final_contacts` and `final_contact_count`: its rows are the channels of those contacts".into()));
            }
            (false, false) => None,
            (true, true) => {
                let (s, rows) = r.f32("final_contacts", &[Some(n), None, Some(CONTACT_COLUMNS)], "(N, C, 8)")?;
                let (_, count) = r.i64("final_contact_count", &[Some(n)], "(N,)")?;
                let c_max = s[1];
                let mut sets = Vec::with_capacity(n);
                for (i, &k) in count.iter().enumerate() {
                    if k < 0 || k as usize > c_max {
                        return Err(r.array_err("final_contact_count", format!("element {i} = {k}; valid: 0..={c_max} (the C of final_contacts)")));
                    }
                    let set: Vec<Contact> = (0..k as usize)
                        .map(|j| {
                            let at = (i * c_max + j) * CONTACT_COLUMNS;
                            let v = &rows[at..at + CONTACT_COLUMNS];
                            Contact {
                                position: [v[0], v[1], v[2]],
                                normal: [v[3], v[4], v[5]],
                                force_n: v[6],
                                friction: v[7],
                            }
                        })
                        .collect();
                    sets.push(set);
                }
                let channels = if names.contains("final_contact_channel") {
                    let (_, ch) = r.i64("final_contact_channel", &[Some(n), Some(c_max)], &format!("(N, C) = ({n}, {c_max}), the N and C of final_contacts"))?;
                    let mut rows = Vec::with_capacity(n);
                    for (i, set) in sets.iter().enumerate() {
                        let mut row = Vec::with_capacity(set.len());
                        for j in 0..set.len() {
                            let c = ch[i * c_max + j];
                            match c {
                                -1 => row.push(None),
                                c if (0..NUM_CHANNELS as i64).contains(&c) => row.push(Some(c as u8)),
                                _ => {
                                    return Err(r.array_err(
                                        "final_contact_channel",
                                        format!("element [{i}, {j}] = {c}; valid: -1 (no sensor zone) or a channel 0..{NUM_CHANNELS}"),
                                    ));
                                }
                            }
                        }
                        rows.push(row);
                    }
                    Some(rows)
                } else {
                    None
                };
                Some((sets, channels))
            }
            (c, _) => {
                let (has, lacks) = if c { ("final_contacts", "final_contact_count") } else { ("final_contact_count", "final_contacts") };
                return Err(r.array_err(lacks, format!("missing: `{has}` is present, and the two come together")));
            }
        };

        // integer ids: range before narrowing
        let mut gt = Vec::with_capacity(n);
        for (i, &g) in grasp_type.iter().enumerate() {
            match u8::try_from(g).ok().filter(|&g| grasp_by_feix_id(g).is_some()) {
                Some(g) => gt.push(g),
                None => {
                    return Err(r.array_err("grasp_type", format!("element {i} = {g} is not a Feix id of the taxonomy; valid: {}", valid_feix_ids())));
                }
            }
        }
        let mut oid = Vec::with_capacity(n);
        for (i, &o) in object_id.iter().enumerate() {
            if !(0..NUM_OBJECTS as i64).contains(&o) {
                return Err(r.array_err("object_id", format!("element {i} = {o} is out of range; valid: 0..{NUM_OBJECTS} (indices into the object list)")));
            }
            oid.push(o as usize);
        }
        let patterns = to_patterns(&forces, n);
        let (final_contacts, final_contact_channel) = match final_contacts {
            Some((s, c)) => (Some(s), c),
            None => (None, None),
        };
        let ds = Dataset {
            forces: patterns,
            grasp_type: gt,
            object_id: oid,
            max_force_n: max_force[0],
            targets,
            seed,
            duration_s,
            object_scales,
            joint_angles,
            final_contacts,
            final_contact_channel,
        };
        ds.check().map_err(|(array, message)| r.array_err(&array, message))?;
        Ok(ds)
    }
}

/// Row-major [n, 46, 18] values as patterns.
fn to_patterns(flat: &[f32], n: usize) -> Vec<Pattern> {
    let mut patterns = vec![[[0.0f32; NUM_CHANNELS]; NUM_STEPS]; n];
    for (i, p) in patterns.iter_mut().enumerate() {
        for (s, f) in p.iter_mut().enumerate() {
            let at = (i * NUM_STEPS + s) * NUM_CHANNELS;
            f.copy_from_slice(&flat[at..at + NUM_CHANNELS]);
        }
    }
    patterns
}

fn contact_row(c: &Contact) -> [f32; CONTACT_COLUMNS] {
    [c.position[0], c.position[1], c.position[2], c.normal[0], c.normal[1], c.normal[2], c.force_n, c.friction]
}

fn valid_feix_ids() -> String {
    GRASP_TYPES.iter().map(|g| format!("{} ({})", g.feix_id, g.name)).collect::<Vec<_>>().join(", ")
}

//! Importer for raw recordings: CSV files of any length and sampling rate to a [`Dataset`].
//!
//! **File.** One grasp per file; one row per sample: the time in seconds, then the 18 forces in
//! newtons. Commas separate fields; blank lines and lines starting with `#` are skipped. An optional
//! header row (any non-numeric first field) names the columns: if it names all 18 channels of
//! [`crate::channels`], columns are taken by name (the time column is `time`, `t` or `time_s`, else
//! the first); otherwise by position. Times must increase strictly. The grasp type (Feix id) and
//! the object are given per file ([`RawGrasp`]).
//!
//! **Rules** (parameters of [`ImportConfig`]), on the total force F(t) = sum of the 18 channels,
//! after negative readings are set to 0:
//! - *first contact* t0: the first sample where F > `contact_threshold_n`;
//! - *plateau* P: the mean of F over the samples of the last `plateau_window_s` of the recording;
//! - *stable grasp* t1: the first sample time after t0 from which F stays within
//!   P (1 ± `stable_tolerance`) for `stable_window_s` (all samples in [t1, t1 + window] in the
//!   band, and t1 + window within the recording); if there is none, the end of the recording;
//! - the grasp [t0, t1] is resampled to 46 equally spaced times by linear interpolation of each
//!   channel, and divided by the data set's `max_force_n` (given, or the largest resampled force of
//!   all files imported together).
//!
//! **Folder.** A recording folder ([`import_folder`]) holds the CSV files and `manifest.csv`: a
//! header row `file,grasp_type,object`, then one row per grasp: the CSV's name relative to the
//! folder, the grasp type (a name of `synergrasp list grasps` or its Feix id) and the object (a
//! name of `synergrasp list objects` or its index). [`write_folder`] writes a data set's grasps in
//! this format (the sample in `docs/glove-sample/` was made so from simulated grasps).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::channels::{CHANNELS, NUM_CHANNELS, channel_index};
use crate::dataset::{Dataset, NUM_OBJECTS, NUM_STEPS};
use crate::error::{Result, SynergiesError};
use crate::taxonomy::{grasp_by_feix_id, grasp_by_name};

/// The rules for cutting a recording; see the module docs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ImportConfig {
    /// First contact: total force above this, newtons. Default 0.2 (above the 0.05-0.4 N chatter of
    /// a touch sensor only when summed over few channels; raise it for noisy gloves).
    pub contact_threshold_n: f64,
    /// Half-width of the stability band, as a fraction of the plateau. Default 0.05 (±5 %).
    pub stable_tolerance: f64,
    /// How long the total force must stay in the band, seconds. Default 0.2.
    pub stable_window_s: f64,
    /// The plateau is the mean total force over this last part of the recording, seconds.
    /// Default 0.2 (at least one sample is used).
    pub plateau_window_s: f64,
}

impl Default for ImportConfig {
    fn default() -> Self {
        ImportConfig { contact_threshold_n: 0.2, stable_tolerance: 0.05, stable_window_s: 0.2, plateau_window_s: 0.2 }
    }
}

/// A raw recording.
#[derive(Clone, Debug, PartialEq)]
pub struct Recording {
    /// Where it was read from (for messages).
    pub path: PathBuf,
    /// Sample times, seconds, strictly increasing.
    pub time_s: Vec<f64>,
    /// Forces per sample, newtons, channel order of [`crate::channels`].
    pub forces_n: Vec<[f64; NUM_CHANNELS]>,
}

/// A recording cut and resampled, in newtons.
#[derive(Clone, Debug, PartialEq)]
pub struct Cut {
    /// First contact, seconds.
    pub t_contact_s: f64,
    /// Stable grasp, seconds.
    pub t_stable_s: f64,
    /// The plateau P of the total force, newtons.
    pub plateau_n: f64,
    /// The 46 resampled frames, newtons.
    pub pattern_n: [[f64; NUM_CHANNELS]; NUM_STEPS],
}

/// One file to import and what it shows.
#[derive(Clone, Debug, PartialEq)]
pub struct RawGrasp {
    /// The CSV file.
    pub path: PathBuf,
    /// Feix id of the grasp type.
    pub feix_id: u8,
    /// Object index, 0..[`NUM_OBJECTS`].
    pub object_id: usize,
}

fn rec_err(path: &Path, line: Option<usize>, message: String) -> SynergiesError {
    SynergiesError::Recording { path: path.to_path_buf(), line, message }
}

/// Reads a CSV recording.
pub fn read_csv(path: impl AsRef<Path>) -> Result<Recording> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| SynergiesError::io(path, e))?;
    parse_csv(path, &text)
}

/// Parses CSV text (`path` names it in messages).
pub fn parse_csv(path: &Path, text: &str) -> Result<Recording> {
    let mut columns: Option<(usize, [usize; NUM_CHANNELS])> = None;
    let mut width = 1 + NUM_CHANNELS;
    let mut time_s = Vec::new();
    let mut forces_n = Vec::new();
    let mut first = true;
    for (ln, line) in text.lines().enumerate() {
        let ln = ln + 1;
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if first {
            first = false;
            if fields[0].parse::<f64>().is_err() {
                width = fields.len();
                let named: Vec<Option<usize>> = (0..NUM_CHANNELS)
                    .map(|c| fields.iter().position(|f| channel_index(f) == Some(c)))
                    .collect();
                if named.iter().all(Option::is_some) {
                    let t = fields.iter().position(|f| matches!(*f, "time" | "t" | "time_s")).unwrap_or(0);
                    columns = Some((t, std::array::from_fn(|c| named[c].unwrap_or(0))));
                } else if width != 1 + NUM_CHANNELS {
                    return Err(rec_err(path, Some(ln), format!("header with {width} columns; expected time and 18 forces, or columns named after the channels")));
                }
                continue;
            }
        }
        if fields.len() != width {
            return Err(rec_err(path, Some(ln), format!("{} fields; expected {width} (time in s, then 18 forces in N)", fields.len())));
        }
        let mut vals = Vec::with_capacity(width);
        for (i, f) in fields.iter().enumerate() {
            match f.parse::<f64>() {
                Ok(v) if v.is_finite() => vals.push(v),
                _ => return Err(rec_err(path, Some(ln), format!("field {} = `{f}` is not a finite number", i + 1))),
            }
        }
        let (tcol, cols) = columns.unwrap_or((0, std::array::from_fn(|c| c + 1)));
        let t = vals[tcol];
        if let Some(&prev) = time_s.last()
            && t <= prev
        {
            return Err(rec_err(path, Some(ln), format!("time {t} s does not increase (previous {prev} s)")));
        }
        time_s.push(t);
        forces_n.push(std::array::from_fn(|c| vals[cols[c]]));
    }
    if time_s.len() < 2 {
        return Err(rec_err(path, None, format!("{} sample(s); a recording needs at least 2", time_s.len())));
    }
    Ok(Recording { path: path.to_path_buf(), time_s, forces_n })
}

/// Cuts a recording from first contact to stable grasp and resamples it to 46 steps (newtons).
pub fn cut(rec: &Recording, cfg: &ImportConfig) -> Result<Cut> {
    let path = &rec.path;
    let n = rec.time_s.len();
    if n < 2 || rec.forces_n.len() != n {
        return Err(rec_err(path, None, format!("{n} times and {} force rows", rec.forces_n.len())));
    }
    let forces: Vec<[f64; NUM_CHANNELS]> = rec.forces_n.iter().map(|f| f.map(|v| v.max(0.0))).collect();
    let total: Vec<f64> = forces.iter().map(|f| f.iter().sum()).collect();
    let t = &rec.time_s;
    let t_end = t[n - 1];

    let i0 = total.iter().position(|&f| f > cfg.contact_threshold_n).ok_or_else(|| {
        rec_err(path, None, format!("the total force never exceeds the contact threshold {} N (its maximum is {:.3} N)", cfg.contact_threshold_n, total.iter().copied().fold(0.0, f64::max)))
    })?;
    if i0 == n - 1 {
        return Err(rec_err(path, None, "first contact is the last sample: no grasp to cut".into()));
    }

    let plateau_from = (0..n).find(|&i| t[i] >= t_end - cfg.plateau_window_s).unwrap_or(n - 1).min(n - 1);
    let plateau = total[plateau_from..].iter().sum::<f64>() / (n - plateau_from) as f64;
    let band = cfg.stable_tolerance * plateau;
    // next_bad[i]: the first index >= i out of the band (n if none)
    let mut next_bad = vec![n; n + 1];
    for i in (0..n).rev() {
        next_bad[i] = if (total[i] - plateau).abs() > band { i } else { next_bad[i + 1] };
    }
    // rounding slack for sample times that land on the window's end
    let slack = 1e-9 * (t_end - t[0]).abs().max(1e-12);
    let mut i1 = n - 1;
    let mut j_end = i0 + 1;
    for i in i0 + 1..n {
        if t[i] + cfg.stable_window_s > t_end + slack {
            break;
        }
        j_end = j_end.max(i);
        while j_end + 1 < n && t[j_end + 1] <= t[i] + cfg.stable_window_s + slack {
            j_end += 1;
        }
        if next_bad[i] > j_end {
            i1 = i;
            break;
        }
    }
    let (t0, t1) = (t[i0], t[i1]);

    let mut pattern_n = [[0.0; NUM_CHANNELS]; NUM_STEPS];
    let mut j = i0;
    for (k, frame) in pattern_n.iter_mut().enumerate() {
        let tk = if k == NUM_STEPS - 1 { t1 } else { t0 + (t1 - t0) * k as f64 / (NUM_STEPS - 1) as f64 };
        while j + 1 < i1 && t[j + 1] <= tk {
            j += 1;
        }
        let (ta, tb) = (t[j], t[j + 1]);
        let a = ((tk - ta) / (tb - ta)).clamp(0.0, 1.0);
        for c in 0..NUM_CHANNELS {
            frame[c] = forces[j][c] + a * (forces[j + 1][c] - forces[j][c]);
        }
    }
    Ok(Cut { t_contact_s: t0, t_stable_s: t1, plateau_n: plateau, pattern_n })
}

/// Imports recordings into a data set: reads, cuts, resamples and normalises each file by
/// `max_force_n` (None: the largest resampled force over all files). Fills `duration_s`.
pub fn import_files(files: &[RawGrasp], cfg: &ImportConfig, max_force_n: Option<f64>) -> Result<Dataset> {
    let mut cuts = Vec::with_capacity(files.len());
    for f in files {
        if grasp_by_feix_id(f.feix_id).is_none() {
            return Err(rec_err(&f.path, None, format!("grasp type {} is not a Feix id of the taxonomy", f.feix_id)));
        }
        if f.object_id >= NUM_OBJECTS {
            return Err(rec_err(&f.path, None, format!("object {} is out of range 0..{NUM_OBJECTS}", f.object_id)));
        }
        cuts.push(cut(&read_csv(&f.path)?, cfg)?);
    }
    let largest = cuts.iter().flat_map(|c| c.pattern_n.iter().flatten()).copied().fold(0.0, f64::max);
    let max = match max_force_n {
        Some(m) if m.is_finite() && m > 0.0 => m,
        Some(m) => return Err(SynergiesError::invalid("max_force_n", format!("{m}; must be a positive force in newtons"))),
        None if largest > 0.0 => largest,
        None => return Err(SynergiesError::invalid("max_force_n", "no file holds a positive force to normalise by")),
    };
    let mut ds = Dataset::new(max);
    let mut durations = Vec::with_capacity(files.len());
    for (f, c) in files.iter().zip(&cuts) {
        let peak = c.pattern_n.iter().flatten().copied().fold(0.0, f64::max);
        if peak > max {
            return Err(rec_err(&f.path, None, format!("a force of {peak:.3} N exceeds max_force_n = {max} N; give a larger max force")));
        }
        ds.forces.push(c.pattern_n.map(|fr| fr.map(|v| ((v / max) as f32).clamp(0.0, 1.0))));
        ds.grasp_type.push(f.feix_id);
        ds.object_id.push(f.object_id);
        durations.push(c.t_stable_s - c.t_contact_s);
    }
    ds.duration_s = Some(durations);
    Ok(ds)
}

/// The name of a recording folder's manifest.
pub const MANIFEST: &str = "manifest.csv";

/// Reads `dir`'s manifest ([`MANIFEST`], see the module docs). `object_index` resolves an object
/// name to its index (a number is taken as the index).
pub fn read_manifest(dir: &Path, object_index: &dyn Fn(&str) -> Option<usize>) -> Result<Vec<RawGrasp>> {
    let path = dir.join(MANIFEST);
    let text = std::fs::read_to_string(&path).map_err(|e| SynergiesError::io(&path, e))?;
    let mut grasps = Vec::new();
    let mut header = true;
    for (ln, line) in text.lines().enumerate() {
        let (ln, line) = (ln + 1, line.trim());
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if header {
            header = false;
            if fields != ["file", "grasp_type", "object"] {
                return Err(rec_err(&path, Some(ln), format!("header `{line}`; expected `file,grasp_type,object`")));
            }
            continue;
        }
        let [file, grasp, object] = fields[..] else {
            return Err(rec_err(&path, Some(ln), format!("{} fields; expected file,grasp_type,object", fields.len())));
        };
        let feix_id = match grasp.parse::<u8>() {
            Ok(id) => id,
            Err(_) => grasp_by_name(grasp).map(|g| g.feix_id).ok_or_else(|| rec_err(&path, Some(ln), format!("unknown grasp type `{grasp}` (a name of `synergrasp list grasps` or a Feix id)")))?,
        };
        let object_id = match object.parse::<usize>() {
            Ok(i) => i,
            Err(_) => object_index(object).ok_or_else(|| rec_err(&path, Some(ln), format!("unknown object `{object}` (a name of `synergrasp list objects` or an index)")))?,
        };
        grasps.push(RawGrasp { path: dir.join(file), feix_id, object_id });
    }
    if grasps.is_empty() {
        return Err(rec_err(&path, None, "no grasp listed".into()));
    }
    Ok(grasps)
}

/// Imports the grasps of a recording folder (its manifest, then [`import_files`]).
pub fn import_folder(dir: &Path, cfg: &ImportConfig, max_force_n: Option<f64>, object_index: &dyn Fn(&str) -> Option<usize>) -> Result<Dataset> {
    import_files(&read_manifest(dir, object_index)?, cfg, max_force_n)
}

/// Writes a recording as CSV in the importer's format: a header `time_s,<the 18 channel names>`,
/// then one row per sample (times in s, forces in N; shortest round-trip decimals).
pub fn write_csv(path: &Path, time_s: &[f64], forces_n: &[[f64; NUM_CHANNELS]]) -> Result<()> {
    use std::fmt::Write as _;
    let mut text = String::from("time_s");
    for c in &CHANNELS {
        text.push(',');
        text.push_str(c.name);
    }
    text.push('\n');
    for (t, f) in time_s.iter().zip(forces_n) {
        write!(text, "{t}").expect("to a String");
        for v in f {
            write!(text, ",{v}").expect("to a String");
        }
        text.push('\n');
    }
    std::fs::write(path, text).map_err(|e| SynergiesError::io(path, e))
}

/// Forces written by [`write_folder`] are rounded to this (N): 0.1 mN, finer than a glove resolves.
pub const WRITE_FORCE_RESOLUTION_N: f64 = 1e-4;
/// Times written by [`write_folder`] are rounded to this (s).
pub const WRITE_TIME_RESOLUTION_S: f64 = 1e-6;

/// Writes grasps `indices` of `ds` as a recording folder into `dir` (created; files of the same
/// names are replaced): `grasp_<i>.csv` with the grasp's 46 frames in newtons, sample k at
/// k / 45 of its `duration_s` (1 s where the data set has none), rounded to
/// [`WRITE_FORCE_RESOLUTION_N`] and [`WRITE_TIME_RESOLUTION_S`], and the manifest naming each
/// object by `object_name`.
pub fn write_folder(ds: &Dataset, indices: &[usize], dir: &Path, object_name: &dyn Fn(usize) -> String) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| SynergiesError::io(dir, e))?;
    let mut manifest = String::from("file,grasp_type,object\n");
    for &i in indices {
        let pattern = ds.forces.get(i).ok_or_else(|| SynergiesError::invalid("indices", format!("grasp {i} is out of range 0..{}", ds.len())))?;
        let duration = ds.duration_s.as_ref().map_or(1.0, |d| d[i]);
        // dividing by a power of ten gives the double nearest the decimal, which prints short
        let round = |v: f64, step: f64| (v / step).round() / (1.0 / step).round();
        let time_s: Vec<f64> = (0..NUM_STEPS).map(|k| round(duration * k as f64 / (NUM_STEPS - 1) as f64, WRITE_TIME_RESOLUTION_S)).collect();
        let forces_n: Vec<[f64; NUM_CHANNELS]> = pattern.iter().map(|fr| fr.map(|v| round(v as f64 * ds.max_force_n, WRITE_FORCE_RESOLUTION_N))).collect();
        let file = format!("grasp_{i}.csv");
        write_csv(&dir.join(&file), &time_s, &forces_n)?;
        let grasp = grasp_by_feix_id(ds.grasp_type[i]).map_or_else(|| ds.grasp_type[i].to_string(), |g| g.name.to_string());
        manifest.push_str(&format!("{file},{grasp},{}\n", object_name(ds.object_id[i])));
    }
    let path = dir.join(MANIFEST);
    std::fs::write(&path, manifest).map_err(|e| SynergiesError::io(&path, e))
}

//! The importer on synthetic recordings with known first contact, stable time and values.

#![allow(clippy::needless_range_loop, reason = "index loops mirror the subscripts of the maths")]

mod common;

use common::temp_path;
use synergrasp_synergies::NUM_CHANNELS;
use synergrasp_synergies::channels::channel_names;
use synergrasp_synergies::import::{ImportConfig, MANIFEST, RawGrasp, cut, import_files, import_folder, parse_csv, read_csv, read_manifest, write_folder, WRITE_FORCE_RESOLUTION_N};

/// Channel shares of the total force (sum 1).
fn shares() -> [f64; NUM_CHANNELS] {
    let raw: [f64; NUM_CHANNELS] = std::array::from_fn(|c| 1.0 + (c % 4) as f64);
    let s: f64 = raw.iter().sum();
    raw.map(|v| v / s)
}

/// CSV text of `total(t)` split by the shares, at the given times.
fn csv(times: &[f64], total: impl Fn(f64) -> f64) -> String {
    let sh = shares();
    let mut s = String::from("# synthetic\n");
    for &t in times {
        s.push_str(&format!("{t:.17e}"));
        for c in 0..NUM_CHANNELS {
            s.push_str(&format!(",{:.17e}", total(t) * sh[c]));
        }
        s.push('\n');
    }
    s
}

fn uniform(rate_hz: f64, end_s: f64) -> Vec<f64> {
    (0..=(end_s * rate_hz).round() as usize).map(|i| i as f64 / rate_hz).collect()
}

/// 0 until 0.5 s, a linear rise to 10 N at 1.5 s, then flat.
fn ramp(t: f64) -> f64 {
    10.0 * ((t - 0.5) / 1.0).clamp(0.0, 1.0)
}

#[test]
fn ramp_at_100_hz_gives_the_known_cut_and_exact_values() {
    let times = uniform(100.0, 3.0);
    let rec = parse_csv("ramp.csv".as_ref(), &csv(&times, ramp)).unwrap();
    let c = cut(&rec, &ImportConfig::default()).unwrap();
    // first contact: total > 0.2 N, i.e. t > 0.52 s: the first sample after 0.52 is 0.53 s
    // (0.52 itself gives 0.2 N up to rounding, so it may count either way)
    assert!(c.t_contact_s > 0.515 && c.t_contact_s < 0.535, "{}", c.t_contact_s);
    assert!((c.plateau_n - 10.0).abs() < 1e-12);
    // stable: within 5 % of 10 N from 9.5 N on, i.e. t >= 1.45 s
    assert!((c.t_stable_s - 1.45).abs() < 0.0051, "{}", c.t_stable_s);
    // the signal is linear between samples, so linear interpolation is exact
    let sh = shares();
    for (k, f) in c.pattern_n.iter().enumerate() {
        let tk = c.t_contact_s + (c.t_stable_s - c.t_contact_s) * k as f64 / 45.0;
        for ch in 0..NUM_CHANNELS {
            assert!((f[ch] - ramp(tk) * sh[ch]).abs() < 1e-9, "step {k} ch {ch}");
        }
    }
}

#[test]
fn any_sampling_rate_gives_the_same_cut_within_one_sample() {
    let cfg = ImportConfig::default();
    for rate in [37.0, 250.0, 1000.0] {
        // jittered, non-uniform times
        let times: Vec<f64> = uniform(rate, 3.0).iter().enumerate().map(|(i, t)| t + if i % 2 == 1 { 0.3 / rate } else { 0.0 }).collect();
        let rec = parse_csv("r.csv".as_ref(), &csv(&times, ramp)).unwrap();
        let c = cut(&rec, &cfg).unwrap();
        let dt = 1.3 / rate;
        assert!(c.t_contact_s >= 0.52 - 1e-9 && c.t_contact_s <= 0.52 + dt, "{rate}: {}", c.t_contact_s);
        assert!(c.t_stable_s >= 1.45 - 1e-9 && c.t_stable_s <= 1.45 + dt, "{rate}: {}", c.t_stable_s);
        // interior values: exact except next to the kink at 0.5 s (before the cut) and 1.5 s (after it)
        let sh = shares();
        for (k, f) in c.pattern_n.iter().enumerate() {
            let tk = c.t_contact_s + (c.t_stable_s - c.t_contact_s) * k as f64 / 45.0;
            assert!((f[0] - ramp(tk) * sh[0]).abs() < 1e-9, "{rate}: step {k}");
        }
    }
}

#[test]
fn overshoot_settles_when_the_known_decay_enters_the_band() {
    // rise to 13 N by 1 s, then decay to 10 N: 10 (1 + 0.3 exp(-(t-1)/0.2)); within 5 % when
    // 0.3 exp(-(t-1)/0.2) <= 0.05, i.e. t >= 1 + 0.2 ln 6 = 1.3584 s
    let f = |t: f64| if t < 0.5 { 0.0 } else if t < 1.0 { 26.0 * (t - 0.5) } else { 10.0 * (1.0 + 0.3 * (-(t - 1.0) / 0.2).exp()) };
    let times = uniform(1000.0, 4.0);
    let c = cut(&parse_csv("o.csv".as_ref(), &csv(&times, f)).unwrap(), &ImportConfig::default()).unwrap();
    let want = 1.0 + 0.2 * 6f64.ln();
    // the plateau is the mean of the last 0.2 s: 10 N up to 0.3 exp(-14) * 10
    assert!((c.plateau_n - 10.0).abs() < 1e-4);
    assert!((c.t_stable_s - want).abs() <= 0.0011, "{} vs {want}", c.t_stable_s);
}

#[test]
fn a_dip_shorter_than_the_window_delays_stability_until_after_it() {
    // the ramp is in the band from 1.45 s; a dip to 8 N from 1.60 to 1.62 s; window 0.2 s:
    // the first time with 0.2 s of band ahead is the first sample after the dip
    let f = |t: f64| if (1.60..=1.62).contains(&t) { 8.0 } else { ramp(t) };
    let times = uniform(100.0, 3.0);
    let c = cut(&parse_csv("d.csv".as_ref(), &csv(&times, f)).unwrap(), &ImportConfig::default()).unwrap();
    assert!((c.t_stable_s - 1.63).abs() < 1e-6, "{}", c.t_stable_s);
    // a shorter window that fits between 1.45 and the dip
    let cfg = ImportConfig { stable_window_s: 0.1, ..ImportConfig::default() };
    let c = cut(&parse_csv("d.csv".as_ref(), &csv(&times, f)).unwrap(), &cfg).unwrap();
    assert!((c.t_stable_s - 1.45).abs() < 0.0051, "{}", c.t_stable_s);
}

#[test]
fn never_stable_ends_at_the_end_of_the_recording() {
    // oscillates by ±20 % to the end
    let f = |t: f64| if t < 0.5 { 0.0 } else { 10.0 * (1.0 + 0.2 * (20.0 * t).sin()) };
    let times = uniform(200.0, 2.0);
    let c = cut(&parse_csv("n.csv".as_ref(), &csv(&times, f)).unwrap(), &ImportConfig::default()).unwrap();
    assert_eq!(c.t_stable_s, *times.last().unwrap());
}

#[test]
fn files_import_normalised_with_header_by_name_and_durations() {
    let times = uniform(100.0, 3.0);
    let a = temp_path("a.csv");
    std::fs::write(&a, csv(&times, ramp)).unwrap();
    // the same signal at twice the force, columns shuffled under a header
    let b = temp_path("b.csv");
    let sh = shares();
    let names = channel_names();
    let order: Vec<usize> = (0..NUM_CHANNELS).rev().collect();
    let mut text = String::from("time");
    for &c in &order {
        text.push(',');
        text.push_str(names[c]);
    }
    text.push('\n');
    for &t in &times {
        text.push_str(&format!("{t}"));
        for &c in &order {
            text.push_str(&format!(",{:.17e}", 2.0 * ramp(t) * sh[c]));
        }
        text.push('\n');
    }
    std::fs::write(&b, text).unwrap();
    assert_eq!(read_csv(&b).unwrap().forces_n[200].map(|v| v / 2.0), read_csv(&a).unwrap().forces_n[200]);

    let files = [RawGrasp { path: a.clone(), feix_id: 9, object_id: 3 }, RawGrasp { path: b.clone(), feix_id: 2, object_id: 13 }];
    let ds = import_files(&files, &ImportConfig::default(), None).unwrap();
    // max force: the largest resampled value: channel 3 (share 4/43) of file b at its stable time
    let tb = cut(&read_csv(&b).unwrap(), &ImportConfig::default()).unwrap().t_stable_s;
    let largest = 2.0 * ramp(tb) * sh[3];
    assert!((ds.max_force_n - largest).abs() < 1e-9 * largest, "{}", ds.max_force_n);
    assert_eq!(ds.grasp_type, vec![9, 2]);
    assert_eq!(ds.object_id, vec![3, 13]);
    let d = ds.duration_s.as_ref().unwrap();
    // b crosses 0.2 N earlier (twice the force), both stable at 1.45 s
    assert!(d[1] > d[0]);
    assert_eq!(ds.forces[1][45][3], 1.0);
    ds.validate().unwrap();
    // a given max force: values scale, a too small one is an error naming the file
    let ds20 = import_files(&files, &ImportConfig::default(), Some(32.4)).unwrap();
    let ta = cut(&read_csv(&a).unwrap(), &ImportConfig::default()).unwrap().t_stable_s;
    assert!((ds20.forces[0][45][0] as f64 - ramp(ta) * sh[0] / 32.4).abs() < 1e-6);
    let e = import_files(&files, &ImportConfig::default(), Some(0.5)).unwrap_err().to_string();
    assert!(e.contains(a.to_str().unwrap()) && e.contains("exceeds"), "{e}");
}

#[test]
fn bad_recordings_are_errors_with_file_and_line() {
    let cfg = ImportConfig::default();
    let zero = parse_csv("z.csv".as_ref(), &csv(&uniform(10.0, 1.0), |_| 0.1)).unwrap();
    let e = cut(&zero, &cfg).unwrap_err().to_string();
    assert!(e.contains("z.csv") && e.contains("never exceeds"), "{e}");
    let row = |t: f64| format!("{t}{}\n", ",1".repeat(NUM_CHANNELS));
    let e = parse_csv("t.csv".as_ref(), &format!("{}{}{}", row(0.0), row(0.1), row(0.1))).unwrap_err().to_string();
    assert!(e.contains("t.csv: line 3") && e.contains("does not increase"), "{e}");
    let e = parse_csv("w.csv".as_ref(), &format!("{}0.1,1,2\n", row(0.0))).unwrap_err().to_string();
    assert!(e.contains("w.csv: line 2") && e.contains("3 fields"), "{e}");
    let e = parse_csv("x.csv".as_ref(), &format!("{}{}", row(0.0), row(0.1).replace(",1,", ",abc,"))).unwrap_err().to_string();
    assert!(e.contains("line 2") && e.contains("`abc`"), "{e}");
    let missing = temp_path("missing.csv");
    let e = import_files(&[RawGrasp { path: missing.clone(), feix_id: 9, object_id: 0 }], &cfg, None).unwrap_err().to_string();
    assert!(e.contains(missing.to_str().unwrap()), "{e}");
    let e = import_files(&[RawGrasp { path: missing.clone(), feix_id: 99, object_id: 0 }], &cfg, None).unwrap_err().to_string();
    assert!(e.contains("99"), "{e}");
}

/// A data set written as a recording folder reads back to the written resolution (0.1 mN),
/// and its manifest names each grasp's type and object.
#[test]
fn a_folder_written_from_a_data_set_reads_back_to_its_resolution_and_imports() {
    let mut ds = synergrasp_synergies::Dataset::new(40.0);
    for (g, feix) in [(0usize, 9u8), (1, 2)] {
        let mut p = [[0.0f32; NUM_CHANNELS]; 46];
        for (k, fr) in p.iter_mut().enumerate() {
            for (c, v) in fr.iter_mut().enumerate() {
                *v = (ramp(k as f64 / 45.0) * (1.0 + c as f64) / 60.0) as f32 * (1.0 + g as f32) / 4.0;
            }
        }
        ds.forces.push(p);
        ds.grasp_type.push(feix);
        ds.object_id.push(3 + g);
    }
    ds.duration_s = Some(vec![0.9, 1.8]);
    let dir = temp_path("folder");
    let names = ["marker", "card", "can", "mug", "apple"];
    write_folder(&ds, &[0, 1], &dir, &|i| names[i].to_string()).unwrap();
    let manifest = std::fs::read_to_string(dir.join(MANIFEST)).unwrap();
    assert_eq!(manifest, "file,grasp_type,object\ngrasp_0.csv,palmar_pinch,mug\ngrasp_1.csv,small_diameter,apple\n");
    let rec = read_csv(dir.join("grasp_1.csv")).unwrap();
    assert_eq!(rec.time_s.len(), 46);
    assert_eq!(rec.time_s[45], 1.8);
    for k in 0..46 {
        for c in 0..NUM_CHANNELS {
            let written = ds.forces[1][k][c] as f64 * 40.0;
            assert!((rec.forces_n[k][c] - written).abs() <= WRITE_FORCE_RESOLUTION_N / 2.0 + 1e-12, "sample {k}, channel {c}: {} vs {written}", rec.forces_n[k][c]);
        }
    }
    let index = |name: &str| names.iter().position(|n| *n == name);
    let grasps = read_manifest(&dir, &index).unwrap();
    assert_eq!(grasps.iter().map(|g| (g.feix_id, g.object_id)).collect::<Vec<_>>(), [(9, 3), (2, 4)]);
    let imported = import_folder(&dir, &ImportConfig::default(), Some(40.0), &index).unwrap();
    assert_eq!((imported.len(), imported.grasp_type.clone(), imported.object_id.clone()), (2, vec![9, 2], vec![3, 4]));
}

#[test]
fn bad_manifests_are_errors_with_file_line_and_what_is_valid() {
    let index = |name: &str| (name == "can").then_some(2);
    let write = |text: &str| {
        let dir = temp_path("manifest");
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join(MANIFEST), text).unwrap();
        dir
    };
    for (text, wanted) in [
        ("file,type,object\n", "line 1: header"),
        ("file,grasp_type,object\na.csv,tripod\n", "line 2: 2 fields"),
        ("file,grasp_type,object\na.csv,tripodd,can\n", "unknown grasp type `tripodd`"),
        ("file,grasp_type,object\na.csv,tripod,cann\n", "unknown object `cann`"),
        ("file,grasp_type,object\n", "no grasp listed"),
    ] {
        let e = read_manifest(&write(text), &index).unwrap_err().to_string();
        assert!(e.contains(MANIFEST) && e.contains(wanted), "{text:?}: {e}");
    }
    let ok = read_manifest(&write("# a comment\nfile,grasp_type,object\na.csv,14,can\nb.csv,tripod,2\n"), &index).unwrap();
    assert_eq!(ok.iter().map(|g| (g.feix_id, g.object_id)).collect::<Vec<_>>(), [(14, 2), (14, 2)]);
    let e = read_manifest(&temp_path("nowhere"), &index).unwrap_err().to_string();
    assert!(e.contains("nowhere"), "{e}");
}

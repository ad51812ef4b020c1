//! Data set format: round trip, numpy interoperability both ways, and the errors of bad files.

#![allow(clippy::needless_range_loop, reason = "index loops mirror the subscripts of the maths")]

mod common;

use common::{run_python, temp_path};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use synergrasp_synergies::dataset::{Contact, JointAngles};
use synergrasp_synergies::{Dataset, GRASP_TYPES, NUM_CHANNELS, NUM_OBJECTS, NUM_STEPS, SynergiesError};

fn random_dataset(n: usize, seed: u64, extras: bool) -> Dataset {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut ds = Dataset::new(32.4);
    for i in 0..n {
        let mut p = [[0.0f32; NUM_CHANNELS]; NUM_STEPS];
        for f in p.iter_mut() {
            for v in f.iter_mut() {
                *v = rng.random::<f32>();
            }
        }
        p[0][0] = 0.0;
        p[45][17] = 1.0;
        ds.forces.push(p);
        ds.grasp_type.push(GRASP_TYPES[i % GRASP_TYPES.len()].feix_id);
        ds.object_id.push(i % NUM_OBJECTS);
    }
    if extras {
        // targets may exceed 1 (a target above the data set's largest measured force)
        ds.targets = Some(ds.forces.iter().map(|p| p.map(|f| f.map(|v| 1.25 * v))).collect());
        ds.seed = Some((0..n as i64).map(|i| i * 1000 - 7).collect());
        ds.duration_s = Some((0..n).map(|i| 0.5 + i as f64 * 0.01).collect());
        ds.object_scales = Some((0..n).map(|i| [0.8 + 0.01 * i as f64, 0.98 + 1e-3 * i as f64, 1.1]).collect());
        ds.joint_angles = Some(JointAngles { num_joints: 3, values: (0..n * NUM_STEPS * 3).map(|i| i as f32 * 1e-3).collect() });
        ds.final_contacts = Some(
            (0..n)
                .map(|i| {
                    (0..i % 4)
                        .map(|j| Contact {
                            position: [0.01 * j as f32, 0.02, -0.03],
                            normal: [0.0, 0.0, 1.0],
                            force_n: 1.5 + i as f32,
                            friction: 0.8,
                        })
                        .collect()
                })
                .collect(),
        );
        // channels of the contacts: -1 (None) and the ends of 0..18 among them
        ds.final_contact_channel = Some((0..n).map(|i| (0..i % 4).map(|j| [None, Some(0), Some(17), Some(((i + j) % 18) as u8)][j]).collect()).collect());
    }
    ds
}

#[test]
fn round_trip_is_exact_and_bytes_are_deterministic() {
    for extras in [false, true] {
        let ds = random_dataset(23, 1, extras);
        let p = temp_path("rt.npz");
        ds.save(&p).unwrap();
        let back = Dataset::load(&p).unwrap();
        assert_eq!(back, ds);
        assert_eq!(back.content_hash(), ds.content_hash());
        let p2 = temp_path("rt2.npz");
        back.save(&p2).unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), std::fs::read(&p2).unwrap(), "same data set, same bytes");
    }
}

#[test]
fn content_hash_sees_every_value() {
    let ds = random_dataset(5, 2, true);
    let h = ds.content_hash();
    assert!(h.starts_with("sha256:") && h.len() == 7 + 64, "{h}");
    let mut a = ds.clone();
    a.forces[4][45][3] = f32::from_bits(a.forces[4][45][3].to_bits() ^ 1);
    let mut b = ds.clone();
    b.object_id[0] = (b.object_id[0] + 1) % NUM_OBJECTS;
    let mut c = ds.clone();
    c.max_force_n = 32.5;
    let mut d = ds.clone();
    d.seed = None;
    let mut e = ds.clone();
    e.final_contact_channel.as_mut().unwrap()[3][1] = Some(5);
    let mut g = ds.clone();
    g.final_contact_channel = None;
    let mut t = ds.clone();
    t.targets.as_mut().unwrap()[2][10][4] += 1e-3;
    let mut u = ds.clone();
    u.targets = None;
    for other in [a, b, c, d, e, g, t, u] {
        assert_ne!(other.content_hash(), h);
    }
}

#[test]
fn empty_data_set_round_trips() {
    let ds = Dataset::new(10.0);
    let p = temp_path("empty.npz");
    ds.save(&p).unwrap();
    assert_eq!(Dataset::load(&p).unwrap(), ds);
}

#[test]
fn numpy_reads_what_we_write() {
    let ds = random_dataset(17, 3, true);
    let p = temp_path("np.npz");
    ds.save(&p).unwrap();
    let out = run_python(
        r#"
import sys, json, numpy as np
d = np.load(sys.argv[1])
print(json.dumps({k: [str(d[k].dtype), list(d[k].shape)] for k in d.files}))
f = d["forces"].astype(np.float64)
print(json.dumps({"sum": float(f.sum()), "probe": float(f[16, 45, 17]), "probe2": float(f[3, 7, 11]),
  "gt": d["grasp_type"].tolist(), "obj": d["object_id"].tolist(), "max": float(d["max_force_n"]),
  "seed": d["seed"].tolist(), "count": d["final_contact_count"].tolist(),
  "c": float(d["final_contacts"][3, 2, 6]), "ja": float(d["joint_angles"][2, 5, 1]),
  "ch": d["final_contact_channel"].tolist(), "t": float(d["targets"][16, 45, 17]),
  "os": d["object_scales"][2].tolist()}))
"#,
        &[p.to_str().unwrap()],
    );
    let mut lines = out.lines();
    let meta: serde_json::Value = serde_json::from_str(lines.next().unwrap()).unwrap();
    let v: serde_json::Value = serde_json::from_str(lines.next().unwrap()).unwrap();
    let n = 17;
    let expect = serde_json::json!({
        "forces": ["float32", [n, 46, 18]],
        "grasp_type": ["int64", [n]],
        "object_id": ["int64", [n]],
        "max_force_n": ["float64", []],
        "targets": ["float32", [n, 46, 18]],
        "seed": ["int64", [n]],
        "duration_s": ["float64", [n]],
        "object_scales": ["float64", [n, 3]],
        "joint_angles": ["float32", [n, 46, 3]],
        "final_contact_count": ["int64", [n]],
        "final_contacts": ["float32", [n, 3, 8]],
        "final_contact_channel": ["int64", [n, 3]],
    });
    assert_eq!(meta, expect);
    let sum: f64 = ds.frames().flat_map(|f| f.iter()).map(|&x| x as f64).sum();
    assert!((v["sum"].as_f64().unwrap() - sum).abs() < 1e-9 * sum);
    assert_eq!(v["probe"].as_f64().unwrap(), ds.forces[16][45][17] as f64);
    assert_eq!(v["probe2"].as_f64().unwrap(), ds.forces[3][7][11] as f64);
    let gt: Vec<u8> = serde_json::from_value(v["gt"].clone()).unwrap();
    assert_eq!(gt, ds.grasp_type);
    let obj: Vec<usize> = serde_json::from_value(v["obj"].clone()).unwrap();
    assert_eq!(obj, ds.object_id);
    assert_eq!(v["max"].as_f64().unwrap(), 32.4);
    assert_eq!(v["t"].as_f64().unwrap(), ds.targets.as_ref().unwrap()[16][45][17] as f64);
    let os: Vec<f64> = serde_json::from_value(v["os"].clone()).unwrap();
    assert_eq!(os, ds.object_scales.as_ref().unwrap()[2]);
    assert!(ds.targets.as_ref().unwrap()[16][45][17] > 1.0, "a target above 1 survives the round trip");
    let seed: Vec<i64> = serde_json::from_value(v["seed"].clone()).unwrap();
    assert_eq!(&seed, ds.seed.as_ref().unwrap());
    let count: Vec<usize> = serde_json::from_value(v["count"].clone()).unwrap();
    assert_eq!(count, ds.final_contacts.as_ref().unwrap().iter().map(Vec::len).collect::<Vec<_>>());
    assert_eq!(v["c"].as_f64().unwrap(), ds.final_contacts.as_ref().unwrap()[3][2].force_n as f64);
    assert_eq!(v["ja"].as_f64().unwrap(), ds.joint_angles.as_ref().unwrap().values[(2 * 46 + 5) * 3 + 1] as f64);
    // channels: -1 for "no zone" and for the padding rows past each grasp's count
    let ch: Vec<Vec<i64>> = serde_json::from_value(v["ch"].clone()).unwrap();
    for (i, row) in ch.iter().enumerate() {
        let want = &ds.final_contact_channel.as_ref().unwrap()[i];
        for (j, &c) in row.iter().enumerate() {
            let expect = want.get(j).copied().flatten().map_or(-1, |c| c as i64);
            assert_eq!(c, expect, "final_contact_channel[{i}, {j}]");
        }
    }
}

#[test]
fn contact_channels_are_optional_and_old_files_without_them_load() {
    // numpy writes contacts without channels (a file from before the array existed): it loads, None
    let contacts = "a['final_contact_count'] = np.array([0, 1, 2, 2, 0], np.int64); a['final_contacts'] = np.ones((5, 2, 8), np.float32)";
    let ds = Dataset::load(numpy_file("old.npz", contacts, false)).unwrap();
    assert_eq!(ds.final_contacts.as_ref().unwrap().iter().map(Vec::len).collect::<Vec<_>>(), vec![0, 1, 2, 2, 0]);
    assert_eq!(ds.final_contact_channel, None);
    // with channels: padding rows past the count may hold anything (numpy users write 0)
    let with = format!("{contacts}; a['final_contact_channel'] = np.array([[0, 0], [-1, 0], [3, 17], [0, -1], [0, 0]], np.int64)");
    let ds = Dataset::load(numpy_file("chan.npz", &with, true)).unwrap();
    assert_eq!(ds.final_contact_channel.unwrap(), vec![vec![], vec![None], vec![Some(3), Some(17)], vec![Some(0), None], vec![]]);
    // a data set whose channels do not fit its contacts is refused on save, naming the array
    let mut bad = random_dataset(6, 5, true);
    bad.final_contact_channel.as_mut().unwrap()[3].push(Some(1));
    let e = bad.save(temp_path("bad-save.npz")).unwrap_err().to_string();
    assert!(e.contains("final_contact_channel") && e.contains("grasp 3") && e.contains("4 channels for its 3 final contacts"), "{e}");
    let mut bad = random_dataset(6, 5, true);
    bad.final_contact_channel.as_mut().unwrap()[2][1] = Some(18);
    let e = bad.validate().unwrap_err().to_string();
    assert!(e.contains("final_contact_channel") && e.contains("[2, 1] = 18") && e.contains("0..18"), "{e}");
    let mut bad = random_dataset(6, 5, true);
    bad.final_contacts = None;
    let e = bad.validate().unwrap_err().to_string();
    assert!(e.contains("final_contact_channel") && e.contains("without `final_contacts`"), "{e}");
}

/// A numpy snippet that writes a valid data set of 5 grasps with known values, then applies `edit`.
fn numpy_file(name: &str, edit: &str, compressed: bool) -> std::path::PathBuf {
    let p = temp_path(name);
    let save = if compressed { "np.savez_compressed" } else { "np.savez" };
    let code = format!(
        r#"
import sys, numpy as np
n = 5
forces = ((np.arange(n * 46 * 18) % 97) / 96.0).astype(np.float32).reshape(n, 46, 18)
a = dict(forces=forces, grasp_type=np.array([2, 14, 22, 9, 16], dtype=np.int64),
         object_id=np.array([0, 1, 13, 4, 2], dtype=np.int64), max_force_n=np.float64(20.0))
{edit}
{save}(sys.argv[1], **a)
"#
    );
    run_python(&code, &[p.to_str().unwrap()]);
    p
}

fn expected_numpy_forces(i: usize, s: usize, c: usize) -> f32 {
    (((i * 46 + s) * 18 + c) % 97) as f32 / 96.0
}

#[test]
fn we_read_what_numpy_writes_compressed_and_fortran() {
    for (edit, compressed) in [
        ("", false),
        ("", true),
        ("a['forces'] = np.asfortranarray(a['forces']); a['extra_note'] = np.arange(3)", true),
        ("a['forces'] = a['forces'].astype('>f4'); a['duration_s'] = np.linspace(1, 2, 5)", false),
    ] {
        let p = numpy_file("np-written.npz", edit, compressed);
        let ds = Dataset::load(&p).unwrap_or_else(|e| panic!("{edit}: {e}"));
        assert_eq!(ds.len(), 5);
        assert_eq!(ds.grasp_type, vec![2, 14, 22, 9, 16]);
        assert_eq!(ds.object_id, vec![0, 1, 13, 4, 2]);
        assert_eq!(ds.max_force_n, 20.0);
        for i in 0..5 {
            for s in 0..46 {
                for c in 0..18 {
                    assert_eq!(ds.forces[i][s][c], expected_numpy_forces(i, s, c), "{edit} [{i},{s},{c}]");
                }
            }
        }
    }
}

/// The error's text, which must name the file.
fn load_err(p: &std::path::Path) -> (SynergiesError, String) {
    let e = match Dataset::load(p) {
        Ok(_) => panic!("{} loaded, but it must fail", p.display()),
        Err(e) => e,
    };
    let s = e.to_string();
    assert!(s.contains(p.to_str().unwrap()), "error does not name the file: {s}");
    (e, s)
}

#[test]
fn bad_arrays_give_errors_that_name_file_array_and_rule() {
    let cases: &[(&str, &str, &[&str])] = &[
        ("a['forces'] = a['forces'][:, :40]", "forces", &["(5, 40, 18)", "(N, 46, 18)"]),
        ("a['forces'] = a['forces'][..., :17]", "forces", &["(5, 46, 17)", "(N, 46, 18)"]),
        ("a['forces'][2, 3, 4] = np.nan", "forces", &["[2, 3, 4]", "NaN", "0..1"]),
        ("a['forces'][1, 0, 0] = 1.5", "forces", &["[1, 0, 0]", "1.5", "0..1"]),
        ("a['forces'][0, 0, 1] = -0.1", "forces", &["[0, 0, 1]", "0..1"]),
        ("a['forces'] = a['forces'].astype(np.float64)", "forces", &["<f8", "float32"]),
        ("a['grasp_type'] = a['grasp_type'].astype(np.int32)", "grasp_type", &["<i4", "int64"]),
        ("a['grasp_type'][3] = 99", "grasp_type", &["element 3 = 99", "Feix id", "9 (palmar_pinch)"]),
        ("a['grasp_type'][0] = -1", "grasp_type", &["element 0 = -1"]),
        ("a['object_id'][4] = 14", "object_id", &["element 4 = 14", "0..14"]),
        ("a['object_id'] = a['object_id'][:4]", "object_id", &["(4,)", "(N,)"]),
        ("a['max_force_n'] = np.array([20.0])", "max_force_n", &["(1,)", "0-d"]),
        ("a['max_force_n'] = np.float64(-1)", "max_force_n", &["-1", "positive"]),
        ("a['duration_s'] = np.array([1, 2, np.inf, 4, 5.0])", "duration_s", &["element 2 = inf"]),
        ("a['object_scales'] = np.ones((5, 2))", "object_scales", &["(5, 2)", "(N, 3)"]),
        ("a['object_scales'] = np.ones((5, 3)); a['object_scales'][3, 1] = 0", "object_scales", &["[3, 1]", "> 0"]),
        ("a['targets'] = a['forces'][:, :45].copy()", "targets", &["(5, 45, 18)", "(N, 46, 18)"]),
        ("a['targets'] = a['forces'].copy(); a['targets'][4, 1, 2] = -0.5", "targets", &["[4, 1, 2]", "-0.5", ">= 0"]),
        ("a['targets'] = a['forces'].copy(); a['targets'][0, 0, 0] = np.inf", "targets", &["[0, 0, 0]", "inf"]),
        ("a['final_contacts'] = np.zeros((5, 2, 8), np.float32)", "final_contact_count", &["missing"]),
        ("a['final_contact_channel'] = np.zeros((5, 2), np.int64)", "final_contact_channel", &["without `final_contacts`"]),
        (
            "a['final_contact_count'] = np.array([0, 1, 2, 2, 0], np.int64); a['final_contacts'] = np.ones((5, 2, 8), np.float32); a['final_contact_channel'] = np.zeros((5, 3), np.int64)",
            "final_contact_channel",
            &["(5, 3)", "(N, C) = (5, 2)"],
        ),
        (
            "a['final_contact_count'] = np.array([0, 1, 2, 2, 0], np.int64); a['final_contacts'] = np.ones((5, 2, 8), np.float32); a['final_contact_channel'] = np.full((5, 2), 18, np.int64)",
            "final_contact_channel",
            &["element [1, 0] = 18", "-1 (no sensor zone) or a channel 0..18"],
        ),
        (
            "a['final_contact_count'] = np.array([0, 1, 2, 2, 0], np.int64); a['final_contacts'] = np.ones((5, 2, 8), np.float32); a['final_contact_channel'] = np.zeros((5, 2), np.int32)",
            "final_contact_channel",
            &["<i4", "int64"],
        ),
    ];
    for (edit, array, needles) in cases {
        let p = numpy_file("bad.npz", edit, false);
        let (e, s) = load_err(&p);
        match &e {
            SynergiesError::Array { array: a, .. } => assert_eq!(a, array, "{edit}: {s}"),
            other => panic!("{edit}: expected an array error, got {other:?}"),
        }
        for n in *needles {
            assert!(s.contains(n), "{edit}: `{n}` not in: {s}");
        }
    }
}

#[test]
fn missing_array_is_named() {
    let p = numpy_file("missing.npz", "del a['object_id']", false);
    let (e, s) = load_err(&p);
    assert!(matches!(e, SynergiesError::Format { .. }), "{e:?}");
    assert!(s.contains("object_id") && s.contains("forces, grasp_type, object_id, max_force_n"), "{s}");
}

#[test]
fn truncated_corrupt_and_foreign_files_are_errors_naming_the_file() {
    let ds = random_dataset(9, 4, true);
    let p = temp_path("good.npz");
    ds.save(&p).unwrap();
    let bytes = std::fs::read(&p).unwrap();

    // truncated anywhere: the central directory at the end is gone
    for cut in [0, 10, bytes.len() / 3, bytes.len() / 2, bytes.len() - 30, bytes.len() - 1] {
        let t = temp_path("trunc.npz");
        std::fs::write(&t, &bytes[..cut]).unwrap();
        load_err(&t);
    }
    // a flipped byte inside the forces data: the zip CRC or the value checks catch it
    for off in [200usize, 1000, bytes.len() / 4] {
        let mut b = bytes.clone();
        b[off] ^= 0x5a;
        let t = temp_path("flip.npz");
        std::fs::write(&t, &b).unwrap();
        load_err(&t);
    }
    // not a zip at all
    let t = temp_path("text.npz");
    std::fs::write(&t, "time,thumb_dp\n0,1\n").unwrap();
    let (_, s) = load_err(&t);
    assert!(s.contains("npz"), "{s}");
    // missing file
    let t = temp_path("absent.npz");
    let (e, _) = load_err(&t);
    assert!(matches!(e, SynergiesError::Io { .. }));
}

#[test]
fn save_refuses_invalid_data_sets() {
    let mut ds = random_dataset(3, 5, false);
    ds.forces[1][2][3] = f32::NAN;
    let p = temp_path("invalid.npz");
    let e = ds.save(&p).unwrap_err().to_string();
    assert!(e.contains("forces") && e.contains("[1, 2, 3]"), "{e}");
    let mut ds = random_dataset(3, 5, false);
    ds.object_id.pop();
    assert!(ds.validate().unwrap_err().to_string().contains("object_id"));
}

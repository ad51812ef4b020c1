//! Faults at load time and in the physics: every one an error that names the file or field and
//! what is valid, raised when the environment (or data set, or policy) is built, never
//! mid-episode; unstable physics ends the episode as truncated with `sim_unstable` and the next
//! reset is clean. (The inputs that fuzzing found bugs with are replayed by
//! `fuzz_regressions.rs`.)

use std::path::{Path, PathBuf};

use synergrasp_env::{ActionType, EnvConfig, EnvError, GraspEnv, VecEnv};
use synergrasp_synergies::dynamic::{DynamicConfig, DynamicModel};
use synergrasp_synergies::{Dataset, NUM_CHANNELS, NUM_STEPS, StaticModel};

fn models_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../env/assets/models")
}

/// A fresh folder for this test's files.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("synergrasp-faults-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn env_error(cfg: EnvConfig) -> String {
    match GraspEnv::new(cfg) {
        Ok(_) => panic!("the configuration was accepted"),
        Err(e) => e.to_string(),
    }
}

// ---------------------------------------------------------------------------------------------
// model files named in EnvConfig

#[test]
fn a_missing_or_corrupt_model_file_is_an_error_naming_it() {
    let dir = scratch("models");
    let shipped = |f: &str| std::fs::read(models_dir().join(f)).unwrap();
    let kinds: [(&str, &str, fn(PathBuf) -> EnvConfig); 3] = [
        ("static.safetensors", "static model", |p| EnvConfig { static_model: Some(p), ..EnvConfig::default() }),
        ("dynamic.safetensors", "dynamic model", |p| EnvConfig { dynamic_model: Some(p), ..EnvConfig::default() }),
        ("dynamic_temporal.safetensors", "temporal", |p| EnvConfig { dynamic_temporal: Some(p), ..EnvConfig::default() }),
    ];
    for (file, what, cfg) in kinds {
        let good = shipped(file);
        let mut flipped = good.clone();
        let last = flipped.len() - 1;
        flipped[last] ^= 0x01; // a bit of the last tensor's data: only the checksum can tell
        let other = if file == "static.safetensors" { shipped("dynamic.safetensors") } else { shipped("static.safetensors") };
        let cases: [(&str, Option<Vec<u8>>, &[&str]); 6] = [
            ("missing", None, &["No such file"]),
            ("empty", Some(Vec::new()), &[]),
            ("truncated", Some(good[..good.len() / 2].to_vec()), &[]),
            ("not safetensors", Some(b"{\"hello\": \"world\"}\n".to_vec()), &[]),
            ("bit flipped", Some(flipped), &["corrupt"]),
            ("another kind of model", Some(other), &["format"]),
        ];
        for (case, bytes, words) in cases {
            let path = dir.join(format!("{case}-{file}").replace(' ', "_"));
            if let Some(b) = &bytes {
                std::fs::write(&path, b).unwrap();
            }
            let e = env_error(cfg(path.clone()));
            assert!(e.contains(&*path.to_string_lossy()), "{file} {case}: the error does not name the file: {e}");
            assert!(e.contains(what), "{file} {case}: the error does not say which model: {e}");
            for w in words {
                assert!(e.contains(w), "{file} {case}: the error does not say '{w}': {e}");
            }
        }
    }
}

#[test]
fn a_model_with_a_non_finite_weight_is_refused_naming_file_and_tensor() {
    let dir = scratch("nan");
    let mut d = DynamicModel::load(models_dir().join("dynamic.safetensors")).unwrap();
    d.params[7] = f32::NAN;
    let path = dir.join("nan-dynamic.safetensors");
    match d.save(&path) {
        // refusing to write it is fine too
        Err(e) => assert!(e.to_string().contains("finite") || e.to_string().contains("NaN"), "{e}"),
        Ok(()) => {
            let e = env_error(EnvConfig { dynamic_model: Some(path.clone()), ..EnvConfig::default() });
            assert!(e.contains(&*path.to_string_lossy()) && e.contains("finite"), "{e}");
        }
    }
}

/// Models that each load alone but do not belong together: the temporal model was fitted in
/// another dynamic model's latent space, or the static model to data of another F_max.
#[test]
fn models_that_do_not_belong_together_are_an_error_naming_the_files() {
    let dir = scratch("pairing");
    let shipped_static = StaticModel::load(models_dir().join("static.safetensors")).unwrap();
    let other = DynamicModel::init(&DynamicConfig::default(), shipped_static.max_force_n);
    let dyn_path = dir.join("untrained-dynamic.safetensors");
    other.save(&dyn_path).unwrap();
    let e = env_error(EnvConfig { dynamic_model: Some(dyn_path.clone()), ..EnvConfig::default() });
    assert!(e.contains(&*dyn_path.to_string_lossy()) && e.contains("temporal"), "{e}");

    let mut st = shipped_static.clone();
    st.max_force_n *= 2.0;
    let st_path = dir.join("other-fmax-static.safetensors");
    st.save(&st_path).unwrap();
    let e = env_error(EnvConfig { static_model: Some(st_path.clone()), ..EnvConfig::default() });
    assert!(e.contains(&*st_path.to_string_lossy()) && e.contains("F_max"), "{e}");
}

#[test]
fn models_that_do_not_belong_together_are_refused_at_load() {
    // what holds today (the files' names aside): refused when the environment is built
    let dir = scratch("pairing-now");
    let shipped_static = StaticModel::load(models_dir().join("static.safetensors")).unwrap();
    let other = DynamicModel::init(&DynamicConfig::default(), shipped_static.max_force_n);
    let dyn_path = dir.join("untrained-dynamic.safetensors");
    other.save(&dyn_path).unwrap();
    let e = env_error(EnvConfig { dynamic_model: Some(dyn_path), ..EnvConfig::default() });
    assert!(e.contains("temporal"), "{e}");
    let mut st = shipped_static;
    st.max_force_n *= 2.0;
    let st_path = dir.join("other-fmax-static.safetensors");
    st.save(&st_path).unwrap();
    let e = env_error(EnvConfig { static_model: Some(st_path), ..EnvConfig::default() });
    assert!(e.contains("F_max"), "{e}");
}

// ---------------------------------------------------------------------------------------------
// data sets

/// A minimal `.npz` writer (stored zip of `.npy` entries), so that the test can write files
/// `Dataset::save` refuses to.
mod npz {
    fn crc32(b: &[u8]) -> u32 {
        let mut c = !0u32;
        for &x in b {
            c ^= x as u32;
            for _ in 0..8 {
                c = if c & 1 != 0 { (c >> 1) ^ 0xEDB8_8320 } else { c >> 1 };
            }
        }
        !c
    }

    /// One `.npy` array: numpy's `descr` (e.g. `<f4`), shape, little-endian data.
    pub fn npy(descr: &str, shape: &[usize], data: &[u8]) -> Vec<u8> {
        let shape = match shape.len() {
            0 => "()".to_string(),
            1 => format!("({},)", shape[0]),
            _ => format!("({})", shape.iter().map(|d| d.to_string()).collect::<Vec<_>>().join(", ")),
        };
        let mut h = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape}, }}");
        while (10 + h.len() + 1) % 64 != 0 {
            h.push(' ');
        }
        h.push('\n');
        let mut out = b"\x93NUMPY\x01\x00".to_vec();
        out.extend((h.len() as u16).to_le_bytes());
        out.extend(h.as_bytes());
        out.extend(data);
        out
    }

    pub fn zip(entries: &[(&str, Vec<u8>)]) -> Vec<u8> {
        let (mut out, mut central) = (Vec::new(), Vec::new());
        for (name, data) in entries {
            let name = format!("{name}.npy");
            let (crc, len, off) = (crc32(data), data.len() as u32, out.len() as u32);
            let common = |v: &mut Vec<u8>| {
                v.extend(20u16.to_le_bytes()); // version needed
                v.extend(0u16.to_le_bytes()); // flags
                v.extend(0u16.to_le_bytes()); // stored
                v.extend(0u16.to_le_bytes()); // time
                v.extend(0x21u16.to_le_bytes()); // date 1980-01-01
                v.extend(crc.to_le_bytes());
                v.extend(len.to_le_bytes());
                v.extend(len.to_le_bytes());
                v.extend((name.len() as u16).to_le_bytes());
                v.extend(0u16.to_le_bytes()); // extra
            };
            out.extend(0x0403_4b50u32.to_le_bytes());
            common(&mut out);
            out.extend(name.as_bytes());
            out.extend(data);
            central.extend(0x0201_4b50u32.to_le_bytes());
            central.extend(20u16.to_le_bytes()); // made by
            common(&mut central);
            central.extend([0u8; 6]); // comment length, disk, internal attributes
            central.extend(0u32.to_le_bytes()); // external attributes
            central.extend(off.to_le_bytes());
            central.extend(name.as_bytes());
        }
        let (cd_off, cd_len, n) = (out.len() as u32, central.len() as u32, entries.len() as u16);
        out.extend(central);
        out.extend(0x0605_4b50u32.to_le_bytes());
        out.extend([0u8; 4]);
        out.extend(n.to_le_bytes());
        out.extend(n.to_le_bytes());
        out.extend(cd_len.to_le_bytes());
        out.extend(cd_off.to_le_bytes());
        out.extend(0u16.to_le_bytes());
        out
    }

    pub fn f32s(v: &[f32]) -> Vec<u8> {
        v.iter().flat_map(|x| x.to_le_bytes()).collect()
    }
    pub fn i64s(v: &[i64]) -> Vec<u8> {
        v.iter().flat_map(|x| x.to_le_bytes()).collect()
    }
    pub fn f64s(v: &[f64]) -> Vec<u8> {
        v.iter().flat_map(|x| x.to_le_bytes()).collect()
    }
}

/// The arrays of a valid two-grasp data set, to be spoilt one at a time.
fn good_arrays() -> Vec<(&'static str, Vec<u8>)> {
    let forces: Vec<f32> = (0..2 * NUM_STEPS * NUM_CHANNELS).map(|i| (i % 97) as f32 / 97.0).collect();
    vec![
        ("forces", npz::npy("<f4", &[2, NUM_STEPS, NUM_CHANNELS], &npz::f32s(&forces))),
        ("grasp_type", npz::npy("<i8", &[2], &npz::i64s(&[1, 14]))),
        ("object_id", npz::npy("<i8", &[2], &npz::i64s(&[0, 3]))),
        ("max_force_n", npz::npy("<f8", &[], &npz::f64s(&[32.4]))),
    ]
}

fn with(name: &str, value: Option<Vec<u8>>) -> Vec<u8> {
    let mut a = good_arrays();
    a.retain(|(n, _)| *n != name);
    if let Some(v) = value {
        a.push((Box::leak(name.to_string().into_boxed_str()), v));
    }
    npz::zip(&a)
}

#[test]
fn a_data_set_of_the_wrong_shape_or_with_nan_is_an_error_naming_file_and_array() {
    let dir = scratch("datasets");
    let ok = dir.join("good.npz");
    std::fs::write(&ok, npz::zip(&good_arrays())).unwrap();
    assert_eq!(Dataset::load(&ok).unwrap().len(), 2, "the hand-made npz is a valid data set");

    let mut nan_forces: Vec<f32> = vec![0.5; 2 * NUM_STEPS * NUM_CHANNELS];
    nan_forces[NUM_CHANNELS * 3 + 5] = f32::NAN;
    let mut big_forces = vec![0.5f32; 2 * NUM_STEPS * NUM_CHANNELS];
    big_forces[17] = 1.5;
    let forces = |shape: &[usize]| npz::npy("<f4", shape, &npz::f32s(&vec![0.5; shape.iter().product()]));
    let cases: Vec<(&str, Vec<u8>, &[&str])> = vec![
        ("17 channels", with("forces", Some(forces(&[2, NUM_STEPS, 17]))), &["forces", "shape (2, 46, 17)", "(N, 46, 18)"]),
        ("45 steps", with("forces", Some(forces(&[2, 45, NUM_CHANNELS]))), &["forces", "(N, 46, 18)"]),
        ("2-D forces", with("forces", Some(forces(&[2, NUM_STEPS * NUM_CHANNELS]))), &["forces", "(N, 46, 18)"]),
        ("float64 forces", with("forces", Some(npz::npy("<f8", &[2, NUM_STEPS, NUM_CHANNELS], &npz::f64s(&vec![0.5; 2 * NUM_STEPS * NUM_CHANNELS])))), &["forces", "float32"]),
        ("NaN force", with("forces", Some(npz::npy("<f4", &[2, NUM_STEPS, NUM_CHANNELS], &npz::f32s(&nan_forces)))), &["forces", "[0, 3, 5]", "0..1"]),
        ("force above 1", with("forces", Some(npz::npy("<f4", &[2, NUM_STEPS, NUM_CHANNELS], &npz::f32s(&big_forces)))), &["forces", "0..1"]),
        ("3 grasp types for 2 grasps", with("grasp_type", Some(npz::npy("<i8", &[3], &npz::i64s(&[1, 2, 3])))), &["grasp_type", "(N,)"]),
        ("unknown grasp type", with("grasp_type", Some(npz::npy("<i8", &[2], &npz::i64s(&[1, 99])))), &["grasp_type", "99", "valid"]),
        ("object out of range", with("object_id", Some(npz::npy("<i8", &[2], &npz::i64s(&[0, -1])))), &["object_id", "valid: 0.."]),
        ("missing object_id", with("object_id", None), &["missing", "object_id"]),
        ("NaN max force", with("max_force_n", Some(npz::npy("<f8", &[], &npz::f64s(&[f64::NAN])))), &["max_force_n", "positive"]),
        ("zero max force", with("max_force_n", Some(npz::npy("<f8", &[], &npz::f64s(&[0.0])))), &["max_force_n", "positive"]),
        ("npy data cut short", with("forces", Some(npz::npy("<f4", &[2, NUM_STEPS, NUM_CHANNELS], &npz::f32s(&[0.5; 100])))), &["forces"]),
        ("not a zip", b"forces = [1, 2, 3]\n".to_vec(), &["npz"]),
        ("truncated archive", npz::zip(&good_arrays())[..3000].to_vec(), &[]),
    ];
    for (case, bytes, words) in cases {
        let path = dir.join(format!("{}.npz", case.replace(' ', "_")));
        std::fs::write(&path, &bytes).unwrap();
        let e = match Dataset::load(&path) {
            Ok(_) => panic!("{case}: loaded"),
            Err(e) => e.to_string(),
        };
        assert!(e.contains(&*path.to_string_lossy()), "{case}: the error does not name the file: {e}");
        for w in words {
            assert!(e.contains(w), "{case}: the error does not say '{w}': {e}");
        }
    }
    let missing = dir.join("nothing-here.npz");
    let e = Dataset::load(&missing).unwrap_err().to_string();
    assert!(e.contains(&*missing.to_string_lossy()), "{e}");
}


/// An 8 kB archive whose zip directory claims a 2 GB `forces.npy` (found by fuzzing): an error
/// naming the file, not an abort on the allocation, under a 1.5 GB memory limit.
#[test]
fn a_data_set_that_lies_about_its_size_does_not_abort_the_process() {
    assert!(synergrasp_tests::passes_under_memory_limit("load_the_lying_data_set", 1536), "the child aborted (see its output above)");
}

#[test]
#[ignore = "run by a_data_set_that_lies_about_its_size_does_not_abort_the_process under a memory limit"]
fn load_the_lying_data_set() {
    let fuzz = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fuzz");
    let p = ["regressions", "findings"].iter().map(|f| fuzz.join(f).join("dataset/declared-size-2gb.npz")).find(|p| p.exists()).expect("the file");
    let e = Dataset::load(&p).err().expect("a corrupt archive").to_string();
    assert!(e.contains("declared-size-2gb.npz"), "{e}");
}

// ---------------------------------------------------------------------------------------------
// configuration

#[test]
fn an_out_of_range_configuration_is_an_error_naming_the_field_and_the_valid_range() {
    let cases: &[(&str, &str, &[&str])] = &[
        (r#"{"action_type": "static", "synergies": 0}"#, "synergies", &["1..=18"]),
        (r#"{"action_type": "static", "synergies": 19}"#, "synergies", &["1..=18"]),
        (r#"{"synergies": -1}"#, "synergies", &[]),
        (r#"{"frame_skip": 0}"#, "frame_skip", &["1..=1000"]),
        (r#"{"frame_skip": 1001}"#, "frame_skip", &["1..=1000"]),
        (r#"{"frame_skip": 2.5}"#, "frame_skip", &[]),
        (r#"{"frame_skip": 1e30}"#, "frame_skip", &[]),
        (r#"{"residual_scale": -1}"#, "residual_scale", &[">= 0"]),
        (r#"{"epsilon_weight": -0.1}"#, "epsilon_weight", &[">= 0"]),
        (r#"{"hold_weight": -1}"#, "hold_weight", &[">= 0"]),
        (r#"{"quality_weight": -1}"#, "quality_weight", &[">= 0"]),
        (r#"{"success_weight": -1}"#, "success_weight", &[">= 0"]),
        (r#"{"reward": "v2"}"#, "reward", &["v0", "v1"]),
        (r#"{"epsilon_weight": 5}"#, "epsilon_weight", &["reward v0", "reward = \"v0\""]),
        (r#"{"reward": "v0", "success_weight": 1}"#, "success_weight", &["reward v1"]),
        (r#"{"effort_weight": -1}"#, "effort_weight", &[">= 0"]),
        (r#"{"drop_weight": -1e300}"#, "drop_weight", &[">= 0"]),
        (r#"{"drop_distance_m": 0}"#, "drop_distance_m", &["> 0"]),
        (r#"{"reset_noise_scale": 0.5}"#, "reset_noise_scale", &["0.2"]),
        (r#"{"reset_noise_scale": -0.01}"#, "reset_noise_scale", &[">= 0"]),
        (r#"{"mass_scale_range": [0, 1]}"#, "mass_scale_range", &["0 < lo <= hi <= 10"]),
        (r#"{"mass_scale_range": [1.2, 0.8]}"#, "mass_scale_range", &["lo <= hi"]),
        (r#"{"mass_scale_range": [1, 11]}"#, "mass_scale_range", &["<= 10"]),
        (r#"{"mass_scale_range": [1]}"#, "mass_scale_range", &[]),
        (r#"{"size_scale_range": [1, 1.6]}"#, "size_scale_range", &["<= 1.5"]),
        (r#"{"friction_scale_range": [-1, 1]}"#, "friction_scale_range", &["0 < lo"]),
        (r#"{"action_type": "joint"}"#, "action_type", &["dynamic", "static", "raw"]),
        (r#"{"action_mode": "relative"}"#, "action_mode", &["absolute", "residual"]),
        (r#"{"object": "spoon"}"#, "spoon", &["valid objects"]),
        (r#"{"grasp_type": "fist"}"#, "fist", &["valid grasp types"]),
        (r#"{"object": "bowl", "grasp_type": "lateral"}"#, "grasp_types", &["afford"]),
        (r#"{"object": "can", "objects": ["mug"]}"#, "object", &["not both"]),
        (r#"{"frame_skipp": 3}"#, "frame_skipp", &["valid fields"]),
        (r#"{"static_model": 3}"#, "static_model", &[]),
        (r#"[1, 2]"#, "config", &["JSON object"]),
        (r#"{"frame_skip": 20"#, "config", &["JSON"]),
    ];
    for (json, field, words) in cases {
        let e = match EnvConfig::from_json(json).and_then(|c| c.validate().map(|_| c)) {
            Ok(c) => panic!("{json} was accepted: {c:?}"),
            Err(e) => e.to_string(),
        };
        assert!(e.contains(field), "{json}: the error does not name '{field}': {e}");
        for w in *words {
            assert!(e.contains(w), "{json}: the error does not give the valid range '{w}': {e}");
        }
    }
    // values JSON cannot carry, through the struct
    for (cfg, field) in [
        (EnvConfig { residual_scale: f64::NAN, ..EnvConfig::default() }, "residual_scale"),
        (EnvConfig { epsilon_weight: f64::INFINITY, ..EnvConfig::default() }, "epsilon_weight"),
        (EnvConfig { drop_distance_m: f64::NAN, ..EnvConfig::default() }, "drop_distance_m"),
        (EnvConfig { mass_scale_range: [f64::NAN, 1.0], ..EnvConfig::default() }, "mass_scale_range"),
        (EnvConfig { friction_scale_range: [1.0, f64::INFINITY], ..EnvConfig::default() }, "friction_scale_range"),
    ] {
        let e = env_error(cfg);
        assert!(e.contains(field), "{e}");
    }
    // and at construction, never later
    let e = VecEnv::new(EnvConfig::default(), 0).err().expect("0 envs refused").to_string();
    assert!(e.contains("num_envs") && e.contains("at least 1"), "{e}");
}

// ---------------------------------------------------------------------------------------------
// physics

/// A huge (finite) object velocity, injected mid-episode, as absurd forces would cause: the step
/// reports `sim_unstable` (or stays finite), the episode is truncated, the observation finite,
/// and the next reset clean.
#[test]
fn absurd_state_ends_the_episode_as_truncated_and_the_next_reset_is_clean() {
    let mut env = GraspEnv::new(EnvConfig { action_type: ActionType::Raw, object: Some("marker".into()), ..EnvConfig::default() }).unwrap();
    for (k, v) in [(0usize, 1e12f64), (3, -1e30), (5, f64::MAX)] {
        env.reset(Some(k as u64)).unwrap();
        env.step(&[1.0; 18]).unwrap();
        let w = env.world_mut();
        let n = w.data.qvel().len();
        w.data.qvel_mut()[n - 6 + k] = v;
        let s = env.step(&[1.0; 18]).unwrap();
        let i = *env.info();
        assert!(i.sim_unstable, "qvel {v}: not reported as unstable: {s:?}");
        assert!(s.truncated && !s.terminated, "{s:?}");
        assert!(env.observation().iter().all(|x| x.is_finite()) && s.reward.is_finite());
        assert!(matches!(env.step(&[0.0; 18]), Err(EnvError::NeedsReset { .. })));
        env.reset(Some(k as u64)).unwrap();
        assert!(env.world().data.ffi().warning.iter().all(|w| w.number == 0), "the reset kept MuJoCo's warnings");
        let s = env.step(&[0.0; 18]).unwrap();
        assert!(!s.truncated && !env.info().sim_unstable);
    }
}

/// The lightest, smallest objects the configuration allows, full force on every channel and
/// bang-bang actions: whatever happens, observations and rewards stay finite and an unstable
/// step truncates.
#[test]
fn a_tiny_light_object_under_full_force_never_leaks_nan() {
    let cfg = EnvConfig {
        action_type: ActionType::Raw,
        object: Some("marker".into()),
        mass_scale_range: [0.01, 0.01],
        size_scale_range: [0.9, 0.9],
        ..EnvConfig::default()
    };
    let mut env = GraspEnv::new(cfg).unwrap();
    let mut unstable = 0;
    for e in 0..6u64 {
        env.reset(Some(e)).unwrap();
        for i in 0..46 {
            let a: Vec<f32> = (0..18).map(|c| if (c + i + e as usize) % 3 == 0 { -1.0 } else { 1.0 }).collect();
            let s = env.step(&a).unwrap();
            assert!(env.observation().iter().all(|x| x.is_finite()) && s.reward.is_finite());
            if env.info().sim_unstable {
                unstable += 1;
                assert!(s.truncated && !s.terminated);
            }
            if s.terminated || s.truncated {
                break;
            }
        }
    }
    eprintln!("{unstable} of 6 episodes unstable");
}

// ---------------------------------------------------------------------------------------------
// grasp quality

/// A contact normal need not be unit length; one of length 1e300 (finite) must mean the same
/// direction, not the zero vector its overflowing length once gave (docs/robustness.md,
/// finding 5).
#[test]
fn a_long_normal_means_the_same_direction() {
    use synergrasp_quality::{Contact, QualityParams, QualitySolver};
    let faces: Vec<Contact> = (0..6)
        .map(|i| {
            let mut p = [0.0; 3];
            p[i / 2] = if i % 2 == 0 { 0.03 } else { -0.03 };
            Contact { position: p, normal: [-p[0], -p[1], -p[2]], force: 1.0 }
        })
        .collect();
    let params = QualityParams { torque_scale: 33.0, ..QualityParams::default() };
    let mut s = QualitySolver::new();
    let want = s.evaluate(&faces, &params).unwrap();
    for k in [1e10, 1e200, 1e300] {
        let long: Vec<Contact> = faces.iter().map(|c| Contact { normal: c.normal.map(|x| x * k), ..*c }).collect();
        let got = s.evaluate(&long, &params).unwrap();
        assert!((got.epsilon - want.epsilon).abs() <= 1e-9 * want.epsilon, "normals x {k:e}: {got:?} vs {want:?}");
        assert!((got.epsilon_cone - want.epsilon_cone).abs() <= 1e-6 * want.epsilon_cone, "normals x {k:e}: {got:?} vs {want:?}");
    }
}

// ---------------------------------------------------------------------------------------------
// policies: the SB3 export

/// A safetensors file written by hand: f32 tensors and string metadata.
fn safetensors(tensors: &[(&str, Vec<usize>, Vec<f32>)], meta: &[(&str, &str)]) -> Vec<u8> {
    let mut header = serde_json::Map::new();
    let mut data = Vec::new();
    for (name, shape, v) in tensors {
        let start = data.len();
        data.extend(v.iter().flat_map(|x| x.to_le_bytes()));
        header.insert(name.to_string(), serde_json::json!({"dtype": "F32", "shape": shape, "data_offsets": [start, data.len()]}));
    }
    header.insert("__metadata__".into(), serde_json::Value::Object(meta.iter().map(|(k, v)| (k.to_string(), serde_json::json!(v))).collect()));
    let mut h = serde_json::Value::Object(header).to_string();
    while h.len() % 8 != 0 {
        h.push(' ');
    }
    let mut out = (h.len() as u64).to_le_bytes().to_vec();
    out.extend(h.as_bytes());
    out.extend(data);
    out
}

fn mlp_file(var: f32, clip: &str, eps: &str) -> Vec<u8> {
    safetensors(
        &[
            ("mlp.0.weight", vec![4, 3], vec![0.1; 12]),
            ("mlp.0.bias", vec![4], vec![0.0; 4]),
            ("action.weight", vec![2, 4], vec![0.2; 8]),
            ("action.bias", vec![2], vec![0.0; 2]),
            ("obs_rms.mean", vec![3], vec![0.0; 3]),
            ("obs_rms.var", vec![3], vec![1.0, var, 1.0]),
        ],
        &[("format", "synergrasp-mlp-v1"), ("activation", "tanh"), ("obs_clip", clip), ("obs_epsilon", eps)],
    )
}

#[test]
fn a_valid_mlp_file_loads_and_a_broken_one_is_an_error_naming_it() {
    use synergrasp_policies::Mlp;
    let mut m = Mlp::from_bytes(&mlp_file(1.0, "10.0", "1e-8"), "ok.safetensors").unwrap();
    let mut a = [0.0f32; 2];
    m.predict(&[0.1, 0.2, 0.3], &mut a).unwrap();
    assert!(a.iter().all(|v| v.is_finite()));
    let mut no_bias = mlp_file(1.0, "10.0", "1e-8");
    no_bias.truncate(no_bias.len() - 7);
    for (case, bytes) in [("truncated", no_bias), ("empty", vec![]), ("text", b"hello".to_vec())] {
        let e = Mlp::from_bytes(&bytes, "policy.safetensors").err().unwrap_or_else(|| panic!("{case} loaded")).to_string();
        assert!(e.contains("policy.safetensors"), "{case}: {e}");
    }
}

/// Observation-normalisation values that make `predict` panic (f32::clamp with min > max or NaN)
/// or give NaN actions must be refused when the file is loaded.
#[test]
fn mlp_normalisation_values_that_break_predict_are_refused_at_load() {
    use synergrasp_policies::Mlp;
    for (var, clip, eps) in [(1.0, "-1", "1e-8"), (1.0, "NaN", "1e-8"), (-2.0, "10", "1e-8"), (1.0, "10", "NaN"), (0.0, "10", "0"), (1.0, "10", "-1")] {
        let name = format!("var {var} clip {clip} eps {eps}");
        let e = Mlp::from_bytes(&mlp_file(var, clip, eps), "policy.safetensors").err().unwrap_or_else(|| panic!("{name}: loaded")).to_string();
        assert!(e.contains("policy.safetensors") && (e.contains("obs_clip") || e.contains("obs_epsilon") || e.contains("obs_rms")), "{name}: {e}");
    }
}

// ---------------------------------------------------------------------------------------------
// the build

/// Without the MuJoCo library the build stops with "run scripts/setup": cargo runs every rustc
/// through `scripts/rustc-wrapper` (`.cargo/config.toml`), which checks for the library first;
/// with it, the wrapper runs the compiler it was given.
#[test]
fn a_missing_mujoco_library_says_to_run_scripts_setup() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let wrapper = root.join("scripts/rustc-wrapper");
    let empty = scratch("no-mujoco");
    let out = std::process::Command::new(&wrapper).arg("true").env("MUJOCO_DYNAMIC_LINK_DIR", &empty).output().unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("run scripts/setup") && err.contains("libmujoco.so"), "{err}");
    let lib = root.join(".deps/mujoco/lib");
    let out = std::process::Command::new(&wrapper).arg("true").env("MUJOCO_DYNAMIC_LINK_DIR", &lib).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

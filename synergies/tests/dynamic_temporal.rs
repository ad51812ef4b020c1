//! The dynamic temporal model's file (per-type GMR and pooled statistics in a dynamic model's
//! latent space): bitwise round trip, the pairing with its dynamic model, corrupt files.
#![allow(clippy::needless_range_loop, reason = "index loops mirror the subscripts of the maths")]

mod common;

use std::collections::HashMap;

use safetensors::SafeTensors;
use safetensors::tensor::TensorView;
use synergrasp_synergies::dataset::step_time;
use synergrasp_synergies::dynamic::{DynamicConfig, DynamicModel, DynamicTemporal};
use synergrasp_synergies::gmm::{GmmConfig, SampleConfig};
use synergrasp_synergies::{Dataset, NUM_STEPS, SynergiesError};

fn data() -> Dataset {
    common::synthetic_dataset(&["tripod", "lateral", "power_disk"], 10, 5)
}

fn trained(seed: u64) -> DynamicModel {
    let cfg = DynamicConfig { epochs_pretrain: 15, epochs_full: 5, batch_size: 8, seed, ..DynamicConfig::default() };
    DynamicModel::train(&data(), &cfg, |_| {}).unwrap()
}

fn fitted() -> (Dataset, DynamicModel, DynamicTemporal) {
    let ds = data();
    let m = trained(0);
    let sample = SampleConfig { correlation_time: 0.3, scale: 0.8 };
    let gmm = GmmConfig { seed: 7, ..GmmConfig::default() };
    let t = DynamicTemporal::fit(&m, &ds, &gmm, &sample).unwrap();
    (ds, m, t)
}

fn gmr_bits(t: &DynamicTemporal) -> Vec<u64> {
    let times: Vec<f64> = (0..NUM_STEPS).map(step_time).collect();
    t.types
        .iter()
        .flat_map(|ty| {
            let (mean, cov) = ty.gmr.evaluate(&times);
            mean.into_iter().chain(cov).map(f64::to_bits).collect::<Vec<_>>()
        })
        .collect()
}

#[test]
fn temporal_model_round_trips_bitwise_and_records_its_dynamic_model() {
    let (ds, m, t) = fitted();
    assert_eq!(t.dataset_hash, ds.content_hash());
    assert_eq!(t.dynamic_model_sha256, m.tensors_sha256());
    // ... which is the checksum in the dynamic model file's own header
    let mb = m.to_bytes().unwrap();
    let (_, meta) = SafeTensors::read_metadata(&mb).unwrap();
    let header: serde_json::Value = serde_json::from_str(&meta.metadata().as_ref().unwrap()["synergrasp"]).unwrap();
    assert_eq!(header["tensors_sha256"].as_str().unwrap(), t.dynamic_model_sha256);
    let p = common::temp_path("temporal.safetensors");
    t.save(&p).unwrap();
    let back = DynamicTemporal::load(&p).unwrap();
    assert_eq!(back, t);
    assert_eq!(back.sample, SampleConfig { correlation_time: 0.3, scale: 0.8 });
    assert_eq!(back.gmm.seed, 7);
    // bit for bit: the GMR means and covariances at the 46 steps, the pooled statistics, the
    // file's bytes, the generated patterns
    let bits = gmr_bits(&t);
    assert_eq!(bits.len(), 3 * NUM_STEPS * (8 + 64));
    assert_eq!(gmr_bits(&back), bits);
    for (a, b) in t.types.iter().zip(&back.types) {
        let pb = |v: &[[f64; 8]]| v.as_flattened().iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(pb(&a.pooled_mean), pb(&b.pooled_mean));
        assert_eq!(pb(&a.pooled_var), pb(&b.pooled_var));
        assert_eq!(back.mean_trajectory(a.feix_id).unwrap(), t.mean_trajectory(a.feix_id).unwrap());
        assert_eq!(back.generate(&m, a.feix_id, 2, 3).unwrap(), t.generate(&m, a.feix_id, 2, 3).unwrap());
    }
    assert_eq!(back.to_bytes().unwrap(), std::fs::read(&p).unwrap());
    // the header lists what it holds
    let h = back.header();
    assert_eq!(h.grasp_types.iter().map(|g| g.feix_id).collect::<Vec<_>>(), ds.grasp_types_present());
    assert_eq!(h.grasp_types.iter().map(|g| g.num_grasps).sum::<usize>(), ds.len());
    // the pairing: its own model passes, a model saved and loaded again too
    t.check_matches(&m).unwrap();
    let mp = common::temp_path("dynamic.safetensors");
    m.save(&mp).unwrap();
    let m_back = DynamicModel::load(&mp).unwrap();
    DynamicTemporal::load_for(&p, &m_back).unwrap();
}

#[test]
fn a_temporal_model_refuses_another_dynamic_model() {
    let (_, m, t) = fitted();
    let other = trained(1);
    assert_ne!(other.tensors_sha256(), m.tensors_sha256());
    let e = t.check_matches(&other).unwrap_err().to_string();
    assert!(e.contains(&m.tensors_sha256()) && e.contains(&other.tensors_sha256()) && e.contains("--save-temporal"), "{e}");
    let p = common::temp_path("temporal.safetensors");
    t.save(&p).unwrap();
    let e = DynamicTemporal::load_for(&p, &other).unwrap_err().to_string();
    assert!(e.contains(p.to_str().unwrap()) && e.contains("tensors_sha256"), "{e}");
    // same weights, other training data: refused too
    let mut relabelled = m.clone();
    relabelled.dataset_hash = "0".repeat(64);
    let e = t.check_matches(&relabelled).unwrap_err().to_string();
    assert!(e.contains("data set"), "{e}");
}

/// The file's tensors, with `edit` applied to the (name -> (shape, bytes)) map, written again
/// with the original header (so the tensor checksum still matches when the data are unchanged).
fn rewrite(bytes: &[u8], edit: impl FnOnce(&mut HashMap<String, (Vec<usize>, Vec<u8>)>)) -> Vec<u8> {
    let st = SafeTensors::deserialize(bytes).unwrap();
    let (_, meta) = SafeTensors::read_metadata(bytes).unwrap();
    let mut map: HashMap<String, (Vec<usize>, Vec<u8>)> = st.tensors().into_iter().map(|(n, t)| (n, (t.shape().to_vec(), t.data().to_vec()))).collect();
    edit(&mut map);
    let views: Vec<(String, TensorView<'_>)> =
        map.iter().map(|(n, (s, b))| (n.clone(), TensorView::new(safetensors::Dtype::F64, s.clone(), b).unwrap())).collect();
    safetensors::serialize(views, meta.metadata().clone()).unwrap()
}

#[test]
fn corrupt_truncated_and_misshapen_files_are_errors_naming_the_file_and_the_problem() {
    let (_, _, t) = fitted();
    let b = t.to_bytes().unwrap();
    let load = |bytes: &[u8]| {
        let p = common::temp_path("bad.safetensors");
        std::fs::write(&p, bytes).unwrap();
        let e = DynamicTemporal::load(&p).expect_err("loaded a bad file").to_string();
        assert!(e.contains(p.to_str().unwrap()), "the error names the file: {e}");
        e
    };
    for cut in [0, 7, 8, 100, b.len() / 2, b.len() - 8, b.len() - 1] {
        load(&b[..cut]);
    }
    let header_len = u64::from_le_bytes(b[..8].try_into().unwrap()) as usize;
    for off in [8 + header_len + 5, 8 + header_len + (b.len() - 8 - header_len) / 2, b.len() - 3] {
        let mut c = b.clone();
        c[off] ^= 0x04;
        let e = load(&c);
        assert!(e.contains("corrupt"), "a flipped data bit at {off}: {e}");
    }
    // the same data under a wrong shape (the checksum covers the data, so the shape check speaks)
    let feix = t.types[0].feix_id;
    let e = load(&rewrite(&b, |m| m.get_mut(&format!("pooled.{feix}.mean")).unwrap().0 = vec![8, NUM_STEPS]));
    assert!(e.contains(&format!("pooled.{feix}.mean")) && e.contains("[8, 46]") && e.contains("expected F64 [46, 8]"), "{e}");
    let e = load(&rewrite(&b, |m| {
        let s = &mut m.get_mut(&format!("gmm.{feix}.covariances")).unwrap().0;
        *s = vec![s.iter().product()];
    }));
    assert!(e.contains(&format!("gmm.{feix}.covariances")) && e.contains("expected F64 [5, 9, 9]"), "{e}");
    // a missing tensor
    let e = load(&rewrite(&b, |m| {
        m.remove(&format!("pooled.{feix}.var"));
    }));
    assert!(e.contains("corrupt") || e.contains("tensors"), "{e}");
    // another kind of model file is refused by its format
    let m = trained(0);
    let e = load(&m.to_bytes().unwrap());
    assert!(e.contains("synergrasp-dynamic-temporal"), "{e}");
    assert!(matches!(DynamicTemporal::load(common::temp_path("absent.safetensors")), Err(SynergiesError::Io { .. })));
}

#[test]
fn settings_that_json_cannot_hold_are_refused_on_save() {
    let (_, _, mut t) = fitted();
    t.sample.correlation_time = f64::INFINITY;
    let e = t.to_bytes().unwrap_err().to_string();
    assert!(e.contains("sample.correlation_time"), "{e}");
}

//! The shipped default synergy models (`env/assets/models/`, made by `scripts/ship-models`): they
//! load, they belong together, and they are re-creatable: the default demonstrations recorded
//! again in this process have the data set hash of their headers, and the static model and the
//! dynamic space's per-type models fitted again on them are bitwise the shipped ones, and the
//! shipped recording summary is theirs. (The dynamic model's training, about 4 minutes, is not
//! repeated here.)
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::time::Instant;

use synergrasp_policies::record::{RecordConfig, Recording, record_dataset};
use synergrasp_synergies::dynamic::{DynamicModel, DynamicTemporal};
use synergrasp_synergies::gmm::{GmmConfig, SampleConfig};
use synergrasp_synergies::pca::pattern_rmse;
use synergrasp_synergies::{StaticConfig, StaticModel};

fn models_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../env/assets/models")
}

struct Shipped {
    static_model: StaticModel,
    dynamic: DynamicModel,
    temporal: DynamicTemporal,
}

fn shipped() -> Shipped {
    let d = models_dir();
    let hint = "re-create the shipped models with scripts/ship-models";
    Shipped {
        static_model: StaticModel::load(d.join("static.safetensors")).unwrap_or_else(|e| panic!("{e} ({hint})")),
        dynamic: DynamicModel::load(d.join("dynamic.safetensors")).unwrap_or_else(|e| panic!("{e} ({hint})")),
        temporal: DynamicTemporal::load(d.join("dynamic_temporal.safetensors")).unwrap_or_else(|e| panic!("{e} ({hint})")),
    }
}

/// The default demonstrations, recorded once per test process.
fn recorded() -> &'static Recording {
    static REC: OnceLock<Recording> = OnceLock::new();
    REC.get_or_init(|| {
        // the recording's unstable attempts make MuJoCo warn: collected, as `synergrasp demos`
        // does, instead of printed into the test log and appended to MUJOCO_LOG.TXT
        synergrasp_env::mujoco_warnings::install();
        let t0 = Instant::now();
        let rec = record_dataset(&RecordConfig::default(), &()).expect("the default recording");
        let warnings: usize = synergrasp_env::mujoco_warnings::collected().iter().map(|(_, n)| n).sum();
        eprintln!("recorded the default demonstrations ({} grasps) in {:.1} s; MuJoCo warned {warnings} times", rec.dataset.len(), t0.elapsed().as_secs_f64());
        rec
    })
}

#[test]
fn shipped_models_load_and_belong_together() {
    let s = shipped();
    let hash = &s.static_model.dataset_hash;
    assert!(hash.starts_with("sha256:") && hash.len() == 7 + 64, "{hash}");
    assert_eq!(&s.dynamic.dataset_hash, hash, "the static and the dynamic model were made from different data sets");
    assert_eq!(&s.temporal.dataset_hash, hash, "the temporal model was fitted to another data set");
    s.temporal.check_matches(&s.dynamic).unwrap();
    DynamicTemporal::load_for(models_dir().join("dynamic_temporal.safetensors"), &s.dynamic).unwrap();
    assert_eq!(s.static_model.max_force_n, s.dynamic.max_force_n);
    // the defaults: k = 8 static synergies, the full schedule, every type in both spaces
    assert_eq!(s.static_model.k(), 8);
    assert_eq!(s.static_model.config, StaticConfig::default());
    assert_eq!(s.dynamic.epochs_trained, s.dynamic.config.epochs_pretrain + s.dynamic.config.epochs_full);
    assert_eq!(s.dynamic.config, synergrasp_synergies::dynamic::DynamicConfig::default());
    assert_eq!((&s.temporal.gmm, &s.temporal.sample), (&GmmConfig::default(), &SampleConfig::default()));
    let st: Vec<(u8, usize)> = s.static_model.types.iter().map(|t| (t.feix_id, t.num_grasps)).collect();
    let dy: Vec<(u8, usize)> = s.temporal.types.iter().map(|t| (t.feix_id, t.num_grasps)).collect();
    assert_eq!(st, dy);
    let n = s.dynamic.split.train.len() + s.dynamic.split.val.len() + s.dynamic.split.test.len();
    assert_eq!(n, st.iter().map(|t| t.1).sum::<usize>());
    // the files are small enough to ship in the repository
    for f in ["static.safetensors", "dynamic.safetensors", "dynamic_temporal.safetensors"] {
        let len = std::fs::metadata(models_dir().join(f)).unwrap().len();
        assert!(len < 256 * 1024, "{f}: {len} bytes");
    }
}

#[test]
fn shipped_models_are_recreated_from_the_default_demonstrations() {
    let s = shipped();
    let rec = recorded();
    let ds = &rec.dataset;
    assert_eq!(
        ds.content_hash(),
        s.static_model.dataset_hash,
        "the default demonstrations recorded now differ from those the shipped models were made from: \
         the demonstrator or the world changed; re-create the models with scripts/ship-models"
    );
    // the shipped recording summary (the environment reads its pilot table) is this recording's,
    // but for the wall time
    let mut summary = serde_json::to_value(&rec.summary).unwrap();
    summary.as_object_mut().unwrap().remove("wall_s");
    let shipped_summary: serde_json::Value = serde_json::from_slice(&std::fs::read(models_dir().join("demos_summary.json")).unwrap()).unwrap();
    assert_eq!(summary, shipped_summary, "env/assets/models/demos_summary.json is not the default recording's summary");
    // the fits after the recording are deterministic: bitwise the shipped files
    let (refit, _) = StaticModel::fit(ds, &StaticConfig::default()).unwrap();
    assert_eq!(refit.to_bytes().unwrap(), std::fs::read(models_dir().join("static.safetensors")).unwrap());
    let temporal = DynamicTemporal::fit(&s.dynamic, ds, &GmmConfig::default(), &SampleConfig::default()).unwrap();
    assert_eq!(temporal, s.temporal);
    assert_eq!(temporal.to_bytes().unwrap(), std::fs::read(models_dir().join("dynamic_temporal.safetensors")).unwrap());
    // the dynamic model reproduces the demonstrations (a grasp's RMSE over its 46 x 18 values,
    // averaged over grasps, as `synergrasp evaluate` reports it) within the bar: 2.0 % of
    // the max force on the test split (the paper: 1.99 %); an untrained model is near 9 %.
    let per_grasp = |idx: &[usize]| {
        let pats: Vec<_> = idx.iter().map(|&i| ds.forces[i]).collect();
        let rec = s.dynamic.reconstruct(&pats);
        pats.iter().zip(&rec).map(|(p, r)| pattern_rmse(p, r)).sum::<f64>() / idx.len() as f64
    };
    let all: Vec<usize> = (0..ds.len()).collect();
    let (rmse_test, rmse_all) = (per_grasp(&s.dynamic.split.test), per_grasp(&all));
    eprintln!("dynamic reconstruction RMSE (mean over grasps): test {:.3} %, all {:.3} % of the max force", 100.0 * rmse_test, 100.0 * rmse_all);
    assert!(rmse_test <= 0.020, "test split RMSE {:.3} % of the max force", 100.0 * rmse_test);
    assert!(rmse_all <= 0.020, "all grasps RMSE {:.3} % of the max force", 100.0 * rmse_all);
}

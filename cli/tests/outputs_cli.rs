//! No command overwrites what it reads or ships: options that write are outputs by name, an
//! existing file is kept without `--force`, and the shipped assets are refused.
mod common;

use common::{s, synergrasp, temp_dir};
use std::path::Path;

use synergrasp_synergies::Dataset;

/// A data set of 12 grasps of one type (evaluate refuses its outputs before fitting it).
fn small_dataset() -> Dataset {
    let mut ds = Dataset::new(10.0);
    for g in 0..12 {
        let mut p = [[0.0f32; 18]; 46];
        for (i, frame) in p.iter_mut().enumerate() {
            frame[g % 3] = 0.5 * i as f32 / 45.0;
        }
        ds.forces.push(p);
        ds.grasp_type.push(9);
        ds.object_id.push(0);
    }
    ds
}

/// The long options of a subcommand, from its `--help`.
fn options(cmd: &str) -> Vec<String> {
    let o = synergrasp(&[cmd, "--help"]);
    assert!(o.status.success());
    String::from_utf8_lossy(&o.stdout)
        .lines()
        .map(str::trim_start)
        .filter(|l| l.starts_with('-'))
        .filter_map(|l| l.split([' ', ',']).find(|w| w.starts_with("--")).map(str::to_owned))
        .collect()
}

#[test]
fn every_option_that_writes_is_named_as_an_output() {
    // the options that write, per command; every other option of these commands only reads
    let writers: &[(&str, &[&str])] = &[
        ("evaluate", &["--out", "--save-plots", "--save-static-model"]),
        ("demos", &["--out", "--save-summary"]),
        ("train-dynamic", &["--out", "--save-temporal", "--save-json"]),
        ("check", &["--save-json"]),
        ("rollout", &["--save-trajectory"]),
        ("scene", &["--out"]),
        ("ablate", &["--out"]),
        ("calibrate", &["--out"]),
        ("assets", &["--out"]),
    ];
    for (cmd, outs) in writers {
        let opts = options(cmd);
        for o in *outs {
            assert!(opts.iter().any(|x| x == o), "{cmd} has no {o}: {opts:?}");
        }
        assert!(opts.iter().any(|x| x == "--force"), "{cmd} has no --force: {opts:?}");
        for o in &opts {
            let named_out = o == "--out" || o.starts_with("--save-");
            assert_eq!(named_out, outs.contains(&o.as_str()), "{cmd} {o}: an output name on an option that does not write, or the reverse");
        }
    }
    // the names that read as inputs, which evaluate once wrote to
    let evaluate = options("evaluate");
    for gone in ["--model", "--json", "--plots"] {
        assert!(!evaluate.iter().any(|x| x == gone), "evaluate still has {gone}");
    }
}

#[test]
fn an_existing_file_is_kept_without_force() {
    let dir = temp_dir("outputs");
    let kept = dir.join("scene.xml");
    std::fs::write(&kept, "keep me").unwrap();
    let o = synergrasp(&["scene", "--object", "mug", "--grasp", "medium_wrap", "--out", s(&kept)]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("--force") && e.contains("scene.xml"), "{e}");
    assert_eq!(std::fs::read_to_string(&kept).unwrap(), "keep me");
    let o = synergrasp(&["scene", "--object", "mug", "--grasp", "medium_wrap", "--out", s(&kept), "--force"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(std::fs::read_to_string(&kept).unwrap().starts_with("<mujoco"));

    // evaluate refuses once its data is read, before it fits anything
    let data = dir.join("d.npz");
    small_dataset().save(&data).unwrap();
    let json = dir.join("e.json");
    std::fs::write(&json, "{}").unwrap();
    let o = synergrasp(&["evaluate", "--data", s(&data), "--out", s(&json)]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("pass --force"), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read_to_string(&json).unwrap(), "{}");
    let model = dir.join("static.safetensors");
    std::fs::write(&model, "a model").unwrap();
    let o = synergrasp(&["evaluate", "--data", s(&data), "--out", s(&dir.join("new.json")), "--save-static-model", s(&model)]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("--save-static-model"), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read_to_string(&model).unwrap(), "a model");
    assert!(!dir.join("new.json").exists(), "nothing written before the refusal");

    // a non-empty folder
    let plots = dir.join("plots");
    std::fs::create_dir_all(&plots).unwrap();
    std::fs::write(plots.join("mine.png"), "x").unwrap();
    let o = synergrasp(&["ablate", "--out", s(&plots)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("not empty"), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_shipped_assets_are_refused_even_with_force() {
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("../env/assets/models/dynamic.safetensors");
    let before = std::fs::read(&shipped).unwrap();
    let dir = temp_dir("assets");
    // the case: the flag read as an input, given the shipped dynamic model
    let data = dir.join("d.npz");
    small_dataset().save(&data).unwrap();
    let o = synergrasp(&["evaluate", "--data", s(&data), "--out", s(&dir.join("e.json")), "--save-static-model", s(&shipped), "--force"]);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("shipped assets"), "{e}");
    let o = synergrasp(&["scene", "--object", "mug", "--grasp", "medium_wrap", "--out", s(&shipped.with_file_name("x.xml")), "--force"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!shipped.with_file_name("x.xml").exists());
    assert_eq!(std::fs::read(&shipped).unwrap(), before);
    std::fs::remove_dir_all(&dir).ok();
}

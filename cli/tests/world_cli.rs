//! The world subcommands end to end: list, scene, errors.
use std::process::Command;

fn synergrasp(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_synergrasp")).args(args).output().unwrap()
}

#[test]
fn list_grasps_json_has_the_16_types_with_feix_ids_and_objects() {
    let out = synergrasp(&["list", "grasps", "--json"]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let a = v.as_array().unwrap();
    assert_eq!(a.len(), 16);
    assert_eq!(a[0]["name"], "small_diameter");
    assert_eq!(a[0]["feix_id"], 2);
    assert!(a.iter().all(|g| !g["objects"].as_array().unwrap().is_empty()));
    let objects: serde_json::Value = serde_json::from_slice(&synergrasp(&["list", "objects", "--json"]).stdout).unwrap();
    assert_eq!(objects.as_array().unwrap().len(), 14);
    let channels: serde_json::Value = serde_json::from_slice(&synergrasp(&["list", "channels", "--json"]).stdout).unwrap();
    assert_eq!(channels[17]["name"], "palm_distal_ulnar");
}

#[test]
fn scene_writes_a_self_contained_mjcf_and_bad_names_exit_2_with_the_valid_ones() {
    let dir = std::env::temp_dir().join(format!("synergrasp-scene-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("scene.xml");
    let o = synergrasp(&["scene", "--object", "marker", "--grasp", "palmar_pinch", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let xml = std::fs::read_to_string(&out).unwrap();
    assert!(xml.contains("<key name=\"palmar_pinch\"") && !xml.contains("<include"));
    let bad = synergrasp(&["scene", "--object", "teapot", "--grasp", "tripod", "--out", out.to_str().unwrap()]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("wood_block"));
    std::fs::remove_dir_all(&dir).ok();
}

/// `calibrate --object` re-calibrates one object and copies the others from the embedded table:
/// calibrating the card again reproduces the shipped table exactly (the calibration is
/// deterministic and the shipped table is its output). Unknown names exit 2 with the valid ones,
/// for `check --object` too.
#[test]
fn calibrating_one_object_reproduces_the_shipped_table_and_bad_names_exit_2() {
    let dir = std::env::temp_dir().join(format!("synergrasp-calibrate-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("preshapes.json");
    let o = synergrasp(&["calibrate", "--object", "card", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("card         lateral              held"));
    let parse = |s: &str| serde_json::from_str::<serde_json::Value>(s).unwrap();
    let shipped = include_str!("../../env/assets/preshapes.json");
    assert_eq!(parse(&std::fs::read_to_string(&out).unwrap()), parse(shipped));
    for cmd in [&["calibrate", "--object", "teapot", "--out", out.to_str().unwrap()][..], &["check", "--object", "teapot"][..]] {
        let bad = synergrasp(cmd);
        assert_eq!(bad.status.code(), Some(2), "{cmd:?}");
        assert!(String::from_utf8_lossy(&bad.stderr).contains("wood_block"), "{cmd:?}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn check_with_jittered_starts_counts_each_pairs_holds_and_refuses_bad_counts() {
    let dir = std::env::temp_dir().join(format!("synergrasp-check-starts-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let json = dir.join("check.json");
    let o = synergrasp(&["check", "--object", "box", "--starts", "3", "--save-json", json.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("of 3 starts held") && stdout.contains("trials held over 3 starts per grasp"), "{stdout}");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let (pre, jit) = (v["preshape"].as_array().unwrap(), v["jittered"].as_array().unwrap());
    assert_eq!(jit.len(), 2 * pre.len());
    // a jittered start is not the pre-shape: its trial differs
    assert_ne!(pre[0]["displacement"], jit[0]["displacement"]);
    for bad in [&["check", "--starts", "0"][..], &["check", "--start-noise", "nan"][..]] {
        assert_eq!(synergrasp(bad).status.code(), Some(2), "{bad:?}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

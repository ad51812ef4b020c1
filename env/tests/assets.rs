//! The committed MJCF files in env/assets are the generator's output, and they load.
use std::path::Path;

use mujoco_rs::prelude::*;
use synergrasp_env::World;
use synergrasp_env::assets::asset_files;

#[test]
fn committed_asset_files_are_current_and_scene_files_load_with_their_includes() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets");
    for (rel, content) in asset_files(&Default::default()).unwrap() {
        let committed = std::fs::read_to_string(dir.join(&rel))
            .unwrap_or_else(|e| panic!("{rel}: {e}; run `synergrasp assets --out env/assets`"));
        assert!(committed == content, "{rel} is stale: run `synergrasp assets --out env/assets`");
    }
    for name in ["marker", "pitcher", "card"] {
        let model = MjModel::from_xml(dir.join(format!("scenes/scene_{name}.xml"))).unwrap();
        let world = World::new(&Default::default(), name).unwrap();
        let (a, b) = (model.ffi(), world.model().ffi());
        assert_eq!((a.nq, a.nu, a.nsensor, a.nkey, a.ngeom), (b.nq, b.nu, b.nsensor, b.nkey, b.ngeom), "{name}");
    }
    MjModel::from_xml(dir.join("hand/rh_hand.xml")).unwrap();
}

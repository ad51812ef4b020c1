//! The MJCF files that ship in `env/assets/`, written from the worlds they describe.

use crate::error::Result;
use crate::hand::HandSpec;
use crate::objects::objects;
use crate::scene::{hand_file, object_file, scene_file};
use crate::world::World;

/// The asset files of every object's scene, as (path relative to the assets folder, content):
/// `hand/rh_hand.xml`, `objects/<name>.xml` and `scenes/scene_<name>.xml` (menagerie's layout:
/// a scene file includes the hand). `synergrasp assets --out env/assets` writes them; a test
/// checks that the committed ones are current.
pub fn asset_files(hand: &HandSpec) -> Result<Vec<(String, String)>> {
    let mut files = vec![("hand/rh_hand.xml".to_string(), hand_file(hand))];
    for o in objects() {
        let world = World::new(hand, o.name)?;
        files.push((format!("objects/{}.xml", o.name), object_file(&o)));
        files.push((format!("scenes/scene_{}.xml", o.name), scene_file(&o, &world.keyframes)));
    }
    Ok(files)
}

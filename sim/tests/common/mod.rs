//! What the tests of `wivi-sim` share beyond `wivi-test-support` (which knows no scene type):
//! the default building, loaded.
#![allow(dead_code)]

use wivi_sim::Scene;

/// The default building, `scenes/teaching-building.toml`, which must load.
pub fn building() -> Scene {
    let path = wivi_test_support::building_toml();
    Scene::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

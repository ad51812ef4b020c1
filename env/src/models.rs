//! The synergy models an environment decodes actions with: the static model (PCA + per-type GMMs),
//! the dynamic model (LSTM autoencoder) and its per-type GMR in the latent space.

use std::path::Path;
use std::sync::Arc;

use synergrasp_synergies::StaticModel;
use synergrasp_synergies::dynamic::DynamicModel;
use synergrasp_synergies::dynamic::temporal::DynamicTemporal;

use crate::error::{EnvError, Result};

/// The three model files, loaded.
#[derive(Clone, Debug)]
pub struct SynergyModels {
    /// PCA synergies and the per-type GMMs over (t, s).
    pub static_model: StaticModel,
    /// The LSTM autoencoder.
    pub dynamic: DynamicModel,
    /// Per-type GMR in the dynamic model's latent space.
    pub temporal: DynamicTemporal,
    /// The (object, grasp type) pairs the demonstrations behind the models hold (their pilot
    /// held at least once), when known: the shipped models know theirs
    /// (`env/assets/models/demos_summary.json`); models loaded from files know them when a
    /// `demos_summary.json` (of `synergrasp demos --save-summary`) lies next to the dynamic model.
    pub recorded_pairs: Option<Vec<(String, String)>>,
}

fn model_error(what: &str, e: impl std::fmt::Display) -> EnvError {
    EnvError::Model { message: format!("{what}: {e}") }
}

impl SynergyModels {
    /// Loads the three files; `None` takes the shipped model of that kind.
    pub fn load(static_path: Option<&Path>, dynamic_path: Option<&Path>, temporal_path: Option<&Path>) -> Result<Arc<SynergyModels>> {
        if static_path.is_none() && dynamic_path.is_none() && temporal_path.is_none() {
            return shipped();
        }
        let ship = if static_path.is_none() || dynamic_path.is_none() || temporal_path.is_none() { Some(shipped()?) } else { None };
        let static_model = match static_path {
            Some(p) => StaticModel::load(p).map_err(|e| model_error("static model", e))?,
            None => ship.as_ref().expect("shipped loaded").static_model.clone(),
        };
        let dynamic = match dynamic_path {
            Some(p) => DynamicModel::load(p).map_err(|e| model_error("dynamic model", e))?,
            None => ship.as_ref().expect("shipped loaded").dynamic.clone(),
        };
        let temporal = match temporal_path {
            Some(p) => DynamicTemporal::load(p).map_err(|e| model_error("dynamic temporal model", e))?,
            None => ship.as_ref().expect("shipped loaded").temporal.clone(),
        };
        let name = |p: Option<&Path>| p.map_or("the shipped one".to_string(), |p| p.display().to_string());
        let mut models = Self::from_parts(static_model, dynamic, temporal).map_err(|e| {
            model_error(
                &format!("static model {}, dynamic model {}, dynamic temporal model {}", name(static_path), name(dynamic_path), name(temporal_path)),
                e,
            )
        })?;
        // the demonstrations' pilot table, next to the dynamic model when it comes from a file
        let summary = match dynamic_path {
            Some(p) => p.parent().map(|d| d.join("demos_summary.json")).filter(|s| s.exists()),
            None => None,
        };
        let pairs = match summary {
            Some(s) => {
                let text = std::fs::read_to_string(&s).map_err(|e| model_error(&s.display().to_string(), e))?;
                Some(recorded_pairs(&text).map_err(|e| model_error(&s.display().to_string(), e))?)
            }
            None => ship.as_ref().and_then(|m| m.recorded_pairs.clone()),
        };
        Arc::get_mut(&mut models).expect("just made").recorded_pairs = pairs;
        Ok(models)
    }

    /// Checks that the parts belong together.
    pub fn from_parts(static_model: StaticModel, dynamic: DynamicModel, temporal: DynamicTemporal) -> Result<Arc<SynergyModels>> {
        temporal.check_matches(&dynamic).map_err(|e| model_error("dynamic temporal model", e))?;
        if (static_model.max_force_n - dynamic.max_force_n).abs() > 1e-9 * static_model.max_force_n {
            return Err(model_error(
                "models",
                format!("the static model's F_max is {} N, the dynamic model's {} N: they were fitted to different data", static_model.max_force_n, dynamic.max_force_n),
            ));
        }
        Ok(Arc::new(SynergyModels { static_model, dynamic, temporal, recorded_pairs: None }))
    }
}

const SHIPPED_STATIC: &[u8] = include_bytes!("../assets/models/static.safetensors");
const SHIPPED_DYNAMIC: &[u8] = include_bytes!("../assets/models/dynamic.safetensors");
const SHIPPED_TEMPORAL: &[u8] = include_bytes!("../assets/models/dynamic_temporal.safetensors");
const SHIPPED_SUMMARY: &str = include_str!("../assets/models/demos_summary.json");

/// The pairs whose pilot demonstrations held at least once, from a `synergrasp demos --save-summary`
/// file (its `pilot` rows: object, grasp type, held, tried).
pub fn recorded_pairs(summary_json: &str) -> Result<Vec<(String, String)>> {
    #[derive(serde::Deserialize)]
    struct Summary {
        pilot: Vec<(String, String, usize, usize)>,
    }
    let s: Summary = serde_json::from_str(summary_json).map_err(|e| model_error("demonstration summary", e))?;
    Ok(s.pilot.into_iter().filter(|p| p.2 > 0).map(|(o, g, _, _)| (o, g)).collect())
}

/// The shipped models (`env/assets/models/`, embedded in the binary; how they were made:
/// `env/assets/models/README.md`), parsed once per process.
pub fn shipped() -> Result<Arc<SynergyModels>> {
    static CELL: std::sync::OnceLock<std::result::Result<Arc<SynergyModels>, String>> = std::sync::OnceLock::new();
    CELL.get_or_init(|| {
        let s = StaticModel::from_bytes(SHIPPED_STATIC).map_err(|e| format!("shipped static model: {e}"))?;
        let d = DynamicModel::from_bytes(SHIPPED_DYNAMIC).map_err(|e| format!("shipped dynamic model: {e}"))?;
        let t = DynamicTemporal::from_bytes(SHIPPED_TEMPORAL).map_err(|e| format!("shipped dynamic temporal model: {e}"))?;
        let mut m = SynergyModels::from_parts(s, d, t).map_err(|e| e.to_string())?;
        Arc::get_mut(&mut m).expect("just made").recorded_pairs = Some(recorded_pairs(SHIPPED_SUMMARY).map_err(|e| e.to_string())?);
        Ok(m)
    })
    .clone()
    .map_err(|message| EnvError::Model { message })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_build_checks_the_formats_the_readers_expect() {
        // build.rs refuses a shipped file whose header names another kind; its names must be
        // the ones the readers check
        assert_eq!(env!("SHIPPED_STATIC_FORMAT"), synergrasp_synergies::model_io::STATIC_FORMAT);
        assert_eq!(env!("SHIPPED_DYNAMIC_FORMAT"), synergrasp_synergies::dynamic::io::DYNAMIC_FORMAT);
        assert_eq!(env!("SHIPPED_TEMPORAL_FORMAT"), synergrasp_synergies::dynamic::temporal::TEMPORAL_FORMAT);
    }

    #[test]
    fn the_shipped_models_parse_and_belong_together() {
        let m = shipped().unwrap();
        assert!(m.recorded_pairs.as_ref().is_some_and(|p| !p.is_empty()));
        // each slot's bytes are refused by the other slots' readers
        assert!(StaticModel::from_bytes(SHIPPED_DYNAMIC).is_err());
        assert!(DynamicModel::from_bytes(SHIPPED_STATIC).is_err());
        assert!(DynamicTemporal::from_bytes(SHIPPED_STATIC).is_err());
    }
}

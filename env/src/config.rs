//! The environment's configuration: one serde struct, every field with its default. The Python
//! keywords of `gymnasium.make("synergrasp/Grasp-v1", ...)` carry the same names.

use std::fmt;
use std::path::PathBuf;
use std::str::FromStr;

use serde::{Deserialize, Serialize};
use synergrasp_synergies::taxonomy;

use crate::error::{EnvError, Result};
use crate::objects::objects;

/// The space the agent acts in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ActionType {
    /// The 8-D latent space of the LSTM autoencoder; one decoder step per control step, its
    /// hidden state carried through the episode (the default).
    #[default]
    Dynamic,
    /// The first k PCA synergies (`synergies` = k): f = mu + W_k^T s.
    Static,
    /// The 18 contact-force targets themselves.
    Raw,
}

/// How an action maps into the space.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ActionMode {
    /// a in [-1, 1] spans the space's range: s = c + a * h, with c and h the centre and half
    /// width of the human-like region (see [`crate::actions`]); raw: f = (a + 1) / 2 * F_max.
    #[default]
    Absolute,
    /// a is an offset around the grasp type's human-like mean, in units of its GMR standard
    /// deviation: s = E_g(t) + residual_scale * a * sd_g(t). The zero action is the human prior.
    Residual,
}

/// Which reward the environment pays (see [`crate::GraspEnv`]'s "Rewards" for the formulas).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RewardVersion {
    /// The first release's reward (Gymnasium id `synergrasp/Grasp-v0`): epsilon of the contact
    /// forces / F_max, which grows with squeeze, plus 1 per lifting step held. Kept so that
    /// results made with it can be reproduced; weights `epsilon_weight` and `hold_weight`.
    V0,
    /// The default (`synergrasp/Grasp-v1`): the scale-free quality `epsilon_relative`, a success
    /// bonus at the last step when the grasp held, the effort cost and the drop penalty;
    /// weights `quality_weight` and `success_weight` (docs/decisions/reward.md).
    #[default]
    V1,
}

macro_rules! named_enum {
    ($t:ident, $field:literal, $($v:ident => $n:literal),*) => {
        impl $t {
            /// The name used in configuration files, Python keywords and the CLI.
            pub fn name(self) -> &'static str {
                match self { $($t::$v => $n),* }
            }
        }
        impl fmt::Display for $t {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.name())
            }
        }
        impl FromStr for $t {
            type Err = EnvError;
            fn from_str(s: &str) -> Result<Self> {
                match s {
                    $($n => Ok($t::$v),)*
                    _ => Err(EnvError::InvalidValue {
                        field: $field.into(),
                        message: format!("'{s}' is not one of {}", [$($n),*].join(", ")),
                    }),
                }
            }
        }
    };
}
named_enum!(ActionType, "action_type", Dynamic => "dynamic", Static => "static", Raw => "raw");
named_enum!(ActionMode, "action_mode", Absolute => "absolute", Residual => "residual");
named_enum!(RewardVersion, "reward", V0 => "v0", V1 => "v1");

/// Configuration of a [`crate::GraspEnv`]. Unknown fields are an error (serde
/// `deny_unknown_fields`); every field has the default shown.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EnvConfig {
    /// The action space: `dynamic` (default), `static` or `raw`.
    pub action_type: ActionType,
    /// Number k of static synergies for `action_type = static`, 1..=18 (default 8). The
    /// dynamic space has 8 dimensions whatever this says.
    pub synergies: usize,
    /// `absolute` (default) or `residual`.
    pub action_mode: ActionMode,
    /// Scale of a residual action, in GMR standard deviations per unit of action (default 1.0).
    pub residual_scale: f64,
    /// Objects to draw scenarios from (default: empty = for each grasp type, the objects the
    /// demonstrator holds it on when the models know them, as the shipped ones do; else all
    /// objects that afford it). See `synergrasp list objects`.
    pub objects: Vec<String>,
    /// Grasp types to draw scenarios from. Default: empty = the 7 analysed types less those the
    /// models have no demonstrations of (with the shipped models: all 7 types, on the 14
    /// object-type pairs whose demonstrations held). A scenario is an (object, grasp type) pair
    /// the object affords; reset draws one uniformly.
    pub grasp_types: Vec<String>,
    /// Shorthand for `objects = [object]` (default none).
    pub object: Option<String>,
    /// Shorthand for `grasp_types = [grasp_type]` (default none).
    pub grasp_type: Option<String>,
    /// Physics steps (2 ms) per control step (default 20; the episode of 46 control steps then
    /// lasts 1.84 s, as the demonstrations).
    pub frame_skip: usize,
    /// The reward: `v1` (default) or `v0` (the first release's, for reproducing its results).
    /// Each version reads its own weights; setting a weight of the other version away from its
    /// default is an error.
    pub reward: RewardVersion,
    /// Reward v1: weight w_q of the scale-free grasp-quality term (default 20.0).
    pub quality_weight: f64,
    /// Reward v1: the success bonus w_success, paid once at the last step when the grasp held
    /// (default 5.0).
    pub success_weight: f64,
    /// Reward v0: weight w_eps of the epsilon term (default 10.0).
    pub epsilon_weight: f64,
    /// Reward v0: weight w_hold of the per-step holding term (default 1.0).
    pub hold_weight: f64,
    /// Weight w_effort of the force-effort cost, both versions (default 0.5).
    pub effort_weight: f64,
    /// Weight w_drop of the drop penalty, both versions (default 10.0).
    pub drop_weight: f64,
    /// The object counts as dropped, and the episode terminates, when after the lift's start it
    /// moved more than this from its place in the palm (m, default 0.03).
    pub drop_distance_m: f64,
    /// Range [lo, hi] of the object's mass scale, drawn uniformly per episode (default
    /// [0.5, 2.0]: an everyday object from half to twice its nominal load, as a container from
    /// nearly empty to full; docs/decisions/task-randomisation.md). A size scale s multiplies
    /// the mass again by s^3.
    pub mass_scale_range: [f64; 2],
    /// Range of the object's size scale, about its origin on the table (default [0.9, 1.1]).
    /// The pre-shapes are calibrated for the nominal size; an enlarged object would start inside
    /// the hand, so the reset opens the hand out of it ([`crate::World::open_out_of_object`]).
    pub size_scale_range: [f64; 2],
    /// Range of the object's friction scale (default [0.5, 1.5]: the sliding friction from half
    /// to one and a half times the nominal skin-object value, a factor of three, as between
    /// slippery and rough surfaces in human precision-grip studies).
    pub friction_scale_range: [f64; 2],
    /// Half width of the uniform noise on the starting hand pose (default 0.01): each finger
    /// joint +-reset_noise_scale rad (pads +-reset_noise_scale x 0.1 m), the hand's position
    /// +-reset_noise_scale x 0.1 m per axis.
    pub reset_noise_scale: f64,
    /// The static synergy model (safetensors; default none: the shipped one).
    pub static_model: Option<PathBuf>,
    /// The dynamic synergy model (default none: the shipped one).
    pub dynamic_model: Option<PathBuf>,
    /// The dynamic model's per-grasp-type GMR (default none: the shipped one).
    pub dynamic_temporal: Option<PathBuf>,
}

impl Default for EnvConfig {
    fn default() -> Self {
        EnvConfig {
            action_type: ActionType::Dynamic,
            synergies: synergrasp_synergies::DEFAULT_K,
            action_mode: ActionMode::Absolute,
            residual_scale: 1.0,
            objects: Vec::new(),
            grasp_types: Vec::new(),
            object: None,
            grasp_type: None,
            frame_skip: 20,
            reward: RewardVersion::V1,
            quality_weight: DEFAULT_QUALITY_WEIGHT,
            success_weight: DEFAULT_SUCCESS_WEIGHT,
            epsilon_weight: DEFAULT_EPSILON_WEIGHT,
            hold_weight: DEFAULT_HOLD_WEIGHT,
            effort_weight: 0.5,
            drop_weight: 10.0,
            drop_distance_m: 0.03,
            mass_scale_range: DEFAULT_MASS_SCALE_RANGE,
            size_scale_range: DEFAULT_SIZE_SCALE_RANGE,
            friction_scale_range: DEFAULT_FRICTION_SCALE_RANGE,
            reset_noise_scale: 0.01,
            static_model: None,
            dynamic_model: None,
            dynamic_temporal: None,
        }
    }
}

/// The default task's object mass scale range (docs/decisions/task-randomisation.md).
pub const DEFAULT_MASS_SCALE_RANGE: [f64; 2] = [0.5, 2.0];
/// The default task's object size scale range.
pub const DEFAULT_SIZE_SCALE_RANGE: [f64; 2] = [0.9, 1.1];
/// The default task's object friction scale range.
pub const DEFAULT_FRICTION_SCALE_RANGE: [f64; 2] = [0.5, 1.5];

/// Reward v1's quality weight: with it the quality term is the larger part of the return of a
/// grasp that holds well (docs/decisions/reward.md).
pub const DEFAULT_QUALITY_WEIGHT: f64 = 20.0;
/// Reward v1's success bonus: larger than the effort cost of a whole episode of the human prior
/// (0.5 x 46 x mean(target) / F_max), so that holding pays more than not touching.
pub const DEFAULT_SUCCESS_WEIGHT: f64 = 5.0;
/// Reward v0's epsilon weight (the first release's).
pub const DEFAULT_EPSILON_WEIGHT: f64 = 10.0;
/// Reward v0's per-step holding weight (the first release's).
pub const DEFAULT_HOLD_WEIGHT: f64 = 1.0;

fn invalid(field: &str, message: impl Into<String>) -> EnvError {
    EnvError::InvalidValue { field: field.into(), message: message.into() }
}

impl EnvConfig {
    /// The names of the fields, in declaration order.
    pub const FIELDS: [&'static str; 24] = [
        "action_type",
        "synergies",
        "action_mode",
        "residual_scale",
        "objects",
        "grasp_types",
        "object",
        "grasp_type",
        "frame_skip",
        "reward",
        "quality_weight",
        "success_weight",
        "epsilon_weight",
        "hold_weight",
        "effort_weight",
        "drop_weight",
        "drop_distance_m",
        "mass_scale_range",
        "size_scale_range",
        "friction_scale_range",
        "reset_noise_scale",
        "static_model",
        "dynamic_model",
        "dynamic_temporal",
    ];

    /// A configuration from a JSON object. An unknown field is an error listing the valid ones;
    /// a bad value an error naming its field.
    pub fn from_json(text: &str) -> Result<EnvConfig> {
        let v: serde_json::Value = serde_json::from_str(text).map_err(|e| invalid("config", format!("not valid JSON: {e}")))?;
        Self::from_value(v)
    }

    /// [`Self::from_json`] from a parsed value.
    pub fn from_value(v: serde_json::Value) -> Result<EnvConfig> {
        let serde_json::Value::Object(map) = &v else {
            return Err(invalid("config", format!("must be a JSON object of fields, got {v}")));
        };
        for (k, val) in map {
            if !Self::FIELDS.contains(&k.as_str()) {
                return Err(invalid(k, format!("is not a configuration field; valid fields: {}", Self::FIELDS.join(", "))));
            }
            let one = serde_json::Value::Object([(k.clone(), val.clone())].into_iter().collect());
            serde_json::from_value::<EnvConfig>(one).map_err(|e| invalid(k, format!("{val} is not valid: {e}")))?;
        }
        serde_json::from_value(v).map_err(|e| invalid("config", e.to_string()))
    }

    /// Checks every field; the error names the field, what is wrong and what is valid.
    pub fn validate(&self) -> Result<()> {
        if self.action_type == ActionType::Static && !(1..=synergrasp_synergies::NUM_CHANNELS).contains(&self.synergies) {
            return Err(invalid("synergies", format!("{} is not in 1..=18", self.synergies)));
        }
        if self.frame_skip == 0 || self.frame_skip > 1000 {
            return Err(invalid("frame_skip", format!("{} is not in 1..=1000", self.frame_skip)));
        }
        for (name, v) in [
            ("residual_scale", self.residual_scale),
            ("quality_weight", self.quality_weight),
            ("success_weight", self.success_weight),
            ("epsilon_weight", self.epsilon_weight),
            ("hold_weight", self.hold_weight),
            ("effort_weight", self.effort_weight),
            ("drop_weight", self.drop_weight),
            ("reset_noise_scale", self.reset_noise_scale),
        ] {
            if !v.is_finite() || v < 0.0 {
                return Err(invalid(name, format!("{v} must be a finite number >= 0")));
            }
        }
        // a weight the chosen reward does not read would be ignored in silence: say so instead
        let (unread, other): (&[(&str, f64, f64)], RewardVersion) = match self.reward {
            RewardVersion::V1 => (&[("epsilon_weight", self.epsilon_weight, DEFAULT_EPSILON_WEIGHT), ("hold_weight", self.hold_weight, DEFAULT_HOLD_WEIGHT)], RewardVersion::V0),
            RewardVersion::V0 => (&[("quality_weight", self.quality_weight, DEFAULT_QUALITY_WEIGHT), ("success_weight", self.success_weight, DEFAULT_SUCCESS_WEIGHT)], RewardVersion::V1),
        };
        if let Some((name, v, _)) = unread.iter().find(|(_, v, d)| v != d) {
            return Err(invalid(name, format!("{v} is set, but {name} is a weight of reward {other}, and this configuration's reward is {}; set reward = \"{other}\" or leave {name} at its default", self.reward)));
        }
        if !(self.drop_distance_m.is_finite() && self.drop_distance_m > 0.0) {
            return Err(invalid("drop_distance_m", format!("{} must be a finite number > 0", self.drop_distance_m)));
        }
        if self.reset_noise_scale > 0.2 {
            return Err(invalid("reset_noise_scale", format!("{} is more than 0.2", self.reset_noise_scale)));
        }
        for (name, [lo, hi], max) in
            [("mass_scale_range", self.mass_scale_range, 10.0), ("size_scale_range", self.size_scale_range, 1.5), ("friction_scale_range", self.friction_scale_range, 10.0)]
        {
            if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo <= hi && hi <= max) {
                return Err(invalid(name, format!("[{lo}, {hi}] must satisfy 0 < lo <= hi <= {max}")));
            }
        }
        if self.object.is_some() && !self.objects.is_empty() {
            return Err(invalid("object", "give either `object` or `objects`, not both"));
        }
        if self.grasp_type.is_some() && !self.grasp_types.is_empty() {
            return Err(invalid("grasp_type", "give either `grasp_type` or `grasp_types`, not both"));
        }
        self.scenarios().map(|_| ())
    }

    /// The scenarios (object, grasp type) this configuration draws from, in object order then the
    /// object's affordance order; an error when a name is unknown or no pair is afforded.
    pub fn scenarios(&self) -> Result<Vec<(&'static str, &'static str)>> {
        let all = objects();
        let object_names: Vec<String> = match &self.object {
            Some(o) => vec![o.clone()],
            None => self.objects.clone(),
        };
        for o in &object_names {
            crate::world::find_object(o)?;
        }
        let grasp_names: Vec<String> = match &self.grasp_type {
            Some(g) => vec![g.clone()],
            None => self.grasp_types.clone(),
        };
        for g in &grasp_names {
            crate::world::find_grasp(g)?;
        }
        let mut out = Vec::new();
        for o in &all {
            if !object_names.is_empty() && !object_names.iter().any(|n| n == o.name) {
                continue;
            }
            for (g, _) in &o.affordances {
                let gt = taxonomy::grasp_by_name(g).expect("affordances name taxonomy types");
                let wanted = if grasp_names.is_empty() { gt.analysed } else { grasp_names.iter().any(|n| n == g) };
                if wanted {
                    out.push((o.name, gt.name));
                }
            }
        }
        if out.is_empty() {
            let afforded: Vec<String> = all
                .iter()
                .filter(|o| object_names.is_empty() || object_names.iter().any(|n| n == o.name))
                .map(|o| format!("{}: {}", o.name, o.affordances.iter().map(|(g, _)| *g).collect::<Vec<_>>().join(" ")))
                .collect();
            return Err(invalid(
                "grasp_types",
                format!("no object of the selection affords the grasp types asked for; the objects afford: {}", afforded.join("; ")),
            ));
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_lists_every_field_of_the_struct() {
        let v = serde_json::to_value(EnvConfig::default()).unwrap();
        let keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
        let mut fields = EnvConfig::FIELDS.to_vec();
        let mut keys_sorted = keys.clone();
        fields.sort();
        keys_sorted.sort();
        assert_eq!(fields, keys_sorted);
    }

    #[test]
    fn json_round_trips_and_names_the_bad_field() {
        let c = EnvConfig { action_type: ActionType::Raw, objects: vec!["can".into()], ..EnvConfig::default() };
        assert_eq!(EnvConfig::from_json(&serde_json::to_string(&c).unwrap()).unwrap(), c);
        let e = EnvConfig::from_json(r#"{"frame_skip": "ten"}"#).unwrap_err().to_string();
        assert!(e.contains("frame_skip") && e.contains("ten"), "{e}");
        let e = EnvConfig::from_json(r#"{"frame_skipp": 3}"#).unwrap_err().to_string();
        assert!(e.contains("frame_skipp") && e.contains("valid fields") && e.contains("reset_noise_scale"), "{e}");
        assert!(EnvConfig::from_json("[1]").is_err());
    }
}

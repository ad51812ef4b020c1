//! The JSON problem of `synergrasp quality`, and its validation.
//!
//! ```json
//! {"contacts": [{"position": [x, y, z], "normal": [nx, ny, nz], "force": f}, ...],
//!  "friction": mu, "cone_edges": m, "center": [x, y, z], "torque_scale": lambda}
//! ```
//!
//! Every field is required (a problem file says what it computes), unknown fields are refused
//! (a misspelt field would otherwise fall back silently), and each error names the field, e.g.
//! `contacts[2].normal: must not be the zero vector`. A file holds one problem or an array of
//! them; [`parse_problems`] reports the index of the problem at fault.

use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::{Contact, GraspQuality, QualityError, QualityParams, QualitySolver, Result, wrench};

/// One grasp-quality problem.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct QualityProblem {
    /// The contacts.
    pub contacts: Vec<Contact>,
    /// Coulomb friction coefficient mu in [0, 100].
    pub friction: f64,
    /// Edges per linearised cone, >= 3.
    pub cone_edges: usize,
    /// Object centre (m).
    pub center: [f64; 3],
    /// Torque scale lambda > 0 (1/m).
    pub torque_scale: f64,
}

/// A bad problem in a file: which one (None for a file that is not JSON at all) and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}{error}", match .index { Some(i) => format!("problem {i}: "), None => String::new() })]
pub struct ProblemError {
    /// Index of the problem in the array (0 for a single problem); None for unreadable JSON.
    pub index: Option<usize>,
    /// What is wrong.
    pub error: QualityError,
}

fn number(v: &Value, field: &str) -> Result<f64> {
    v.as_f64().ok_or_else(|| QualityError::invalid(field, format!("must be a number, got {v}")))
}

fn vec3(v: &Value, field: &str) -> Result<[f64; 3]> {
    match v.as_array() {
        Some(a) if a.len() == 3 => {
            let mut out = [0.0; 3];
            for (k, x) in a.iter().enumerate() {
                out[k] = number(x, &format!("{field}[{k}]"))?;
            }
            Ok(out)
        }
        _ => Err(QualityError::invalid(field, format!("must be an array of 3 numbers, got {v}"))),
    }
}

fn object<'a>(v: &'a Value, field: &str, allowed: &[&str]) -> Result<&'a serde_json::Map<String, Value>> {
    let o = v.as_object().ok_or_else(|| {
        let what = if field.is_empty() { "the problem" } else { field };
        QualityError::invalid(what, format!("must be a JSON object, got {v}"))
    })?;
    if let Some(k) = o.keys().find(|k| !allowed.contains(&k.as_str())) {
        let path = if field.is_empty() { k.clone() } else { format!("{field}.{k}") };
        return Err(QualityError::invalid(path, format!("unknown field (expected one of {})", allowed.join(", "))));
    }
    Ok(o)
}

fn get<'a>(o: &'a serde_json::Map<String, Value>, key: &str, path: &str) -> Result<&'a Value> {
    o.get(key).ok_or_else(|| QualityError::invalid(path, "missing field"))
}

impl QualityProblem {
    /// Reads and validates one problem from a JSON value.
    pub fn from_value(v: &Value) -> Result<Self> {
        let o = object(v, "", &["contacts", "friction", "cone_edges", "center", "torque_scale"])?;
        let cs = get(o, "contacts", "contacts")?
            .as_array()
            .ok_or_else(|| QualityError::invalid("contacts", "must be an array of contacts"))?;
        let mut contacts = Vec::with_capacity(cs.len());
        for (i, c) in cs.iter().enumerate() {
            let path = format!("contacts[{i}]");
            let co = object(c, &path, &["position", "normal", "force"])?;
            contacts.push(Contact {
                position: vec3(get(co, "position", &format!("{path}.position"))?, &format!("{path}.position"))?,
                normal: vec3(get(co, "normal", &format!("{path}.normal"))?, &format!("{path}.normal"))?,
                force: number(get(co, "force", &format!("{path}.force"))?, &format!("{path}.force"))?,
            });
        }
        let m = get(o, "cone_edges", "cone_edges")?;
        let cone_edges = m
            .as_u64()
            .and_then(|m| usize::try_from(m).ok())
            .ok_or_else(|| QualityError::invalid("cone_edges", format!("must be a whole number >= 3, got {m}")))?;
        let p = Self {
            contacts,
            friction: number(get(o, "friction", "friction")?, "friction")?,
            cone_edges,
            center: vec3(get(o, "center", "center")?, "center")?,
            torque_scale: number(get(o, "torque_scale", "torque_scale")?, "torque_scale")?,
        };
        p.validate()?;
        Ok(p)
    }

    /// The parameters of this problem.
    pub fn params(&self) -> QualityParams {
        QualityParams {
            friction: self.friction,
            cone_edges: self.cone_edges,
            center: self.center,
            torque_scale: self.torque_scale,
        }
    }

    /// Checks every value (the same checks the solver makes, before any work is done).
    pub fn validate(&self) -> Result<()> {
        let params = self.params();
        wrench::validate_params(&params)?;
        wrench::prepare(&self.contacts, &params.center, false, &mut Vec::new())
    }

    /// All figures of this problem.
    pub fn evaluate(&self, solver: &mut QualitySolver) -> Result<GraspQuality> {
        solver.evaluate(&self.contacts, &self.params())
    }
}

/// Parses a file's text: one problem or an array of problems. Returns the problems and whether
/// the text was an array (the output then is an array too).
pub fn parse_problems(text: &str) -> std::result::Result<(Vec<QualityProblem>, bool), ProblemError> {
    let v: Value = serde_json::from_str(text)
        .map_err(|e| ProblemError { index: None, error: QualityError::invalid("input", format!("not valid JSON: {e}")) })?;
    match &v {
        Value::Array(items) => {
            let mut out = Vec::with_capacity(items.len());
            for (i, item) in items.iter().enumerate() {
                out.push(QualityProblem::from_value(item).map_err(|error| ProblemError { index: Some(i), error })?);
            }
            Ok((out, true))
        }
        _ => Ok((vec![QualityProblem::from_value(&v).map_err(|error| ProblemError { index: Some(0), error })?], false)),
    }
}

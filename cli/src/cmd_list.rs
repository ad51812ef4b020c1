//! `synergrasp list objects|grasps|channels [--json]`.
use std::io::Write;
use std::process::ExitCode;

use serde_json::json;
use synergrasp_env::objects::objects;
use synergrasp_synergies::{CHANNELS, GRASP_TYPES};

use crate::ListWhat;

/// Runs the subcommand.
pub fn run(what: ListWhat, as_json: bool) -> ExitCode {
    let all = objects();
    let rows: Vec<serde_json::Value> = match what {
        ListWhat::Objects => all
            .iter()
            .map(|o| {
                json!({
                    "index": o.index, "name": o.name, "description": o.description,
                    "mass_kg": o.mass, "friction": o.friction,
                    "center_of_mass": o.center_of_mass(),
                    "characteristic_radius_m": o.characteristic_radius(),
                    "grasps": o.affordances.iter().map(|(g, _)| *g).collect::<Vec<_>>(),
                })
            })
            .collect(),
        ListWhat::Grasps => GRASP_TYPES
            .iter()
            .map(|g| {
                json!({
                    "index": g.index, "name": g.name, "feix_id": g.feix_id, "class": g.class,
                    "opposition": g.opposition, "thumb_abducted": g.thumb_abducted,
                    "analysed": g.analysed,
                    "channels": g.channels.iter().map(|c| CHANNELS[c].name).collect::<Vec<_>>(),
                    "objects": all.iter().filter(|o| o.target(g.name).is_some()).map(|o| o.name).collect::<Vec<_>>(),
                })
            })
            .collect(),
        ListWhat::Channels => CHANNELS
            .iter()
            .map(|c| json!({"index": c.index, "name": c.name, "region": format!("{:?}", c.region).to_lowercase(), "description": c.description}))
            .collect(),
    };
    // a closed pipe (`| head`) ends the listing quietly
    let mut out = std::io::stdout().lock();
    if as_json {
        let _ = writeln!(out, "{}", serde_json::to_string_pretty(&rows).expect("JSON of plain values"));
    } else {
        for r in &rows {
            let extra = match what {
                ListWhat::Objects => format!("{:.3} kg  {}", r["mass_kg"].as_f64().unwrap_or(0.0), r["description"].as_str().unwrap_or("")),
                ListWhat::Grasps => format!(
                    "Feix {:>2}  {}",
                    r["feix_id"],
                    r["objects"].as_array().map(|a| a.iter().filter_map(|v| v.as_str()).collect::<Vec<_>>().join(", ")).unwrap_or_default()
                ),
                ListWhat::Channels => r["description"].as_str().unwrap_or("").to_string(),
            };
            if writeln!(out, "{:>2}  {:<20} {}", r["index"], r["name"].as_str().unwrap_or(""), extra).is_err() {
                break;
            }
        }
    }
    ExitCode::SUCCESS
}

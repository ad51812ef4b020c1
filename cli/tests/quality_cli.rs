//! `synergrasp quality` end to end: the built binary on files and stdin.
use std::io::Write;
use std::process::{Command, Stdio};

fn run(input: &str) -> (i32, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_synergrasp"))
        .args(["quality", "--input", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(input.as_bytes()).unwrap();
    let out = child.wait_with_output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8(out.stdout).unwrap(), String::from_utf8(out.stderr).unwrap())
}

/// Six contacts at the centres of the faces of a cube of half-side 1, pushing inward.
fn cube(force: f64) -> String {
    let faces = [[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, -1.0]];
    let cs: Vec<String> = faces
        .iter()
        .map(|p| format!(r#"{{"position": [{}, {}, {}], "normal": [{}, {}, {}], "force": {force}}}"#, p[0], p[1], p[2], -p[0], -p[1], -p[2]))
        .collect();
    format!(r#"{{"contacts": [{}], "friction": 0.5, "cone_edges": 8, "center": [0, 0, 0], "torque_scale": 1}}"#, cs.join(", "))
}

#[test]
fn one_problem_gives_one_object() {
    let (code, out, err) = run(&cube(1.0));
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v["epsilon"].as_f64().unwrap() > 0.0);
    assert!(v["epsilon_cone"].as_f64().unwrap() >= v["epsilon"].as_f64().unwrap());
    assert_eq!(v["force_closure"], serde_json::Value::Bool(true));
}

#[test]
fn an_array_gives_an_array_and_forces_scale_epsilon() {
    let (code, out, err) = run(&format!("[{}, {}]", cube(1.0), cube(2.0)));
    assert_eq!(code, 0, "{err}");
    let v: Vec<serde_json::Value> = serde_json::from_str(&out).unwrap();
    assert_eq!(v.len(), 2);
    let (e1, e2) = (v[0]["epsilon"].as_f64().unwrap(), v[1]["epsilon"].as_f64().unwrap());
    assert!((e2 - 2.0 * e1).abs() <= 1e-12 * e2, "{e1} {e2}");
    assert_eq!(v[0]["epsilon_unit"], v[1]["epsilon_unit"]);
}

#[test]
fn bad_input_names_problem_and_field_with_status_2() {
    let zero_normal = cube(1.0).replacen("\"normal\": [-1, -0, -0]", "\"normal\": [0, 0, 0]", 1);
    let cases = [
        (format!("[{}, {}]", cube(1.0), zero_normal), "problem 1: contacts[0].normal"),
        (cube(-1.0), "problem 0: contacts[0].force"),
        (cube(1.0).replace("\"friction\": 0.5, ", ""), "problem 0: friction: missing field"),
        (cube(1.0).replace("\"cone_edges\": 8", "\"cone_edges\": 2"), "problem 0: cone_edges"),
        (cube(1.0).replace("\"friction\": 0.5", "\"friction\": NaN"), "not valid JSON"),
        ("{".to_string(), "not valid JSON"),
    ];
    for (input, want) in cases {
        let (code, out, err) = run(&input);
        assert_eq!(code, 2, "input {input}: stdout {out} stderr {err}");
        assert!(err.contains(want), "stderr {err:?} should contain {want:?}");
        assert!(out.is_empty());
    }
}

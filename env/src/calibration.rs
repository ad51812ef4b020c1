//! The palm-offset calibration: the lattice of candidate offsets that `synergrasp calibrate`
//! tries per (object, grasp type), and the offsets it chose, embedded from
//! `env/assets/preshapes.json`.

/// The calibrated palm offsets, embedded from `env/assets/preshapes.json`: a JSON object
/// `{"<object>/<grasp>": [x, y, z], ...}` in the hand frame (m). Pairs not in it use no offset.
pub fn calibrated_offset(object: &str, grasp: &str) -> [f64; 3] {
    static TABLE: std::sync::OnceLock<std::collections::HashMap<String, [f64; 3]>> = std::sync::OnceLock::new();
    let table = TABLE.get_or_init(|| {
        serde_json::from_str(include_str!("../assets/preshapes.json")).expect("env/assets/preshapes.json is valid JSON")
    });
    table.get(&format!("{object}/{grasp}")).copied().unwrap_or([0.0; 3])
}

/// The candidate palm offsets of the calibration (hand frame, m): a lattice of the palm up to
/// 3 cm further along or back along the fingers (x), up to 2 cm towards either side (y), and
/// from 5 mm closer to 1 cm further from the object (z). (It was 3 x 3 x 2 points up to 1.5 /
/// 1 / 1 cm; a scan of this wider lattice over all 41 pairs found holds that the narrow one
/// missed: apple tripod, marker tripod, screwdriver prismatic 2 finger.)
pub const CALIBRATION_AXES: [&[f64]; 3] = [&[-0.03, -0.015, 0.0, 0.015, 0.03], &[-0.02, -0.01, 0.0, 0.01, 0.02], &[-0.005, 0.0, 0.01]];

/// The lattice of [`CALIBRATION_AXES`], x slowest and z fastest.
pub fn calibration_grid() -> Vec<[f64; 3]> {
    let [xs, ys, zs] = CALIBRATION_AXES;
    xs.iter().flat_map(|&x| ys.iter().flat_map(move |&y| zs.iter().map(move |&z| [x, y, z]))).collect()
}

/// The indices (into [`calibration_grid`]) of the lattice neighbours of point `i`: one step
/// along one axis, either way (up to 6).
pub fn calibration_neighbours(i: usize) -> Vec<usize> {
    let n = CALIBRATION_AXES.map(|a| a.len());
    let idx = [i / (n[1] * n[2]), i / n[2] % n[1], i % n[2]];
    let mut out = Vec::new();
    for axis in 0..3 {
        for step in [-1i64, 1] {
            let mut k = idx.map(|v| v as i64);
            k[axis] += step;
            if (0..3).all(|a| k[a] >= 0 && k[a] < n[a] as i64) {
                out.push(((k[0] as usize) * n[1] + k[1] as usize) * n[2] + k[2] as usize);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn calibration_neighbours_are_one_lattice_step_apart_and_symmetric() {
        let grid = calibration_grid();
        let n = CALIBRATION_AXES.map(|a| a.len());
        assert_eq!(grid.len(), n[0] * n[1] * n[2]);
        for i in 0..grid.len() {
            let nb = calibration_neighbours(i);
            for &j in &nb {
                // exactly one coordinate differs, by one step of its axis
                let differ: Vec<usize> = (0..3).filter(|&a| grid[i][a] != grid[j][a]).collect();
                assert_eq!(differ.len(), 1, "{:?} {:?}", grid[i], grid[j]);
                let a = differ[0];
                let pos = |v: f64| CALIBRATION_AXES[a].iter().position(|&x| x == v).unwrap();
                assert_eq!(pos(grid[i][a]).abs_diff(pos(grid[j][a])), 1);
                assert!(calibration_neighbours(j).contains(&i));
            }
            // 2 per axis inside, fewer on the lattice's boundary
            let expected: usize = (0..3).map(|a| {
                let p = CALIBRATION_AXES[a].iter().position(|&x| x == grid[i][a]).unwrap();
                (p > 0) as usize + (p + 1 < n[a]) as usize
            }).sum();
            assert_eq!(nb.len(), expected);
        }
        // the rule-based place is on the lattice
        assert!(grid.contains(&[0.0; 3]));
    }
}

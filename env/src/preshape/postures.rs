//! The open and closed joint posture of every digit for each grasp family (step 1 of the
//! pre-shape).

use synergrasp_synergies::taxonomy::{Family, GraspType};

/// Joint angles of one digit, open and closed, in degrees: (joint suffix, open, closed).
pub(super) type DigitPosture = Vec<(&'static str, f64, f64)>;

fn finger(mcp: (f64, f64), pip: (f64, f64), dip: (f64, f64)) -> DigitPosture {
    vec![("mcp", mcp.0, mcp.1), ("pip", pip.0, pip.1), ("dip", dip.0, dip.1)]
}

/// A finger that the grasp type does not load: held nearly straight, slightly raised, out of
/// the object's and the table's way (curling it into the palm would sweep through the object
/// that sits under the palm in a pad grasp).
pub(super) fn tucked() -> DigitPosture {
    finger((-10.0, -10.0), (10.0, 10.0), (5.0, 5.0))
}

/// The posture of each digit (thumb..little) and the fixed joints (spread, opposition, arch).
pub(super) struct Posture {
    pub(super) digits: [DigitPosture; 5],
    pub(super) fixed: Vec<(String, f64)>,
}

/// Thumb posture (open, closed) over its four joints (CMC abduction, CMC flexion, MCP, IP), in
/// degrees. The values were converted from the postures of an earlier, five-axis thumb by
/// matching the pad's position and normal and the IP joint's position in the palm frame
/// (`docs/decisions/anatomical-thumb.md`); where inverse kinematics places the thumb pad
/// (pinches, spheres, disks, wraps) the closed posture is only its start.
fn thumb(open: [f64; 4], closed: [f64; 4]) -> DigitPosture {
    ["cmc_abd", "cmc_flex", "mcp", "ip"].iter().zip(open.iter().zip(closed)).map(|(j, (o, c))| (*j, *o, c)).collect()
}

/// Whether grasp type `g` loads a channel of digit `d` (0 thumb, 1..4 index..little).
pub(super) fn digit_loaded(g: &GraspType, d: usize) -> bool {
    match d {
        0 => g.channels.contains(0) || g.channels.contains(1),
        d => (0..3).any(|k| g.channels.contains(2 + 3 * (d - 1) + k)),
    }
}

pub(super) fn posture(g: &GraspType) -> Posture {
    use synergrasp_synergies::taxonomy::GraspClass;
    let loaded = |d: usize| digit_loaded(g, d);
    let mut fixed: Vec<(String, f64)> = Vec::new();
    let mut set = |j: &str, v: f64| fixed.push((j.to_string(), v));
    // thumb pad onto the index's middle phalanx (lateral, and closed over the fingers in a wrap)
    let over_closed = [-23.8, 3.2, 40.0, 70.0];
    let thumb_over = thumb([-0.5, -37.6, 40.0, -2.6], over_closed);
    // thumb pad against the index pad in a pinch
    let thumb_pinch = thumb([-1.2, -39.6, 40.0, -20.0], [-5.6, 2.9, 40.0, 37.7]);
    // thumb tip against the index tip
    let thumb_tip = thumb([2.3, -26.8, 40.0, -20.0], [-15.3, 3.7, 40.0, -20.0]);
    let thumb_around = thumb([6.3, -30.7, 40.0, 1.8], [15.0, 12.7, 40.0, 42.6]);
    let thumb_away = thumb([-9.4, -39.6, -15.4, 16.7], [-9.4, -39.6, -15.4, 16.7]);
    let (thumb, fingers): (DigitPosture, DigitPosture) = match g.family {
        // a large diameter: the thumb closes abducted out of the palm, round the cylinder's
        // wrist side opposite the fingers (its closed posture by inverse kinematics, step 4d),
        // from open in the palm plane (opened out of the palm it stands in the object)
        Family::Wrap if g.name == "large_diameter" => (thumb([-9.4, -39.6, -15.4, 16.7], [35.1, -38.5, 40.0, 70.0]), finger((0.0, 90.0), (0.0, 100.0), (0.0, 80.0))),
        // a wrap's thumb opens in the palm plane, spread radially, and closes over the fingers
        // as `thumb_over` (opened as `thumb_over` it stands in the object and backs the palm off)
        Family::Wrap => (thumb([-6.6, -39.6, -22.0, 20.8], over_closed), finger((0.0, 90.0), (0.0, 100.0), (0.0, 80.0))),
        // a hook: the knuckles stay nearly straight and the middle and distal joints curl round
        // the handle, placed in their crook (step 2); closed knuckles drive the fingertips
        // through the handle's gap onto the body
        Family::Hook => (thumb_away.clone(), finger((0.0, 5.0), (0.0, 95.0), (0.0, 70.0))),
        Family::Sphere | Family::Disk => {
            for (f, a) in [("index", 12.0), ("middle", 3.0), ("ring", -6.0), ("little", -15.0)] {
                set(&format!("{f}_mcp_abd"), a);
            }
            let power_disk = g.family == Family::Disk && g.class == GraspClass::Power;
            let fingers = if power_disk {
                // hooks: the fingers swing down at the knuckle with the middle joint bent, so
                // that past the rim their tips catch its lower edge; curled as for a sphere
                // they wedged between the rim and what the disk lies on (the jar lid's jar)
                finger((-5.0, 50.0), (30.0, 30.0), (25.0, 5.0))
            } else if g.class == GraspClass::Power {
                finger((0.0, 80.0), (10.0, 100.0), (5.0, 80.0))
            } else {
                finger((-10.0, 60.0), (0.0, 60.0), (0.0, 30.0))
            };
            // a power disk: the open thumb lies in the palm plane, so that the palm can come
            // down onto the disk's face (hanging below the palm it held the palm 2 cm above the
            // jar lid); closing, it comes down onto the face (it cannot reach round the rim of
            // the 10 cm lid)
            if power_disk {
                (thumb([-12.8, -26.6, -35.0, -20.0], [15.0, 12.7, 40.0, 42.6]), fingers)
            } else {
                (thumb_around, fingers)
            }
        }
        Family::Pad => match g.name {
            "parallel_extension" => (thumb_tip, finger((-10.0, 50.0), (0.0, 10.0), (0.0, 0.0))),
            "tip_pinch" => (thumb_tip, finger((0.0, 40.0), (20.0, 60.0), (10.0, 40.0))),
            // pulp to pulp: the thumb abducted in front of the palm, turned and nearly straight,
            // its pad on the index pad (which the index's pad twist turns towards it), the
            // index spread towards the ulnar side; closed: the pads opposed 3.5 cm apart (a
            // development search over both digits' joints within a human pinch's index range,
            // 5 degrees off the joint limits where it could)
            "palmar_pinch" => {
                set("index_mcp_abd", -15.0);
                (thumb([5.7, -26.9, 40.0, -20.0], [1.9, -17.4, 40.0, -9.5]), finger((20.0, 54.0), (10.0, 29.0), (10.0, 32.0)))
            }
            _ => (thumb_pinch, finger((0.0, 50.0), (10.0, 60.0), (0.0, 30.0))),
        },
        Family::Lateral => (thumb_over, finger((70.0, 70.0), (80.0, 80.0), (60.0, 60.0))),
    };
    set("palm_arch", if matches!(g.family, Family::Wrap | Family::Sphere | Family::Hook) { 10.0 } else { 0.0 });
    let digits = std::array::from_fn(|d| match d {
        0 if loaded(0) => thumb.clone(),
        0 => thumb_away.clone(),
        _ if loaded(d) => fingers.clone(),
        // key grip: the other fingers curl into a fist under the index
        _ if g.family == Family::Lateral => finger((80.0, 80.0), (95.0, 95.0), (70.0, 70.0)),
        _ => tucked(),
    });
    Posture { digits, fixed }
}

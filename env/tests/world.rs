//! The world: names and order, every scene under noise, holding, force tracking, errors.
use mujoco_rs::prelude::*;
use mujoco_rs::wrappers::mj_model::MjtObjBase as MjtObj;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use synergrasp_env::hand::EXTRA_TOUCH_ZONES;
use synergrasp_env::objects::objects;
use synergrasp_env::trials::{HoldTrial, TRIAL_FORCE_N};
use synergrasp_env::{EnvError, World};
use synergrasp_synergies::{CHANNELS, GRASP_TYPES};

fn world(object: &str) -> World {
    World::new(&Default::default(), object).unwrap()
}

#[test]
fn sensor_and_actuator_names_and_order_follow_the_design() {
    let w = world("can");
    let m = w.model();
    let f = m.ffi();
    // the channels' own zones in channel order, then the extra zones
    let zones: Vec<(String, usize)> = CHANNELS
        .iter()
        .enumerate()
        .map(|(i, c)| (c.name.to_string(), i))
        .chain(EXTRA_TOUCH_ZONES.iter().map(|(z, c)| (z.to_string(), CHANNELS.iter().position(|k| k.name == *c).unwrap())))
        .collect();
    assert_eq!(f.nsensor as usize, zones.len());
    for (i, (zone, channel)) in zones.iter().enumerate() {
        assert_eq!(m.id_to_name(MjtObj::mjOBJ_SENSOR, i), Some(format!("rh_{zone}_touch").as_str()));
        // each sensor reads its zone's site, and the zone reports to its channel
        let site = unsafe { *f.sensor_objid.add(i) } as usize;
        assert_eq!(m.id_to_name(MjtObj::mjOBJ_SITE, site), Some(format!("rh_{zone}_zone").as_str()));
        assert_eq!((w.ids.touch_zones[i].site, w.ids.touch_zones[i].channel), (site, *channel));
    }
    for (i, c) in CHANNELS.iter().enumerate() {
        assert_eq!(m.id_to_name(MjtObj::mjOBJ_ACTUATOR, i), Some(format!("rh_A_{}", c.name).as_str()));
    }
    // 21 hand joints with human ranges, 4 palm pad slides, two free joints (hand base, object)
    let hinges = (0..f.njnt as usize).filter(|&j| unsafe { *f.jnt_type.add(j) } == 3).count();
    assert_eq!(hinges, 21);
}

#[test]
fn every_scene_compiles_and_steps_2s_under_actuator_noise_without_warnings() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for o in objects() {
        let mut w = world(o.name);
        for (g, _) in &o.affordances {
            w.reset_to(g).unwrap();
            let nu = w.model().ffi().nu as usize;
            let range: Vec<(f64, f64)> = (0..nu)
                .map(|a| unsafe { (*w.model().ffi().actuator_ctrlrange.add(2 * a), *w.model().ffi().actuator_ctrlrange.add(2 * a + 1)) })
                .collect();
            let base: Vec<f64> = w.data.ctrl().to_vec();
            for _ in 0..1000 {
                for a in 0..nu {
                    // tendons: noise up to 10 % of the range; posture servos: +-0.1 rad
                    let (lo, hi) = range[a];
                    let v = if a < CHANNELS.len() { rng.random_range(0.0..0.1 * hi) } else { base[a] + rng.random_range(-0.1..0.1) };
                    w.data.ctrl_mut()[a] = v.clamp(lo, hi);
                }
                w.data.step();
            }
            let warnings: Vec<i32> = w.data.ffi().warning.iter().map(|x| x.number).collect();
            assert!(warnings.iter().all(|&n| n == 0), "{} {g}: MuJoCo warnings {warnings:?}", o.name);
            assert!(w.data.qpos().iter().all(|q| q.is_finite()), "{} {g}: non-finite state", o.name);
        }
    }
}

/// The committed world check: what `synergrasp check --save-json env/tests/data/check.json
/// --force` wrote with the shipped pre-shapes (run it again after a recalibration or a change of
/// the world, and review the difference). The hold trial of every (object, grasp type) pair gives
/// the same outcome as recorded: held, tracking its targets (`HoldTrial::tracks`), on its own
/// pattern (`HoldTrial::on_pattern`), no MuJoCo warning. The outcomes are exact on one CPU
/// feature set; contact physics may round differently on another.
#[test]
fn hold_trials_give_the_committed_check() {
    use rayon::prelude::*;
    let committed: Vec<HoldTrial> = serde_json::from_str(include_str!("data/check.json")).expect("env/tests/data/check.json");
    assert_eq!(committed.len(), objects().iter().map(|o| o.affordances.len()).sum::<usize>(), "every afforded pair is in the check");
    let now: Vec<HoldTrial> = objects()
        .par_iter()
        .flat_map_iter(|o| {
            let mut w = world(o.name);
            o.affordances.iter().map(move |(g, _)| w.hold_trial(g, TRIAL_FORCE_N).unwrap()).collect::<Vec<_>>()
        })
        .collect();
    let outcome = |t: &HoldTrial| (t.object.clone(), t.grasp.clone(), t.held, t.held && t.tracks(), t.held && t.on_pattern(), t.warnings);
    let differ: Vec<_> = committed.iter().zip(&now).filter(|(a, b)| outcome(a) != outcome(b)).map(|(a, b)| (outcome(a), outcome(b))).collect();
    assert!(differ.is_empty(), "(object, grasp, held, tracks, on pattern, warnings), committed vs now: {differ:#?}");
}

/// Analysed grasp types that track their targets on no object (issue #29). The box's parallel
/// extension touches with the index's middle phalanx and the middle finger's (3.4 and 0.2 N of
/// 5) while the ulnar fingertips stay off the face, and the bowl's does not hold (with
/// whole-phalanx zones and the former thumb it was a thumb-index pinch that tracked its two
/// pads). The jar lid's power disk, its only object, is the one of
/// `the_power_disk_holds_the_jar_lid_with_the_palm_at_half_force`. The card's lateral grasp, its
/// only object, presses the card with the thumb onto the index's proximal phalanx (3.6 N, no
/// target) more than onto its middle phalanx (0.8 N of 5). The test fails when one of them
/// tracks again, so that the list only shrinks.
const ANALYSED_NOT_TRACKING: &[&str] = &["parallel_extension", "power_disk", "lateral"];

/// What the committed check must show, whatever a recalibration changes: each of the 7 analysed
/// grasp types holds on some object, and tracks its targets on some object with at least two
/// loaded channels in steady contact (a pinch loads two pads: both must touch), but for the
/// known failures of [`ANALYSED_NOT_TRACKING`].
#[test]
fn the_committed_check_holds_and_tracks_every_analysed_type() {
    let committed: Vec<HoldTrial> = serde_json::from_str(include_str!("data/check.json")).expect("env/tests/data/check.json");
    for g in GRASP_TYPES.iter().filter(|g| g.analysed) {
        let of_type: Vec<&HoldTrial> = committed.iter().filter(|t| t.grasp == g.name).collect();
        assert!(of_type.iter().any(|t| t.held), "no object holds the analysed type {}", g.name);
        let tracks = of_type.iter().any(|t| t.held && t.tracks() && t.tracking_errors().len() >= 2);
        if ANALYSED_NOT_TRACKING.contains(&g.name) {
            assert!(!tracks, "{} tracks again: take it off ANALYSED_NOT_TRACKING", g.name);
        } else {
            assert!(tracks, "no object tracks the analysed type {} on two channels", g.name);
        }
    }
}

/// The fixed hook carries the pitcher by its handle, the thumb out of the way: the handle lies
/// in the crook of the curled fingers (`preshape`'s hook placement), every fingertip and both
/// distal palm pads press on it within 10 % of their targets, less than 10 % of the force lands
/// off the hook's pattern, and nothing presses the thumb's pads. With the knuckles closing to 60
/// degrees, as before, the fingertips went through the handle onto the pitcher's body, which
/// tipped away, and the hand lifted without it. (The little finger's proximal phalanx reads 89 %
/// under its target since the thumb's CMC axes changed, from the same pre-shape: the hook held
/// on its whole pattern before.)
///
/// Ignored, a known failure of issue #29: since the palm's zones cover its face round the pads
/// (glove-like sensing), the palm's ulnar face reads the handle it bears beside the unloaded pad,
/// 13.6 N on the distal ulnar channel against its 5 N target at every offset tried, and the
/// little fingertip presses the pitcher's body as well (+46 %).
#[test]
#[ignore = "issue #29: the palm's ulnar face bears the handle (palm_distal_ulnar 13.6 N of 5), little_dp +46 %"]
fn a_hook_carries_the_pitcher_by_its_handle() {
    let t = world("pitcher").hold_trial("fixed_hook", TRIAL_FORCE_N).unwrap();
    assert!(t.held, "displacement {:.4} m, lift {:.4} m", t.displacement, t.lift);
    assert!(t.off_target_share() < 0.1, "{:.0} % of the force off the pattern", 100.0 * t.off_target_share());
    let errors = t.tracking_errors();
    for name in ["index_dp", "middle_dp", "ring_dp", "little_dp", "palm_distal_radial", "palm_distal_ulnar"] {
        let c = CHANNELS.iter().position(|ch| ch.name == name).unwrap();
        assert!(t.steady_contact[c], "{name} is not in steady contact");
        let e = errors.iter().find(|(k, _)| *k == c).unwrap().1;
        assert!(e.abs() < 0.1, "{name} tracks with error {:+.1} %", 100.0 * e);
    }
    assert!(t.measured[0] + t.measured[1] < 0.05, "the thumb reads {:.2} N", t.measured[0] + t.measured[1]);
}

/// The palmar pinch's pre-shape turns the thumb pad and the index pad towards each other (their
/// normals, the distal bodies' -z, more than 100 degrees apart; now 170, 114 and 143 degrees on
/// the marker, box and wood block) on every object that affords it: possible because the index
/// pad is turned towards the thumb (`INDEX_PAD_TWIST`). With the thumb's former posture and an
/// untwisted pad they made 55, 24 and 62 degrees, and the thumb's proximal phalanx carried the
/// pinch.
#[test]
fn the_palmar_pinch_turns_the_pads_towards_each_other() {
    for o in objects().iter().filter(|o| o.affordances.iter().any(|(g, _)| *g == "palmar_pinch")) {
        let mut w = world(o.name);
        w.reset_to("palmar_pinch").unwrap();
        let normal = |body: &str| {
            let b = w.model().name_to_id(mujoco_rs::wrappers::mj_model::MjtObjBase::mjOBJ_BODY, body).unwrap();
            let m = w.data.xmat()[b];
            [-m[2], -m[5], -m[8]]
        };
        let (t, i) = (normal("rh_thumb_dp"), normal("rh_index_dp"));
        let dot = t[0] * i[0] + t[1] * i[1] + t[2] * i[2];
        assert!(dot < 100f64.to_radians().cos(), "{}: pad normals at {:.0} degrees", o.name, dot.acos().to_degrees());
    }
}

/// No pre-shape puts a thumb joint within `THUMB_LIMIT_MARGIN_DEG` of a limit: a human grasp
/// does not start at the end of a joint's range (and a servo or tendon there has no room left).
#[test]
fn no_preshape_puts_a_thumb_joint_near_its_limit() {
    use synergrasp_env::preshape::THUMB_LIMIT_MARGIN_DEG;
    let mut near = Vec::new();
    for o in objects().iter() {
        let w = world(o.name);
        let m = w.model();
        for key in &w.keyframes {
            for j in ["cmc_abd", "cmc_flex", "mcp", "ip"] {
                let id = m.name_to_id(MjtObj::mjOBJ_JOINT, &format!("rh_thumb_{j}")).unwrap();
                let (lo, hi) = (m.jnt_range()[id][0].to_degrees(), m.jnt_range()[id][1].to_degrees());
                let q = key.qpos[m.jnt_qposadr()[id] as usize].to_degrees();
                // 1e-6 degrees: the keyframe's angle written and read back
                if q < lo + THUMB_LIMIT_MARGIN_DEG - 1e-6 || q > hi - THUMB_LIMIT_MARGIN_DEG + 1e-6 {
                    near.push(format!("{} {} thumb_{j} = {q:.1} in [{lo:.1}, {hi:.1}]", o.name, key.name));
                }
            }
        }
    }
    assert!(near.is_empty(), "{near:#?}");
}

/// A finger channel reads the force on the palmar side of its phalanx, the knuckles' included:
/// at the end of the hold trials in which a knuckle carries load (the can's large diameter
/// presses the middle finger's PIP knuckle; the marker's tripod the index's), and in which no
/// finger touches with its back, the reading of every finger channel equals the summed normal
/// force of its geoms' contacts. (The wood block's prismatic 3 finger and the box's prismatic 4
/// finger loaded MCP knuckles until their row of fingertips was turned onto the face, see
/// `preshape`.)
#[test]
fn touch_sensors_read_the_force_on_the_knuckles_too() {
    use mujoco_rs::mujoco_c::mj_contactForce;
    for (object, grasp, knuckle) in [("can", "large_diameter", "middle_mp"), ("marker", "tripod", "index_mp")] {
        let mut w = world(object);
        w.hold_trial(grasp, 5.0).unwrap();
        let m = w.model();
        let mut on_geoms = [0.0; 18];
        for (i, c) in w.data.contact().iter().enumerate() {
            let mut f = [0.0; 6];
            // SAFETY: i < ncon; f has 6 entries
            unsafe { mj_contactForce(m.ffi(), w.data.ffi(), i as i32, &mut f) };
            for g in c.geom {
                let name = m.id_to_name(MjtObj::mjOBJ_GEOM, g as usize).unwrap_or("");
                let base = name.strip_prefix("rh_").map(|n| n.trim_end_matches("_pad")).unwrap_or("");
                if let Some(ch) = CHANNELS.iter().position(|c| c.name == base) {
                    on_geoms[ch] += f[0];
                }
            }
        }
        let touch = w.touch();
        let k = CHANNELS.iter().position(|c| c.name == knuckle).unwrap();
        assert!(on_geoms[k] > 1.0, "{object} {grasp}: {knuckle} carries {:.2} N", on_geoms[k]);
        for (ch, c) in CHANNELS.iter().enumerate().filter(|(_, c)| !c.name.starts_with("palm")) {
            assert!((touch[ch] - on_geoms[ch]).abs() < 0.01 + 0.01 * on_geoms[ch], "{object} {grasp} {}: touch {:.3} N, contacts {:.3} N", c.name, touch[ch], on_geoms[ch]);
        }
    }
}

/// The off-target share and the on-pattern rule on hand-made readings.
#[test]
fn off_target_share_counts_the_force_on_channels_without_a_target() {
    let mut target = [0.0; 18];
    target[0] = 5.0;
    target[2] = 5.0;
    let mut measured = [0.0; 18];
    measured[0] = 5.2; // +4 %
    measured[2] = 4.7; // -6 %
    measured[1] = 1.1; // thumb_pp, no target: 1.1 of 11 N
    let mut t = synergrasp_env::trials::HoldTrial {
        object: "box".into(),
        grasp: "palmar_pinch".into(),
        held: true,
        displacement: 0.0,
        lift: 0.1,
        target,
        measured,
        steady_contact: [true; 18],
        warnings: 0,
        quality: None,
        missing_contacts: Vec::new(),
        outside_zones_share: 0.0,
    };
    assert!((t.off_target_share() - 0.1).abs() < 1e-12, "{}", t.off_target_share());
    t.measured[1] = 1.2; // 1.2 of 11.1 N: 10.8 %
    assert!(!t.on_pattern());
    t.measured[1] = 1.0; // 9.2 %
    assert!(t.on_pattern());
    t.measured[2] = 4.4; // -12 %
    assert!(!t.on_pattern());
    t.measured = [0.0; 18];
    assert_eq!(t.off_target_share(), 0.0);
}

/// The power disk's hold trial presses the jar lid's face with half the force on the palm pads
/// ([`trial_pattern`](synergrasp_env::trials::trial_pattern), which says why), the other types
/// the uniform pattern; the lid stays in the hand, and every channel in steady contact at the
/// end tracks its target within 10 %.
///
/// Ignored, a known failure of issue #29: on the anatomical thumb's recalibrated placement the
/// lid holds, but the middle fingertip reads 1.65 N of 5 (-67 %) and the palm pads 3.6 and 6.7 N
/// of 2.5, while the thumb and the index do not touch.
#[test]
#[ignore = "issue #29: on the recalibrated placement middle_dp reads -67 %, the thumb and index do not touch"]
fn the_power_disk_holds_the_jar_lid_with_the_palm_at_half_force() {
    use synergrasp_env::trials::{TRIAL_FORCE_N, trial_pattern, trial_pattern_uniform};
    let p = trial_pattern("power_disk", TRIAL_FORCE_N);
    for (i, c) in CHANNELS.iter().enumerate() {
        let want = if c.name.starts_with("palm_") { 0.5 * TRIAL_FORCE_N } else { trial_pattern_uniform("power_disk", TRIAL_FORCE_N)[i] };
        assert_eq!(p[i], want, "{}", c.name);
    }
    assert_eq!(trial_pattern("power_sphere", TRIAL_FORCE_N), trial_pattern_uniform("power_sphere", TRIAL_FORCE_N));
    let t = world("jar_lid").hold_trial("power_disk", TRIAL_FORCE_N).unwrap();
    assert!(t.held && t.lift > 0.09, "displacement {:.4} m, lift {:.4} m", t.displacement, t.lift);
    let errs = t.tracking_errors();
    assert!(errs.len() >= 4, "only {} channels in steady contact", errs.len());
    for (c, e) in errs {
        assert!(e.abs() < 0.10, "{} tracks with error {:+.1} %", CHANNELS[c].name, 100.0 * e);
    }
}

/// On a fixed object, the distal pads of a power wrap track a 5 N step within 10 %.
///
/// Ignored, a known failure of issue #29: the screwdriver's recalibrated small diameter puts two
/// fingertips on the handle, and over the wraps (`synergrasp check --tracking`) the fingertips
/// within 10 % with at least four in steady contact on 3 of the 12 wrap pairs, the medium wraps of
/// the bottle, the mug and the can (the hammer's index +21 %, the can's and the pitcher's large
/// diameter little finger +153 and +157 %, the bottle's large diameter thumb +285 %).
#[test]
#[ignore = "issue #29: the screwdriver's small diameter has 2 fingertips in contact; wraps' tips track within 10 % on 3 of 12 pairs"]
fn fingertips_track_force_steps_on_a_fixed_object() {
    for (object, grasp) in [("mug", "medium_wrap"), ("screwdriver", "small_diameter")] {
        let t = world(object).tracking_trial(grasp, 5.0).unwrap();
        let tips: Vec<(usize, f64)> = t.tracking_errors().into_iter().filter(|(c, _)| CHANNELS[*c].name.ends_with("_dp")).collect();
        assert!(tips.len() >= 4, "{object} {grasp}: only {} fingertips in steady contact", tips.len());
        for (c, e) in tips {
            assert!(e.abs() < 0.10, "{object} {grasp}: {} tracks with error {:+.1} %", CHANNELS[c].name, 100.0 * e);
        }
    }
}

#[test]
fn unknown_names_are_errors_that_list_the_valid_ones() {
    let e = World::new(&Default::default(), "teapot").err().unwrap();
    assert!(matches!(e, EnvError::UnknownObject { .. }));
    assert!(e.to_string().contains("marker") && e.to_string().contains("wood_block"), "{e}");
    let w = world("card");
    let e = w.keyframe_of("tripod").unwrap_err();
    assert!(e.to_string().contains("lateral"), "{e}");
    let e = w.keyframe_of("bear_hug").unwrap_err();
    assert!(matches!(e, EnvError::UnknownGrasp { .. }) && e.to_string().contains("palmar_pinch"), "{e}");
}

#[test]
fn every_grasp_type_has_an_object_and_exported_scenes_load_with_the_preshape_first() {
    let all = objects();
    for g in GRASP_TYPES.iter() {
        assert!(all.iter().any(|o| o.target(g.name).is_some()), "no object affords {}", g.name);
    }
    let w = world("box");
    let xml = w.scene_xml_for("palmar_pinch").unwrap();
    let m = MjModel::from_xml_string(&xml).unwrap();
    assert_eq!(m.id_to_name(MjtObj::mjOBJ_KEY, 0), Some("palmar_pinch"));
}

/// The episode protocol: 46 control steps, the lift in the last third; a grasp that holds in
/// the trial holds in an episode with the same constant pattern.
#[test]
fn episode_protocol_lifts_in_the_last_third_and_reports_the_hold() {
    use synergrasp_env::episode::{GraspRun, Protocol};
    let mut w = world("wood_block");
    let target = synergrasp_env::trials::trial_pattern_uniform("palmar_pinch", TRIAL_FORCE_N);
    let mut run = GraspRun::start(&mut w, "palmar_pinch", Protocol::default()).unwrap();
    let z0 = w.data.mocap_pos()[0][2];
    let mut steps = 0;
    while !run.is_done() {
        run.step(&mut w, &target);
        steps += 1;
        let dz = w.data.mocap_pos()[0][2] - z0;
        if steps <= 31 {
            assert_eq!(dz, 0.0, "the mount must not move before the lift (step {steps})");
        }
    }
    assert_eq!(steps, 46);
    assert!((w.data.mocap_pos()[0][2] - z0 - 0.10).abs() < 1e-12);
    assert!(run.held(&w), "displacement {:.4} m", run.displacement());
}

/// The world scores its own contacts: a held power sphere is in force closure, with epsilon in
/// (0, epsilon_cone]; the Simox view of an object builds from its surface samples.
#[test]
fn the_world_scores_its_grasps_with_the_quality_metric() {
    let mut w = world("tennis_ball");
    let t = w.hold_trial("power_sphere", TRIAL_FORCE_N).unwrap();
    assert!(t.held);
    let q = t.quality.expect("contacts scored");
    assert!(q.force_closure && q.epsilon > 0.0, "{q:?}");
    assert!(q.epsilon <= q.epsilon_cone * (1.0 + 1e-8), "{q:?}");
    // torque scale: 1 / the ball's radius
    assert!((w.quality_params().torque_scale - 1.0 / 0.033).abs() < 0.05 / 0.033);
    let mut solver = synergrasp_quality::QualitySolver::new();
    let simox = w.object.simox_object(&mut solver, 16, Default::default()).unwrap();
    assert!(simox.ows > 0.0 && (simox.torque_factor - 2.0 / 0.066).abs() < 0.05 * 2.0 / 0.066, "{simox:?}");
}

#[test]
fn out_of_range_hand_parameters_are_errors_naming_the_field_and_range() {
    use synergrasp_env::hand::HandSpec;
    for spec in [HandSpec { body_height: f64::NAN, ..Default::default() }, HandSpec { body_height: 0.2, ..Default::default() }] {
        let e = World::new(&spec, "can").err().unwrap().to_string();
        assert!(e.contains("hand.body_height") && e.contains("1.4 to 2.1"), "{e}");
    }
    // a smaller and a taller adult hand both build, with the hand length scaling
    for h in [1.55, 1.95] {
        let w = World::new(&HandSpec { body_height: h, ..Default::default() }, "can").unwrap();
        assert!((w.hand.hand_length() - 0.108 * h).abs() < 1e-12);
    }
}

/// Co-activation (`ForceControlConfig::coactivation`; by default in the pad grasps only, and
/// parsed from its names): with only a fingertip loaded, the
/// finger's middle and proximal tendons pull too (never push), the digits without a loaded
/// channel and the palm pads stay slack; without it only the loaded channels' tendons pull.
/// On the fixed can, the prismatic grasps then track every loaded channel in contact within
/// 10 % (without it they do not: the fingers curl onto their unloaded phalanges).
#[test]
fn coactivation_pulls_every_tendon_of_a_loaded_digit_and_tracks_the_can() {
    use synergrasp_env::control::{Coactivation, ForceController};
    let mut target = [0.0; 18];
    target[2] = 3.0; // index_dp
    target[16] = 3.0; // palm_distal_radial
    // the default rule: pad grasps co-activate, the grasps that wrap, hook or cup do not
    let find = |g: &str| synergrasp_env::world::find_grasp(g).unwrap();
    for g in ["palmar_pinch", "tripod", "prismatic_3_finger", "parallel_extension", "tip_pinch"] {
        assert!(Coactivation::default().applies_to(find(g)), "{g}");
    }
    for g in ["small_diameter", "power_disk", "power_sphere", "precision_sphere", "precision_disk", "fixed_hook", "lateral"] {
        assert!(!Coactivation::default().applies_to(find(g)), "{g}");
    }
    assert_eq!("pad-grasps".parse::<Coactivation>(), Ok(Coactivation::PadGrasps));
    assert_eq!("never".parse::<Coactivation>(), Ok(Coactivation::Never));
    assert!("sometimes".parse::<Coactivation>().unwrap_err().contains("valid: pad_grasps, always, never"));
    let grasp = find("prismatic_4_finger");
    for coactivation in [false, true] {
        let mut w = world("box");
        w.control.coactivation = if coactivation { Coactivation::Always } else { Coactivation::Never };
        w.reset_to("prismatic_4_finger").unwrap();
        let mut ctl = ForceController::new(w.data.model(), &w.ids, w.control.clone(), grasp);
        ctl.apply(&mut w.data, &target);
        let t = ctl.tendon_force;
        assert!(t.iter().all(|&f| f >= 0.0), "a pull-only mode pushes: {t:?}");
        assert!(t[2] > 0.0 && t[16] > 0.0, "{t:?}");
        assert_eq!(t[3] > 0.0 || t[4] > 0.0, coactivation, "index_mp/index_pp with coactivation {coactivation}: {t:?}");
        for (c, &f) in t.iter().enumerate() {
            if !(2..=4).contains(&c) && c != 16 {
                assert_eq!(f, 0.0, "{} pulls with coactivation {coactivation}", CHANNELS[c].name);
            }
        }
    }
    for grasp in ["prismatic_4_finger", "prismatic_3_finger"] {
        let mut within = [0; 2];
        for (k, coactivation) in [false, true].into_iter().enumerate() {
            let mut w = world("can");
            w.control.coactivation = if coactivation { Coactivation::Always } else { Coactivation::Never };
            let errors = w.tracking_trial(grasp, 5.0).unwrap().tracking_errors();
            assert!(errors.len() >= 3, "{grasp}: {errors:?}");
            within[k] = errors.iter().filter(|(_, e)| e.abs() < 0.10).count();
            if coactivation {
                assert_eq!(within[k], errors.len(), "{grasp} with coactivation: {errors:?}");
            }
        }
        assert!(within[0] < within[1], "{grasp}: pull-only {} vs co-activation {} channels within 10 %", within[0], within[1]);
    }
}

/// The calibration's second lattice lies round the place where the pads miss their contact
/// targets least (`World::ik_place`): there the summed inverse-kinematics cost is under 0.8 of
/// the rule-based place's (which puts the closed posture's pad meeting point at the target's
/// centre; measured 0.52 on the marker's tripod, 0.0 to 0.63 on the others) on pinches and
/// sphere grasps of objects of 1.8 to 7.6 cm, and a grasp type whose
/// pre-shape puts no pad on a target (the hook) keeps the rule-based place.
#[test]
fn the_pads_place_brings_the_pads_closer_to_their_targets() {
    let pairs = [
        ("marker", "tripod"),
        ("wood_block", "tripod"),
        ("tennis_ball", "prismatic_3_finger"),
        ("tennis_ball", "precision_sphere"),
        ("apple", "tripod"),
        ("can", "prismatic_4_finger"),
    ];
    for (object, grasp) in pairs {
        let w = world(object);
        let place = w.ik_place(grasp).unwrap();
        let (_, at_rule) = w.preshape_scored(grasp, [0.0; 3]).unwrap();
        let (_, at_place) = w.preshape_scored(grasp, place).unwrap();
        assert!(at_rule > 0.0, "{object} {grasp}: no inverse kinematics");
        assert!(at_place < 0.8 * at_rule, "{object} {grasp}: cost {at_place:.2} at {place:?} against {at_rule:.2} at the rule-based place");
        assert!(place.iter().all(|v| v.abs() <= 0.04), "{place:?}");
    }
    let w = world("pitcher");
    assert_eq!(w.ik_place("fixed_hook").unwrap(), [0.0; 3]);
    assert_eq!(w.preshape_scored("fixed_hook", [0.0; 3]).unwrap().1, 0.0);
}

/// A wrap's pre-shape puts the palm on the part: the open hand is backed off from the rule-based
/// place only as far as the palm pads stand out of the palm (4.4 mm). Its thumb opens in the palm
/// plane; opened 40 degrees in front of the palm (on the CMC's earlier axes) it stood 22 mm deep
/// in the bottle and 20 mm in the hammer's handle, the palm was backed off 2 to 2.4 cm, and only
/// the fingertips reached the part (with that thumb this test fails on the pitcher's handle
/// first: 6.8 mm). The large diameter's thumb opens in the palm plane too: opened 45 degrees
/// out of it, the palm stood 59 mm off the pitcher and 42 mm off the bottle.
#[test]
fn wrap_pre_shapes_put_the_palm_on_the_part() {
    use synergrasp_synergies::taxonomy::Family;
    for object in objects() {
        let mut w = world(object.name);
        for (grasp, _) in &object.affordances {
            if synergrasp_env::world::find_grasp(grasp).unwrap().family != Family::Wrap {
                continue;
            }
            let key = w.preshape_with_offset(grasp, [0.0; 3]).unwrap();
            w.set_state(&key);
            w.data.forward_kinematics();
            let (palm, part) = (w.ids.palm_geoms.clone(), w.ids.object_geoms.clone());
            let gap = palm.iter().flat_map(|&a| part.iter().map(move |&b| (a, b))).map(|(a, b)| w.data.geom_distance(a, b, 0.1, None)).fold(f64::INFINITY, f64::min);
            eprintln!("{} {grasp}: palm {:.1} mm from the part", object.name, 1e3 * gap);
            assert!(gap < 0.005, "{} {grasp}: the palm is {:.1} mm from the part", object.name, 1e3 * gap);
        }
    }
}

/// Every object part's own geometry (its surface samples and nearest surface points, which the
/// pre-shapes and the grasp quality use) agrees with the MuJoCo geom the scene builds from it: a
/// ray that MuJoCo casts from 3 mm outside each sample, against its normal, meets that geom 3 mm
/// away, and the part's nearest surface point to the ray's start is the sample. Checked on every
/// part of every object, the bowl's tilted wall plates included.
#[test]
fn object_parts_agree_with_their_mujoco_geoms() {
    use mujoco_rs::wrappers::fun::mju_ray_geom;
    for o in objects() {
        let mut w = world(o.name);
        w.reset_to(o.affordances[0].0).unwrap();
        let m = w.model();
        let b = m.name_to_id(MjtObj::mjOBJ_BODY, "object").unwrap();
        let (origin, r) = (w.data.xpos()[b], w.data.xmat()[b]);
        let turn = |v: [f64; 3]| std::array::from_fn::<f64, 3, _>(|i| r[3 * i] * v[0] + r[3 * i + 1] * v[1] + r[3 * i + 2] * v[2]);
        for (i, part) in o.parts.iter().enumerate() {
            let g = m.name_to_id(MjtObj::mjOBJ_GEOM, &format!("object_{i}")).unwrap();
            let mut samples = Vec::new();
            part.surface_samples(64, &mut samples);
            assert!(samples.len() >= 32, "{} part {i}: {} samples", o.name, samples.len());
            for (p, n) in samples {
                let out: [f64; 3] = std::array::from_fn(|k| p[k] + 0.003 * n[k]);
                let start: [f64; 3] = std::array::from_fn(|k| origin[k] + turn(out)[k]);
                let dir = turn(n.map(|x| -x));
                let hit = mju_ray_geom(&w.data.geom_xpos()[g], &w.data.geom_xmat()[g], &m.geom_size()[g], &start, &dir, m.geom_type()[g], None);
                assert!((hit - 0.003).abs() < 1e-5, "{} part {i} ({part:?}): the ray from 3 mm outside {p:?} meets the geom at {hit:.6} m", o.name);
                let (q, _) = part.nearest_surface_point(out);
                assert!((0..3).all(|k| (q[k] - p[k]).abs() < 1e-9), "{} part {i}: nearest surface point {q:?} of {out:?}, sample {p:?}", o.name);
            }
        }
    }
}

/// A hold counts only when the touch sensors carry the object's weight: with every touch zone
/// moved 10 m off its segment, the hammer's small diameter still lifts the hammer and keeps it in
/// place, but no sensor reads anything, and the trial is not a hold. (The bowl's parallel
/// extension once did this for real, on the thumb's metacarpal, which had no sensor then.)
#[test]
fn an_object_carried_on_parts_without_a_sensor_is_not_held() {
    let mut w = world("hammer");
    let mut m = w.data.model().clone();
    for z in &w.ids.touch_zones {
        m.site_pos_mut()[z.site] = [0.0, 0.0, 10.0];
    }
    w.data.swap_model(std::sync::Arc::new(m));
    w.reset_to("small_diameter").unwrap();
    let t = w.hold_trial_from_here("small_diameter", 5.0).unwrap();
    let sensed: f64 = t.measured.iter().sum();
    assert!(t.displacement < 0.01 && t.lift > 0.05, "the hammer is carried: displacement {:.4} m, lift {:.3} m", t.displacement, t.lift);
    assert!(sensed < 1e-9, "the sensors read {sensed:.3} N");
    assert!(!t.held);
    // the same trial with the sensors in place is a hold
    assert!(world("hammer").hold_trial("small_diameter", 5.0).unwrap().held);
}

/// The variation that the environment and the demonstrator share (`ObjectNominal::apply`,
/// `World::keep_object_lowest`, `World::jitter_hand_pose`): a mug shrunk by 10 % keeps its
/// lowest point (the objects' origins lie at their base, so the scaling about it keeps the base
/// on the table; `keep_object_lowest` covers an origin elsewhere) and rests there (it neither
/// sinks into the table nor drops onto it over 0.2 s), weighs 0.9^3 of its mass, and the hand's
/// pose noise moves every hand joint by at most its bound and the hand and its mount together by
/// at most a tenth of it per axis.
#[test]
fn object_scaling_keeps_it_on_its_support_and_pose_noise_stays_in_bounds() {
    use synergrasp_env::randomise::ObjectNominal;
    let mut w = world("mug");
    w.reset_to("medium_wrap").unwrap();
    w.data.forward();
    let lowest = w.object_lowest_z();
    let (b, mass) = (w.ids.object_body, w.model().body_mass()[w.ids.object_body]);
    let mut m = w.data.model().clone();
    ObjectNominal::of(&w).apply(&mut m, b, [1.0, 0.9, 1.0]);
    w.data.swap_model(std::sync::Arc::new(m));
    assert!((w.model().body_mass()[b] - mass * 0.729).abs() < 1e-12);
    w.reset_to("medium_wrap").unwrap();
    w.keep_object_lowest(lowest, 0.9);
    w.data.forward();
    assert!((w.object_lowest_z() - lowest).abs() < 1e-9, "lowest point {} m, was {lowest} m", w.object_lowest_z());
    let z0 = w.data.xpos()[b][2];
    for _ in 0..100 {
        w.data.step();
    }
    assert!((w.data.xpos()[b][2] - z0).abs() < 2e-4, "the shrunk mug moved {} m", w.data.xpos()[b][2] - z0);

    let joints = w.hand_joints();
    assert!(!joints.is_empty());
    w.reset_to("medium_wrap").unwrap();
    let (q0, mocap0) = (w.data.qpos().to_vec(), w.data.mocap_pos()[0]);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    w.jitter_hand_pose(&joints, 0.0, &mut rng);
    assert_eq!(w.data.qpos(), &q0[..], "no noise moves nothing");
    w.jitter_hand_pose(&joints, 0.01, &mut rng);
    let q = w.data.qpos().to_vec();
    let mut moved = 0;
    for &synergrasp_env::randomise::HandJoint { qpos: a, slide, .. } in &joints {
        let bound = if slide { 0.001 } else { 0.01 };
        assert!((q[a] - q0[a]).abs() <= bound + 1e-12, "joint at qpos {a} moved {}", q[a] - q0[a]);
        moved += usize::from(q[a] != q0[a]);
    }
    assert!(moved > joints.len() / 2, "only {moved} of {} joints moved", joints.len());
    let root = w.ids.hand_root_qpos;
    for k in 0..3 {
        let d = q[root + k] - q0[root + k];
        assert!(d.abs() <= 0.001 && d != 0.0, "hand shift {d} m on axis {k}");
        assert!((w.data.mocap_pos()[0][k] - mocap0[k] - d).abs() < 1e-15, "the mount moves with the hand");
    }
}

/// `set_preshape` replaces one grasp's pre-shape: `reset_to` then starts from the new keyframe
/// (joint positions, mount target, controls), the other grasps' pre-shapes stay, a world of the
/// same scene built afterwards is not changed, and putting the old keyframe back restores the old
/// start exactly.
#[test]
fn set_preshape_moves_the_start_of_one_grasp_only() {
    let mut w = world("can");
    let (grasp, other) = ("medium_wrap", "precision_disk");
    let state = |w: &mut World, g: &str| {
        w.reset_to(g).unwrap();
        (w.data.qpos().to_vec(), w.data.mocap_pos()[0], w.data.ctrl().to_vec())
    };
    let before = state(&mut w, grasp);
    let other_before = state(&mut w, other);
    let original = w.keyframes[w.keyframe_of(grasp).unwrap()].clone();
    let shifted = w.preshape_with_offset(grasp, [0.015, 0.0, 0.01]).unwrap();
    assert_ne!(shifted.qpos, original.qpos, "the shifted pre-shape differs");
    w.set_preshape(grasp, &shifted).unwrap();
    let after = state(&mut w, grasp);
    assert_eq!(after.0, shifted.qpos);
    assert_eq!(after.1, shifted.mocap_pos);
    assert_eq!(after.2, shifted.ctrl);
    assert_eq!(w.keyframes[w.keyframe_of(grasp).unwrap()].qpos, shifted.qpos);
    assert_eq!(state(&mut w, other), other_before, "the other grasp's pre-shape is unchanged");
    // worlds of one scene share what was built once, not their models
    let mut fresh = world("can");
    assert_eq!(state(&mut fresh, grasp), before, "a world built after the change starts from the original pre-shape");
    w.set_preshape(grasp, &original).unwrap();
    assert_eq!(state(&mut w, grasp), before);
    let err = w.set_preshape("lateral", &shifted).unwrap_err().to_string();
    assert!(err.contains("lateral") && err.contains("medium_wrap"), "{err}");
}

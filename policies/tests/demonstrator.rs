//! The scripted demonstrator: deterministic for a seed, recorded from the touch sensors, loading
//! the grasp type's channels, staggered onsets, the world's model restored.
use synergrasp_env::World;
use synergrasp_env::hand::HandSpec;
use synergrasp_policies::demonstrator::DemoParams;
use synergrasp_policies::{DemoConfig, PolicyError, demonstrate};
use synergrasp_synergies::taxonomy::grasp_by_name;
use synergrasp_synergies::{CHANNELS, NUM_CHANNELS};

fn world(object: &str) -> World {
    World::new(&HandSpec::default(), object).unwrap()
}

#[test]
fn same_seed_same_demonstration_on_another_world_other_seed_differs() {
    let cfg = DemoConfig::default();
    let mut w1 = world("box");
    let mut w2 = world("box");
    let a = demonstrate(&mut w1, "palmar_pinch", 7, &cfg).unwrap();
    // run something else on w2 first: nothing may carry over between episodes
    demonstrate(&mut w2, "parallel_extension", 1, &cfg).unwrap();
    let b = demonstrate(&mut w2, "palmar_pinch", 7, &cfg).unwrap();
    assert_eq!(a, b);
    let c = demonstrate(&mut w1, "palmar_pinch", 8, &cfg).unwrap();
    assert_ne!(a.forces_n, c.forces_n);
    assert_ne!(a.params, c.params);
}

#[test]
fn records_the_touch_sensors_in_range_on_the_types_channels() {
    let mut w = world("box");
    let base_mass = w.model().body_mass()[w.ids.object_body];
    let base_friction = w.model().geom_friction()[w.ids.object_geoms[0]][0];
    let d = demonstrate(&mut w, "palmar_pinch", 3, &DemoConfig::default()).unwrap();
    assert_eq!(d.forces_n.len(), 46);
    assert_eq!(d.targets_n.len(), 46);
    // recorded as each control step's mean touch reading; the same episode recorded at the end
    // of each step has the same physics, and its last row is what the sensors read at the end
    let final_touch = w.touch();
    let end = demonstrate(&mut w, "palmar_pinch", 3, &DemoConfig { record_step_mean: false, ..DemoConfig::default() }).unwrap();
    assert_eq!(*end.forces_n.last().unwrap(), w.touch());
    assert_eq!(w.touch(), final_touch);
    assert_eq!(end.targets_n, d.targets_n);
    assert_eq!(end.held, d.held);
    // a light filter: the step means follow the end readings (they differ where a contact
    // is made or lost within a step)
    let total = |f: &Vec<[f64; NUM_CHANNELS]>| f.iter().flatten().sum::<f64>();
    let (tm, te) = (total(&d.forces_n), total(&end.forces_n));
    assert!((tm - te).abs() < 0.1 * te, "step means {tm} N vs end readings {te} N in all");
    // measured forces, not the targets
    assert_ne!(d.forces_n, d.targets_n);
    let g = grasp_by_name("palmar_pinch").unwrap();
    for (row, target) in d.forces_n.iter().zip(&d.targets_n) {
        for c in 0..NUM_CHANNELS {
            assert!(row[c].is_finite() && row[c] >= 0.0 && row[c] < 100.0, "channel {c}: {}", row[c]);
            assert!(target[c] >= 0.0 && target[c] <= DemoConfig::default().max_target_n + 1e-9);
            if !g.channels.contains(c) {
                assert_eq!(target[c], 0.0, "channel {c} is not loaded by a palmar pinch");
            }
        }
    }
    // the loaded channels carry force at the end (which phalanx the object meets is the world's
    // business: the box also presses on the proximal thumb phalanx)
    let last = d.forces_n.last().unwrap();
    assert!(g.channels.iter().any(|c| last[c] > 1.0), "{last:?}");
    // the loaded channels rise from (nearly) nothing to a plateau
    let c = g.channels.iter().max_by(|&a, &b| last[a].total_cmp(&last[b])).unwrap();
    let ch: Vec<f64> = d.forces_n.iter().map(|r| r[c]).collect();
    assert!(ch[0] < 0.5 * ch[30], "channel {c}: {ch:?}");
    assert!(d.grip_n > 0.0 && d.final_normal_n > 0.0);
    // the mass and friction were varied for the episode and restored afterwards
    assert!(d.mass_kg != base_mass && d.friction != base_friction);
    assert_eq!(w.model().body_mass()[w.ids.object_body], base_mass);
    assert_eq!(w.model().geom_friction()[w.ids.object_geoms[0]][0], base_friction);
}

/// The grip is the margin times the grasp-force optimum at the hand's contacts, and it follows
/// the mass: on the box's parallel extension, whose first contacts are the same in the light and
/// the heavy run.
#[test]
fn the_grip_follows_the_grasp_force_optimum_and_the_weight() {
    let (object, grasp) = ("box", "parallel_extension");
    let mut w = world(object);
    let cfg = DemoConfig { margin: (2.0, 2.0), gfo_cap_n: 100.0, mass_scale: (1.0, 1.0), friction_scale: (1.0, 1.0), size_scale: (1.0, 1.0), ..DemoConfig::default() };
    let d = demonstrate(&mut w, grasp, 1, &cfg).unwrap();
    let gfo = d.gfo_total_n.expect("the box's first contacts can hold its weight");
    // at least the weight over twice the friction (two opposed contacts), with the lift's inertia
    assert!(gfo > d.mass_kg * 9.81 / (2.0 * d.friction), "gfo {gfo}");
    assert_eq!(d.planned_grip_n, 2.0 * gfo);
    // the plateaus of the channels in touch share the grip before the lift (none is capped here)
    let before_lift: f64 = d.targets_n[30].iter().sum();
    assert!(before_lift >= 0.999 * d.planned_grip_n, "targets {before_lift} N for a grip of {} N", d.planned_grip_n);
    // each slip response raised it by SLIP_GRIP_GAIN, up to max_target_n per channel
    let raised = d.planned_grip_n * synergrasp_policies::demonstrator::SLIP_GRIP_GAIN.powi(d.slips as i32);
    assert!(d.grip_n <= raised + 1e-9 && (d.grip_n == raised || d.grip_n % DemoConfig::default().max_target_n == 0.0), "{} after {} slips from {}", d.grip_n, d.slips, d.planned_grip_n);
    let heavy = DemoConfig { mass_scale: (2.0, 2.0), ..cfg };
    let h = demonstrate(&mut w, grasp, 1, &heavy).unwrap();
    assert!(h.planned_grip_n > 1.5 * d.planned_grip_n, "{} vs {}", h.planned_grip_n, d.planned_grip_n);
    // the safety margin's parts: the final contacts' normal forces and the least at them
    let min = d.final_min_normal_n.expect("the box's final contacts can hold its weight");
    let sum: f64 = d.final_contacts.iter().map(|c| c.force).sum();
    assert!(min > 0.0 && d.final_normal_n == sum, "{} N, least {min} N", d.final_normal_n);
}

/// Force sharing: half to the thumb side, half to the fingers in Kinoshita's proportions, a
/// digit's phalanges equally, each times its factors; only the channels in the mask.
#[test]
fn channel_shares_follow_the_human_proportions() {
    use synergrasp_policies::demonstrator::{FINGER_SHARE, channel_shares};
    let g = grasp_by_name("prismatic_4_finger").unwrap();
    let weight: [f64; NUM_CHANNELS] = std::array::from_fn(|c| if g.channels.contains(c) { 1.0 } else { 0.0 });
    let all = [true; NUM_CHANNELS];
    let s = channel_shares(&weight, &all);
    assert!((s.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    let digit = |r: usize| (0..NUM_CHANNELS).filter(|&c| CHANNELS[c].region as usize == r).map(|c| s[c]).sum::<f64>();
    assert!((digit(0) - 0.5).abs() < 1e-12, "thumb {}", digit(0));
    for f in 0..4 {
        assert!((digit(f + 1) - 0.5 * FINGER_SHARE[f] / FINGER_SHARE.iter().sum::<f64>()).abs() < 1e-12, "finger {f}: {}", digit(f + 1));
    }
    // a digit's factor moves its share within its side; the other side keeps its half
    let mut heavy_index = weight;
    for c in (0..NUM_CHANNELS).filter(|&c| CHANNELS[c].region as usize == 1) {
        heavy_index[c] *= 1.2;
    }
    let h = channel_shares(&heavy_index, &all);
    let hd = |r: usize| (0..NUM_CHANNELS).filter(|&c| CHANNELS[c].region as usize == r).map(|c| h[c]).sum::<f64>();
    assert!(hd(1) > digit(1) && hd(2) < digit(2) && (hd(0) - 0.5).abs() < 1e-12);
    // masked out channels get nothing; a side alone takes the whole grip
    let fingers_only: [bool; NUM_CHANNELS] = std::array::from_fn(|c| CHANNELS[c].region as usize != 0);
    let f = channel_shares(&weight, &fingers_only);
    assert!((f.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    assert!((0..NUM_CHANNELS).filter(|&c| CHANNELS[c].region as usize == 0).all(|c| f[c] == 0.0));
    assert_eq!(channel_shares(&weight, &[false; NUM_CHANNELS]), [0.0; NUM_CHANNELS]);
}

#[test]
fn thumb_and_index_start_first_and_draws_vary() {
    let cfg = DemoConfig::default();
    let mut onsets = Vec::new();
    for seed in 0..50 {
        let p = DemoParams::draw("small_diameter", seed, &cfg).unwrap();
        let first = |d: usize| (0..NUM_CHANNELS).filter(|&c| CHANNELS[c].region as usize == d).map(|c| p.onset[c]).fold(f64::MAX, f64::min);
        for late in [3, 4, 5] {
            assert!(first(0) < first(late) && first(1) < first(late), "seed {seed}: {:?}", p.onset);
        }
        assert!(p.margin >= cfg.margin.0 && p.margin < cfg.margin.1);
        assert!(p.weight.iter().all(|&w| w > 0.0), "a small diameter loads every channel");
        onsets.push(p.onset[0]);
    }
    onsets.sort_by(f64::total_cmp);
    assert!(onsets[49] - onsets[0] > 0.5);
    let pinch = DemoParams::draw("palmar_pinch", 0, &cfg).unwrap();
    assert_eq!(pinch.weight.iter().filter(|&&w| w > 0.0).count(), 2);
}

#[test]
fn bad_config_and_unafforded_grasp_are_errors() {
    let mut w = world("card");
    let bad = DemoConfig { speed: (1.0, 0.5), ..DemoConfig::default() };
    let e = demonstrate(&mut w, "lateral", 0, &bad).unwrap_err();
    assert!(matches!(e, PolicyError::InvalidValue { .. }) && e.to_string().contains("speed"), "{e}");
    let mut onset = DemoConfig::default().digit_onset;
    onset[4] = (-1.0, 2.0);
    let e = demonstrate(&mut w, "lateral", 0, &DemoConfig { digit_onset: onset, ..DemoConfig::default() }).unwrap_err();
    assert!(e.to_string().contains("digit_onset[4]") && e.to_string().contains("-1..2"), "{e}");
    let e = demonstrate(&mut w, "lateral", 0, &DemoConfig { size_scale: (0.0, 1.0), ..DemoConfig::default() }).unwrap_err();
    assert!(e.to_string().contains("size_scale"), "{e}");
    let e = demonstrate(&mut w, "lateral", 0, &DemoConfig { pose_noise: f64::NAN, ..DemoConfig::default() }).unwrap_err();
    assert!(e.to_string().contains("pose_noise") && e.to_string().contains("0..0.2"), "{e}");
    let e = demonstrate(&mut w, "power_disk", 0, &DemoConfig::default()).unwrap_err();
    assert!(e.to_string().contains("lateral"), "{e}");
}

/// The object's size and the hand's starting pose vary between demonstrations (issue #4): the
/// size factor is drawn in its range and the recorded mass follows it with the cube; the
/// physics sees both (the same seed without them records other forces); and without them the
/// parameters drawn before the size are those of the default config (it is drawn last).
#[test]
fn object_size_and_hand_pose_vary_between_demonstrations() {
    let mut w = world("wood_block");
    let base_mass = w.model().body_mass()[w.ids.object_body];
    let cfg = DemoConfig::default();
    let mut sizes = Vec::new();
    for seed in 0..4 {
        let d = demonstrate(&mut w, "tripod", seed, &cfg).unwrap();
        let s = d.params.size_scale;
        assert!((cfg.size_scale.0..=cfg.size_scale.1).contains(&s), "size {s}");
        let mass = base_mass * d.params.mass_scale * s.powi(3);
        assert!((d.mass_kg - mass).abs() < 1e-12 * mass, "{} kg, not {mass} kg", d.mass_kg);
        sizes.push(s);
    }
    assert!(sizes.windows(2).all(|p| p[0] != p[1]), "{sizes:?}");
    let still = DemoConfig { size_scale: (1.0, 1.0), pose_noise: 0.0, ..DemoConfig::default() };
    let a = demonstrate(&mut w, "tripod", 3, &cfg).unwrap();
    let b = demonstrate(&mut w, "tripod", 3, &still).unwrap();
    let c = demonstrate(&mut w, "tripod", 3, &DemoConfig { size_scale: (1.0, 1.0), ..DemoConfig::default() }).unwrap();
    assert_eq!(b.params, DemoParams { size_scale: 1.0, ..a.params.clone() });
    assert_ne!(a.forces_n, b.forces_n, "the size and the pose change nothing");
    assert_ne!(b.forces_n, c.forces_n, "the pose noise changes nothing");
    // the data set records the factors, the mass's as the recorded mass over the nominal one
    let ds = synergrasp_policies::record::dataset_of(&[&a, &b], None).unwrap();
    let scales = ds.object_scales.unwrap();
    assert!((scales[0][0] - a.mass_kg / base_mass).abs() < 1e-12, "{:?}", scales[0]);
    assert_eq!(scales[0][1..], [a.params.size_scale, a.params.friction_scale]);
    assert_eq!(scales[1][1], 1.0);
}

/// The channel of each final contact follows the touch sensors: on held grasps, the normal forces
/// of the contacts given channel c sum to c's touch reading in that state (MuJoCo's own sum,
/// which also holds contacts with other things than the object: none after the lift), every
/// contact given c is on a geom that one of c's zones covers (by geom name, an independent
/// reference), and every reading above noise has its contacts.
#[test]
fn final_contact_channels_sum_to_the_touch_readings() {
    use mujoco_rs::wrappers::mj_model::MjtObjBase as MjtObj;
    use synergrasp_env::contacts::object_contacts;
    use synergrasp_env::contacts::touch_channels;
    use synergrasp_synergies::CHANNELS;
    let cfg = DemoConfig::default();
    let mut checked = 0;
    let grasps = [
        ("box", "palmar_pinch", 3),
        ("marker", "small_diameter", 1),
        ("tennis_ball", "prismatic_3_finger", 2),
        ("box", "prismatic_4_finger", 3),
        ("wood_block", "tripod", 3),
        ("box", "parallel_extension", 1),
        ("screwdriver", "small_diameter", 1),
        ("wood_block", "tip_pinch", 1),
        ("card", "lateral", 1),
        ("apple", "precision_sphere", 1),
    ];
    for (object, grasp, seed) in grasps {
        let mut w = world(object);
        let Ok(d) = demonstrate(&mut w, grasp, seed, &cfg) else { continue };
        if !d.held {
            continue;
        }
        checked += 1;
        let mut contacts = Vec::new();
        object_contacts(&w.data, w.ids.object_body, &w.ids.hand_bodies, &mut contacts);
        let channels = touch_channels(&w.data, &w.ids, &contacts);
        assert_eq!(channels, d.final_contact_channels, "{object}/{grasp}: recorded channels are those of the final state");
        assert_eq!(channels.len(), d.final_contacts.len());
        let mut sum = [0.0f64; NUM_CHANNELS];
        for (h, ch) in contacts.iter().zip(&channels) {
            if let Some(c) = ch {
                sum[*c as usize] += h.contact.force;
                let name = w.model().id_to_name(MjtObj::mjOBJ_GEOM, h.hand_geom).unwrap_or("");
                let part = name.strip_prefix("rh_").unwrap_or(name).trim_end_matches("_pad");
                // a phalanx or pad senses for its own channel; the palm's frame and the thumb's
                // metacarpal for the palm channels of their zones (the model card's zone table)
                let allowed: &[&str] = match part {
                    "thumb_mc" => &["palm_thenar"],
                    "palm_radial" => &["palm_thenar", "palm_distal_radial"],
                    "palm_ulnar" => &["palm_hypothenar", "palm_distal_ulnar"],
                    own => &[own][..],
                };
                assert!(allowed.contains(&CHANNELS[*c as usize].name), "{object}/{grasp}: a contact of geom {name} given channel {}", CHANNELS[*c as usize].name);
            }
        }
        let touch = w.touch();
        let loaded = touch.iter().filter(|&&t| t > 0.05).count();
        assert!(loaded >= 2, "{object}/{grasp}: a held grasp loads at least two channels: {touch:?}");
        for c in 0..NUM_CHANNELS {
            assert!((sum[c] - touch[c]).abs() <= 1e-9 * touch[c].max(1.0), "{object}/{grasp} {}: contacts {} N, touch {} N", CHANNELS[c].name, sum[c], touch[c]);
        }
    }
    assert!(checked >= 6, "only {checked} of the grasps held");
}

unsafe extern "C" fn quiet(_msg: *const std::ffi::c_char) {}

#[test]
fn a_demonstration_whose_physics_goes_unstable_is_marked_so_and_not_held() {
    // MuJoCo's own handler would print every warning and write MUJOCO_LOG.TXT here
    // SAFETY: a handler that does nothing; set before this test's MuJoCo calls (other tests of
    // this binary raise no warning)
    unsafe { mujoco_rs::mujoco_c::mju_user_warning = Some(quiet) };
    let cfg = DemoConfig::default();
    let mut w = world("marker");
    let d = demonstrate(&mut w, "palmar_pinch", 3, &cfg).unwrap();
    assert!(d.stable && d.held, "the default marker pinch is stable and holds");
    // a marker of a milligram, squeezed with newtons: MuJoCo warns and resets the state
    let mut m = w.data.model().clone();
    let b = w.ids.object_body;
    m.body_mass_mut()[b] = 1e-6;
    for v in m.body_inertia_mut()[b].iter_mut() {
        *v = 1e-14;
    }
    w.data.swap_model(std::sync::Arc::new(m));
    let d = demonstrate(&mut w, "palmar_pinch", 3, &cfg).unwrap();
    assert!(!d.stable, "a milligram marker pinched with newtons");
    assert!(!d.held, "an unstable demonstration is not held, whatever the object did after");
}

/// `force_spread` on closed-form cases: patterns of 0 and 2 everywhere are each 1 from their
/// mean; equal patterns spread 0; one pattern has no spread to measure (infinite).
#[test]
fn force_spread_is_the_rms_distance_from_the_mean_pattern() {
    use synergrasp_policies::demonstrator::force_spread;
    let p = |v: f64| vec![[v; NUM_CHANNELS]; 46];
    assert_eq!(force_spread(&[p(0.0), p(2.0)]), 1.0);
    assert_eq!(force_spread(&[p(3.0), p(3.0), p(3.0)]), 0.0);
    assert_eq!(force_spread(&[p(1.0)]), f64::INFINITY);
    // one channel of one step off by 4 in one of two patterns: the squared distances sum to 2 x 2^2
    let mut q = p(1.0);
    q[10][5] += 4.0;
    let expected = (8.0 / (2.0 * 46.0 * NUM_CHANNELS as f64)).sqrt();
    assert!((force_spread(&[p(1.0), q]) - expected).abs() < 1e-15);
}

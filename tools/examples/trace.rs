//! A diagnostic: the first 1.2 s of a hold trial from a grasp's calibrated pre-shape (the
//! trial pattern at 5 N, its 0.3 s ramp, no lift), printed every 10 ms for 0.2 s then every
//! 0.1 s: thumb and index joint angles, the tendon forces, the touch readings and the normal
//! force of every contact per geom pair; first the thumb pad's lever arm on each thumb joint.
//! It shows which phalanx carries the force when a channel does not track. With `--lift` it
//! runs the whole hold trial instead (close, lift 10 cm, hold 2 s; printed every 0.5 s after
//! the first 1.2 s).
//!
//! `cargo run --release -p synergrasp-tools --example trace -- OBJECT GRASP [--coactivation always|never |
//! --extensors] [--lift] [--offset X,Y,Z] [--qpos FILE]`: `--offset` starts from the pre-shape
//! with that palm offset (hand frame, m; a calibration candidate) instead of the calibrated one;
//! `--qpos` writes the qpos at every printed time, one space-separated line each, the last the
//! final state, for rendering the states in the scene that `synergrasp scene` writes.
use mujoco_rs::mujoco_c::mj_contactForce;
use mujoco_rs::wrappers::mj_model::MjtObjBase as MjtObj;
use synergrasp_env::World;
use synergrasp_env::control::Coactivation;
use synergrasp_env::hand::HandSpec;
use synergrasp_env::trials::{TRIAL_CLOSE_S, TRIAL_HOLD_S, TRIAL_LIFT_M, TRIAL_LIFT_S, TRIAL_RAMP_S};
use synergrasp_env::episode::mount_lift;
use synergrasp_synergies::CHANNELS;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let mut w = World::new(&HandSpec::default(), &a[1]).unwrap();
    w.control.coactivation = a.iter().position(|s| s == "--coactivation").map_or(Ok(Coactivation::default()), |i| a[i + 1].parse()).unwrap();
    w.control.extensors = a.iter().any(|s| s == "--extensors");
    let qpos_out = a.iter().position(|s| s == "--qpos").map(|i| a[i + 1].clone());
    match a.iter().position(|s| s == "--offset") {
        Some(i) => {
            let o: Vec<f64> = a[i + 1].split(',').map(|v| v.parse().expect("--offset x,y,z in m")).collect();
            let key = w.preshape_with_offset(&a[2], [o[0], o[1], o[2]]).unwrap();
            w.set_state(&key);
        }
        None => w.reset_to(&a[2]).unwrap(),
    }
    let g = synergrasp_env::world::find_grasp(&a[2]).unwrap();
    let target = synergrasp_env::trials::trial_pattern(g.name, 5.0);
    let mut ctl = synergrasp_env::control::ForceController::new(w.data.model(), &w.ids, w.control.clone(), g);
    let m = w.model();
    let joints = ["rh_thumb_cmc_abd", "rh_thumb_cmc_flex", "rh_thumb_mcp", "rh_thumb_ip", "rh_index_mcp", "rh_index_pip", "rh_index_dip"];
    let qa: Vec<usize> = joints.iter().map(|j| unsafe { *m.ffi().jnt_qposadr.add(m.name_to_id(MjtObj::mjOBJ_JOINT, j).unwrap()) as usize }).collect();
    let names: Vec<String> = (0..m.ffi().ngeom as usize).map(|g| m.id_to_name(MjtObj::mjOBJ_GEOM, g).unwrap_or("?").to_string()).collect();
    let dt = m.opt().timestep;
    {
        use mujoco_rs::mujoco_c::mj_jac;
        let nv = m.ffi().nv as usize;
        let body = m.name_to_id(MjtObj::mjOBJ_BODY, "rh_thumb_dp").unwrap();
        let site = m.name_to_id(MjtObj::mjOBJ_SITE, "rh_thumb_dp_site").unwrap();
        let b = w.data.xmat()[body];
        let n = [-b[2], -b[5], -b[8]];
        let sp = w.data.site_xpos()[site];
        let p = [sp[0] + n[0] * 0.0093, sp[1] + n[1] * 0.0093, sp[2] + n[2] * 0.0093];
        let mut jacp = vec![0.0; 3 * nv];
        unsafe { mj_jac(m.ffi(), w.data.ffi(), jacp.as_mut_ptr(), std::ptr::null_mut(), &p, body as i32) };
        let dofs: Vec<(String, usize)> = ["rh_thumb_cmc_abd", "rh_thumb_cmc_flex", "rh_thumb_mcp", "rh_thumb_ip"].iter().map(|j| (j.to_string(), unsafe { *m.ffi().jnt_dofadr.add(m.name_to_id(MjtObj::mjOBJ_JOINT, j).unwrap()) as usize })).collect();
        let tau: Vec<String> = dofs.iter().map(|(j, v)| format!("{j}={:.1}mm", 1e3 * (jacp[*v] * n[0] + jacp[nv + *v] * n[1] + jacp[2 * nv + *v] * n[2]))).collect();
        let bi = m.name_to_id(MjtObj::mjOBJ_BODY, "rh_index_dp").unwrap();
        let c = w.data.xmat()[bi];
        let ni = [-c[2], -c[5], -c[8]];
        println!("thumb pad normal . index pad normal = {:.2} (opposed pads: -1)", n[0] * ni[0] + n[1] * ni[1] + n[2] * ni[2]);
        println!("thumb pad lever arms (tau per N along the pad normal): {}", tau.join(" "));
    }
    let lift = a.iter().any(|s| s == "--lift");
    let (n_close, n_lift, n_hold) = [TRIAL_CLOSE_S, TRIAL_LIFT_S, TRIAL_HOLD_S].map(|s| (s / dt).round() as usize).into();
    let n_steps = if lift { n_close + n_lift + n_hold } else { (1.2 / dt) as usize };
    let z0 = w.data.mocap_pos()[0][2];
    let mut frames: Vec<String> = Vec::new();
    for step in 0..n_steps {
        if lift && step >= n_close {
            let s = ((step - n_close) as f64 / n_lift as f64).min(1.0);
            w.data.mocap_pos_mut()[0][2] = z0 + mount_lift(TRIAL_LIFT_M, s);
        }
        let ramp = (step as f64 * dt / TRIAL_RAMP_S).min(1.0);
        let now: [f64; 18] = std::array::from_fn(|i| ramp * target[i]);
        ctl.apply(&mut w.data, &now);
        w.data.step();
        if step % 50 == 49 && (step < 600 || step % 250 == 249) || step < 40 && step % 5 == 0 {
            let q = w.data.qpos();
            frames.push(q.iter().map(|v| format!("{v}")).collect::<Vec<_>>().join(" "));
            let ang: Vec<String> = qa.iter().map(|&i| format!("{:.0}", q[i].to_degrees())).collect();
            let tf: Vec<String> = (0..18).filter(|&i| ctl.tendon_force[i] != 0.0).map(|i| format!("{}={:.1}", CHANNELS[i].name, ctl.tendon_force[i])).collect();
            let t = w.touch();
            let tt: Vec<String> = (0..18).filter(|&i| t[i] > 0.01).map(|i| format!("{}={:.2}", CHANNELS[i].name, t[i])).collect();
            println!("t={:.2} joints(abd,flex,rot,mcp,ip,imcp,ipip,idip)=[{}]\n  tendons {}\n  touch {}", (step + 1) as f64 * dt, ang.join(","), tf.join(" "), tt.join(" "));
            let mut cs = Vec::new();
            for (i, c) in w.data.contact().iter().enumerate() {
                let mut f = [0.0; 6];
                unsafe { mj_contactForce(w.data.model().ffi(), w.data.ffi(), i as i32, &mut f) };
                if f[0] > 0.01 {
                    cs.push(format!("{}|{}={:.2}", names[c.geom[0] as usize], names[c.geom[1] as usize], f[0]));
                }
            }
            println!("  contacts {}", cs.join(" "));
            // loaded channels: what the controller sees and asks (demand = target + kp e + integral)
            // and the torque per N of its contact normal on each joint of the digit (mm)
            let (pts, nrm) = ctl.contact_frames();
            let m = w.data.model();
            let nv = m.ffi().nv as usize;
            let mut jac = vec![0.0; 3 * nv];
            for i in (0..18).filter(|&i| now[i] > 0.0) {
                let body = unsafe { *m.ffi().site_bodyid.add(w.ids.channel_site[i]) };
                unsafe { mujoco_rs::mujoco_c::mj_jac(m.ffi(), w.data.ffi(), jac.as_mut_ptr(), std::ptr::null_mut(), &pts[i], body) };
                let digit = CHANNELS[i].name.split('_').next().unwrap();
                let levers: Vec<String> = (0..m.ffi().njnt as usize)
                    .filter_map(|j| {
                        let name = m.id_to_name(MjtObj::mjOBJ_JOINT, j)?;
                        if !name.starts_with(&format!("rh_{digit}_")) { return None; }
                        let v = unsafe { *m.ffi().jnt_dofadr.add(j) as usize };
                        let l = jac[v] * nrm[i][0] + jac[nv + v] * nrm[i][1] + jac[2 * nv + v] * nrm[i][2];
                        Some(format!("{}={:.1}", &name[3 + digit.len() + 1..], 1e3 * l))
                    })
                    .collect();
                let e = now[i] - ctl.filtered()[i];
                println!("  ctl {} filtered={:.2} demand={:.2} tendon={:.1} levers[mm] {}", CHANNELS[i].name, ctl.filtered()[i], now[i] + w.control.kp * e + ctl.integral()[i], ctl.tendon_force[i], levers.join(" "));
            }
            let obj = w.ids.object_geoms[0];
            let gids: Vec<(&str, usize)> = ["rh_thumb_dp_pad", "rh_thumb_dp", "rh_thumb_pp", "rh_index_dp_pad"].iter().map(|n| (*n, w.model().name_to_id(MjtObj::mjOBJ_GEOM, n).unwrap())).collect();
            let dist: Vec<String> = gids.iter().map(|(n, g)| format!("{n}={:.1}mm", 1e3 * w.data.geom_distance(*g, obj, 0.05, None))).collect();
            println!("  distance to the object {}", dist.join(" "));
        }
    }
    if let Some(path) = qpos_out {
        std::fs::write(path, frames.join("\n") + "\n").unwrap();
    }
}

use super::*;
use crate::config::{Mode, SimConfig};
use crate::hold::{PinchGains, PinchHold};
use twirl_core::finger::HandGeometry;

fn frame() -> FingertipFrame {
    FingertipFrame {
        origin: Vector3::new(0.01, -0.02, 0.0),
        axis: Vector3::z(),
        pad: Vector3::y(),
        radius_m: 0.005,
    }
}

fn pressing(frame: &FingertipFrame, length_m: f32, angle_rad: f32, force: f32) -> FingerContact {
    FingerContact {
        touching: true,
        normal_force: force,
        point: frame.point(&ContactLocation {
            length_m,
            angle_rad,
        }),
        ..FingerContact::default()
    }
}

fn exact() -> TactileConfig {
    TactileConfig {
        taxel_pitch_m: 0.0,
        noise_m: 0.0,
        ..TactileConfig::default()
    }
}

#[test]
fn the_distal_link_frame_is_section_4s_contact_location() {
    let geometry = HandGeometry::default();
    let finger = geometry.fingers[0];
    let k = finger.kinematics(&[0.2, -0.4, 0.7]).unwrap();
    let frame =
        FingertipFrame::from_kinematics(&k, TipCylinder::DistalLink, finger.fingertip_radius);
    for (length, angle) in [(0.05, 0.0), (0.03, 1.2), (0.06, -2.5)] {
        let core = twirl_core::contact::ContactLocation::on_fingertip(&finger, length, angle);
        let point = k.contact(&core).unwrap().point;
        assert!(
            (frame.point(&ContactLocation {
                length_m: length,
                angle_rad: angle
            }) - point)
                .norm()
                < 1e-6
        );
        let back = frame.locate(&point);
        assert!((back.length_m - length).abs() < 1e-6, "{back:?}");
        assert!((back.angle_rad - angle).abs() < 1e-4, "{back:?}");
    }
}

#[test]
fn scene_frames_are_the_engines_fingertip_cylinders() {
    for (mode, config) in crate::config::test_scenes() {
        let scene = Scene::new(&config).unwrap();
        let frames = scene.fingertip_frames();
        for (f, frame) in frames.iter().enumerate() {
            let frame = frame.unwrap();
            let capsule = scene.finger_shape(f).unwrap().fingertip;
            assert!((frame.origin - capsule.start_m).norm() < 1e-5, "{mode} {f}");
            let axis = (capsule.end_m - capsule.start_m).normalize();
            assert!((frame.axis - axis).norm() < 1e-5, "{mode} {f}");
            assert!(frame.pad.dot(&frame.axis).abs() < 1e-6);
            // The first contact lies on the cylinder's surface.
            let contact = scene.setup().contacts[f];
            let on = frame.point(&frame.locate(&contact));
            assert!(
                (on - contact).norm() < 1e-3,
                "{mode} {f}: {}",
                (on - contact).norm()
            );
        }
    }
}

#[test]
fn reports_are_taxel_centres_within_half_a_pitch() {
    let frame = frame();
    let config = TactileConfig {
        noise_m: 0.0,
        ..TactileConfig::default()
    };
    let pitch = config.taxel_pitch_m;
    let ring = (core::f32::consts::TAU * frame.radius_m / pitch).round();
    let step = core::f32::consts::TAU / ring;
    assert_eq!(ring, 31.0);
    let mut sensor = TactileSensor::new(&config, 1).unwrap();
    let mut seen = std::collections::BTreeSet::new();
    for k in 0..200 {
        let length = 0.0001 + k as f32 * 1.37e-4;
        let angle = -3.0 + k as f32 * 0.03;
        let time = k as f64 * 0.01;
        let contacts = [pressing(&frame, length, angle, 1.0); 3];
        let r = sensor.sample(time, &contacts, &[Some(frame); 3]).contacts[1].unwrap();
        assert!(
            (r.length_m - length).abs() <= 0.5 * pitch + 1e-6,
            "{k}: {r:?}"
        );
        let taxel = r.length_m / pitch;
        assert!(
            (taxel - taxel.round()).abs() < 1e-3,
            "not a taxel centre: {r:?}"
        );
        let around = twirl_core::angle::wrap_angle(r.angle_rad - angle);
        assert!(around.abs() <= 0.5 * step + 1e-5, "{k}: {r:?} vs {angle}");
        let slot = r.angle_rad / step;
        assert!(
            (slot - slot.round()).abs() < 1e-3,
            "not a taxel centre: {r:?}"
        );
        seen.insert((r.length_m / pitch).round() as i32);
    }
    // 27 mm swept: each 1 mm taxel reported in turn.
    assert!(seen.len() >= 27, "{}", seen.len());
}

#[test]
fn nothing_is_reported_below_the_force_threshold() {
    let frame = frame();
    let config = exact();
    let mut sensor = TactileSensor::new(&config, 1).unwrap();
    let light = pressing(&frame, 0.01, 0.5, 0.049);
    let firm = pressing(&frame, 0.01, 0.5, 0.051);
    let lifted = FingerContact {
        touching: false,
        ..firm
    };
    let r = sensor.sample(0.0, &[light, firm, lifted], &[Some(frame); 3]);
    assert_eq!(r.contacts[0], None);
    let sensed = r.contacts[1].unwrap();
    assert!((sensed.length_m - 0.01).abs() < 1e-6 && (sensed.angle_rad - 0.5).abs() < 1e-5);
    assert_eq!(r.contacts[2], None);
    // A finger without a frame senses nothing.
    let r = sensor.sample(0.01, &[firm; 3], &[None, Some(frame), None]);
    assert_eq!((r.contacts[0], r.contacts[2]), (None, None));
}

#[test]
fn noise_has_the_configured_spread_along_and_round_and_follows_the_seed() {
    let frame = frame();
    let config = TactileConfig {
        taxel_pitch_m: 0.0,
        ..TactileConfig::default()
    };
    let sigma = config.noise_m;
    let n = 4000;
    let run = |seed: u64| {
        let mut sensor = TactileSensor::new(&config, seed).unwrap();
        let contacts = [pressing(&frame, 0.01, 0.4, 1.0); 3];
        (0..n)
            .map(|k| {
                let r = sensor.sample(k as f64 * 0.01, &contacts, &[Some(frame); 3]);
                r.contacts.map(|c| c.unwrap())
            })
            .collect::<Vec<_>>()
    };
    let samples = run(7);
    let stats = |xs: Vec<f32>| {
        let mean = xs.iter().sum::<f32>() / xs.len() as f32;
        let var = xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f32>() / xs.len() as f32;
        (mean, var.sqrt())
    };
    for f in 0..3 {
        let (mean, sd) = stats(samples.iter().map(|s| s[f].length_m - 0.01).collect());
        // Four standard errors for the mean, 5 % for the spread.
        assert!(mean.abs() < 4.0 * sigma / (n as f32).sqrt(), "{f}: {mean}");
        assert!((sd / sigma - 1.0).abs() < 0.05, "{f}: {sd}");
        let arc = sigma / frame.radius_m;
        let (mean, sd) = stats(samples.iter().map(|s| s[f].angle_rad - 0.4).collect());
        assert!(mean.abs() < 4.0 * arc / (n as f32).sqrt(), "{f}: {mean}");
        assert!((sd / arc - 1.0).abs() < 0.05, "{f}: {sd}");
    }
    // The fingers' noise is independent.
    let (a, b): (Vec<f32>, Vec<f32>) = samples
        .iter()
        .map(|s| (s[0].length_m - 0.01, s[1].length_m - 0.01))
        .unzip();
    let correlation =
        a.iter().zip(&b).map(|(x, y)| x * y).sum::<f32>() / (n as f32 * sigma * sigma);
    assert!(correlation.abs() < 0.1, "{correlation}");
    assert_eq!(run(7), samples);
    assert_ne!(run(8), samples);
}

#[test]
fn reports_are_held_between_samples_at_the_rate() {
    let frame = frame();
    let config = TactileConfig {
        rate_hz: 100.0,
        ..exact()
    };
    let mut sensor = TactileSensor::new(&config, 1).unwrap();
    assert_eq!(sensor.report().contacts, [None; 3]);
    let dt = 1e-3;
    let mut time = 0.0f64;
    let mut samples = Vec::new();
    for step in 0..50 {
        // The contact moves every step; the report only every tenth.
        let contacts = [pressing(&frame, 0.001 * step as f32, 0.0, 1.0); 3];
        let r = *sensor.sample(time, &contacts, &[Some(frame); 3]);
        if samples.last().is_none_or(|&(t, _)| t != r.sampled_at_s) {
            samples.push((r.sampled_at_s, step));
        }
        let held = r.contacts[0].unwrap().length_m;
        let sampled_step = samples.last().unwrap().1;
        assert!(
            (held - 0.001 * sampled_step as f32).abs() < 1e-6,
            "{step}: {held}"
        );
        time += dt;
    }
    let steps: Vec<usize> = samples.iter().map(|&(_, s)| s).collect();
    assert_eq!(steps, vec![0, 10, 20, 30, 40]);
}

#[test]
fn a_report_reads_the_contacts_not_the_bar() {
    for (mode, config) in crate::config::test_scenes() {
        let mut scene = Scene::new(&config).unwrap();
        let hold = PinchHold::new(scene.setup(), config.hand.layout, PinchGains::default());
        for _ in 0..100 {
            scene.set_joint_torques(&hold.torques(&scene.joint_sensors()));
            scene.step();
        }
        let tactile = TactileConfig::default();
        let (contacts, frames) = scene.tactile_inputs();
        assert!(contacts.iter().all(|c| c.touching), "{mode}: {contacts:?}");
        let before =
            *TactileSensor::new(&tactile, 3)
                .unwrap()
                .sample(scene.time_s(), &contacts, &frames);
        assert!(
            before.contacts.iter().all(Option::is_some),
            "{mode}: {before:?}"
        );
        let bar = scene.bar_pose().position;
        scene.engine.shift_bar([0.004, -0.003]);
        assert!((scene.bar_pose().position - bar).norm() > 0.004, "{mode}");
        let (contacts, frames) = scene.tactile_inputs();
        let after =
            *TactileSensor::new(&tactile, 3)
                .unwrap()
                .sample(scene.time_s(), &contacts, &frames);
        assert_eq!(after, before, "{mode}");
    }
}

#[test]
fn each_bad_field_is_named_with_its_value() {
    type Edit = fn(&mut TactileConfig);
    let cases: Vec<(Edit, &str)> = vec![
        (
            |t| t.taxel_pitch_m = -1e-3,
            "hand.tactile.taxel_pitch_m = -0.001: must be finite and >= 0",
        ),
        (
            |t| t.taxel_pitch_m = 0.02,
            "hand.tactile.taxel_pitch_m = 0.02: must be at most half the fingertip's circumference 2 pi r_f = 0.03141593 m (two taxels round it)",
        ),
        (
            |t| t.noise_m = f32::NAN,
            "hand.tactile.noise_m = NaN: must be finite and >= 0",
        ),
        (
            |t| t.threshold_n = -0.1,
            "hand.tactile.threshold_n = -0.1: must be finite and >= 0",
        ),
        (
            |t| t.rate_hz = 0.0,
            "hand.tactile.rate_hz = 0: must be finite and > 0",
        ),
        (
            |t| t.rate_hz = 2000.0,
            "hand.tactile.rate_hz = 2000: must be at most one sample a physics step (physics.dt_s = 0.001 s)",
        ),
    ];
    for (edit, message) in cases {
        let mut c = SimConfig::for_mode(Mode::Planar);
        let mut t = TactileConfig::default();
        edit(&mut t);
        c.hand.tactile = Some(t);
        assert_eq!(c.validate_fields().unwrap_err().to_string(), message);
    }
    let mut c = SimConfig::default();
    assert_eq!(c.hand.tactile, None, "off by default");
    c.hand.tactile = Some(TactileConfig::default());
    c.validate_fields().unwrap();
    // A partial table takes the defaults; an unknown field is refused.
    let bad = TactileConfig {
        rate_hz: -1.0,
        ..TactileConfig::default()
    };
    assert_eq!(
        TactileSensor::new(&bad, 0).unwrap_err().to_string(),
        "hand.tactile.rate_hz = -1: must be finite and > 0"
    );
    let t: TactileConfig = serde_json::from_str(r#"{"noise_m":0.0004}"#).unwrap();
    assert_eq!(t.rate_hz, 100.0);
    assert!(serde_json::from_str::<TactileConfig>(r#"{"pitch_m":0.001}"#).is_err());
}

/// With an exact sensor, the reported contact's J' in J^T makes eq 22
/// (twirl-core's `actual_force`) apply F_d at the true contact; the
/// servo's assumed contact does not.
#[test]
fn the_sensed_contacts_jacobian_is_eq_22s_and_removes_the_force_error() {
    let geometry = HandGeometry::default();
    let finger = geometry.fingers[0];
    let k = finger.kinematics(&[0.1, 0.6, -0.9]).unwrap();
    let frame =
        FingertipFrame::from_kinematics(&k, TipCylinder::DistalLink, finger.fingertip_radius);
    let truth = ContactLocation {
        length_m: 0.062,
        angle_rad: 0.35,
    };
    let contact = pressing(&frame, truth.length_m, truth.angle_rad, 1.0);
    let mut sensor = TactileSensor::new(&exact(), 5).unwrap();
    let sensed = sensor
        .sample(0.0, &[contact; 3], &[Some(frame); 3])
        .contacts[0]
        .unwrap();
    let (point, jacobian) = frame.contact_jacobian(&k, &sensed).unwrap();
    let core = twirl_core::contact::ContactLocation::on_fingertip(
        &finger,
        truth.length_m,
        truth.angle_rad,
    );
    let reference = k.contact(&core).unwrap();
    assert!((point - reference.point).norm() < 1e-6);
    assert!((jacobian - reference.jacobian).amax() < 1e-6);
    let desired = Vector3::new(0.3, -1.0, 0.2);
    let max = twirl_core::contact::DEFAULT_MAX_CONDITION;
    let corrected =
        twirl_core::contact::actual_force(&jacobian, &reference.jacobian, &desired, max).unwrap();
    assert!((corrected - desired).norm() < 1e-4, "{corrected}");
    let assumed =
        twirl_core::contact::actual_force(&k.jacobian, &reference.jacobian, &desired, max).unwrap();
    assert!((assumed - desired).norm() > 0.05, "{assumed}");
}

/// In a real pinch the default sensor's report, turned back into a point,
/// lies within the taxel quantisation and the noise of the simulator's
/// contact point.
#[test]
fn a_pinchs_reports_place_the_contacts_within_a_taxel() {
    for (mode, config) in crate::config::test_scenes() {
        let mut scene = Scene::new(&config).unwrap();
        let hold = PinchHold::new(scene.setup(), config.hand.layout, PinchGains::default());
        let tactile = TactileConfig::default();
        let mut sensor = TactileSensor::new(&tactile, 11).unwrap();
        let mut worst = 0.0f32;
        for _ in 0..200 {
            scene.set_joint_torques(&hold.torques(&scene.joint_sensors()));
            scene.step();
            let (contacts, frames) = scene.tactile_inputs();
            let report = *sensor.sample(scene.time_s(), &contacts, &frames);
            for f in 0..3 {
                let (Some(sensed), Some(frame)) = (report.contacts[f], frames[f]) else {
                    panic!("{mode}: finger {f} unsensed in a 1 N pinch");
                };
                // Between samples the fingers barely move: compare at the
                // sample only.
                if report.sampled_at_s == scene.time_s() {
                    worst = worst.max((frame.point(&sensed) - contacts[f].point).norm());
                }
            }
        }
        // Half a pitch along and half a taxel's arc round, plus four
        // standard deviations of noise on each, plus the contact's sinking.
        let pitch = tactile.taxel_pitch_m;
        let bound = (0.5 * pitch + 4.0 * tactile.noise_m) * 2f32.sqrt() + 3e-4;
        assert!(worst > 0.0 && worst < bound, "{mode}: {worst} vs {bound}");
    }
}

/// The controller sees the bar only through its sensors: with the bar
/// moved 5 mm and the contacts unchanged (no physics step between), every
/// use of the tactile reports on, the commands are bit for bit the same.
#[test]
fn moving_the_bar_without_changing_the_contacts_leaves_the_commands() {
    use crate::gait_choice::{GaitSettings, TactileUses, paper_contacts, paper_leans};
    use crate::simulation::HandController;
    use crate::twirl_controller::TwirlController;

    let mut config = SimConfig::for_mode(Mode::Planar);
    let gait = GaitSettings {
        tactile: TactileUses {
            servo_contact: true,
            land_on_touch: true,
            estimate_on_touch: true,
        },
        ..GaitSettings::default()
    };
    let section = config.validate_fields().unwrap();
    config.hand.contacts =
        Some(paper_contacts(&section, config.hand.fingertip_radius_m, &gait.paper).unwrap());
    config.hand.distal_lean_deg = Some(paper_leans(&gait.paper));
    let mut scene = Scene::new(&config).unwrap();
    let mut controller = TwirlController::for_gait(&scene, &config, &gait, 1e-3).unwrap();
    let mut sensor = TactileSensor::new(&TactileConfig::default(), config.seed).unwrap();
    let read = |scene: &Scene, sensor: &mut TactileSensor| {
        let (contacts, frames) = scene.tactile_inputs();
        let mut sensors = scene.joint_sensors();
        sensors.tactile = Some(*sensor.sample(scene.time_s(), &contacts, &frames));
        (sensors, contacts)
    };
    // Into the first roll: two fingers hold, the travelling one is off.
    for _ in 0..400 {
        let (sensors, _) = read(&scene, &mut sensor);
        let torques = controller.update(scene.time_s(), &sensors).unwrap();
        scene.set_joint_torques(&torques);
        scene.step();
    }
    let (mut twin, mut twin_sensor) = (controller.clone(), sensor.clone());
    let (sensors, contacts) = read(&scene, &mut sensor);
    let sensed = sensors.tactile.unwrap().contacts;
    assert_eq!(sensed.iter().flatten().count(), 2, "{sensed:?}");
    let before = controller.update(scene.time_s(), &sensors).unwrap();

    let bar = scene.bar_pose().position;
    scene.engine.shift_bar([0.004, -0.003]);
    assert!((scene.bar_pose().position - bar).norm() > 0.0049);
    let (moved, moved_contacts) = read(&scene, &mut twin_sensor);
    // What the sensor reads of a contact (its slip velocity, from the bar's
    // poses, changes: the sensor never reads it).
    let read_of = |c: &[FingerContact; 3]| c.map(|c| (c.touching, c.normal_force, c.point));
    assert_eq!(read_of(&moved_contacts), read_of(&contacts));
    assert_eq!(moved.tactile, sensors.tactile);
    let after = twin.update(scene.time_s(), &moved).unwrap();
    assert_eq!(after, before);
}

//! The head camera: reference images, properties a localizer relies on (views differ between
//! places more than between nearby poses, light and people change them), determinism and
//! batching, culling that changes nothing, noise, errors.
//!
//! `WIVI_BLESS_CAMERA=1 cargo test --release -p wivi-sim --test camera` rewrites the reference
//! images under `tests/fixtures/camera/` (look at them before committing).

use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, OnceLock};
use wivi_sim::camera::{
    Camera, CameraError, CameraParams, Conditions, ExposureParams, FurnitureMove, Light, Person,
    PosterChange, RgbImage, SensorNoise, View,
};
use wivi_sim::Scene;

const SIZE: usize = 58;
const PER_VIEW: usize = SIZE * SIZE * 3;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

fn scene() -> &'static Scene {
    static SCENE: OnceLock<Scene> = OnceLock::new();
    SCENE.get_or_init(|| Scene::load(&fixture("camera-floor.toml")).expect("the test floor loads"))
}

/// The default settings with exposure and white balance fixed: these tests are about what
/// the renderer draws (`camera_exposure.rs` tests the auto controls), and the committed
/// reference images are the fixed camera's.
fn fixed() -> CameraParams {
    CameraParams {
        exposure: ExposureParams::fixed(),
        ..CameraParams::default()
    }
}

/// One camera with fixed exposure, shared by the tests (opening a device and building
/// the meshes takes most of a second).
fn camera() -> MutexGuard<'static, Camera> {
    static CAMERA: OnceLock<Mutex<Camera>> = OnceLock::new();
    CAMERA
        .get_or_init(|| {
            Mutex::new(
                Camera::new(scene(), fixed()).expect("a graphics adapter (lavapipe without a GPU)"),
            )
        })
        .lock()
        .unwrap_or_else(|e| e.into_inner())
}

fn view(x: f32, y: f32, yaw_deg: f32) -> View {
    View {
        x,
        y,
        yaw_rad: yaw_deg.to_radians(),
    }
}

fn render(views: &[View], c: &Conditions) -> Vec<u8> {
    camera().render(views, c).expect("renders")
}

fn one(v: View, c: &Conditions) -> Vec<u8> {
    render(&[v], c)
}

/// Mean absolute difference per byte, in digital numbers.
fn mad(a: &[u8], b: &[u8]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (*x as f64 - *y as f64).abs())
        .sum::<f64>()
        / a.len() as f64
}

/// Standard deviation of luminance over a view.
fn luminance_sd(img: &[u8]) -> f64 {
    let lum: Vec<f64> = img
        .chunks(3)
        .map(|p| 0.2126 * p[0] as f64 + 0.7152 * p[1] as f64 + 0.0722 * p[2] as f64)
        .collect();
    let mean = lum.iter().sum::<f64>() / lum.len() as f64;
    (lum.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / lum.len() as f64).sqrt()
}

fn mean(img: &[u8]) -> f64 {
    img.iter().map(|&b| b as f64).sum::<f64>() / img.len() as f64
}

/// Poses in the corridor, the classroom C101, the hall and the WC.
const CORRIDOR: (f32, f32, f32) = (6.0, 7.2, 0.0);
const CLASSROOM: (f32, f32, f32) = (5.0, 14.5, -60.0);
const HALL_TO_ENTRANCE: (f32, f32, f32) = (2.6, 7.2, 180.0);

fn at(p: (f32, f32, f32)) -> View {
    view(p.0, p.1, p.2)
}

#[test]
fn views_match_the_committed_reference_images() {
    let cases: [(&str, View, Light); 6] = [
        ("corridor-day", at(CORRIDOR), Light::Day),
        ("corridor-off", at(CORRIDOR), Light::Off),
        ("classroom-day", at(CLASSROOM), Light::Day),
        ("entrance-day", at(HALL_TO_ENTRANCE), Light::Day),
        ("entrance-night", at(HALL_TO_ENTRANCE), Light::Night),
        ("hall-day", view(2.0, 13.0, -100.0), Light::Day),
    ];
    let bless = std::env::var_os("WIVI_BLESS_CAMERA").is_some();
    for (name, v, light) in cases {
        let got = one(v, &Conditions::with_light(light));
        let path = fixture(&format!("camera/{name}.png"));
        let img = RgbImage {
            width: SIZE as u32,
            height: SIZE as u32,
            pixels: got.clone(),
        };
        if bless {
            std::fs::write(&path, img.png()).unwrap();
            continue;
        }
        let reference = RgbImage::from_png(&std::fs::read(&path).unwrap()).unwrap();
        assert_eq!(
            (reference.width, reference.height),
            (SIZE as u32, SIZE as u32)
        );
        let d = mad(&got, &reference.pixels);
        let far = got
            .iter()
            .zip(&reference.pixels)
            .filter(|(a, b)| (**a as i32 - **b as i32).abs() > 24)
            .count() as f64
            / got.len() as f64;
        assert!(
            d <= 2.5 && far <= 0.02,
            "{name}: mean difference {d:.2} DN, {:.1}% of bytes off by more than 24",
            far * 100.0
        );
    }
}

#[test]
fn views_are_not_uniform() {
    let c = Conditions::default();
    for p in [CORRIDOR, CLASSROOM, HALL_TO_ENTRANCE] {
        let img = one(at(p), &c);
        let sd = luminance_sd(&img);
        assert!(sd > 15.0, "{p:?}: luminance sd {sd:.1}");
        let mut colours: Vec<&[u8]> = img.chunks(3).collect();
        colours.sort();
        colours.dedup();
        assert!(colours.len() > 200, "{p:?}: {} colours", colours.len());
    }
}

#[test]
fn different_rooms_differ_more_than_nearby_poses_in_one_room() {
    let c = Conditions::default();
    let places = [
        CORRIDOR,
        CLASSROOM,
        HALL_TO_ENTRANCE,
        (14.0, 2.5, 0.0),
        (22.0, 12.0, 90.0),
    ];
    let base: Vec<Vec<u8>> = places.iter().map(|&p| one(at(p), &c)).collect();
    let mut nearby_max: f64 = 0.0;
    for &(x, y, yaw) in &places {
        let a = one(view(x, y, yaw), &c);
        let b = one(view(x + 0.1, y + 0.05, yaw + 2.0), &c);
        nearby_max = nearby_max.max(mad(&a, &b));
    }
    let mut between_min = f64::INFINITY;
    for i in 0..places.len() {
        for j in i + 1..places.len() {
            between_min = between_min.min(mad(&base[i], &base[j]));
        }
    }
    assert!(
        between_min > 1.5 * nearby_max,
        "closest two places differ by {between_min:.1} DN, nearby poses by up to {nearby_max:.1} DN"
    );
}

#[test]
fn the_glass_entrance_differs_between_day_and_night() {
    let v = at(HALL_TO_ENTRANCE);
    let day = one(v, &Conditions::with_light(Light::Day));
    let night = one(v, &Conditions::with_light(Light::Night));
    let off = one(v, &Conditions::with_light(Light::Off));
    assert!(
        mad(&day, &night) > 40.0,
        "day vs night {:.1}",
        mad(&day, &night)
    );
    // The glazed centre of the view: bright outdoors by day, dark with reflections at night.
    let centre = |img: &[u8]| -> f64 {
        let mut s = 0.0;
        for y in 15..40 {
            for x in 22..36 {
                s += img[(y * SIZE + x) * 3..(y * SIZE + x) * 3 + 3]
                    .iter()
                    .map(|&b| b as f64)
                    .sum::<f64>();
            }
        }
        s / (25.0 * 14.0 * 3.0)
    };
    assert!(
        centre(&day) > 150.0 && centre(&night) < 100.0,
        "glass by day {:.0}, at night {:.0}",
        centre(&day),
        centre(&night)
    );
    // With the lights off by day the outdoors still shows, the hall is darker.
    assert!(mad(&day, &off) > 3.0 && mean(&off) < mean(&day));
}

#[test]
fn lights_off_darkens_a_corridor_without_windows() {
    let v = at(CORRIDOR);
    let on = one(v, &Conditions::with_light(Light::Day));
    let off = one(v, &Conditions::with_light(Light::Off));
    assert!(
        mean(&off) < 0.7 * mean(&on),
        "lit {:.0}, off {:.0}",
        mean(&on),
        mean(&off)
    );
}

#[test]
fn a_person_in_front_of_the_camera_changes_the_image() {
    let v = at(CORRIDOR);
    let empty = one(v, &Conditions::default());
    let mut c = Conditions::default();
    c.people.push(Person {
        at: [7.6, 7.2],
        facing_deg: 180.0,
        height_m: 1.75,
        shirt: "#c0392b".into(),
        trousers: "#1b2631".into(),
        skin: "#d7a98a".into(),
        hair: "#2b1d14".into(),
    });
    let with = one(v, &c);
    let changed = empty
        .chunks(3)
        .zip(with.chunks(3))
        .filter(|(a, b)| a != b)
        .count();
    assert!(changed > SIZE * SIZE / 10, "{changed} pixels changed");
    // The person stands in the middle of the view: its centre column turns red-ish.
    let px = |img: &[u8], x: usize, y: usize| {
        [
            img[(y * SIZE + x) * 3],
            img[(y * SIZE + x) * 3 + 1],
            img[(y * SIZE + x) * 3 + 2],
        ]
    };
    let shirt = px(&with, 29, 30);
    assert!(
        shirt[0] as i32 > shirt[1] as i32 + 40,
        "centre pixel {shirt:?}"
    );
    // And leaving again restores the empty corridor exactly.
    assert!(
        one(v, &Conditions::default()) == empty,
        "the empty corridor is back"
    );
}

#[test]
fn moved_furniture_and_changed_posters_change_the_image() {
    // The lockers opposite the corridor camera, and the poster P1 on the north wall.
    let v = view(8.5, 7.6, -90.0);
    let before = one(v, &Conditions::default());
    let mut moved = Conditions::default();
    moved.furniture_moves.push(FurnitureMove {
        id: "lockers-1".into(),
        at: [10.6, 6.3],
        yaw_deg: 0.0,
    });
    let after = one(v, &moved);
    assert!(
        mad(&before, &after) > 3.0,
        "moving the lockers: {:.1}",
        mad(&before, &after)
    );
    let p = view(8.5, 7.0, 90.0);
    let poster = one(p, &Conditions::default());
    let mut changed = Conditions::default();
    changed.poster_changes.push(PosterChange {
        id: "P1".into(),
        design: 99,
        title: Some("NEW".into()),
    });
    let new = one(p, &changed);
    assert!(
        mad(&poster, &new) > 2.0,
        "changing the poster: {:.1}",
        mad(&poster, &new)
    );
    assert!(
        one(p, &Conditions::default()) == poster,
        "the old poster is back"
    );
}

#[test]
fn the_same_inputs_give_the_same_bytes_whatever_the_batching() {
    let views: Vec<View> = (0..12)
        .map(|i| view(6.0 + i as f32, 7.2, i as f32 * 30.0))
        .collect();
    let c = Conditions::with_light(Light::Night);
    let all = render(&views, &c);
    assert_eq!(all.len(), views.len() * PER_VIEW);
    assert_eq!(render(&views, &c), all);
    for (i, v) in views.iter().enumerate() {
        let alone = one(*v, &c);
        assert!(
            alone == all[i * PER_VIEW..(i + 1) * PER_VIEW],
            "view {i} alone differs from view {i} in a batch"
        );
    }
    // A camera batching at most 5 views per submit gives the same bytes.
    let mut small = Camera::new(
        scene(),
        CameraParams {
            max_views_per_submit: 5,
            ..fixed()
        },
    )
    .unwrap();
    assert_eq!(small.batch_capacity(), 5);
    assert!(
        small.render(&views, &c).unwrap() == all,
        "batches of 5 differ from one batch"
    );
}

#[test]
fn the_same_bytes_whatever_the_devices() {
    // Views the day's changes touch (the lockers, poster P1, a person), spread over the
    // call so that every piece, on whichever device, holds some.
    let views: Vec<View> = (0..48)
        .map(|i| match i % 4 {
            0 => view(8.5, 7.6, -90.0),
            1 => view(8.5, 7.0, 90.0),
            2 => at(CORRIDOR),
            _ => view(6.0 + i as f32 * 0.2, 7.2, i as f32 * 30.0),
        })
        .collect();
    let mut changed = Conditions::with_light(Light::Night);
    changed.furniture_moves.push(FurnitureMove {
        id: "lockers-1".into(),
        at: [10.6, 6.3],
        yaw_deg: 0.0,
    });
    changed.poster_changes.push(PosterChange {
        id: "P1".into(),
        design: 99,
        title: Some("NEW".into()),
    });
    changed.people.push(Person {
        at: [7.6, 7.2],
        facing_deg: 180.0,
        height_m: 1.75,
        shirt: "#c0392b".into(),
        trousers: "#1b2631".into(),
        skin: "#d7a98a".into(),
        hair: "#2b1d14".into(),
    });
    let with = |devices| Camera::new(scene(), CameraParams { devices, ..fixed() }).unwrap();
    let (mut alone, mut pair) = (with(1), with(2));
    // One view opens one device; the second opens with the changes already in force.
    let first = pair.render(&views[..1], &changed).unwrap();
    assert_eq!(pair.devices_open(), 1);
    let both = pair.render(&views, &changed).unwrap();
    // Side by side only on lavapipe (one device on a GPU or GL).
    let lavapipe = pair.adapter().contains("Vulkan, CPU");
    assert_eq!(pair.devices_open(), if lavapipe { 2 } else { 1 });
    assert!(first == both[..PER_VIEW], "view 0 alone differs");
    assert!(
        both == alone.render(&views, &changed).unwrap(),
        "two devices differ from one under the day's changes"
    );
    // And both devices take the changes back.
    let c = Conditions::with_light(Light::Night);
    let plain = pair.render(&views, &c).unwrap();
    assert!(
        plain == alone.render(&views, &c).unwrap(),
        "two devices differ from one without the changes"
    );
    for k in 0..3 {
        let part = k * PER_VIEW..(k + 1) * PER_VIEW;
        assert!(
            plain[part.clone()] != both[part],
            "change {k} shows in no view"
        );
    }
    assert!(pair.last_triangles() == alone.last_triangles());
}

#[test]
fn occlusion_culling_changes_no_pixel() {
    let mut off = Camera::new(
        scene(),
        CameraParams {
            occlusion_culling: false,
            ..fixed()
        },
    )
    .unwrap();
    let mut views = Vec::new();
    for p in scene().survey_points() {
        for k in 0..8 {
            views.push(view(p.at[0], p.at[1], k as f32 * 45.0 + 10.0));
        }
    }
    let c = Conditions::default();
    let culled = render(&views, &c);
    let full = off.render(&views, &c).unwrap();
    for (i, v) in views.iter().enumerate() {
        let r = i * PER_VIEW..(i + 1) * PER_VIEW;
        assert!(
            culled[r.clone()] == full[r],
            "view {i} {v:?} differs with culling"
        );
    }
}

#[test]
fn sensor_noise_and_exposure_are_seeded() {
    let noisy = CameraParams {
        noise: SensorNoise {
            read_noise_dn: 4.0,
            exposure_jitter_ev: 0.0,
            seed: 7,
        },
        ..fixed()
    };
    let mut cam = Camera::new(scene(), noisy).unwrap();
    let v = at(CLASSROOM);
    let c = Conditions::default();
    let a = cam.render(&[v], &c).unwrap();
    assert!(cam.render(&[v], &c).unwrap() == a, "same seed, same noise");
    let other = Conditions {
        frame_seed: 1,
        ..Conditions::default()
    };
    assert_ne!(
        cam.render(&[v], &other).unwrap(),
        a,
        "another frame, other noise"
    );
    let clean = one(v, &c);
    let diffs: Vec<f64> = a
        .iter()
        .zip(&clean)
        .map(|(x, y)| *x as f64 - *y as f64)
        .collect();
    let sd = (diffs.iter().map(|d| d * d).sum::<f64>() / diffs.len() as f64).sqrt();
    assert!(
        (3.2..4.8).contains(&sd),
        "noise sd {sd:.2} DN for 4 DN asked"
    );
    let mut bright = Camera::new(
        scene(),
        CameraParams {
            exposure_ev: 1.0,
            ..fixed()
        },
    )
    .unwrap();
    let b = bright.render(&[v], &c).unwrap();
    assert!(
        mean(&b) > mean(&clean) + 20.0,
        "+1 EV: {:.0} vs {:.0}",
        mean(&b),
        mean(&clean)
    );
}

#[test]
fn head_tilt_and_height_change_the_view() {
    let v = at(CLASSROOM);
    let c = Conditions::default();
    let level = one(v, &c);
    let mut down = Camera::new(
        scene(),
        CameraParams {
            tilt_deg: -30.0,
            height_m: 1.1,
            ..fixed()
        },
    )
    .unwrap();
    let tilted = down.render(&[v], &c).unwrap();
    assert!(mad(&level, &tilted) > 10.0);
}

#[test]
fn bad_conditions_and_poses_are_clear_errors() {
    let mut c = Conditions::default();
    c.furniture_moves.push(FurnitureMove {
        id: "no-such-desk".into(),
        at: [1.0, 1.0],
        yaw_deg: 0.0,
    });
    let e = camera().render(&[at(CORRIDOR)], &c).unwrap_err();
    assert!(matches!(e, CameraError::Conditions { .. }));
    assert_eq!(
        e.to_string(),
        "conditions field furniture_moves[0].id: the scene has no furniture \"no-such-desk\""
    );
    let mut c = Conditions::default();
    c.people.push(Person {
        at: [1.0, 1.0],
        facing_deg: 0.0,
        height_m: 1.7,
        shirt: "red".into(),
        trousers: "#000000".into(),
        skin: "#d7a98a".into(),
        hair: "#000000".into(),
    });
    let e = camera().render(&[at(CORRIDOR)], &c).unwrap_err();
    assert!(e.to_string().contains("people[0].shirt"), "{e}");
    let e = camera()
        .render(&[view(f32::NAN, 1.0, 0.0)], &Conditions::default())
        .unwrap_err();
    assert!(e.to_string().contains("non-finite"), "{e}");
    let e = Camera::new(
        scene(),
        CameraParams {
            supersample: 9,
            ..fixed()
        },
    )
    .err()
    .unwrap();
    assert_eq!(
        e.to_string(),
        "camera setting supersample must be 1, 2, 3 or 4, is 9"
    );
    let e = CameraParams {
        devices: 9,
        ..fixed()
    }
    .validate()
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "camera setting devices must lie in 0–8, is 9"
    );
}

#[test]
fn the_box_filter_gives_the_same_pixels_in_a_compute_pass_and_on_the_cpu() {
    let views: Vec<View> = [CORRIDOR, CLASSROOM, HALL_TO_ENTRANCE]
        .iter()
        .map(|&p| at(p))
        .collect();
    let c = Conditions::default();
    let mut gpu = Camera::new(
        scene(),
        CameraParams {
            filter: wivi_sim::camera::FilterSide::Gpu,
            ..fixed()
        },
    )
    .unwrap();
    let mut cpu = Camera::new(
        scene(),
        CameraParams {
            filter: wivi_sim::camera::FilterSide::Cpu,
            ..fixed()
        },
    )
    .unwrap();
    let a = gpu.render(&views, &c).unwrap();
    let b = cpu.render(&views, &c).unwrap();
    // The two round linear light to sRGB bytes in their own arithmetic: at most 1 DN apart.
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (*x as i32 - *y as i32).abs())
        .max()
        .unwrap();
    assert!(
        worst <= 1,
        "compute pass and CPU filter differ by up to {worst} DN"
    );
}

#[test]
fn the_gl_backend_renders_what_vulkan_renders() {
    let gl = CameraParams {
        backend: wivi_sim::camera::BackendChoice::Gl,
        ..fixed()
    };
    let mut gl = match Camera::new(scene(), gl) {
        Ok(c) => c,
        // GL on EGL is the fallback: a machine may have Vulkan only (then say so, pass).
        Err(CameraError::NoAdapter { .. }) => {
            eprintln!("no GL adapter on this machine: GL not compared");
            return;
        }
        Err(e) => panic!("GL adapter found but the camera failed: {e}"),
    };
    assert!(gl.adapter().contains("Gl"), "{}", gl.adapter());
    let views: Vec<View> = [CORRIDOR, CLASSROOM, HALL_TO_ENTRANCE]
        .iter()
        .map(|&p| at(p))
        .collect();
    for light in Light::ALL {
        let c = Conditions::with_light(light);
        let a = gl.render(&views, &c).unwrap();
        let b = render(&views, &c);
        let d = mad(&a, &b);
        assert!(
            d < 2.0,
            "{light:?}: GL and Vulkan differ by {d:.2} DN on average"
        );
        assert!(
            gl.render(&views, &c).unwrap() == a,
            "GL is deterministic too"
        );
    }
}

#[test]
fn a_camera_can_move_to_another_thread() {
    let c = Conditions::default();
    let v = at(CORRIDOR);
    let here = one(v, &c);
    let mut own = Camera::new(scene(), fixed()).unwrap();
    let there = std::thread::spawn(move || own.render(&[v], &c).unwrap())
        .join()
        .unwrap();
    assert!(
        here == there,
        "the same view on a camera moved to another thread differs"
    );
}

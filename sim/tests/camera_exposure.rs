//! The camera's auto exposure and white balance: a lit corridor about as bright by day as
//! by night, windows and glass that still differ, a dark room that stays dark, gain that
//! brings noise, settling over a session's photos, the same bytes whatever the batching, and
//! a fixed camera that gives back the bytes of the camera before it metered.
//!
//! `WIVI_EXPOSURE_PNGS=DIR` writes the views these tests look at (day/night, auto/fixed) to
//! DIR, to look at.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use wivi_sim::camera::{
    Camera, CameraParams, Conditions, ControlMode, ExposureParams, Light, RgbImage, SensorNoise,
    View,
};
use wivi_sim::Scene;

const SIZE: usize = 58;
const PER_VIEW: usize = SIZE * SIZE * 3;

fn scene() -> &'static Scene {
    static SCENE: OnceLock<Scene> = OnceLock::new();
    SCENE.get_or_init(|| {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/camera-floor.toml");
        Scene::load(&path).expect("the test floor loads")
    })
}

fn view(x: f32, y: f32, yaw_deg: f32) -> View {
    View {
        x,
        y,
        yaw_rad: yaw_deg.to_radians(),
    }
}

fn fixed() -> CameraParams {
    CameraParams {
        exposure: ExposureParams::fixed(),
        ..CameraParams::default()
    }
}

fn camera(params: CameraParams) -> Camera {
    Camera::new(scene(), params).expect("a graphics adapter (lavapipe without a GPU)")
}

/// Down corridor A, lit by its ceiling lights; the hall's glass entrance.
const CORRIDOR: (f32, f32, f32) = (6.0, 7.2, 0.0);
const HALL_TO_ENTRANCE: (f32, f32, f32) = (2.6, 7.2, 180.0);

fn at(p: (f32, f32, f32)) -> View {
    view(p.0, p.1, p.2)
}

fn srgb_to_linear(b: u8) -> f64 {
    let c = b as f64 / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Mean linear luminance of the pixels of `img` in rows `ys` and columns `xs`.
fn luminance(img: &[u8], ys: std::ops::Range<usize>, xs: std::ops::Range<usize>) -> f64 {
    let mut sum = 0.0;
    for y in ys.clone() {
        for x in xs.clone() {
            let p = &img[(y * SIZE + x) * 3..(y * SIZE + x) * 3 + 3];
            sum += 0.2126 * srgb_to_linear(p[0])
                + 0.7152 * srgb_to_linear(p[1])
                + 0.0722 * srgb_to_linear(p[2]);
        }
    }
    sum / (ys.len() * xs.len()) as f64
}

fn mean_luminance(img: &[u8]) -> f64 {
    luminance(img, 0..SIZE, 0..SIZE)
}

/// Writes `img` to `$WIVI_EXPOSURE_PNGS/name.png` when that is set.
fn keep(name: &str, img: &[u8]) {
    let Some(dir) = std::env::var_os("WIVI_EXPOSURE_PNGS") else {
        return;
    };
    let dir = PathBuf::from(dir);
    std::fs::create_dir_all(&dir).unwrap();
    let png = RgbImage {
        width: SIZE as u32,
        height: SIZE as u32,
        pixels: img.to_vec(),
    }
    .png();
    std::fs::write(dir.join(format!("{name}.png")), png).unwrap();
}

fn fnv(h: u64, bytes: &[u8]) -> u64 {
    bytes
        .iter()
        .fold(h, |h, &b| (h ^ b as u64).wrapping_mul(0x100_0000_01b3))
}

/// FNV-1a of what the camera before auto exposure (commit 792c54e) rendered for the views and
/// settings of [`a_fixed_camera_gives_back_the_bytes_of_the_camera_before_it_metered`], on the
/// adapter named beside it (the bytes are the same on one backend, not across backends).
const BYTES_BEFORE_METERING: (&str, u64) = ("llvmpipe (LLVM 15.0.6", 0x01f7_d605_ab5c_afe1);

#[test]
fn a_fixed_camera_gives_back_the_bytes_of_the_camera_before_it_metered() {
    let views: Vec<View> = vec![
        view(6.0, 7.2, 0.0),
        view(5.0, 14.5, -60.0),
        view(2.6, 7.2, 180.0),
        view(2.0, 13.0, -100.0),
        view(9.0, 7.2, 90.0),
        view(14.0, 7.0, 200.0),
        view(22.0, 12.0, 45.0),
        view(10.0, 3.0, 300.0),
    ];
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    let mut cam = camera(fixed());
    for light in Light::ALL {
        h = fnv(
            h,
            &cam.render(&views, &Conditions::with_light(light)).unwrap(),
        );
    }
    // Exposure compensation, jitter and read noise too (their generators are drawn as before).
    let noisy = CameraParams {
        exposure_ev: 0.7,
        noise: SensorNoise {
            read_noise_dn: 3.0,
            exposure_jitter_ev: 0.3,
            seed: 11,
        },
        ..fixed()
    };
    let mut cam = camera(noisy);
    let c = Conditions {
        frame_seed: 5,
        ..Conditions::with_light(Light::Night)
    };
    h = fnv(h, &cam.render(&views, &c).unwrap());
    let adapter = cam.adapter();
    if !adapter.contains(BYTES_BEFORE_METERING.0) {
        eprintln!(
            "skipped: the reference bytes are {}'s, this is {adapter}",
            BYTES_BEFORE_METERING.0
        );
        return;
    }
    assert_eq!(
        h, BYTES_BEFORE_METERING.1,
        "a fixed camera's bytes changed ({adapter}): {h:#018x}"
    );
}

#[test]
fn auto_exposure_keeps_a_lit_corridor_about_as_bright_by_day_as_by_night() {
    let v = at(CORRIDOR);
    let (day, night) = (
        Conditions::with_light(Light::Day),
        Conditions::with_light(Light::Night),
    );
    let mut auto = camera(CameraParams::default());
    let mut fix = camera(fixed());
    let (a_day, a_night) = (
        auto.render(&[v], &day).unwrap(),
        auto.render(&[v], &night).unwrap(),
    );
    let (f_day, f_night) = (
        fix.render(&[v], &day).unwrap(),
        fix.render(&[v], &night).unwrap(),
    );
    keep("corridor-day-auto", &a_day);
    keep("corridor-night-auto", &a_night);
    keep("corridor-day-fixed", &f_day);
    keep("corridor-night-fixed", &f_night);
    let rel = |a: f64, b: f64| (a - b).abs() / a.max(b);
    let fixed_diff = rel(mean_luminance(&f_day), mean_luminance(&f_night));
    let auto_diff = rel(mean_luminance(&a_day), mean_luminance(&a_night));
    eprintln!(
        "corridor mean luminance: fixed day {:.3} night {:.3}, auto day {:.3} night {:.3}",
        mean_luminance(&f_day),
        mean_luminance(&f_night),
        mean_luminance(&a_day),
        mean_luminance(&a_night)
    );
    // Without metering the night corridor is darker (it loses the daylight from the hall).
    assert!(fixed_diff > 0.15, "fixed: {fixed_diff:.3}");
    // With it both are metered to the same target: what is left comes from highlights
    // clipped at full scale (the lamp panels, which a gain cannot raise), and the 8-bit
    // encoding. Bound: 5 % of the mean.
    assert!(auto_diff < 0.05, "auto: {auto_diff:.3}");
    for img in [&a_day, &a_night] {
        let y = mean_luminance(img);
        assert!(
            (y - 0.18).abs() < 0.18 * 0.06,
            "mean {y:.3} for target 0.18"
        );
    }
}

#[test]
fn glass_doors_still_differ_between_day_and_night() {
    let v = at(HALL_TO_ENTRANCE);
    let mut auto = camera(CameraParams::default());
    let day = auto
        .render(&[v], &Conditions::with_light(Light::Day))
        .unwrap();
    let night = auto
        .render(&[v], &Conditions::with_light(Light::Night))
        .unwrap();
    keep("entrance-day-auto", &day);
    keep("entrance-night-auto", &night);
    // The glazed centre of the view shows the bright outdoors by day, the room mirrored at
    // night. Exposure scales the whole photo (by day the bright glass metered in darkens
    // the wall too), so compare the glass with the brick wall beside it: their ratio does
    // not depend on the exposure.
    let glass = |img: &[u8]| luminance(img, 15..40, 22..36);
    let wall = |img: &[u8]| (luminance(img, 5..45, 0..12) + luminance(img, 5..45, 46..58)) / 2.0;
    let (by_day, at_night) = (glass(&day) / wall(&day), glass(&night) / wall(&night));
    eprintln!("entrance, glass over wall: by day {by_day:.2}, at night {at_night:.2}");
    assert!(
        by_day > 1.5 * at_night,
        "by day {by_day:.2}, at night {at_night:.2}"
    );
}

#[test]
fn a_dark_room_stays_dark_at_the_limits() {
    // The WC has no window: with the lights off exposure time and gain run to their
    // limits, and it stays dark.
    let v = view(14.0, 3.0, 0.0);
    let mut auto = camera(CameraParams::default());
    let mut img = auto
        .render_raw(&[v], &Conditions::with_light(Light::Off))
        .unwrap();
    let settings = auto.expose(&mut img, &[v], 0).unwrap();
    keep("wc-off-auto", &img);
    let p = ExposureParams::default();
    assert_eq!(settings[0].exposure_ms, p.max_exposure_ms);
    assert_eq!(settings[0].gain, p.max_gain);
    let y = mean_luminance(&img);
    assert!(y < 0.01, "a dark room metered to {y:.3}");
}

#[test]
fn gain_brings_read_noise() {
    // A base exposure at the longest time: every brightening is gain. The corridor by day
    // needs little, with the lights off (daylight through the glass doors only) the most.
    let exposure = ExposureParams {
        base_exposure_ms: 33.3,
        ..ExposureParams::default()
    };
    let clean = CameraParams {
        exposure,
        ..CameraParams::default()
    };
    let noisy = CameraParams {
        noise: SensorNoise {
            read_noise_dn: 2.0,
            exposure_jitter_ev: 0.0,
            seed: 3,
        },
        ..clean
    };
    let (mut quiet, mut loud) = (camera(clean), camera(noisy));
    let v = at(CORRIDOR);
    let mut gains = Vec::new();
    for light in [Light::Day, Light::Off] {
        let c = Conditions::with_light(light);
        let mut a = loud.render_raw(&[v], &c).unwrap();
        let gain = loud.expose(&mut a, &[v], 0).unwrap()[0].gain;
        let b = quiet.render(&[v], &c).unwrap();
        let sd = (a
            .iter()
            .zip(&b)
            .map(|(x, y)| (*x as f64 - *y as f64).powi(2))
            .sum::<f64>()
            / a.len() as f64)
            .sqrt();
        eprintln!("{}: gain {gain:.2}, noise sd {sd:.2} DN", light.name());
        // 2 DN × the gain, a little less where the darks clip at 0.
        let want = 2.0 * gain as f64;
        assert!(
            sd > 0.85 * want && sd < 1.1 * want,
            "gain {gain}: sd {sd:.2}"
        );
        gains.push(gain);
    }
    assert!(gains[1] > 2.0 * gains[0], "{gains:?}");
}

#[test]
fn exposure_settles_over_the_photos_of_a_session_in_the_stated_frames() {
    // The corridor by day, then by night (the daylight from the hall gone), one photo a
    // frame, as one session: the exposure follows with the time constant.
    let one_frame = CameraParams {
        exposure: ExposureParams {
            frames_per_photo: 1,
            ..ExposureParams::default()
        },
        ..CameraParams::default()
    };
    let mut cam = camera(one_frame);
    let v = at(CORRIDOR);
    let lit = cam
        .render_raw(&[v], &Conditions::with_light(Light::Day))
        .unwrap();
    let dark = cam
        .render_raw(&[v], &Conditions::with_light(Light::Night))
        .unwrap();
    let views = vec![v; 14];
    let mut pixels = lit.clone();
    for _ in 1..views.len() {
        pixels.extend_from_slice(&dark);
    }
    let settings = cam.expose(&mut pixels, &views, 0).unwrap();
    let e: Vec<f64> = settings
        .iter()
        .map(|s| (s.exposure_ms * s.gain) as f64)
        .collect();
    let mut settled = dark.clone();
    let s = cam.expose(&mut settled, &views[..1], 0).unwrap()[0];
    let (from, to) = (e[0], (s.exposure_ms * s.gain) as f64);
    assert!(to > from * 1.15, "{e:?}");
    // Within 10 % of the step after ⌈τ·ln 10⌉ = 10 frames, not after 9.
    let n = one_frame.exposure.frames_to_settle(0.1) as usize;
    assert_eq!(n, 10);
    let left = |i: usize| (to - e[i]) / (to - from);
    assert!(left(n) < 0.1 && left(n - 1) > 0.1, "{e:?}");
    // The first photo of a session is settled: it is what the view alone gives.
    let mut alone = camera(one_frame);
    assert!(
        pixels[..PER_VIEW]
            == alone
                .render(&[v], &Conditions::with_light(Light::Day))
                .unwrap()[..],
        "the first photo differs from the view alone"
    );
    // The images follow their exposure: the last photo is brighter than the second.
    assert!(
        mean_luminance(&pixels[13 * PER_VIEW..]) > mean_luminance(&pixels[PER_VIEW..2 * PER_VIEW])
    );
}

#[test]
fn auto_exposure_gives_the_same_bytes_whatever_the_batching_and_the_devices() {
    let views: Vec<View> = (0..40)
        .map(|i| view(4.5 + i as f32 * 0.5, 7.2, i as f32 * 25.0))
        .collect();
    let c = Conditions::with_light(Light::Night);
    let with = |batch, devices| {
        camera(CameraParams {
            max_views_per_submit: batch,
            devices,
            ..CameraParams::default()
        })
    };
    let all = with(128, 1).render(&views, &c).unwrap();
    assert!(
        with(5, 1).render(&views, &c).unwrap() == all,
        "batches of 5 differ"
    );
    assert!(
        with(128, 2).render(&views, &c).unwrap() == all,
        "two devices differ"
    );
    // Raw photos do not depend on the others of a call: rendered apart, exposed together.
    let mut cam = with(128, 1);
    let mut apart = Vec::new();
    for v in &views {
        apart.extend(cam.render_raw(std::slice::from_ref(v), &c).unwrap());
    }
    cam.expose(&mut apart, &views, c.frame_seed).unwrap();
    assert!(apart == all, "rendered apart, exposed together differs");
    // And exposure changes the photos, white balance alone too.
    let fixed_all = camera(fixed()).render(&views, &c).unwrap();
    assert!(fixed_all != all);
    let wb_only = CameraParams {
        exposure: ExposureParams {
            mode: ControlMode::Fixed,
            ..ExposureParams::default()
        },
        ..CameraParams::default()
    };
    let wb = camera(wb_only).render(&views, &c).unwrap();
    assert!(wb != fixed_all && wb != all);
}

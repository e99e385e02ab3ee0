//! Offscreen rendering on the software adapter: the picture is not blank, the
//! beam's pixels are where the camera projection puts the centerline, and
//! deflecting the beam moves them the expected way. Also validates the WGSL.

use beamlab::frame::{frame_data, scene_camera, static_mode_shape};
use beamlab::headless::Headless;
use beamlab::render::mesh::palette;
use glam::Vec3;

fn scene() -> beamlab::scene::Scene {
    let mut s =
        beamlab::scene::load(std::path::Path::new("scenes/seed-1d-beam.toml"), &[]).unwrap();
    // iso: the strip bends in its thin direction, so the front view sees only its edge
    s.view.camera = "iso".into();
    s
}

fn background_distance(px: &image::Rgba<u8>, bg: [u8; 3]) -> i32 {
    (0..3).map(|i| (px[i] as i32 - bg[i] as i32).abs()).sum()
}

/// The pixel colour of the background, read at a corner above the scene.
fn bg(img: &image::RgbaImage) -> [u8; 3] {
    let p = img.get_pixel(2, 2);
    [p[0], p[1], p[2]]
}

#[test]
fn shader_validates_with_naga() {
    let module = naga::front::wgsl::parse_str(beamlab::render::SCENE_WGSL).expect("WGSL parses");
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(&module)
    .expect("WGSL validates");
}

#[test]
fn beam_pixels_follow_the_projection() {
    let scene = scene();
    let (w, h) = (320u32, 240u32);
    let mut hl = Headless::new(w, h).expect("a software adapter (install mesa-vulkan-drivers)");
    let camera = scene_camera(&scene);
    let l = scene.params.beam.length_m;
    let mut tip_columns = Vec::new();
    let mut images = Vec::new();
    let mut tips = Vec::new();
    for tip in [0.0, 0.08] {
        let c = static_mode_shape(l, tip, 1.0);
        let frame = frame_data(&scene, &c, [0.0; 2]);
        let img = hl.render(&frame, &camera).unwrap();
        let bgc = bg(&img);
        let lit = img
            .pixels()
            .filter(|p| background_distance(p, bgc) > 30)
            .count();
        assert!(lit > 500, "image is blank: {lit} non-background pixels");
        // centerline points from 30 % to 95 % of the length must land on beam-coloured pixels
        for &frac in &[0.3, 0.5, 0.7, 0.95] {
            let k = ((c.len() - 1) as f64 * frac).round() as usize;
            let p = frame.beams[0].centerline[k];
            let (x, y) = camera.project(p, w, h).expect("in front of the camera");
            let px = img.get_pixel(x.round() as u32, y.round() as u32);
            // the beam is blue: blue dominates red at its pixels
            assert!(
                px[2] as i32 > px[0] as i32 + 25 && background_distance(px, bgc) > 40,
                "tip {tip}: centerline at {frac} L projects to ({x:.1}, {y:.1}) with colour {px:?}"
            );
        }
        let tip_world = frame.beams[0].centerline[c.len() - 1];
        let (x, _) = camera.project(tip_world, w, h).unwrap();
        tip_columns.push(x);
        tips.push(tip_world);
        images.push(img.clone());
        // a point well off the beam is background
        let off = camera
            .project(tip_world + Vec3::new(-0.15, 0.0, 0.0), w, h)
            .unwrap();
        let px = img.get_pixel(off.0 as u32, off.1 as u32);
        assert!(background_distance(px, bgc) < 10, "off-beam pixel {px:?}");
    }
    // deflecting along +X moves the tip to the right in the iso view (yaw −0.6 rad)
    assert!(
        tip_columns[1] > tip_columns[0] + 10.0,
        "tip columns {tip_columns:?}"
    );
    // and where the straight beam's tip was drawn there is now background
    let (x, y) = camera.project(tips[0] - Vec3::Z * 0.01, w, h).unwrap();
    let before = images[0].get_pixel(x.round() as u32, y.round() as u32);
    let after = images[1].get_pixel(x.round() as u32, y.round() as u32);
    let bgc = bg(&images[1]);
    assert!(
        background_distance(before, bgc) > 40 && background_distance(after, bgc) < 10,
        "{before:?} → {after:?}"
    );
    let _ = palette::BEAM;
}

#[test]
fn renders_are_deterministic() {
    let scene = scene();
    let mut hl = Headless::new(160, 120).unwrap();
    let c = static_mode_shape(scene.params.beam.length_m, 0.05, 1.0);
    let frame = frame_data(&scene, &c, [0.0; 2]);
    let a = hl.render(&frame, &scene_camera(&scene)).unwrap();
    let b = hl.render(&frame, &scene_camera(&scene)).unwrap();
    assert_eq!(a.as_raw(), b.as_raw());
}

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
    s.view.camera = beamlab::scene::CameraPreset::Iso;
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
    for source in [beamlab::render::SCENE_WGSL, beamlab::render::BLIT_WGSL] {
        let module = naga::front::wgsl::parse_str(source).expect("WGSL parses");
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::all(),
        )
        .validate(&module)
        .expect("WGSL validates");
    }
}

/// The 3D view's copy into the window (`render::Blit`): every texel of the
/// picture lands on its own pixel of the viewport, nothing outside it
/// changes, and an sRGB target shows the same 8-bit values (decoded, then
/// encoded again on store) to within one step.
#[test]
fn the_picture_copy_puts_every_texel_on_its_pixel() {
    use beamlab::render::{Blit, Gpu, Offscreen};
    let gpu = Gpu::headless().expect("a software adapter (install mesa-vulkan-drivers)");
    let (w, h) = (64u32, 48u32);
    // an independent pattern: every texel different from its neighbours
    let texel = |x: u32, y: u32| [(x * 4) as u8, (y * 5) as u8, ((x * 7) ^ (y * 3)) as u8, 255];
    let data: Vec<u8> = (0..h)
        .flat_map(|y| (0..w).flat_map(move |x| texel(x, y)))
        .collect();
    let source = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("pattern"),
        size: wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8Unorm,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    gpu.queue.write_texture(
        source.as_image_copy(),
        &data,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(4 * w),
            rows_per_image: Some(h),
        },
        source.size(),
    );
    let view = source.create_view(&Default::default());
    let (ox, oy) = (10u32, 20u32);
    for format in [
        wgpu::TextureFormat::Rgba8Unorm,
        wgpu::TextureFormat::Rgba8UnormSrgb,
    ] {
        let target = Offscreen::with_format(&gpu.device, 100, 80, format);
        let mut blit = Blit::new(&gpu.device, format);
        blit.set_source(&gpu.device, &view);
        let mut enc = gpu.device.create_command_encoder(&Default::default());
        {
            let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: None,
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &target.view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_viewport(ox as f32, oy as f32, w as f32, h as f32, 0.0, 1.0);
            blit.draw(&mut pass);
        }
        target.copy_to_buffer(&mut enc);
        gpu.queue.submit([enc.finish()]);
        let img = target.read(&gpu).unwrap();
        let tolerance = if format.is_srgb() { 1 } else { 0 };
        let mut worst = 0;
        for (x, y, p) in img.enumerate_pixels() {
            let inside = (ox..ox + w).contains(&x) && (oy..oy + h).contains(&y);
            let want = if inside {
                texel(x - ox, y - oy)
            } else {
                [0, 0, 0, 255]
            };
            for (got, want) in p.0.iter().zip(want) {
                worst = worst.max((i32::from(*got) - i32::from(want)).abs());
            }
        }
        assert!(
            worst <= tolerance,
            "{format:?}: off by {worst} (allowed {tolerance})"
        );
    }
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

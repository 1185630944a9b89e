//! The mirror camera's capture: double-buffered and asynchronous. Frames
//! come back as the display path draws them, the newest first, and a
//! request with both slots in flight is skipped rather than waited for.

use glam::Vec3;
use roview_render::{Capture, Lamp, RenderScene, Renderer};

fn scene(lamp_x: f32) -> RenderScene {
    let mut s = RenderScene::open_water(8.0);
    s.daylight = 0.2;
    s.lamp = Some(Lamp {
        position: s.camera.position,
        axis: Vec3::new(lamp_x, 0.0, -1.0),
        half_angle_deg: 15.0,
        intensity: 20.0,
    });
    s
}

#[test]
fn captures_return_the_newest_frame_and_skip_when_both_slots_are_busy() {
    let r = Renderer::new_headless().expect("a graphics adapter");
    let mut capture = Capture::new();
    let (a, b) = (scene(-0.6), scene(0.6));
    assert!(capture.request(&r, &a, 96, 54, 1).unwrap());
    assert!(capture.request(&r, &b, 96, 54, 2).unwrap());
    assert_eq!(capture.in_flight(), 2);
    assert!(
        !capture.request(&r, &a, 96, 54, 3).unwrap(),
        "a third request while both slots are in flight is skipped"
    );
    let frame = capture.wait(&r).unwrap().expect("a frame");
    assert_eq!(frame.tag, 2, "the newest of the finished frames");
    assert_eq!((frame.width, frame.height), (96, 54));
    assert_eq!(capture.in_flight(), 0, "the older one is dropped with it");
    // The same pixels the blocking display path draws for that scene.
    let direct = r.render_display(&b, 96, 54).unwrap();
    assert_eq!(frame.rgba, direct.rgba);
    let other = r.render_display(&a, 96, 54).unwrap();
    assert_ne!(frame.rgba, other.rgba, "the two scenes differ");
}

#[test]
fn polling_never_blocks_and_eventually_delivers() {
    let r = Renderer::new_headless().expect("a graphics adapter");
    let mut capture = Capture::new();
    assert_eq!(capture.poll(&r).unwrap(), None, "nothing requested");
    assert!(capture.request(&r, &scene(0.0), 64, 36, 7).unwrap());
    let mut got = None;
    for _ in 0..2000 {
        if let Some(f) = capture.poll(&r).unwrap() {
            got = Some(f);
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(1));
    }
    let f = got.expect("the readback finishes within two seconds");
    assert_eq!(f.tag, 7);
    assert_eq!(f.rgba.len(), 64 * 36 * 4);
}

/// A `w × h` window-like frame (BGRA, sRGB, sampleable) of `bgra` rows.
fn drawn_frame(r: &Renderer, (w, h): (u32, u32), bgra: &[u8]) -> wgpu::Texture {
    let (device, queue) = r.device();
    let size = wgpu::Extent3d {
        width: w,
        height: h,
        depth_or_array_layers: 1,
    };
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("drawn frame"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Bgra8UnormSrgb,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    queue.write_texture(
        texture.as_image_copy(),
        bgra,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(4 * w),
            rows_per_image: Some(h),
        },
        size,
    );
    texture
}

#[test]
fn a_drawn_frame_is_resampled_in_linear_light_the_right_way_up() {
    let r = Renderer::new_headless().expect("a graphics adapter");
    let (w, h) = (128u32, 72u32);
    // Top half: one-pixel columns of black and white; bottom half: an
    // orange (sRGB 255, 128, 0), stored as BGRA.
    let bgra: Vec<u8> = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .flat_map(|(x, y)| match (y < h / 2, x % 2 == 0) {
            (true, true) => [255, 255, 255, 255],
            (true, false) => [0, 0, 0, 255],
            (false, _) => [0, 128, 255, 255],
        })
        .collect();
    let frame = drawn_frame(&r, (w, h), &bgra);
    let mut capture = Capture::new();
    assert!(capture.request_copy(&r, &frame, (64, 36), 4).unwrap());
    assert!(capture.request_copy(&r, &frame, (64, 36), 5).unwrap());
    assert!(
        !capture.request_copy(&r, &frame, (64, 36), 6).unwrap(),
        "a third copy while both slots are in flight is skipped"
    );
    let got = capture.wait(&r).unwrap().expect("a frame");
    assert_eq!((got.tag, got.width, got.height), (5, 64, 36));
    let px = |x: usize, y: usize| &got.rgba[(y * 64 + x) * 4..][..4];
    // Half size: each pixel is the mean of a white and a black column in
    // linear light, 0.5, which sRGB encodes as 188 (a mean of the encoded
    // values would be 128).
    for &(x, y) in &[(3, 2), (40, 15)] {
        for &c in &px(x, y)[..3] {
            assert!(c.abs_diff(188) <= 2, "top at ({x}, {y}): {:?}", px(x, y));
        }
    }
    // The bottom keeps its colour, in RGBA order.
    for &(x, y) in &[(3, 30), (60, 20)] {
        let p = px(x, y);
        assert!(
            p[0] >= 253 && p[1].abs_diff(128) <= 1 && p[2] <= 1 && p[3] == 255,
            "bottom at ({x}, {y}): {p:?}"
        );
    }
}

#[test]
fn a_frame_copied_at_a_quarter_of_its_size_is_averaged_over_each_pixel() {
    let r = Renderer::new_headless().expect("a graphics adapter");
    let (w, h) = (128u32, 72u32);
    // Columns white, black, black, black: at a quarter of the size each
    // pixel covers one of each run of four, a mean of 0.25 in linear
    // light, which sRGB encodes as 137 (one bilinear tap at the pixel's
    // centre falls between two black columns: 0).
    let bgra: Vec<u8> = (0..h)
        .flat_map(|_| (0..w).map(|x| x % 4 == 0))
        .flat_map(|white| if white { [255; 4] } else { [0, 0, 0, 255] })
        .collect();
    let frame = drawn_frame(&r, (w, h), &bgra);
    let mut capture = Capture::new();
    assert!(capture.request_copy(&r, &frame, (32, 18), 1).unwrap());
    let got = capture.wait(&r).unwrap().expect("a frame");
    for px in got.rgba.chunks_exact(4) {
        assert!(
            px[..3].iter().all(|c| c.abs_diff(137) <= 3),
            "a pixel {px:?}, not the mean of its four columns"
        );
    }
}

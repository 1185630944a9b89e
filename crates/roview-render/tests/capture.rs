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

//! Warming the renderer up for a dive: afterwards the dive's frames, from
//! the quay over the water to open water and under the hull, make no
//! pipeline of their own (no freeze on the way down), and the pictures
//! are the ones a cold renderer draws (the warm-up moves no camera's
//! auto exposure).

use std::path::Path;

use glam::Vec3;
use roview_render::{Camera, RenderScene, Renderer, harbour_meshes};
use roview_vessel::{Harbour, Vessel};

const W: u32 = 128;
const H: u32 = 72;

fn renderer() -> Option<Renderer> {
    match Renderer::new_headless() {
        Ok(r) => Some(r),
        Err(e) => {
            eprintln!("skipped: {e}");
            None
        }
    }
}

/// The tug at its berth, lamps on, the auto exposure metering camera 0;
/// then the same scene from each place a dive passes.
fn dive_frames() -> Vec<RenderScene> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/vessels/harbour-tug.toml");
    let harbour = Harbour::new(Vessel::load(&p).unwrap());
    let mut s = RenderScene::open_water(15.0);
    s.meshes = harbour_meshes(&harbour);
    s.fouling_lof = 3;
    // An exposed berth's swell: a camera a metre down is among its
    // troughs, and the frames' far cells start deeper.
    s.swell = roview_ocean::Ocean::new(roview_ocean::SeaPreset::OpenOcean).swell;
    s.snow = true;
    s.post = true;
    s.auto_exposure = Some(0);
    [
        // On the quay, above the water.
        (Vec3::new(-12.0, 2.0, 14.0), Vec3::new(0.5, -0.3, -1.0)),
        // Far out in open water: no structure shades the daylight.
        (Vec3::new(400.0, -3.0, 400.0), Vec3::NEG_Z),
        // Beside the hull, under it.
        (Vec3::new(0.0, -2.5, 7.0), Vec3::NEG_Z),
    ]
    .into_iter()
    .enumerate()
    .map(|(i, (eye, forward))| {
        let mut f = s.clone();
        f.camera = Camera {
            position: eye,
            forward: forward.normalize(),
            up: Vec3::Y,
            fov_y_deg: 70.0,
        };
        f.mount_lamp_rig(eye, forward.normalize());
        f.time_s = 0.5 * i as f64;
        f
    })
    .collect()
}

#[test]
fn after_the_warm_up_a_dive_makes_no_pipeline_and_draws_what_a_cold_renderer_draws() {
    let (Some(cold), Some(warm)) = (renderer(), renderer()) else {
        return;
    };
    let frames = dive_frames();
    warm.warm_up(&frames[0], wgpu::TextureFormat::Rgba8UnormSrgb);
    let made = warm.pipelines_cached();
    let mut cold_after_first = 0;
    for (i, f) in frames.iter().enumerate() {
        let a = cold.render_display(f, W, H).unwrap();
        let b = warm.render_display(f, W, H).unwrap();
        assert!(a.rgba == b.rgba, "frame {i} differs after the warm-up");
        if i == 0 {
            cold_after_first = cold.pipelines_cached();
        }
    }
    assert_eq!(
        warm.pipelines_cached(),
        made,
        "the dive's frames made pipelines the warm-up had not"
    );
    // The frames do need more than the first one's pipelines: the warm-up
    // is what made them.
    assert!(
        cold.pipelines_cached() > cold_after_first,
        "the later frames need nothing new ({cold_after_first} pipelines)"
    );
}

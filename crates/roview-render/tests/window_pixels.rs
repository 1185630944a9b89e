//! A window's frames handed over as pixels (the CPU adapter's path): each
//! frame is drawn in the same submission as its copy, and shown while the
//! next is drawn, so the sink gets every frame one call late, whole and in
//! order; a frame asked to be read back is shown at once.

use std::sync::{Arc, Mutex};

use roview_render::{FrameSink, RenderScene, Renderer, WindowRenderer};

/// Keeps the mean red of each frame it is shown (BGRA rows).
struct Recorder(Arc<Mutex<Vec<f64>>>);

impl FrameSink for Recorder {
    fn show(&mut self, bgra: &[u8], stride_px: u32, (w, h): (u32, u32)) -> Result<(), String> {
        let mut sum = 0.0;
        for row in bgra.chunks_exact(stride_px as usize * 4).take(h as usize) {
            for px in row[..w as usize * 4].chunks_exact(4) {
                sum += f64::from(px[2]);
            }
        }
        self.0
            .lock()
            .map_err(|e| e.to_string())?
            .push(sum / f64::from(w * h));
        Ok(())
    }
}

/// Open water lit brighter or darker: frames the sink can tell apart.
fn scene(daylight: f32) -> RenderScene {
    let mut s = RenderScene::open_water(15.0);
    s.daylight = daylight;
    s
}

#[test]
fn frames_reach_the_sink_one_call_late_and_in_order() {
    let renderer = Renderer::new_headless().expect("a graphics adapter");
    let shown = Arc::new(Mutex::new(Vec::new()));
    let mut window =
        WindowRenderer::with_sink_only(renderer, 64, 36, Box::new(Recorder(shown.clone())));
    let levels = [0.05, 1.0, 0.3, 2.0];
    let reference: Vec<f64> = levels
        .iter()
        .map(|&d| {
            let f = window.renderer.render_display(&scene(d), 64, 36).unwrap();
            f.rgba.chunks_exact(4).map(|p| f64::from(p[0])).sum::<f64>() / (64.0 * 36.0)
        })
        .collect();
    for pair in reference.windows(2) {
        assert!(
            (pair[0] - pair[1]).abs() > 2.0,
            "the scenes differ: {reference:?}"
        );
    }
    for (k, &d) in levels.iter().enumerate() {
        window.present(&scene(d), None).unwrap();
        let got = shown.lock().unwrap().clone();
        assert_eq!(
            got.len(),
            k,
            "after frame {k} the sink has the frames before it"
        );
    }
    // Asked for, the next frame is read back and shown at once (after the
    // one still pending).
    window.read_next_frame().unwrap();
    window.present(&scene(levels[0]), None).unwrap();
    let read = window.take_read_frame().expect("the frame asked for");
    let got = shown.lock().unwrap().clone();
    assert_eq!(got.len(), levels.len() + 1);
    for (k, want) in reference.iter().chain(&reference[..1]).enumerate() {
        assert!(
            (got[k] - want).abs() < 1.0,
            "frame {k}: the sink's mean red {} against the display path's {want}",
            got[k]
        );
    }
    let red = read
        .rgba
        .chunks_exact(4)
        .map(|p| f64::from(p[0]))
        .sum::<f64>()
        / (64.0 * 36.0);
    assert!(
        (red - reference[0]).abs() < 1.0,
        "the frame read is the one drawn"
    );
}

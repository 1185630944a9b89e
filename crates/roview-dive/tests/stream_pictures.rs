//! Where the front end's window shows the stream's camera, the stream's
//! pictures are taken from the window's frames: the feed then asks for a
//! copy at the stream's cadence and draws nothing itself; otherwise it
//! renders the mirror camera as before.

use std::net::SocketAddr;
use std::sync::Arc;
use std::time::{Duration, Instant};

use roview_dive::{Dive, DiveSetup, FeedOptions, StreamFeed};
use roview_render::Renderer;
use roview_sim::Scenario;
use roview_stream::{Stream, StreamConfig};

const SIZE: (u32, u32) = (64, 36);
const FPS: f64 = 20.0;

fn streamed_dive() -> (Dive, Arc<Stream>) {
    let stream = Stream::start(StreamConfig {
        bind: SocketAddr::from(([127, 0, 0, 1], 0)),
        width: SIZE.0,
        height: SIZE.1,
        fps: FPS,
        ..StreamConfig::default()
    })
    .expect("a stream on a free port");
    let stream = Arc::new(stream);
    let options = FeedOptions {
        size_px: SIZE,
        fps: FPS,
        pictures: true,
        realtime: false,
    };
    let text = "duration_s = 5.0\n[ocean]\npreset = \"still\"\n\
                [start]\nposition_m = [0.0, -5.0, 0.0]\n[scene]\nseabed_depth_m = 20.0\n";
    let scenario = Scenario::parse(text, "open.toml").expect("a valid scenario");
    let setup = DiveSetup {
        feed: Some(StreamFeed::new(stream.clone(), options)),
        ..DiveSetup::quiet("open.toml")
    };
    (Dive::of_scenario(&scenario, setup).expect("a dive"), stream)
}

/// Steps `seconds` of sim time, collecting the tags of the copies asked
/// for after each step (a front end takes one a frame; here, a step).
fn fly(dive: &mut Dive, renderer: &Renderer, seconds: f64) -> Vec<u64> {
    let mut tags = Vec::new();
    let until = dive.sim().time_s() + seconds;
    while dive.sim().time_s() < until {
        dive.step(None, Some(renderer)).expect("a step");
        if let Some(copy) = dive.take_window_copy() {
            assert_eq!(copy.size, SIZE, "the stream's size");
            tags.push(copy.tag);
        }
        assert!(dive.take_window_copy().is_none(), "a copy is asked once");
    }
    tags
}

/// Frames the stream has encoded once the encoder has caught up.
fn encoded_after_settling(stream: &Stream) -> u64 {
    let deadline = Instant::now() + Duration::from_secs(3);
    let mut last = stream.frames_encoded();
    while Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(100));
        let now = stream.frames_encoded();
        if now == last && now > 0 {
            break;
        }
        last = now;
    }
    stream.frames_encoded()
}

#[test]
fn a_window_showing_the_camera_gives_the_pictures_and_nothing_is_drawn_twice() {
    let Ok(renderer) = Renderer::new_headless() else {
        eprintln!("no adapter; skipped");
        return;
    };
    let (mut dive, stream) = streamed_dive();
    dive.take_stream_pictures_from_window(true);
    let tags = fly(&mut dive, &renderer, 1.0);
    // One copy asked per stream frame time: 20 in a second of sim time
    // (the first at t = 0+), tags rising one by one.
    assert!(
        (19..=21).contains(&tags.len()),
        "{} copies in a second at {FPS} fps",
        tags.len()
    );
    assert!(tags.windows(2).all(|w| w[1] == w[0] + 1), "{tags:?}");
    assert_eq!(
        encoded_after_settling(&stream),
        0,
        "the feed drew the camera itself"
    );
    // The window stops showing it (another camera): the feed renders.
    dive.take_stream_pictures_from_window(false);
    assert!(fly(&mut dive, &renderer, 1.0).is_empty());
    assert!(
        encoded_after_settling(&stream) > 0,
        "no picture reached the stream"
    );
}

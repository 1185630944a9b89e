//! JPEG encode of one 960×540 frame at quality 70 (the stream's defaults)
//! on one core, with the two pure-Rust encoders that build here:
//! `jpeg-encoder` (the one the stream uses) and the `image` crate's. Issue 6
//! target: ≤ 5 ms. The frame is a rendered-looking image (smooth haze, an
//! edge, grain), not noise, which no camera produces.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};

const W: u32 = 960;
const H: u32 = 540;

fn frame() -> Vec<u8> {
    let mut rgba = Vec::with_capacity((W * H * 4) as usize);
    let mut seed = 0x2545_f491u32;
    for y in 0..H {
        for x in 0..W {
            seed ^= seed << 13;
            seed ^= seed >> 17;
            seed ^= seed << 5;
            let grain = (seed % 9) as f32 - 4.0;
            let haze = 60.0 + 40.0 * (y as f32 / H as f32);
            let hull = if x > W / 3 && y < 2 * H / 3 { 0.6 } else { 1.0 };
            let g = (haze * hull + grain).clamp(0.0, 255.0) as u8;
            rgba.extend_from_slice(&[g / 3, g, (g as u16 * 6 / 5).min(255) as u8, 255]);
        }
    }
    rgba
}

fn bench(c: &mut Criterion) {
    let rgba = frame();
    let mut group = c.benchmark_group("jpeg");
    group
        .sample_size(30)
        .measurement_time(Duration::from_secs(4));
    group.bench_function("960x540_q70/jpeg_encoder", |b| {
        b.iter(|| {
            roview_stream::encode_jpeg(black_box(&rgba), W, H, 70)
                .expect("jpeg-encoder encodes RGBA")
                .len()
        })
    });
    // The image crate's encoder takes no alpha: it gets the frame as RGB,
    // converted outside the timing (in its favour).
    let rgb: Vec<u8> = rgba
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    group.bench_function("960x540_q70/image_crate", |b| {
        b.iter(|| {
            let mut out = Vec::new();
            image::codecs::jpeg::JpegEncoder::new_with_quality(&mut out, 70)
                .encode(black_box(&rgb), W, H, image::ExtendedColorType::Rgb8)
                .expect("the image crate encodes RGB");
            out.len()
        })
    });
    group.finish();
    let size = roview_stream::encode_jpeg(&rgba, W, H, 70).map_or(0, |j| j.len());
    println!("jpeg/960x540_q70/bytes: {size}");
}

criterion_group!(benches, bench);
criterion_main!(benches);

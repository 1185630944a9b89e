//! `roview render` writes the moment of a scenario as a PNG: the pilot's
//! view in 8-bit colour, the fouling mask, and the range as 16-bit grey in
//! centimetres, at the size asked; a bad size is refused. What it draws
//! of the seabed's sand ripples is a field of crests, not a grating.

use std::process::Command;

fn roview(args: &[&str]) -> std::process::Output {
    let xdg = std::env::temp_dir().join("roview-test-xdg");
    let _ = std::fs::create_dir_all(&xdg);
    Command::new(env!("CARGO_BIN_EXE_roview"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("RUST_LOG", "warn")
        .env("XDG_RUNTIME_DIR", xdg)
        .output()
        .expect("roview runs")
}

fn png_info(path: &std::path::Path) -> (u32, u32, png::ColorType, png::BitDepth, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    (
        info.width,
        info.height,
        info.color_type,
        info.bit_depth,
        buf,
    )
}

#[test]
fn render_writes_the_three_views() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("look.toml");
    std::fs::write(
        &scenario,
        "duration_s = 5.0\nvessel = \"harbour-tug\"\nvisibility_m = 25.0\nfouling_lof = 4\n",
    )
    .unwrap();
    let s = scenario.to_str().unwrap();
    let final_png = dir.path().join("final.png");
    let o = roview(&[
        "render",
        "--scenario",
        s,
        "--out",
        final_png.to_str().unwrap(),
        "--size",
        "128x72",
        "--camera",
        "orbit",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (w, h, color, depth, pixels) = png_info(&final_png);
    assert_eq!(
        (w, h, color, depth),
        (128, 72, png::ColorType::Rgba, png::BitDepth::Eight)
    );
    let distinct: std::collections::BTreeSet<&[u8]> = pixels.chunks(4).collect();
    assert!(
        distinct.len() > 20,
        "a real image, not a flat fill ({} colours)",
        distinct.len()
    );

    let mask = dir.path().join("mask.png");
    let o = roview(&[
        "render",
        "--scenario",
        s,
        "--out",
        mask.to_str().unwrap(),
        "--size",
        "128x72",
        "--camera",
        "orbit",
        "--view",
        "fouling-mask",
    ]);
    assert!(o.status.success());
    let (_, _, _, _, m) = png_info(&mask);
    assert!(
        m.chunks(4)
            .all(|p| p[..3].iter().all(|c| *c == 0 || *c == 255)),
        "mask is binary per channel"
    );
    assert!(
        m.chunks(4).any(|p| p[0] == 255 && p[2] == 255),
        "LoF 4 shows macrofouling on the hull"
    );

    let range = dir.path().join("range.png");
    let o = roview(&[
        "render",
        "--scenario",
        s,
        "--out",
        range.to_str().unwrap(),
        "--size",
        "64x36",
        "--camera",
        "orbit",
        "--view",
        "range",
    ]);
    assert!(o.status.success());
    let (w, h, color, depth, r) = png_info(&range);
    assert_eq!(
        (w, h, color, depth),
        (64, 36, png::ColorType::Grayscale, png::BitDepth::Sixteen)
    );
    let centre = u16::from_be_bytes([r[(18 * 64 + 32) * 2], r[(18 * 64 + 32) * 2 + 1]]);
    // The orbit camera stands 25/3 m off the tug's 10 m-beam side.
    assert!(
        (700..=1000).contains(&centre),
        "range at the centre {centre} cm"
    );

    let o = roview(&[
        "render",
        "--scenario",
        s,
        "--out",
        range.to_str().unwrap(),
        "--size",
        "12",
    ]);
    assert_eq!(o.status.code(), Some(2));
}

/// `--view sonar` writes the imaging sonar's fan: apex at the bottom
/// centre, the harbour's structure bright on a dark field, the corners
/// outside the fan black.
#[test]
fn render_writes_the_sonar_fan() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sonar.png");
    let o = roview(&[
        "render",
        "--scenario",
        "assets/scenarios/hull-survey.toml",
        "--at-s",
        "60",
        "--view",
        "sonar",
        "--size",
        "320x180",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (w, h, color, _, rgba) = png_info(&out);
    assert_eq!((w, h, color), (320, 180, png::ColorType::Rgba));
    let luma = |x: u32, y: u32| {
        let i = ((y * w + x) * 4) as usize;
        u32::from(rgba[i]) + u32::from(rgba[i + 1]) + u32::from(rgba[i + 2])
    };
    // A top corner lies outside a 130° fan with its apex at the bottom.
    assert_eq!(luma(1, 1), 0, "outside the fan");
    let bright = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .filter(|&(x, y)| luma(x, y) > 300)
        .count();
    assert!(
        bright > 50,
        "only {bright} bright pixels: no structure in the fan"
    );
}

/// The peak, over lags of 3–59 px, of the normalised autocorrelation of a
/// row of luma with its 15 px moving mean taken off (the ripples' band),
/// or None where the row has next to no texture in that band.
fn ripple_regularity(row: &[f64]) -> Option<f64> {
    let band: Vec<f64> = (7..row.len() - 7)
        .map(|i| row[i] - row[i - 7..=i + 7].iter().sum::<f64>() / 15.0)
        .collect();
    let var = band.iter().map(|v| v * v).sum::<f64>() / band.len() as f64;
    if var < 1.0 {
        return None;
    }
    (3..60)
        .map(|lag| {
            let n = band.len() - lag;
            (0..n).map(|i| band[i] * band[i + lag]).sum::<f64>() / n as f64 / var
        })
        .reduce(f64::max)
}

/// Sand ripples a pilot sees from a metre over the bed, lamps on, are a
/// field of crests that wander, fork and run out, not a grating: along a
/// row across them the texture repeats only loosely (the mean of the rows'
/// autocorrelation peaks under 0.55; a grating's is near 1, the perfect
/// crests this replaced, a corduroy under the lamps, read 0.75 here), and
/// the ripples are there (every row of the patch has texture).
#[test]
fn sand_ripples_seen_over_the_bed_are_not_a_grating() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("bed.png");
    let o = roview(&[
        "render",
        "--scenario",
        "assets/scenarios/sonar-drill.toml",
        "--at-s",
        "100",
        "--size",
        "256x144",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (w, h, _, _, rgba) = png_info(&out);
    assert_eq!((w, h), (256, 144));
    // The sand a metre or two ahead, lower right (the umbilical crosses
    // the left).
    let luma = |x: u32, y: u32| {
        let i = ((y * w + x) * 4) as usize;
        0.2126 * f64::from(rgba[i])
            + 0.7152 * f64::from(rgba[i + 1])
            + 0.0722 * f64::from(rgba[i + 2])
    };
    let rows: Vec<Option<f64>> = (105..h)
        .map(|y| ripple_regularity(&(128..w).map(|x| luma(x, y)).collect::<Vec<_>>()))
        .collect();
    let peaks: Vec<f64> = rows.iter().flatten().copied().collect();
    assert_eq!(peaks.len(), rows.len(), "rows without ripples: {rows:?}");
    let mean = peaks.iter().sum::<f64>() / peaks.len() as f64;
    assert!(mean < 0.55, "the ripples repeat like a grating: {mean:.2}");
}

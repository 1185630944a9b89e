//! PNG files: the gallery's photographs, screenshots and the render tool.

use std::path::Path;

use crate::error::DiveError;

/// Writes an 8-bit RGBA display frame as a PNG.
pub fn write_rgba_png(path: &Path, frame: &roview_render::DisplayFrame) -> Result<(), DiveError> {
    write_png(
        path,
        (frame.width, frame.height),
        png::ColorType::Rgba,
        png::BitDepth::Eight,
        &frame.rgba,
    )
    .map_err(DiveError::write(path))
}

/// Writes `data` (rows top first, tightly packed) as a PNG of `size` px,
/// with the png crate's fast deflate (`fdeflate`): a 960×540 photograph
/// of the hull in 7 ms and about 930 KB, where the balanced default took
/// 250 ms for 620 KB, which froze the game's frame at each shutter
/// press (`cargo bench --bench gallery_png`).
pub fn write_png(
    path: &Path,
    size: (u32, u32),
    color: png::ColorType,
    depth: png::BitDepth,
    data: &[u8],
) -> std::io::Result<()> {
    let file = std::fs::File::create(path)?;
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), size.0, size.1);
    encoder.set_color(color);
    encoder.set_depth(depth);
    encoder.set_compression(png::Compression::Fast);
    let mut writer = encoder.write_header().map_err(std::io::Error::other)?;
    writer
        .write_image_data(data)
        .map_err(std::io::Error::other)?;
    writer.finish().map_err(std::io::Error::other)
}

// The HUD's egui meshes (egui_painter.rs): positions in points, egui's
// premultiplied sRGB-encoded vertex colours and textures, multiplied and
// blended premultiplied. One bilinear tap and one multiply (none for the
// plain fills, fs_hud_solid): on a software
// rasteriser every branch of a shader costs in full under a lane mask, so
// the target's encoding is a pipeline constant, not a branch.

struct Screen {
    // The target's size in points (pixels / pixels per point).
    size_points: vec2<f32>,
    unused: vec2<f32>,
};

@group(0) @binding(0) var<uniform> screen: Screen;
@group(1) @binding(0) var image: texture_2d<f32>;
@group(1) @binding(1) var image_sampler: sampler;

// The target stores linear values (an sRGB view): decode egui's colours.
override LINEAR_TARGET: bool = false;

struct HudOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) colour: vec4<f32>,
};

@vertex
fn vs_hud(@location(0) pos_points: vec2<f32>, @location(1) uv: vec2<f32>, @location(2) colour: vec4<f32>) -> HudOut {
    var out: HudOut;
    let ndc = pos_points / screen.size_points * vec2<f32>(2.0, -2.0) + vec2<f32>(-1.0, 1.0);
    out.clip = vec4<f32>(ndc, 0.0, 1.0);
    out.uv = uv;
    out.colour = colour;
    return out;
}

// IEC 61966-2-1 decoding.
fn linear_of(encoded: vec3<f32>) -> vec3<f32> {
    let lo = encoded / 12.92;
    let hi = pow((encoded + 0.055) / 1.055, vec3<f32>(2.4));
    return select(hi, lo, encoded <= vec3<f32>(0.04045));
}

// The target's encoding of a premultiplied sRGB-encoded colour.
fn encoded_for_target(c: vec4<f32>) -> vec4<f32> {
    if (LINEAR_TARGET) {
        return vec4<f32>(linear_of(c.rgb), c.a);
    }
    return c;
}

@fragment
fn fs_hud(v: HudOut) -> @location(0) vec4<f32> {
    return encoded_for_target(v.colour * textureSample(image, image_sampler, v.uv));
}

// Triangles egui fills with plain colour (their texture coordinates on
// the font atlas's white texel, where the tap reads exactly 1): the
// colour alone, without the tap.
@fragment
fn fs_hud_solid(v: HudOut) -> @location(0) vec4<f32> {
    return encoded_for_target(v.colour);
}

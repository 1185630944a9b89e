// Post: exposure and tone map, an underwater grade, a slight blur, film
// grain and a vignette, from the linear radiance to 8-bit display colour.
// Grain and blur also mask residual hard edges in the haze (paper 4.4).
// Standalone (it needs nothing of common.wgsl).

struct Post {
    // x: exposure, y: blur mix 0..1, z: grain amplitude, w: vignette strength.
    params: vec4<f32>,
    // x: grain seed (changes per frame), y: grade strength 0..1,
    // zw: output size, px (the radiance may be smaller: the quality
    // preset's render scale, upsampled here bilinearly).
    extra: vec4<f32>,
    // The auto exposure (fs_meter): x: the blend weight toward this
    // frame's metering (1 − e^(−dt/τ); 1: adapt at once), y: the mean
    // display brightness the camera aims at (its key), z: the smallest
    // exposure factor (how far it can stop down), w: the largest (its
    // gain).
    meter: vec4<f32>,
    // The camera's dome and link (instructor's faults): x: fog or
    // fouling on the dome, 0..1; y: 1 while the video is lost.
    dome: vec4<f32>,
};

@group(0) @binding(0) var radiance: texture_2d<f32>;
@group(0) @binding(1) var<uniform> post: Post;
@group(0) @binding(2) var radiance_sampler: sampler;
// The auto exposure's factor, 1×1: this frame's in post, the previous
// frame's in the meter pass.
@group(0) @binding(4) var exposure_factor: texture_2d<f32>;

@vertex
fn vs_post(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    // One triangle covering the screen.
    let p = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(p * 2.0 - 1.0, 0.0, 1.0);
}

fn load(uv: vec2<f32>) -> vec3<f32> {
    return textureSampleLevel(radiance, radiance_sampler, uv, 0.0).rgb;
}

// Grain noise in [0, 1) from the pixel and a per-frame seed: an integer
// hash (PCG, Jarzynski & Olano 2020), cheaper than a sine hash on
// software rasterisers and free of its banding.
fn grain_hash(p: vec2<f32>, seed: f32) -> f32 {
    var v = u32(p.x) + 4096u * u32(p.y) + 16777619u * u32(seed * 1000.0);
    v = v * 747796405u + 2891336453u;
    let w = ((v >> ((v >> 28u) + 4u)) ^ v) * 277803737u;
    return f32((w >> 22u) ^ w) / 4294967296.0;
}

// Pipeline constant: true when the target is a plain 8-bit format and the
// shader must encode sRGB itself; sRGB targets encode on store, cheaper.
override ENCODE_SRGB: bool = true;
// Pipeline constant: whether the blur is compiled in. A software
// rasteriser runs a branch's body even where no pixel takes it (4 ms at
// 960x540 on llvmpipe), so the renderer picks a variant per render scale.
override BLUR: bool = true;
// Pipeline constant: whether the exposure is scaled by the auto exposure's
// factor (fs_meter).
override AUTO_EXPOSURE: bool = false;
// Pipeline constant: whether the dome's fog or a lost video is drawn
// (only while an instructor's fault is on: the taps cost on llvmpipe).
override DOME: bool = false;

// A fogged or fouled dome: the droplets scatter the image into a wide
// halo (two rings of taps, out to 8% of the frame's height at full fog)
// and veil it toward its own brightness, as condensation on a camera
// port does.
fn dome_fog(uv: vec2<f32>, sharp: vec3<f32>, amount: f32, aspect: f32) -> vec3<f32> {
    let r = 0.08 * amount;
    var halo = vec3<f32>(0.0);
    for (var k = 0u; k < 8u; k = k + 1u) {
        let a = f32(k) * 0.7853982;
        let d = vec2<f32>(cos(a) / aspect, sin(a));
        halo += load(uv + r * d) + load(uv + 0.45 * r * vec2<f32>(d.y, -d.x));
    }
    halo = halo / 16.0;
    let soft = mix(sharp, halo, min(1.0, 1.5 * amount));
    let veil = vec3<f32>(dot(soft, vec3<f32>(0.2126, 0.7152, 0.0722)));
    return mix(soft, veil, 0.45 * amount);
}


fn to_srgb(x: vec3<f32>) -> vec3<f32> {
    let lo = 12.92 * x;
    let hi = 1.055 * pow(max(x, vec3<f32>(0.0)), vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(hi, lo, x <= vec3<f32>(0.0031308));
}

@fragment
fn fs_post(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let size = post.extra.zw;
    let uv = frag.xy / size;
    var centre = load(uv);
    if (DOME && post.dome.x > 0.0) {
        centre = dome_fog(uv, centre, post.dome.x, size.x / size.y);
    }
    var c = centre;
    // A tent blur over about a source texel: four bilinear taps at
    // half-texel diagonals cover the 3×3 neighbourhood. Only where the
    // scene is drawn at the output's size (BLUR): the bilinear upsample of
    // a reduced render scale softens as much already.
    if (BLUR && post.params.y > 0.0) {
        let t = 0.5 / vec2<f32>(textureDimensions(radiance));
        let blurred = 0.25 * (load(uv + vec2<f32>(t.x, t.y)) + load(uv + vec2<f32>(-t.x, t.y))
            + load(uv + vec2<f32>(t.x, -t.y)) + load(uv + vec2<f32>(-t.x, -t.y)));
        c = mix(centre, blurred, post.params.y);
    }
    // Exposure and Reinhard tone mapping.
    var exposure = post.params.x;
    if (AUTO_EXPOSURE) {
        exposure *= textureLoad(exposure_factor, vec2<i32>(0), 0).r;
    }
    c = c * exposure;
    c = c / (1.0 + c);
    // The camera's grade: a touch less saturated and a slight S-curve in
    // contrast, with no tint of its own (the water's colour is the
    // water's: green in a harbour, blue offshore).
    let luma = dot(c, vec3<f32>(0.2126, 0.7152, 0.0722));
    let curve = c * c * (3.0 - 2.0 * c);
    let graded = mix(vec3<f32>(luma), mix(c, curve, 0.25), 0.9);
    c = mix(c, graded, post.extra.y);
    // Vignette.
    let off = uv - 0.5;
    c *= 1.0 - post.params.w * dot(off, off) * 1.6;
    // Film grain, zero-mean.
    c += (grain_hash(frag.xy, post.extra.x) - 0.5) * post.params.z;
    var out = clamp(c, vec3<f32>(0.0), vec3<f32>(1.0));
    // The link is down: the topside's dark blue "no video" screen, with
    // the sensor noise of a dead input.
    if (DOME && post.dome.y > 0.5) {
        out = vec3<f32>(0.002, 0.004, 0.012) + vec3<f32>(0.002 * grain_hash(frag.xy, post.extra.x + 3.1));
    }
    if (ENCODE_SRGB) {
        return vec4<f32>(to_srgb(out), 1.0);
    }
    return vec4<f32>(out, 1.0);
}

// Post's picture, drawn at the scene's reduced size into an 8-bit sRGB
// target, enlarged to the output's: one bilinear tap of the coded values,
// written as they are into a view of the output without sRGB coding.
// Filtered as coded rather than in linear light: on llvmpipe decoding on
// the tap and encoding on the store cost as much as the half-float post
// they replace (measured), and between neighbouring texels of a picture
// that was already filtered by the upsampled render the difference is a
// level or two at hard edges. Its grain and vignette were drawn at the
// scene's size, as a camera of that resolution would show them.
@fragment
fn fs_upscale(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    return vec4<f32>(load(frag.xy / post.extra.zw), 1.0);
}

const LUMA: vec3<f32> = vec3<f32>(0.2126, 0.7152, 0.0722);

// Mean display brightness (after the Reinhard curve) of the metering grid
// at an exposure factor, from the exposed luminances.
fn metered(exposed: ptr<function, array<f32, 144>>, factor: f32) -> f32 {
    var sum = 0.0;
    for (var i = 0u; i < 144u; i = i + 1u) {
        let e = factor * (*exposed)[i];
        sum += e / (1.0 + e);
    }
    return sum / 144.0;
}

// The camera's auto exposure, one pixel into a 1×1 target: meters a 16×9
// grid of the frame (the beams included: the scene pass added them) and
// finds the exposure factor at
// which the picture's mean display brightness is the key (18% grey by
// default), between stopping down to `meter.z` (an inspection camera
// closes its iris when its lamps light a hull at arm's length) and
// gaining up to `meter.w` (it turns its gain up in the shade under a hull
// or deep in murky water, where the lamps are most of the light). The
// factor then
// moves toward that target from the previous frame's in log space with
// the weight `meter.x` (a first-order lag of time constant τ in scene
// time, so the same frames give the same pictures).
@fragment
fn fs_meter(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    var exposed: array<f32, 144>;
    for (var j = 0u; j < 9u; j = j + 1u) {
        for (var i = 0u; i < 16u; i = i + 1u) {
            let uv = (vec2<f32>(f32(i), f32(j)) + 0.5) / vec2<f32>(16.0, 9.0);
            let c = load(uv);
            exposed[j * 16u + i] = post.params.x * max(dot(c, LUMA), 0.0);
        }
    }
    let key = post.meter.y;
    // Bisection on log2 of the factor: the brightness rises with it.
    var lo = log2(post.meter.z);
    var hi = log2(post.meter.w);
    for (var k = 0u; k < 13u; k = k + 1u) {
        let mid = 0.5 * (lo + hi);
        if (metered(&exposed, exp2(mid)) > key) { hi = mid; } else { lo = mid; }
    }
    let goal = exp2(0.5 * (lo + hi));
    let previous = textureLoad(exposure_factor, vec2<i32>(0), 0).r;
    var factor = goal;
    if (previous > 0.0) {
        factor = exp2(mix(log2(previous), log2(goal), post.meter.x));
    }
    return vec4<f32>(factor, 0.0, 0.0, 1.0);
}

// Shared by the scene, surface and snow passes: the per-frame uniform,
// noise, the lamps' beam profile, the sky, and the water medium along a
// view ray. The renderer prepends this file to each of them.

struct Frame {
    view_proj: mat4x4<f32>,
    // Clip to world, for passes that draw rays rather than meshes.
    inv_view_proj: mat4x4<f32>,
    // xyz camera position (world), w: view mode (0 final, 1 fouling mask, 2 range).
    camera: vec4<f32>,
    // rgb beam attenuation c (1/m), w: sea level y.
    attenuation: vec4<f32>,
    // rgb veiling light B_inf at the camera's depth (at the surface when
    // the camera is above it), w: daylight at the surface.
    veil: vec4<f32>,
    // rgb diffuse attenuation K_d of daylight (1/m), w: lamps on (0 or 1).
    diffuse: vec4<f32>,
    // The lamps: 0 the flood, 1 and 2 the side lamps (shadowed). xyz
    // position, w radiant intensity relative to the surface daylight
    // (0: off).
    lamp_at: array<vec4<f32>, 3>,
    // xyz beam axis, w: 1 / (1 − cos of the rated half angle, where the
    // intensity has fallen to half): a reciprocal, since a software
    // rasteriser divides by a uniform as often as by a per-pixel value.
    lamp_axis: array<vec4<f32>, 3>,
    // xyz: the rig's centre (the lamps share one light direction from it),
    // w: 1 / ln(reach / WATER_NEAR_M), the water volume's slices per
    // natural log of range (water_at).
    rig: vec4<f32>,
    // x: macrofouling threshold (above 1: none), y: Level of Fouling 0..5
    // (slime from 1), zw: viewport width and height, px.
    fouling: vec4<f32>,
    // xyz: direction toward the sun (world), w: scene time, s, reduced
    // modulo 1000 (the ripples' phase).
    sun: vec4<f32>,
    // x: upwelling share of the downwelling irradiance, y: the pilot
    // camera's focus distance, m, z: its aperture diameter, m, w: the
    // water volume's reach (the lamps' reach: the draw range, at most
    // 20 m).
    light: vec4<f32>,
    // The daylight field (scene.wgsl): xy its origin (world x, z), z its
    // side, m, w its depth span below the sea level, m.
    field: vec4<f32>,
};

@group(0) @binding(0) var<uniform> frame: Frame;

struct FragmentOut {
    @location(0) radiance: vec4<f32>,
    @location(1) range: vec4<f32>,
};

const PI: f32 = 3.14159265;

// The rated beam of an LED lamp: the intensity falls smoothly off the axis,
// to half at the rated half angle, as 2^(−(1 − cos θ)/(1 − cos θ_half))
// (near the axis a Gaussian in θ; no hard rim: a diffused LED's penumbra),
// and to nothing behind the lamp's face. Relative to the on-axis
// intensity.
fn beam_profile(i: u32, p: vec3<f32>) -> f32 {
    let lamp = frame.lamp_at[i];
    if (lamp.w <= 0.0) { return 0.0; }
    let axis = frame.lamp_axis[i];
    let c = dot(normalize(p - lamp.xyz), axis.xyz);
    return exp2((c - 1.0) * axis.w) * smoothstep(0.0, 0.2, c);
}

// The sky above the surface, for a direction pointing up into the air: a
// blue zenith paling to the horizon, the sun's glow, scaled by the
// daylight. Radiance relative to the surface irradiance.
fn sky(dir: vec3<f32>) -> vec3<f32> {
    let up = clamp(dir.y, 0.0, 1.0);
    let zenith = vec3<f32>(0.32, 0.47, 0.78);
    let horizon = vec3<f32>(0.78, 0.82, 0.86);
    var s = mix(horizon, zenith, sqrt(up));
    let sun = max(dot(dir, frame.sun.xyz), 0.0);
    let s2 = sun * sun;
    let s8 = s2 * s2 * s2 * s2;
    s += vec3<f32>(1.0, 0.92, 0.8) * (0.35 * s8 + 6.0 * s8 * s8 * s8 * s8);
    return s * frame.veil.w;
}

// Water along a view ray (Akkaynak & Treibitz 2018):
// I = J e^(−c r) + backscatter. The veiling light is not uniform: it is
// daylight scattered into the ray, which fades with depth as the daylight
// does (e^(−K_d z)). With B_inf the veil at the ray's start and dir_y the
// ray's upward direction cosine,
// ∫₀^r c B_inf e^(K_d dir_y t) e^(−c t) dt = B_inf c/k (1 − e^(−k r)),
// k = c − K_d dir_y > 0 (K_d < c always). A horizontal ray gives back
// B_inf (1 − e^(−c r)); the water below looks darker, above brighter.
fn veil_along(dir_y: f32, range: f32) -> vec3<f32> {
    let c = frame.attenuation.rgb;
    let k = max(c - frame.diffuse.rgb * dir_y, 0.05 * c);
    return frame.veil.rgb * c / k * (1.0 - exp(-k * range));
}

fn medium(lit: vec3<f32>, range: f32, dir_y: f32) -> vec3<f32> {
    return lit * exp(-frame.attenuation.rgb * range) + veil_along(dir_y, range);
}

// The stretch of the ray from the camera to a point that lies under
// water, m: all of it for a camera under water; from above, the part
// below the (mean) surface.
fn wet_range(world: vec3<f32>, range: f32) -> f32 {
    let sea = frame.attenuation.w;
    let below = sea - world.y;
    let cam_below = sea - frame.camera.y;
    if (cam_below >= 0.0) {
        if (below >= 0.0) { return range; }
        return range * cam_below / max(cam_below - below, 1e-4);
    }
    if (below <= 0.0) { return 0.0; }
    return range * below / max(below - cam_below, 1e-4);
}

fn hash3(p: vec3<f32>) -> f32 {
    let q = fract(p * vec3<f32>(0.1031, 0.1030, 0.0973));
    let r = q + dot(q, q.yxz + 33.33);
    return fract((r.x + r.y) * r.z);
}

fn hash2(p: vec2<f32>) -> f32 {
    var q = fract(p * vec2<f32>(0.1031, 0.1030));
    q += dot(q, q.yx + 33.33);
    return fract((q.x + q.y) * q.x);
}

// Two hashes of a 2D cell, in [0, 1).
fn hash22(p: vec2<f32>) -> vec2<f32> {
    var q = fract(vec3<f32>(p.xyx) * vec3<f32>(0.1031, 0.1030, 0.0973));
    q += dot(q, q.yzx + 33.33);
    return fract((q.xx + q.yz) * q.zy);
}

// Value noise, trilinear, in [0, 1].
fn noise(p: vec3<f32>) -> f32 {
    let i = floor(p);
    let f = fract(p);
    let u = f * f * (3.0 - 2.0 * f);
    let a = mix(mix(hash3(i), hash3(i + vec3<f32>(1.0, 0.0, 0.0)), u.x),
                mix(hash3(i + vec3<f32>(0.0, 1.0, 0.0)), hash3(i + vec3<f32>(1.0, 1.0, 0.0)), u.x), u.y);
    let b = mix(mix(hash3(i + vec3<f32>(0.0, 0.0, 1.0)), hash3(i + vec3<f32>(1.0, 0.0, 1.0)), u.x),
                mix(hash3(i + vec3<f32>(0.0, 1.0, 1.0)), hash3(i + vec3<f32>(1.0, 1.0, 1.0)), u.x), u.y);
    return mix(a, b, u.z);
}

// Value noise in 2D with a quintic fade (no grid creases), in [0, 1]:
// half the cost of the 3D one, for patterns laid on a surface.
fn noise2(p: vec2<f32>) -> f32 {
    let i = floor(p);
    let f = fract(p);
    let u = f * f * f * (f * (f * 6.0 - 15.0) + 10.0);
    return mix(mix(hash2(i), hash2(i + vec2<f32>(1.0, 0.0)), u.x),
               mix(hash2(i + vec2<f32>(0.0, 1.0)), hash2(i + vec2<f32>(1.0, 1.0)), u.x), u.y);
}

// Three octaves of 2D value noise, each turned against the last so the
// grid does not show, in about [0, 1].
fn fbm2(p: vec2<f32>) -> f32 {
    let q = mat2x2<f32>(0.8, 0.6, -0.6, 0.8) * p * 2.13 + 17.1;
    let r = mat2x2<f32>(0.8, 0.6, -0.6, 0.8) * q * 2.05 + 41.7;
    return 0.55 * noise2(p) + 0.3 * noise2(q) + 0.15 * noise2(r);
}

// The water volume (scene.wgsl, cs_water) at a pixel and range: rgb the
// lamps' beams scattered into the ray up to there, a the share of the
// ray's veil up to there that the daylight reaches. WATER: the frame has
// one (otherwise no beams and a fully lit veil).
const WATER_SLICES: u32 = 8u;
// The first slice's range, m (the beams start at 0.3 m: nearer are the
// housing and the lamps' own glass, and the 1/d² of a lamp at the camera
// would otherwise swamp the view).
const WATER_NEAR_M: f32 = 0.5;
// The renderer fills rig.w from the same range (renderer.rs).
const BEAM_START_M: f32 = 0.3;

// The beams are stored as √(beams / WATER_BEAM_SCALE) in 8 bits: fine
// steps where they are faint, headroom where a beam seen end-on glows.
const WATER_BEAM_SCALE: f32 = 0.5;

@group(2) @binding(1) var water_in: texture_3d<f32>;
@group(2) @binding(2) var water_sampler: sampler;
override WATER: bool = false;

fn water_at(frag: vec2<f32>, range: f32) -> vec4<f32> {
    if (!WATER) { return vec4<f32>(0.0, 0.0, 0.0, 1.0); }
    let uv = frag / vec2<f32>(frame.fouling.z, frame.fouling.w);
    // Slices are geometric in range: texel centres at (k + 0.5) / n.
    let f = clamp(log(max(range, 1e-3) / WATER_NEAR_M) * frame.rig.w, 0.0, 1.0);
    let w = textureSampleLevel(water_in, water_sampler, vec3<f32>(uv, (f * f32(WATER_SLICES - 1u) + 0.5) / f32(WATER_SLICES)), 0.0);
    let near = clamp((range - BEAM_START_M) / (WATER_NEAR_M - BEAM_START_M), 0.0, 1.0);
    return vec4<f32>(w.rgb * w.rgb * WATER_BEAM_SCALE * near, w.a);
}

// The scene pass: meshes lit by the daylight (attenuated with depth,
// shaded under structure by the daylight field) and the vehicle's lamps,
// seen through the water medium along the view ray's range (Akkaynak &
// Treibitz 2018), their surfaces from materials.wgsl. Writes linear
// radiance (alpha: the veil's share, for post's shading of it) and the
// range; `view_mode` selects the tool views. Also the open-water backdrop,
// the beams-and-veil pass at reduced resolution and its composite.
// Prepended with common.wgsl and materials.wgsl.

// The side lamps' shadow maps and the in-water beam quality (group 1:
// the scene pass and the beams).
struct Lamps {
    // Each side lamp's shadow view-projection.
    shadow_view_proj: array<mat4x4<f32>, 2>,
    // x: unused, y: shadow texel size, zw: unused (the shadow filter is
    // SHADOW_TAPS; the water volume's reach is the frame's).
    quality: vec4<f32>,
    // rgb: the water's scattering coefficient b (1/m), for the beams; w:
    // the water volume's divisor of the full size.
    scattering: vec4<f32>,
};

@group(1) @binding(0) var<uniform> lamps: Lamps;
@group(1) @binding(1) var shadow_maps: texture_depth_2d_array;
@group(1) @binding(2) var shadow_sampler: sampler_comparison;
// The daylight field (daylight.wgsl): the share of the downwelling
// daylight that reaches each point, in x, z and depth round the camera.
@group(1) @binding(3) var daylight_field: texture_2d<f32>;
@group(1) @binding(4) var field_sampler: sampler;

// Pipeline constants. A software rasteriser (llvmpipe) runs both sides of
// a branch under a lane mask, so code for a case the frame does not have
// still costs its full price (measured at 960x540 medium: the 9-tap PCF
// path nobody took cost 5 ms); the renderer compiles a pipeline per case
// instead.
// LIT: false compiles a variant without the lamp rig, for scenes with the
// lights off.
override LIT: bool = true;
// SHADOW_TAPS: the side lamps' shadow filter in the scene pass: 0 none (the
// bare beams), 1 one comparison, 4 a 3×3 tent, 9 a 5×5 tent.
override SHADOW_TAPS: u32 = 4u;
// SHARED_SHADOW: the side lamps sit close together (the rig), so one map,
// the first, shadows both.
override SHARED_SHADOW: bool = false;
// FOULING: what growth the meshes drawn can carry: 0 none (not hull, or
// LoF 0), 1 slime (LoF 1), 2 slime and weed (LoF 2), 3 with barnacles
// (LoF 3–4), 4 with the LoF 5 composite of mussels and tunicates.
override FOULING: u32 = 3u;
// MATERIAL: the family of the meshes drawn: 0 plain (a table: fenders,
// paint, the vehicle), 1 hull plating, 2 fittings, 3 seabed, 4 concrete.
override MATERIAL: u32 = 0u;
// DAYLIGHT_FIELD: structure shades the daylight (the field is bound).
override DAYLIGHT_FIELD: bool = false;
// FOULING_MASK: the fouling-mask tool view (view mode 1). Its growth
// field (two octaves of 3D noise) is compiled into that view's pipelines
// only: in the final view's it ran, masked, for every hull pixel.
override FOULING_MASK: bool = false;
// FINE_DETAIL: the surfaces' finest patterns (paint grain and orange
// peel, the slime's flecks, runs and scrapes at a few centimetres, the
// third noise octave). Off in the low preset: at its half resolution a
// pixel covers 1.3 cm at 3 m (2.6 cm at 6 m), so these are under two
// pixels a period where the pilot works, and fade out (materials.wgsl,
// `detail`) while llvmpipe still pays for them in full.
override FINE_DETAIL: bool = true;
// FAR: the far surfaces' pipeline (materials.wgsl, "The far
// surfaces"): each material's large patterns and the local mean of its
// fine ones, for what lies where the water lets so little of a surface's
// light through that its detail cannot show (passes.rs, `far_range_m`).
override FAR: bool = false;

// How much of side lamp i's light reaches p past the shadow map, with
// `taps` comparisons (a constant at every call, so the other cases
// compile out): 0 none (shadows off); 1 one tap (the low preset's
// sampler does no filtering: a hard edge; the high preset's beams filter
// it bilinearly); 4 bilinear comparisons at half-texel diagonals, a 3×3
// tent; 9 at one-texel spacing, a 5×5 tent (Bavoil 2008, fewer taps for
// the same kernel with hardware PCF).
fn shadow(i: u32, p: vec3<f32>, taps: u32) -> f32 {
    if (taps == 0u) { return 1.0; }
    let clip = lamps.shadow_view_proj[i] * vec4<f32>(p, 1.0);
    let ndc = clip.xyz / clip.w;
    let uv = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5);
    if (clip.w <= 0.0 || any(uv < vec2<f32>(0.0)) || any(uv > vec2<f32>(1.0))) { return 1.0; }
    let depth = ndc.z - 0.0015;
    let texel = lamps.quality.y;
    if (taps == 1u) {
        return textureSampleCompareLevel(shadow_maps, shadow_sampler, uv, i, depth);
    }
    if (taps == 4u) {
        let h = 0.5 * texel;
        let lit = textureSampleCompareLevel(shadow_maps, shadow_sampler, uv + vec2<f32>(h, h), i, depth)
            + textureSampleCompareLevel(shadow_maps, shadow_sampler, uv + vec2<f32>(-h, h), i, depth)
            + textureSampleCompareLevel(shadow_maps, shadow_sampler, uv + vec2<f32>(h, -h), i, depth)
            + textureSampleCompareLevel(shadow_maps, shadow_sampler, uv + vec2<f32>(-h, -h), i, depth);
        return 0.25 * lit;
    }
    var lit = 0.0;
    for (var dy = -1; dy <= 1; dy = dy + 1) {
        for (var dx = -1; dx <= 1; dx = dx + 1) {
            let o = vec2<f32>(f32(dx), f32(dy)) * texel;
            lit += textureSampleCompareLevel(shadow_maps, shadow_sampler, uv + o, i, depth);
        }
    }
    return lit / 9.0;
}

// The lamps' power reaching p (relative, before distance and water): the
// flood's beam and each side lamp's beam past its shadow.
fn lamp_power(p: vec3<f32>, taps: u32) -> f32 {
    var power = 0.0;
    if (FLOOD) {
        power = frame.lamp_at[0].w * beam_profile(0u, p);
    }
    if (SHARED_SHADOW) {
        let sides = frame.lamp_at[1].w * beam_profile(1u, p) + frame.lamp_at[2].w * beam_profile(2u, p);
        if (sides > 0.0) { power += sides * shadow(0u, p, taps); }
    } else {
        for (var i = 0u; i < 2u; i = i + 1u) {
            power += frame.lamp_at[1u + i].w * beam_profile(1u + i, p) * shadow(i, p, taps);
        }
    }
    return power;
}

// The daylight field's atlas (daylight.wgsl): FIELD_LAYERS depth layers
// of FIELD_CELLS² cells side by side; the renderer's constants match.
const FIELD_CELLS: f32 = 128.0;
const FIELD_LAYERS: f32 = 16.0;

// The share of the downwelling daylight that reaches p: the daylight
// field, bilinear in each layer and linear between them; 1 outside it,
// above the water, or where nothing shades.
fn daylight_visibility(p: vec3<f32>) -> f32 {
    if (!DAYLIGHT_FIELD) { return 1.0; }
    let f = frame.field;
    let uv = (p.xz - f.xy) / f.z;
    let below = frame.attenuation.w - p.y;
    if (any(uv < vec2<f32>(0.0)) || any(uv > vec2<f32>(1.0)) || below < 0.0) { return 1.0; }
    let w = clamp(below / f.w, 0.0, 1.0) * (FIELD_LAYERS - 1.0);
    let l0 = floor(w);
    let t = uv * (FIELD_CELLS - 1.0) + 0.5;
    let atlas = vec2<f32>(FIELD_CELLS * FIELD_LAYERS, FIELD_CELLS);
    // Red holds layer l0, green the layer below it (daylight.wgsl).
    let ab = textureSampleLevel(daylight_field, field_sampler, vec2<f32>(l0 * FIELD_CELLS + t.x, t.y) / atlas, 0.0).rg;
    return mix(ab.r, ab.g, w - l0);
}

// The same for a surface facing n: the field a little off the surface
// (its cells are coarser than the structure, and the structure's own
// face must not shade itself), as a share of what an open face turned
// that way would see (a wall sees half the downwelling bundle, the
// other half being behind it).
fn daylight_on_surface(p: vec3<f32>, n: vec3<f32>) -> f32 {
    if (!DAYLIGHT_FIELD) { return 1.0; }
    let open = max(0.5 + 0.5 * n.y, 0.15);
    return clamp(daylight_visibility(p + n * 0.7) / open, 0.0, 1.0);
}

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    // x: niche weight, y: material id.
    @location(2) attributes: vec2<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) attributes: vec2<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = frame.view_proj * vec4<f32>(v.position, 1.0);
    out.world = v.position;
    out.normal = v.normal;
    out.attributes = v.attributes;
    return out;
}

// PBR-lite specular: GGX distribution, Smith–Schlick visibility, Schlick
// Fresnel with a dielectric F0 of 0.04 (Walter et al. 2007; Karis 2013).
fn ggx(n: vec3<f32>, v: vec3<f32>, l: vec3<f32>, roughness: f32) -> f32 {
    let h = normalize(v + l + vec3<f32>(0.0, 1e-6, 0.0));
    // Clamped: rounding can push these past 1, and pow of a negative is NaN.
    let nh = clamp(dot(n, h), 0.0, 1.0);
    let nv = max(dot(n, v), 1e-3);
    let nl = max(dot(n, l), 0.0);
    let a = roughness * roughness;
    let a2 = a * a;
    let base = max(nh * nh * (a2 - 1.0) + 1.0, 1e-6);
    let k = (roughness + 1.0) * (roughness + 1.0) * 0.125;
    // (1 − cos)^5 by multiplication: pow is an exp2 of a log2 on a CPU.
    let m = clamp(1.0 - dot(h, v), 0.0, 1.0);
    let m2 = m * m;
    let f = 0.04 + 0.96 * m2 * m2 * m;
    // D G F / (4 nv nl) nl with the nv of G cancelled: one division.
    return a2 * f * nl * nl / (4.0 * PI * base * base * (nv * (1.0 - k) + k) * (nl * (1.0 - k) + k) * max(nl, 1e-3));
}

// The surface at a fragment, from the family's material.
fn surface_of(material: u32, world: vec3<f32>, n: vec3<f32>, niche: f32, fp: f32) -> Surface {
    let c = chart(world, n);
    var s: Surface;
    if (FAR) {
        return far_surface(material, world, n, c, niche);
    }
    if (MATERIAL == 1u) {
        s = hull_plating(world, n, c, niche, fp);
    } else if (MATERIAL == 2u) {
        s = fitting(material, world, n, c, fp);
    } else if (MATERIAL == 3u) {
        s = seabed(world, n, fp);
    } else if (MATERIAL == 4u) {
        s = concrete(world, n, c, fp);
    } else {
        s = plain(material, world, n, fp);
    }
    if (FOULING >= 1u && world.y < frame.attenuation.w && frame.fouling.y >= 0.5) {
        s = foul(s, world, n, c, niche, fp);
    }
    return s;
}

@fragment
fn fs_main(v: VertexOut) -> FragmentOut {
    var out: FragmentOut;
    // The pixel's footprint on the surface, m (patterns finer than it fade).
    // The pixel's side on the surface (fwidth's |dx| + |dy| would
    // overstate it by up to √2 and fade detail the pixel can carry).
    let fp = max(length(dpdx(v.world)), length(dpdy(v.world)));
    let to_camera = frame.camera.xyz - v.world;
    let range = length(to_camera);
    let view_dir = to_camera / max(range, 1e-4);
    // Both faces are drawn: shade the one facing the camera.
    var n = normalize(v.normal);
    let niche = v.attributes.x;
    let material = u32(v.attributes.y + 0.5);
    let sea = frame.attenuation.w;
    let underwater = v.world.y < sea;
    let depth = max(sea - v.world.y, 0.0);
    let hull = MATERIAL == 1u || MATERIAL == 2u;

    if (FOULING_MASK) {
        // The fouling mask: R macrofouling, G slime, B underwater hull; A
        // the growth field itself (for calibration).
        var g = 0.0;
        if (hull && underwater) {
            let s = seams(chart(v.world, n));
            g = growth(v.world, max(niche, seam_niche(s)), depth);
        }
        let macro_fouled = hull && underwater && g > frame.fouling.x;
        let slimed = FOULING >= 1u && hull && underwater && frame.fouling.y >= 0.5;
        out.radiance = vec4<f32>(select(0.0, 1.0, macro_fouled), select(0.0, 1.0, slimed), select(0.0, 1.0, hull && underwater), g);
        out.range = vec4<f32>(range, 0.0, 0.0, 1.0);
        return out;
    }

    var niche_here = niche;
    if (MATERIAL == 1u) {
        niche_here = max(niche, seam_niche(seams(chart(v.world, n))));
    }
    let s = surface_of(material, v.world, n, niche_here, fp);
    let ns = s.normal;
    let rough = s.roughness;

    // Daylight under water or the sun and sky above it: one specular
    // lobe, whichever side of the surface the point is (a software
    // rasteriser runs both arms of a branch).
    var e = vec3<f32>(0.0);
    var sky_spec = vec3<f32>(0.0);
    var sky_dir = vec3<f32>(0.0, 1.0, 0.0);
    if (underwater) {
        // Daylight under water: the downwelling fades with depth (K_d) and
        // is shaded under structure (the daylight field); a face turned
        // down sees only the upwelling, a few per cent of it, mostly the
        // seabed's and the water's light scattered back.
        // The downwelling radiance is peaked about the zenith, so a wall
        // sees about 0.35 of it (Jerlov's measurements put a vertical
        // plane at 0.3–0.4), not the half a uniform sky would give:
        // ((1 + n_y) / 2)^1.5.
        let down = frame.veil.w * exp(-frame.diffuse.rgb * depth);
        let vis = daylight_on_surface(v.world, n);
        let up = frame.light.x * (0.35 + 0.65 * vis);
        let facing = 0.5 * (1.0 + ns.y);
        e = down * (vis * facing * sqrt(facing) + up * (1.0 - facing));
        sky_spec = down * vis * (0.3 * s.specular);
    } else {
        // Above the water: a hazy sun and the sky.
        e = vec3<f32>(frame.veil.w * (0.5 * 0.5 * (1.0 + ns.y) + 0.08 + 0.8 * max(dot(ns, frame.sun.xyz), 0.0)));
        sky_spec = vec3<f32>(frame.veil.w * 0.8 * s.specular);
        sky_dir = frame.sun.xyz;
    }
    var lit = s.albedo * e * s.occlusion + sky_spec * ggx(ns, view_dir, sky_dir, rough);

    // The lamp rig: the flood and the two side lamps, each its rated beam
    // with inverse-square falloff, attenuated on the way out. They sit
    // within 20 cm of each other while what they light is metres away,
    // so they share one light direction (from the rig's centre), path
    // attenuation and specular lobe; each keeps its own beam and the side
    // lamps their shadow. One lobe instead of three is most of the lamps'
    // cost on a software rasteriser.
    if (LIT) {
        let to_lamp = frame.rig.xyz - v.world;
        let d = length(to_lamp);
        let l = to_lamp / max(d, 1e-4);
        let power = lamp_power(v.world, SHADOW_TAPS);
        let reaching = power * exp(-frame.attenuation.rgb * d) / max(d * d, 0.04);
        lit += reaching * (s.albedo * max(dot(ns, l), 0.0) * s.occlusion + vec3<f32>(s.specular * ggx(ns, view_dir, l, rough)));
    }
    lit += s.emission;

    // The water between the surface point and the camera (with the
    // camera above the water, only the stretch below the surface).
    let wet = wet_range(v.world, range);
    let water = water_at(v.clip.xy, wet);
    let color = lit * exp(-frame.attenuation.rgb * wet) + veil_along(-view_dir.y, wet) * water.a + water.rgb;
    out.radiance = vec4<f32>(color, 1.0);
    out.range = vec4<f32>(range, 0.0, 0.0, 1.0);
    return out;
}

// The water volume: the lamps' light scattered into each view ray (their
// beams in turbid water) and the share of the ray's veil the daylight
// reaches, at a quarter of the width and height and at WATER_SLICES
// ranges along each ray (froxels), so every pixel of the scene, the
// backdrop and the surface takes its own ray's values at its own range
// with a bilinear tap in two slices: no halo at silhouettes, no second
// pass over the frame. fs_water writes it before the scene pass.
//
// The beams: single scattering along the view ray of each lamp's light
// inside its beam (the phase function below), attenuated out to the
// point and back to the camera, out to the lamps' reach (the draw range,
// at most 20 m: the same for open water and for geometry the far plane
// clipped, so no seam shows where the clipping starts). Shadowed
// (WATER_SHADOWED, the high preset) the side lamps' shadow maps are
// sampled with one bilinear tap per step, so obstacles cast shafts.
// The veil: the daylight field sampled along the ray, weighted by where
// the veil comes from (c B e^(−k t), as veil_along). Under a hull the
// water itself is in the hull's shade, which is what makes it dark there
// (README, notes: shading the surfaces alone changed the picture by
// under 1%).
//
// The water's phase function for the beams: Henyey–Greenstein with the
// mean cosine of Petzold's average particle phase function, g = 0.924
// (Mobley, Ocean Optics Web Book; its backscatter fraction, 0.017, is close
// to Petzold's 0.018). Strongly forward: light from lamps beside the
// camera comes back at ~180° and faintly, as backscatter does; a beam
// seen from the side or ahead of its lamp glows more. cos_psi: the
// cosine between the light's direction of travel and the ray to the
// camera.
fn phase(cos_psi: f32) -> f32 {
    let g = 0.924;
    let x = 1.0 + g * g - 2.0 * g * cos_psi;
    return (1.0 - g * g) / (12.566371 * x * sqrt(x));
}

// Pipeline constants of the water volume: WATER_BEAMS the lamps'
// in-scatter, WATER_SHADOWED with the side lamps' shadows, WATER_VEIL
// the veil's shade (structure in the daylight field); FLOOD: the flood
// lamp is there (the rig has none), so its beam is compiled in.
override WATER_BEAMS: bool = true;
override WATER_SHADOWED: bool = false;
override WATER_VEIL: bool = false;
override FLOOD: bool = false;

// WATER_HALF: which half of the slices a pass writes (0: 0–3, 1: 4–7):
// four 8-bit targets at a time is what a render pass may hold.
override WATER_HALF: u32 = 0u;

// The lamps' light scattered toward the camera at p (per metre of ray).
fn in_scatter(p: vec3<f32>, view_dir: vec3<f32>) -> vec3<f32> {
    // The side lamps sit a few centimetres from each other and from the
    // rig's centre: one distance, one phase and one attenuation for both.
    let from_rig = p - frame.rig.xyz;
    let d = length(from_rig);
    var power = frame.lamp_at[1].w * beam_profile(1u, p) + frame.lamp_at[2].w * beam_profile(2u, p);
    if (WATER_SHADOWED) {
        power *= shadow(0u, p, 1u);
    }
    var source = power * phase(dot(from_rig / max(d, 1e-4), view_dir)) * exp(-frame.attenuation.rgb * d) / max(d * d, 0.25);
    if (FLOOD) {
        let from_flood = p - frame.lamp_at[0].xyz;
        let df = length(from_flood);
        source += frame.lamp_at[0].w * beam_profile(0u, p) * phase(dot(from_flood / max(df, 1e-4), view_dir)) * exp(-frame.attenuation.rgb * df) / max(df * df, 0.25);
    }
    return lamps.scattering.rgb * source;
}

struct WaterOut {
    @location(0) a: vec4<f32>,
    @location(1) b: vec4<f32>,
    @location(2) c: vec4<f32>,
    @location(3) d: vec4<f32>,
};

// The water volume into its 3D texture, four slices at a time (each a
// target: one march per pixel, in a fragment shader, which a software
// rasteriser runs eight pixels wide). 8-bit: the beams as √(beams / 
// WATER_BEAM_SCALE), the veil's share as it is.
@fragment
fn fs_water(@builtin(position) frag: vec4<f32>) -> WaterOut {
    var out: array<vec4<f32>, 4>;
    let full = frag.xy * lamps.scattering.w;
    let dir = ray_dir(full);
    let view_dir = -dir;
    let c = frame.attenuation.g;
    let k = max(c - frame.diffuse.g * dir.y, 0.05 * c);
    var beam = vec3<f32>(0.0);
    var lit = 0.0;
    var weight = 0.0;
    var t0 = BEAM_START_M;
    let growth = pow(max(frame.light.w, WATER_NEAR_M * 1.01) / WATER_NEAR_M, 1.0 / f32(WATER_SLICES - 1u));
    var t1 = WATER_NEAR_M;
    let steps = 4u * (WATER_HALF + 1u);
    // Where the ray leaves the water (a camera under it looking up): the
    // march's points beyond it are in the air, which scatters no veil;
    // they take the daylight of the last water the ray crossed. Taken as
    // open sky instead, a point flipped from an overhang's shade to full
    // daylight as it crossed the sea level, in stair-stepped bands one
    // water texel high that crawled as the camera turned.
    let t_out = select(1e9, (frame.attenuation.w - frame.camera.y) / max(dir.y, 1e-4) - 0.05, dir.y > 0.0 && frame.camera.y < frame.attenuation.w);
    for (var step = 0u; step < steps; step = step + 1u) {
        let t = 0.5 * (t0 + t1);
        let dt = t1 - t0;
        let p = frame.camera.xyz + dir * min(t, t_out);
        if (WATER_BEAMS) {
            beam += in_scatter(p, view_dir) * exp(-frame.attenuation.rgb * t) * dt;
        }
        if (WATER_VEIL) {
            // The veil's weight over this step, and the daylight there;
            // the first step counts from the camera.
            let start = select(t0, 0.0, step == 0u);
            let w = exp(-k * start) - exp(-k * t1);
            lit += w * daylight_visibility(p);
            weight += w;
        }
        let share = select(1.0, lit / max(weight, 1e-9), WATER_VEIL);
        if (step >= 4u * WATER_HALF) {
            out[step - 4u * WATER_HALF] = vec4<f32>(sqrt(beam / WATER_BEAM_SCALE), share);
        }
        t0 = t1;
        t1 = t1 * growth;
    }
    return WaterOut(out[0], out[1], out[2], out[3]);
}

// The open water behind everything: a screen triangle at the far plane,
// the veiling light along rays that hit nothing under water; above it,
// the sky, and the water's own colour below the horizon where the sea
// surface's grid ends.
@vertex
fn vs_backdrop(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let p = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(p * 2.0 - 1.0, 1.0, 1.0);
}

// The world direction of the view ray through a pixel.
fn ray_dir(frag: vec2<f32>) -> vec3<f32> {
    let size = vec2<f32>(frame.fouling.z, frame.fouling.w);
    let ndc = vec2<f32>(frag.x / size.x * 2.0 - 1.0, 1.0 - frag.y / size.y * 2.0);
    let far = frame.inv_view_proj * vec4<f32>(ndc, 1.0, 1.0);
    return normalize(far.xyz / far.w - frame.camera.xyz);
}

@fragment
fn fs_backdrop(@builtin(position) frag: vec4<f32>) -> FragmentOut {
    var out: FragmentOut;
    out.range = vec4<f32>(0.0, 0.0, 0.0, 1.0);
    let mode = u32(frame.camera.w + 0.5);
    if (mode != 0u) {
        out.radiance = vec4<f32>(0.0, 0.0, 0.0, 0.0);
        discard;
    }
    let dir = ray_dir(frag.xy);
    if (frame.camera.y >= frame.attenuation.w) {
        if (dir.y >= 0.0) {
            out.radiance = vec4<f32>(sky(dir), 1.0);
        } else {
            // The sea far off: mostly the sky's reflection at a grazing
            // angle, over the water's colour.
            let f = 0.02 + 0.98 * pow(1.0 - clamp(-dir.y, 0.0, 1.0), 5.0);
            let body = veil_along(-1.0, 1e4);
            out.radiance = vec4<f32>(mix(body, sky(reflect(dir, vec3<f32>(0.0, 1.0, 0.0))), f), 1.0);
        }
        return out;
    }
    let w = water_at(frag.xy, 1e4);
    out.radiance = vec4<f32>(veil_along(dir.y, 1e4) * w.a + w.rgb, 1.0);
    return out;
}

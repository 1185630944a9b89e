// The sea surface: the ocean crate's Gerstner swell (the same parameters
// the physics samples), displaced per vertex from a rest grid, with the
// short wind ripples on it shaded per pixel. Seen from above: Fresnel
// reflection of the sky over the water and what lies under it (blended
// over the scene drawn so far). Seen from below: Snell's window, the sky
// and what stands above the water refracted through the moving surface
// (so the window's rim wobbles and its picture is distorted), and total
// internal reflection of the water outside it; then the medium.
// Prepended with common.wgsl.

struct Waves {
    // x: number of components (up to 4; the rest are zero), y: sea level, zw: the rest
    // grid's origin (x, z), snapped to its spacing round the camera.
    info: vec4<f32>,
    // Per component: amplitude A, wavenumber k, steepness Q, phase now
    // (φ − ω t, reduced on the CPU).
    shape: array<vec4<f32>, 4>,
    // Per component: direction of travel (x, z), unused, unused.
    direction: array<vec4<f32>, 4>,
    // x: the ripples' slope (0: a glassy sea), yzw: unused.
    ripple: vec4<f32>,
    // What stands above the water near the camera (hull, superstructure,
    // quay), as boxes seen through Snell's window: min xyz, w albedo; max
    // xyz, w unused. Unused boxes are empty (min above max).
    box_min: array<vec4<f32>, 6>,
    box_max: array<vec4<f32>, 6>,
};

@group(0) @binding(1) var<uniform> waves: Waves;

struct SurfaceOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
};

// Position and normal of the surface particle at rest position x0.
fn gerstner(x0: vec2<f32>) -> array<vec3<f32>, 2> {
    var p = vec3<f32>(x0.x, waves.info.y, x0.y);
    var dx = vec3<f32>(1.0, 0.0, 0.0);
    var dz = vec3<f32>(0.0, 0.0, 1.0);
    // A fixed trip count over all four slots (unused ones have zero
    // amplitude, so they add exactly nothing): lavapipe (Mesa 22.3) leaks
    // about 200 KB of host memory on every draw of a vertex shader whose
    // loop count comes from a uniform, which grew every renderer's memory
    // by that much a frame.
    for (var i = 0u; i < 4u; i = i + 1u) {
        let s = waves.shape[i];
        let d = waves.direction[i].xy;
        let theta = s.y * dot(d, x0) + s.w;
        let c = cos(theta);
        let sn = sin(theta);
        p += vec3<f32>(s.z * s.x * d.x * c, s.x * sn, s.z * s.x * d.y * c);
        // Derivatives of the displaced position along x0 and z0.
        dx += vec3<f32>(-s.z * s.x * d.x * d.x * s.y * sn, s.x * d.x * s.y * c, -s.z * s.x * d.y * d.x * s.y * sn);
        dz += vec3<f32>(-s.z * s.x * d.x * d.y * s.y * sn, s.x * d.y * s.y * c, -s.z * s.x * d.y * d.y * s.y * sn);
    }
    return array<vec3<f32>, 2>(p, normalize(cross(dz, dx)));
}

@vertex
fn vs_surface(@location(0) rest_local: vec2<f32>) -> SurfaceOut {
    let g = gerstner(rest_local + waves.info.zw);
    var out: SurfaceOut;
    out.world = g[0];
    out.normal = g[1];
    out.clip = frame.view_proj * vec4<f32>(g[0], 1.0);
    return out;
}

fn schlick(cos_i: f32) -> f32 {
    // Water–air, normal incidence reflectance 0.02.
    let m = 1.0 - clamp(cos_i, 0.0, 1.0);
    let m2 = m * m;
    return 0.02 + 0.98 * m2 * m2 * m;
}

// The slope of the short wind waves on the swell, a sum of five
// travelling ripples 0.3–1.7 m long in spread directions: enough to
// break the window's rim and the reflections, cheap per pixel.
fn ripple_slope(xz: vec2<f32>, t: f32) -> vec2<f32> {
    var s = vec2<f32>(0.0);
    let k = array<f32, 5>(3.7, 6.1, 9.3, 14.2, 21.0);
    let a = array<f32, 5>(0.0, 1.9, 3.3, 4.6, 5.7);
    for (var i = 0u; i < 5u; i = i + 1u) {
        let d = vec2<f32>(cos(a[i]), sin(a[i]));
        // Deep-water dispersion, ω = √(g k).
        let w = sqrt(9.81 * k[i]);
        s += d * cos(k[i] * dot(d, xz) - w * t) / (1.0 + 0.35 * f32(i));
    }
    return s * waves.ripple.x * 0.33;
}

// Where the ray from p along dir (pointing up) meets a box standing
// above the water: its albedo, or −1.
fn hits_box(p: vec3<f32>, dir: vec3<f32>) -> f32 {
    var albedo = -1.0;
    var nearest = 1e9;
    let inv = 1.0 / select(dir, vec3<f32>(1e-6), abs(dir) < vec3<f32>(1e-6));
    for (var i = 0u; i < 6u; i = i + 1u) {
        let lo = waves.box_min[i];
        let hi = waves.box_max[i];
        let t0 = (lo.xyz - p) * inv;
        let t1 = (hi.xyz - p) * inv;
        let near = max(max(min(t0.x, t1.x), min(t0.y, t1.y)), min(t0.z, t1.z));
        let far = min(min(max(t0.x, t1.x), max(t0.y, t1.y)), max(t0.z, t1.z));
        if (far >= max(near, 0.0) && near < nearest && all(lo.xyz <= hi.xyz)) {
            nearest = near;
            albedo = lo.w;
        }
    }
    return albedo;
}

@fragment
fn fs_surface(v: SurfaceOut) -> FragmentOut {
    var out: FragmentOut;
    let to_camera = frame.camera.xyz - v.world;
    let range = length(to_camera);
    let view = to_camera / max(range, 1e-4);
    let slope = ripple_slope(v.world.xz, frame.sun.w);
    let n = normalize(normalize(v.normal) - vec3<f32>(slope.x, 0.0, slope.y));
    out.range = vec4<f32>(range, 0.0, 0.0, 1.0);
    let mode = u32(frame.camera.w + 0.5);
    if (mode == 1u) {
        out.radiance = vec4<f32>(0.0, 0.0, 0.0, 1.0);
        return out;
    }
    if (frame.camera.y >= frame.attenuation.w) {
        // From above: the sky's reflection, and the water and what lies
        // in it (drawn already) through the rest; blended as
        // src + dst × (1 − F).
        let up = select(n, -n, dot(view, n) < 0.0);
        let f = schlick(dot(view, up));
        let refl = reflect(-view, up);
        let s = sky(vec3<f32>(refl.x, abs(refl.y), refl.z));
        out.radiance = vec4<f32>(f * s, f);
        return out;
    }
    // From below. The ray from the camera meets the surface going up; it
    // refracts into the air inside Snell's window (critical angle 48.6°
    // for n = 1.333) and is totally reflected outside it.
    let d = -view;
    let down_n = select(-n, n, dot(d, n) < 0.0);
    let air = refract(d, down_n, 1.333);
    // The water's own light, looking down from just below the surface.
    let body = veil_along(-1.0, 1e4) * exp(frame.diffuse.rgb * max(frame.attenuation.w - frame.camera.y, 0.0));
    var lit = body;
    if (dot(air, air) > 0.0) {
        // Schlick's approximation takes the angle on the thinner side,
        // the air's, when light crosses from the denser (Schlick 1994;
        // with the water's angle the reflectance stays near 0.02 up to
        // the critical angle and the window's rim cut off hard, in
        // pixel steps): the reflectance rises to 1 as the ray nears the
        // critical angle, so the rim fades into the total reflection.
        let cos_t = clamp(dot(air, -down_n), 0.0, 1.0);
        let f = schlick(cos_t);
        var seen = sky(air);
        let box = hits_box(v.world, air);
        if (box >= 0.0) {
            // Structure above the water seen through the window: dark
            // against the sky, lit by it.
            seen = vec3<f32>(box) * frame.veil.w * 0.45;
        }
        // Transmission through the surface into the water (1 − F), and
        // the n² of radiance entering a denser medium folded into the sky.
        lit = (1.0 - f) * seen + f * body;
    }
    let w = water_at(v.clip.xy, range);
    let c = lit * exp(-frame.attenuation.rgb * range) + veil_along(-view.y, range) * w.a + w.rgb;
    out.radiance = vec4<f32>(c, 1.0);
    return out;
}

// What the scene's surfaces are made of, procedurally, at the detail an
// inspection camera sees from 0.5 to 5 m: painted hull plating with its
// seams, weld beads, frames, wear and rust; bronze and zinc fittings; a
// harbour seabed of mud and sand; concrete; and the fouling that grows on
// the hull (NSTM Ch. 081 as the anchors file groups it). Each returns a
// `Surface` the scene pass lights. Patterns fade out where a pixel covers
// more than their period (footprint `fp`, m per pixel) rather than alias.
// Prepended to scene.wgsl after common.wgsl.

struct Surface {
    albedo: vec3<f32>,
    normal: vec3<f32>,
    roughness: f32,
    // Scale of the specular lobe (0: none, the calibration black).
    specular: f32,
    // Light of its own (the vehicle's lamp faces), relative radiance.
    emission: vec3<f32>,
    // Ambient occlusion of crevices and shells, 0..1 (1: open).
    occlusion: f32,
};

// A chart on the surface for laying patterns: uv in metres, with the world
// directions of u and v. On steep faces u runs horizontally along the
// structure (x, or z on faces across it) and v up; on flat faces u, v are
// world x and z.
struct Chart {
    uv: vec2<f32>,
    t: vec3<f32>,
    b: vec3<f32>,
};

fn chart(world: vec3<f32>, n: vec3<f32>) -> Chart {
    var c: Chart;
    let a = abs(n);
    if (a.y > 0.75) {
        c.uv = world.xz;
        c.t = vec3<f32>(1.0, 0.0, 0.0);
        c.b = vec3<f32>(0.0, 0.0, 1.0);
    } else if (a.x > a.z) {
        c.uv = vec2<f32>(world.z, world.y);
        c.t = vec3<f32>(0.0, 0.0, 1.0);
        c.b = vec3<f32>(0.0, 1.0, 0.0);
    } else {
        c.uv = vec2<f32>(world.x, world.y);
        c.t = vec3<f32>(1.0, 0.0, 0.0);
        c.b = vec3<f32>(0.0, 1.0, 0.0);
    }
    return c;
}

// The normal tilted by a height field's slope (du, dv: dh/du, dh/dv).
fn tilt(n: vec3<f32>, c: Chart, slope: vec2<f32>) -> vec3<f32> {
    let t = normalize(c.t - n * dot(c.t, n));
    let b = normalize(c.b - n * dot(c.b, n));
    return normalize(n - t * slope.x - b * slope.y);
}

// How much of a pattern of period `period_m` a pixel of footprint `fp`
// can show: 1 while a period spans 3 pixels or more, 0 below one (the
// footprint is the pixel's side on the surface, and a pixel grid still
// carries a period of two pixels: Nyquist).
fn detail(period_m: f32, fp: f32) -> f32 {
    return smoothstep(1.0, 3.0, period_m / max(fp, 1e-5));
}

// The same for value noise sampled at `cells_per_m`: its features are a
// cell across and its shortest period two cells (the lattice's own
// Nyquist limit), so it is a pattern of period 2 / cells_per_m. (Passing
// the cell as the period faded the paint's grain and the slime's flecks
// out at 3 m, where a pixel still carries them.)
fn noise_detail(cells_per_m: f32, fp: f32) -> f32 {
    return detail(2.0 / cells_per_m, fp);
}

// fbm2, or without FINE_DETAIL its first two octaves (the third, a
// quarter of the first's period, re-weighted onto the second).
fn fbm2_q(p: vec2<f32>) -> f32 {
    if (FINE_DETAIL) { return fbm2(p); }
    let q = mat2x2<f32>(0.8, 0.6, -0.6, 0.8) * p * 2.13 + 17.1;
    return 0.55 * noise2(p) + 0.45 * noise2(q);
}

// A noise2 that is a fine pattern's: its mean, 0.5, without FINE_DETAIL.
fn fine_noise2(p: vec2<f32>) -> f32 {
    if (FINE_DETAIL) { return noise2(p); }
    return 0.5;
}

// ---------------------------------------------------------------------
// Hull plating.

// Plate layout of a small steel hull (tugs and workboats: plates about
// 6 m long in strakes about 1.8 m wide, frames at 0.6 m; Lloyd's rules
// for small craft give frame spacings of 0.5–0.6 m). On the sides the
// strakes run along the hull and the butts are staggered by half a plate
// between strakes; on the bottom the strakes run along x too.
const STRAKE_M: f32 = 1.8;
const PLATE_M: f32 = 6.0;
const FRAME_M: f32 = 0.6;
// A fillet weld bead about 2.5 cm wide standing 3 mm proud.
const BEAD_M: f32 = 0.025;

struct Seams {
    // Distance to the nearest strake seam and butt, m.
    seam: f32,
    butt: f32,
    // Signed offsets (for the bead's slope).
    seam_off: f32,
    butt_off: f32,
    // Distance below the seam above, m (rust runs down from it).
    below_seam: f32,
    // A random number per plate.
    plate: f32,
};

fn seams(c: Chart) -> Seams {
    var s: Seams;
    let sv = c.uv.y / STRAKE_M;
    let row = floor(sv);
    let su = c.uv.x / PLATE_M + 0.5 * (row - 2.0 * floor(row * 0.5));
    let fv = fract(sv) - 0.5;
    let fu = fract(su) - 0.5;
    s.seam_off = (0.5 - abs(fv)) * STRAKE_M * sign(-fv);
    s.butt_off = (0.5 - abs(fu)) * PLATE_M * sign(-fu);
    s.seam = abs(s.seam_off);
    s.butt = abs(s.butt_off);
    s.below_seam = (1.0 - fract(sv)) * STRAKE_M;
    s.plate = hash2(vec2<f32>(floor(su), row));
    return s;
}

// A weld seam's niche weight: fouling seeks the bead's edges.
fn seam_niche(s: Seams) -> f32 {
    let d = min(s.seam, s.butt);
    return 0.6 * exp(-(d * d) / (0.08 * 0.08));
}

// The bead's slope across it at signed offset `o` (a cos² profile).
fn bead_slope(o: f32) -> f32 {
    if (abs(o) > 0.5 * BEAD_M) { return 0.0; }
    return -0.003 * PI / BEAD_M * sin(2.0 * PI * o / BEAD_M) * 8.0;
}

// The paint at height `h` above the sea on a face turned `n`, in its
// `tone`: the zone's colour and roughness.
struct Paint {
    albedo: vec3<f32>,
    roughness: f32,
};

fn paint(h: f32, n: vec3<f32>, c: Chart, tone: f32) -> Paint {
    var p: Paint;
    if (h > 0.0 && n.y > 0.6) {
        // The deck: green-grey deck paint.
        p.albedo = vec3<f32>(0.15, 0.18, 0.14) * tone;
        p.roughness = 0.8;
    } else if (h > 0.3) {
        // Topsides: black enamel, glossier than the antifouling.
        p.albedo = vec3<f32>(0.035, 0.036, 0.04) * tone;
        p.roughness = 0.42;
    } else if (h > -0.45) {
        // The boot-top: a black band through the waterline.
        p.albedo = vec3<f32>(0.045, 0.045, 0.045) * tone;
        p.roughness = 0.55;
    } else {
        // Antifouling: a chalky brick red, leached paler in patches.
        let leach = smoothstep(0.5, 0.85, fbm2_q(c.uv * 0.55 + 5.0));
        p.albedo = mix(vec3<f32>(0.40, 0.085, 0.06), vec3<f32>(0.43, 0.15, 0.11), leach) * tone;
        p.roughness = 0.82;
    }
    return p;
}

fn hull_plating(world: vec3<f32>, n: vec3<f32>, c: Chart, niche: f32, fp: f32) -> Surface {
    var out: Surface;
    out.emission = vec3<f32>(0.0);
    out.specular = 1.0;
    out.occlusion = 1.0;
    let h = world.y - frame.attenuation.w;
    let s = seams(c);
    // Relief: the weld beads, and the plating dished between frames
    // ("hungry horse", a few millimetres over each frame space), which
    // the lamps pick out at a grazing angle.
    var slope = vec2<f32>(0.0);
    let beads = detail(BEAD_M, fp);
    slope.y += bead_slope(s.seam_off) * beads;
    slope.x += bead_slope(s.butt_off) * beads;
    let fx = world.x / FRAME_M;
    slope.x += 0.035 * sin(2.0 * PI * fx) * detail(FRAME_M, fp) * select(1.0, 0.4, abs(n.y) > 0.75);
    // The paint's own orange peel and the slight waviness of the plates.
    let peel = noise_detail(31.0, fp);
    slope += (vec2<f32>(fine_noise2(c.uv * 31.0), fine_noise2(c.uv * 31.0 + 9.1)) - 0.5) * 0.12 * peel;
    let bead = max(1.0 - smoothstep(0.3 * BEAD_M, 0.6 * BEAD_M, s.seam), 1.0 - smoothstep(0.3 * BEAD_M, 0.6 * BEAD_M, s.butt));

    // The paint: a gentle mottle, plate-to-plate tone (each plate was
    // painted and touched up on its own), the brush's and the runs'
    // streaks, and a fine speckle, faded with the footprint.
    let mottle = fbm2_q(c.uv * vec2<f32>(0.9, 1.4)) - 0.5;
    let runs = (fine_noise2(vec2<f32>(c.uv.x * 26.0, c.uv.y * 0.9)) - 0.5) * noise_detail(26.0, fp);
    let grain = (fine_noise2(c.uv * 95.0) - 0.5) * noise_detail(95.0, fp) + (fine_noise2(c.uv * 23.0 + 3.3) - 0.5) * noise_detail(23.0, fp);
    let tone = 1.0 + 0.35 * mottle + 0.12 * (s.plate - 0.5) + 0.12 * runs + 0.35 * grain;
    let zone = paint(h, n, c, tone);
    var albedo = zone.albedo;
    let rough = zone.roughness;
    // Weld beads: rougher, darker and touched with rust.
    albedo = mix(albedo, albedo * 0.6 + vec3<f32>(0.035, 0.014, 0.004), bead * beads);
    // Wear: scraped to the grey primer, and through it to rusting steel,
    // in short horizontal scrapes where the fenders and the quay rub near
    // the waterline, and at edges and fittings (the niche weight marks
    // them); nowhere else.
    let rub = smoothstep(1.3, 0.3, abs(h + 0.2)) * select(1.0, 0.0, n.y > 0.6);
    let exposed = clamp(rub + 0.8 * niche, 0.0, 1.0);
    let scrape = noise2(c.uv * vec2<f32>(2.2, 16.0)) * 0.7 + fine_noise2(c.uv * vec2<f32>(9.0, 40.0)) * 0.3;
    let wear = smoothstep(0.74, 0.8, scrape) * exposed;
    let bare = smoothstep(0.8, 0.86, scrape) * exposed;
    albedo = mix(albedo, vec3<f32>(0.3, 0.3, 0.28), wear);
    albedo = mix(albedo, vec3<f32>(0.25, 0.11, 0.045), bare);
    // Rust streaks running down from the seams, the butts and the
    // fittings: long thin runs, fading over half a metre.
    let streaks = fine_noise2(vec2<f32>(c.uv.x * 40.0, c.uv.y * 1.1)) * noise2(vec2<f32>(c.uv.x * 9.0, c.uv.y * 0.6 + 4.0));
    let source = exp(-s.below_seam / 0.4) * 0.8 + exp(-s.butt / 0.04) * 0.6 + niche * 0.6;
    let rust = smoothstep(0.28, 0.55, streaks) * clamp(source, 0.0, 1.0) * select(1.0, 0.0, n.y > 0.6) * noise_detail(40.0, fp);
    albedo = mix(albedo, vec3<f32>(0.3, 0.12, 0.045), 0.75 * rust);
    out.albedo = albedo;
    out.normal = tilt(n, c, slope);
    out.roughness = mix(rough, 0.9, max(bead * beads, rust));
    return out;
}

// ---------------------------------------------------------------------
// Fittings: bronze propellers, zinc anodes, painted gratings and grilles.

fn fitting(material: u32, world: vec3<f32>, n: vec3<f32>, c: Chart, fp: f32) -> Surface {
    var out: Surface;
    out.emission = vec3<f32>(0.0);
    out.specular = 1.0;
    out.occlusion = 1.0;
    out.normal = n;
    let grain = (noise2(c.uv * 60.0) - 0.5) * noise_detail(60.0, fp);
    let mottle = fbm2_q(c.uv * 3.0) - 0.5;
    if (material == 9u) {
        // Nickel-aluminium bronze, tarnished to brown with brighter
        // polished edges where the water wears it.
        out.albedo = vec3<f32>(0.45, 0.32, 0.18) * (0.85 + 0.5 * mottle + 0.5 * grain);
        out.roughness = 0.35 + 0.2 * mottle;
    } else if (material == 10u) {
        // A zinc anode: pale grey, pitted as it wastes away.
        let pits = smoothstep(0.65, 0.8, noise2(c.uv * 45.0)) * noise_detail(45.0, fp);
        out.albedo = vec3<f32>(0.5, 0.5, 0.48) * (0.9 + 0.4 * mottle + 0.5 * grain) * (1.0 - 0.5 * pits);
        out.roughness = 0.7;
        out.normal = tilt(n, c, (vec2<f32>(noise2(c.uv * 45.0 + 2.0), noise2(c.uv * 45.0 + 7.0)) - 0.5) * 0.6 * pits);
    } else {
        // Gratings, grilles, transducers: painted like the antifouling.
        out.albedo = vec3<f32>(0.34, 0.08, 0.06) * (0.85 + 0.5 * mottle + 0.6 * grain);
        out.roughness = 0.75;
    }
    return out;
}

// ---------------------------------------------------------------------
// Fouling.

// The growth field in [0, 1] whose excess over the Level of Fouling's
// threshold is macrofouling cover: patchy noise, pulled up in niches (the
// mesh's niche weight and the weld seams), toward the keel (hard growth),
// and in the lit band a metre or two under the waterline, where weed
// grows thickest (anchors file, NSTM Ch. 081).
fn growth(world: vec3<f32>, niche: f32, depth: f32) -> f32 {
    let n = 0.6 * noise(world * 1.7) + 0.4 * noise(world * 5.3);
    let below = clamp(depth / 6.0, 0.0, 1.0);
    let band = smoothstep(0.05, 0.4, depth) * smoothstep(2.4, 0.9, depth);
    return clamp(n + 0.35 * niche + 0.15 * below + 0.07 * band - 0.2, 0.0, 1.0);
}

// Slime (LoF 1 and up): a translucent biofilm, olive to brown, thicker in
// patches and in runs down the plating; the paint shows through it.
fn slime(s: Surface, world: vec3<f32>, c: Chart, lof: f32, fp: f32) -> Surface {
    var out = s;
    let film = fbm2_q(c.uv * vec2<f32>(0.9, 0.6) + 11.0);
    let runs = noise2(vec2<f32>(c.uv.x * 9.0, c.uv.y * 0.8)) * noise_detail(9.0, fp);
    // A biofilm is not a smooth coat: diatom colonies and trapped silt
    // fleck it at the centimetre scale, which is what tells slime from
    // paint at a few metres.
    // Three rotated octaves (fbm2) so no grid shows, the finest faded
    // with the footprint.
    let fleck = (fbm2_q(c.uv * 34.0 + 5.0) - 0.5) * noise_detail(34.0, fp);
    let amount = clamp((0.3 + 0.12 * min(lof, 4.0)) * (0.55 + 0.9 * film + 0.3 * runs), 0.0, 0.85) * (1.0 + 0.3 * fleck);
    let tone = mix(vec3<f32>(0.13, 0.14, 0.06), vec3<f32>(0.2, 0.15, 0.07), noise2(c.uv * 0.5 + 3.0)) * (1.0 + 0.9 * fleck);
    out.albedo = mix(s.albedo, tone, amount);
    // A wet film is smoother than the paint it covers.
    out.roughness = mix(s.roughness, 0.45, amount);
    return out;
}

// Filamentous weed (green turning brown with depth): tufts 10–30 cm
// long hanging down the plating, widest a third of the way down, each of
// fibres a few millimetres thick that show as strands close to, swaying;
// between the tufts the dark, matted short turf.
fn weed(s: Surface, c: Chart, n: vec3<f32>, depth: f32, fp: f32) -> Surface {
    var out = s;
    let fresh = mix(vec3<f32>(0.12, 0.24, 0.05), vec3<f32>(0.2, 0.17, 0.06), clamp(depth / 3.0, 0.0, 1.0));
    let turf = mix(s.albedo, fresh * 0.35, 0.8);
    let t = normalize(c.t - n * dot(c.t, n));
    // Three fibres across a tuft 3–5 cm wide: a period of about 1.2 cm.
    let fibres_seen = detail(0.012, fp);
    var cover = 0.0;
    var across = 0.0;
    var shade = 1.0;
    var tip = 0.0;
    for (var layer = 0u; layer < 2u; layer = layer + 1u) {
        let width = select(0.055, 0.04, layer == 1u);
        let cu = c.uv.x / width + 0.5 * f32(layer);
        let col = floor(cu);
        let r = hash22(vec2<f32>(col, 11.3 + 5.0 * f32(layer)));
        let len = 0.1 + 0.2 * r.x;
        let sv = c.uv.y / len + r.y;
        let along = 1.0 - fract(sv);
        let r2 = hash22(vec2<f32>(col + 0.5, floor(sv) + 7.0 * f32(layer)));
        let sway = (r2.y - 0.5) * 0.9 * along * along + (r2.x - 0.5) * 0.2;
        let x = fract(cu) - 0.5 - sway;
        let half = 0.42 * sin(PI * min(along * 1.25 + 0.06, 1.0)) + 0.05;
        let rim = 1.0 - smoothstep(0.7 * half, half, abs(x));
        let fibres = 0.55 + 0.45 * cos((x / half * 3.0 + r2.x * 2.0) * PI + along * 3.0);
        let on = rim * mix(1.0, fibres, fibres_seen) * step(0.22, r2.x);
        if (on > cover) {
            cover = on;
            across = clamp(x / half, -1.0, 1.0);
            shade = 0.75 + 0.5 * r2.y;
            tip = along;
        }
    }
    let far = detail(0.04, fp);
    let amount = mix(0.65, cover, far);
    // A tuft bulges out of the plating, rounded across; its tips are
    // younger and lighter.
    let bulge = normalize(n * sqrt(max(1.0 - across * across, 0.0)) + t * across * 0.8);
    let colour = fresh * mix(1.0, shade, far) * (0.8 + 0.45 * tip);
    out.albedo = mix(turf, colour, amount);
    out.normal = normalize(mix(n, bulge, amount * far));
    out.roughness = 0.55;
    out.occlusion = mix(0.5, 1.0, amount);
    return out;
}

// Acorn barnacles: conical shells 1.5–4 cm across on a jittered grid,
// with ridged walls, a dark aperture, a contact shadow round the base and
// the shadow of the daylight from above falling below each.
fn barnacles(s: Surface, c: Chart, n: vec3<f32>, density: f32, fp: f32) -> Surface {
    var out = s;
    let scale = 26.0;
    let p = c.uv * scale;
    let i = floor(p);
    var best = 9.0;
    var centre = vec2<f32>(0.0);
    var radius = 0.0;
    for (var y = -1; y <= 1; y = y + 1) {
        for (var x = -1; x <= 1; x = x + 1) {
            let cell = i + vec2<f32>(f32(x), f32(y));
            let r = hash22(cell + 0.5);
            let here = cell + 0.2 + 0.6 * r;
            // Clustered: denser where a coarser field says so; a spread of
            // ages (sizes).
            let crowd = density * (0.4 + 1.2 * noise2(cell * 0.23));
            let size = select(0.0, 0.14 + 0.34 * r.x * r.x + 0.06, hash2(cell + 9.3) < crowd);
            let d = distance(p, here) - size;
            if (d < best) {
                best = d;
                centre = here;
                radius = size;
            }
        }
    }
    if (radius <= 0.0) { return out; }
    let offset = p - centre;
    let d = length(offset);
    let rho = d / radius;
    let seen = detail(0.03, fp);
    if (rho < 1.0) {
        // The shell: a steep cone to the rim of the aperture.
        let radial = offset / max(d, 1e-4);
        let ridges = 0.8 + 0.2 * cos(12.0 * atan2(offset.y, offset.x));
        if (rho < 0.32) {
            out.albedo = mix(vec3<f32>(0.05, 0.05, 0.045), vec3<f32>(0.25, 0.23, 0.2), smoothstep(0.04, 0.0, abs(offset.x) / radius) * 0.5);
            out.occlusion = 0.4;
        } else {
            // White calcareous wall plates (calcite and aragonite reflect
            // over 0.8; a live shell's film creams them), the grooves
            // between their ribs shaded, each shell its own age's tone.
            out.albedo = vec3<f32>(0.8, 0.78, 0.7) * ridges * (0.85 + 0.3 * hash2(centre));
            out.occlusion = mix(0.7, 1.0, rho);
        }
        out.normal = tilt(n, c, -radial * 1.3 * seen);
        out.roughness = 0.7;
    } else {
        // Round the base: the contact shadow, and the daylight's shadow
        // falling below (lower v) the shell.
        let contact = smoothstep(radius * 1.5, radius, d);
        let below = distance(p, centre - vec2<f32>(0.0, 0.55 * radius));
        let fallen = (1.0 - smoothstep(radius * 0.8, radius * 1.3, below)) * step(0.0, -offset.y);
        out.occlusion = s.occlusion * (1.0 - 0.5 * contact * seen) * (1.0 - 0.45 * fallen * seen);
    }
    return out;
}

// LoF 5's composite growth: clumps of blue mussels over the hard growth,
// glossy blue-black shells about 5 cm long lying every way, with pale
// tunicates among them.
fn mussels(s: Surface, world: vec3<f32>, c: Chart, n: vec3<f32>, cover: f32, fp: f32) -> Surface {
    var out = s;
    let clump = smoothstep(0.5, 0.62, noise(world * 2.6) + 0.3 * cover);
    if (clump <= 0.0) { return out; }
    let scale = 17.0;
    let p = c.uv * scale;
    let i = floor(p);
    var best = 9.0;
    var shell = vec2<f32>(0.0);
    var axis = vec2<f32>(1.0, 0.0);
    for (var y = -1; y <= 1; y = y + 1) {
        for (var x = -1; x <= 1; x = x + 1) {
            let cell = i + vec2<f32>(f32(x), f32(y));
            let r = hash22(cell + 3.1);
            let here = cell + 0.25 + 0.5 * r;
            let a = 6.2832 * hash2(cell + 1.7);
            let dir = vec2<f32>(cos(a), sin(a));
            let o = p - here;
            let e = vec2<f32>(dot(o, dir) / 0.62, dot(o, vec2<f32>(-dir.y, dir.x)) / 0.3);
            let d = length(e);
            if (d < best) {
                best = d;
                shell = e;
                axis = dir;
            }
        }
    }
    let seen = detail(0.06, fp);
    let inside = (1.0 - smoothstep(0.85, 1.0, best)) * clump;
    let dome = sqrt(max(1.0 - best * best, 0.0));
    let lines = 0.85 + 0.15 * cos(best * 22.0);
    let blue = vec3<f32>(0.035, 0.04, 0.065) * lines + vec3<f32>(0.05, 0.04, 0.02) * smoothstep(0.7, 1.0, best);
    let tunicate = smoothstep(0.78, 0.86, noise(world * 7.7));
    out.albedo = mix(mix(s.albedo * 0.5, blue, inside), vec3<f32>(0.7, 0.62, 0.5), tunicate * clump);
    let side = vec2<f32>(shell.x * axis.x - shell.y * axis.y, shell.x * axis.y + shell.y * axis.x);
    out.normal = normalize(mix(s.normal, tilt(n, c, -side * 1.2 * (1.0 - dome)), inside * seen));
    out.roughness = mix(s.roughness, 0.28, inside);
    out.occlusion = mix(s.occlusion, mix(0.5, 1.0, dome), inside * seen);
    return out;
}

// The fouled hull: slime over everything wet at LoF ≥ 1; where the growth
// field passes the threshold, macrofouling of the kind the depth and the
// level call for, blended in over a soft, ragged edge rather than cut.
fn foul(s0: Surface, world: vec3<f32>, n: vec3<f32>, c: Chart, niche: f32, fp: f32) -> Surface {
    let depth = frame.attenuation.w - world.y;
    let lof = frame.fouling.y;
    var s = slime(s0, world, c, lof, fp);
    if (FOULING < 2u) { return s; }
    let th = frame.fouling.x;
    let g = growth(world, niche, depth);
    // Ragged edges at two scales, blended over a few centimetres.
    let ragged = (noise2(c.uv * 9.0) - 0.5) * 0.08 + (fine_noise2(c.uv * 37.0) - 0.5) * 0.05;
    let cover = smoothstep(th - 0.05, th + 0.05, g + ragged);
    if (cover <= 0.0) { return s; }
    var m = s;
    // LoF 2 is weed and grass throughout; from LoF 3 weed in the lit band
    // under the waterline and barnacles below it and in the niches.
    let weedy = select(smoothstep(2.8, 0.9, depth + 1.2 * niche), 1.0, FOULING == 2u);
    if (weedy > 0.0) {
        m = weed(s, c, n, depth, fp);
    }
    if (FOULING >= 3u) {
        // Barnacles settle gregariously (their larvae seek their own
        // kind): crowded inside a patch, shell to shell at its heart.
        let density = 0.7 + 0.5 * clamp((g - th) * 4.0, 0.0, 1.0);
        let hard = barnacles(s, c, n, density, fp);
        m.albedo = mix(hard.albedo, m.albedo, weedy);
        m.normal = normalize(mix(hard.normal, m.normal, weedy));
        m.roughness = mix(hard.roughness, m.roughness, weedy);
        m.occlusion = mix(hard.occlusion, m.occlusion, weedy);
        if (FOULING >= 4u) {
            m = mussels(m, world, c, n, g - th, fp);
        }
    }
    var out = s;
    out.albedo = mix(s.albedo, m.albedo, cover);
    out.normal = normalize(mix(s.normal, m.normal, cover));
    out.roughness = mix(s.roughness, m.roughness, cover);
    out.occlusion = mix(s.occlusion, m.occlusion, cover);
    return out;
}

// ---------------------------------------------------------------------
// The seabed of a dredged harbour berth: grey-brown mud grading into
// sand, the sand rippled by the current and the propellers' wash (ripples
// about 11 cm apart), scattered stones and shell, worm casts and
// burrows in the mud, darker patches of organic film.

fn seabed(world: vec3<f32>, n: vec3<f32>, fp: f32) -> Surface {
    var out: Surface;
    out.emission = vec3<f32>(0.0);
    out.specular = 1.0;
    out.occlusion = 1.0;
    let uv = world.xz;
    let c = Chart(uv, vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(0.0, 0.0, 1.0));
    let sandy = smoothstep(0.38, 0.62, fbm2_q(uv * 0.09 + 2.0));
    let mud = vec3<f32>(0.2, 0.185, 0.15);
    let sand = vec3<f32>(0.42, 0.38, 0.29);
    let patches = fbm2_q(uv * 0.6) - 0.5;
    var albedo = mix(mud, sand, sandy) * (1.0 + 0.5 * patches + 0.35 * (noise2(uv * 14.0) - 0.5) * noise_detail(14.0, fp));
    // Organic film in the mud's hollows.
    albedo = mix(albedo, vec3<f32>(0.1, 0.11, 0.07), 0.5 * smoothstep(0.6, 0.8, fbm2_q(uv * 0.35 + 7.0)) * (1.0 - sandy));
    var slope = vec2<f32>(0.0);
    // Ripples: crests across the flow, bent by the flow's eddies, and not
    // a grating: each crest wanders by up to half a wavelength over a few
    // tens of centimetres, crests fork where the pattern slips by half a
    // wavelength along them (a defect every half metre or so: the
    // Y-junctions of a real ripple field), crests run out and start again
    // a few wavelengths along, and the ripples' height varies from patch
    // to patch (perfect crests under a low lamp read as corduroy). A
    // current ripple is about a sixth as high as it is long (Soulsby
    // 1997, §8.2), its lee steeper than its stoss side: slopes up to
    // about 0.6.
    let bend = 1.6 * noise2(uv * 0.45);
    let dir = vec2<f32>(cos(0.6 + 0.5 * bend), sin(0.6 + 0.5 * bend));
    let along = vec2<f32>(dot(uv, vec2<f32>(-dir.y, dir.x)), dot(uv, dir));
    let wander = 0.8 * noise2(uv * 4.1 + 4.7);
    let slip = 0.5 * smoothstep(0.42, 0.58, noise2(along * vec2<f32>(4.5, 2.5) + 21.0));
    let phase = 2.0 * PI * (along.y / 0.11 + bend + wander + slip);
    let crest = mix(0.12, 1.0, smoothstep(0.3, 0.65, noise2(along * vec2<f32>(5.0, 6.0) + 13.0)));
    // A periodic pattern aliases into rings in the distance where noise
    // only blurs: each term fades out from 12 to 4 px a wavelength, the
    // harmonic that steepens the lee (half the wavelength) first.
    let height = sandy * crest * mix(0.3, 1.0, smoothstep(0.25, 0.75, noise2(uv * 1.1 + 9.0)));
    let h1 = detail(0.0275, fp) * height;
    let h2 = detail(0.01375, fp) * height;
    let ripple = cos(phase) * h1 + 0.3 * cos(2.0 * phase) * h2;
    slope += dir * (sin(phase) * h1 + 0.6 * sin(2.0 * phase) * h2) * 0.45;
    albedo *= 1.0 + 0.08 * ripple;
    // Stones and shell on a 20 cm grid.
    let p = uv * 5.0;
    let cell = floor(p);
    let r = hash22(cell);
    let centre = cell + 0.2 + 0.6 * r;
    let size = (0.05 + 0.2 * hash2(cell + 4.0)) * step(0.72, hash2(cell + 8.0));
    let d = distance(p, centre);
    if (d < size) {
        let o = (p - centre) / size;
        let shelly = step(0.55, r.y);
        albedo = mix(vec3<f32>(0.13, 0.12, 0.1) * (0.7 + 0.6 * r.x), vec3<f32>(0.6, 0.57, 0.5), shelly);
        slope = o * 1.5 * detail(0.04, fp);
        out.occlusion = 1.0;
    } else if (d < size * 1.5) {
        out.occlusion = mix(0.6, 1.0, (d - size) / (0.5 * size + 1e-4));
    }
    // Burrows and casts in the mud, on an 8 cm grid.
    let q = uv * 12.0;
    let qc = floor(q);
    let hole = distance(q, qc + 0.3 + 0.4 * hash22(qc + 2.0)) * step(0.8, hash2(qc + 5.0));
    let burrow = (1.0 - smoothstep(0.06, 0.12, hole)) * step(1e-4, hole) * (1.0 - sandy) * detail(0.03, fp);
    albedo *= 1.0 - 0.7 * burrow;
    out.albedo = albedo;
    out.normal = tilt(n, c, slope);
    out.roughness = 0.95;
    return out;
}

// ---------------------------------------------------------------------
// Concrete of the quay wall, the pier and its piles: grey with aggregate
// showing, formwork joints every 1.2 m up and 2.4 m along, rust and
// lime stains run down from them, and a band of green-black algae and
// weed through the tidal range with barnacles in it.

// The concrete's weathering over its albedo `a` at height `h` above the
// sea: stains run down from the joints; through the tidal band and the
// wet wall below it an algae film, weed and barnacles (`crust`, their
// share), thinning with depth.
struct Weathered {
    albedo: vec3<f32>,
    crust: f32,
};

fn weathered_concrete(a: vec3<f32>, c: Chart, h: f32) -> Weathered {
    var w: Weathered;
    let stain = smoothstep(0.5, 0.8, noise2(vec2<f32>(c.uv.x * 14.0, c.uv.y * 0.6))) * exp(-abs(fract(c.uv.y / 1.2) * 1.2) / 0.8);
    w.albedo = mix(a, vec3<f32>(0.3, 0.22, 0.15), 0.5 * stain);
    let wet = smoothstep(0.6, 0.0, h);
    let algae = wet * smoothstep(-4.0, -0.5, h) * (0.55 + 0.45 * fbm2_q(c.uv * vec2<f32>(1.5, 3.0)));
    w.albedo = mix(w.albedo, mix(vec3<f32>(0.06, 0.08, 0.04), vec3<f32>(0.14, 0.14, 0.06), noise2(c.uv * 2.0)), algae);
    w.crust = smoothstep(0.55, 0.7, noise2(c.uv * 9.0)) * wet * smoothstep(-2.5, -0.3, h) * (1.0 - step(0.2, h));
    return w;
}

fn concrete(world: vec3<f32>, n: vec3<f32>, c: Chart, fp: f32) -> Surface {
    var out: Surface;
    out.emission = vec3<f32>(0.0);
    out.specular = 1.0;
    out.occlusion = 1.0;
    let h = world.y - frame.attenuation.w;
    let aggregate = (noise2(c.uv * 70.0) - 0.5) * noise_detail(70.0, fp) + (noise2(c.uv * 18.0 + 5.0) - 0.5) * noise_detail(18.0, fp);
    let mottle = fbm2_q(c.uv * 0.8) - 0.5;
    var albedo = vec3<f32>(0.42, 0.41, 0.38) * (1.0 + 0.5 * mottle + 0.6 * aggregate);
    // Formwork joints: a shallow groove, a little darker.
    let jv = (fract(c.uv.y / 1.2 + 0.5) - 0.5) * 1.2;
    let ju = (fract(c.uv.x / 2.4 + 0.5) - 0.5) * 2.4;
    let joint = max(1.0 - smoothstep(0.006, 0.014, abs(jv)), 1.0 - smoothstep(0.006, 0.014, abs(ju))) * detail(0.02, fp);
    var slope = vec2<f32>(0.0);
    slope.y += select(0.0, sign(jv) * 0.8, abs(jv) < 0.014) * detail(0.02, fp);
    slope.x += select(0.0, sign(ju) * 0.8, abs(ju) < 0.014) * detail(0.02, fp);
    albedo *= 1.0 - 0.35 * joint;
    let w = weathered_concrete(albedo, c, h);
    let crust = w.crust;
    var s: Surface;
    s.albedo = w.albedo;
    s.normal = tilt(n, c, slope);
    s.roughness = 0.92;
    s.specular = 1.0;
    s.emission = vec3<f32>(0.0);
    s.occlusion = 1.0;
    if (crust > 0.0) {
        let b = barnacles(s, c, n, 0.7, fp);
        s.albedo = mix(s.albedo, b.albedo, crust);
        s.normal = normalize(mix(s.normal, b.normal, crust));
        s.occlusion = mix(1.0, b.occlusion, crust);
    }
    return s;
}

// ---------------------------------------------------------------------
// Everything else from a table: fenders, paint, the vehicle.

fn plain(material: u32, world: vec3<f32>, n: vec3<f32>, fp: f32) -> Surface {
    var out: Surface;
    out.normal = n;
    out.specular = 1.0;
    out.emission = vec3<f32>(0.0);
    out.occlusion = 1.0;
    out.roughness = 0.6;
    let grain = (noise(world * 60.0) - 0.5) * noise_detail(60.0, fp);
    switch material {
        case 3u: { out.albedo = vec3<f32>(0.04, 0.04, 0.04) * (1.0 + grain); out.roughness = 0.7; }   // rubber
        case 5u: { out.albedo = vec3<f32>(0.0); out.specular = 0.0; out.roughness = 0.95; }         // the calibration black
        case 6u: { out.albedo = vec3<f32>(0.78, 0.78, 0.75) * (1.0 + 0.3 * grain); out.roughness = 0.5; } // white paint
        case 7u: { out.albedo = vec3<f32>(0.03, 0.03, 0.035) * (1.0 + grain); out.roughness = 0.55; }  // black HDPE
        case 8u: { out.albedo = vec3<f32>(0.75, 0.55, 0.05) * (1.0 + 0.3 * grain); out.roughness = 0.55; } // safety yellow
        case 15u: { out.albedo = vec3<f32>(0.035, 0.035, 0.035) * (1.0 + 0.3 * grain); out.roughness = 0.5; } // black paint
        case 11u: { out.albedo = vec3<f32>(0.03, 0.035, 0.04); out.roughness = 0.08; }               // glass
        case 12u: { out.albedo = vec3<f32>(0.55, 0.56, 0.58) * (1.0 + 0.3 * grain); out.roughness = 0.35; } // aluminium
        case 13u: { out.albedo = vec3<f32>(0.06, 0.07, 0.08); out.roughness = 0.05; }               // acrylic
        case 14u: {
            // A lamp's face: its LEDs glow when the lights are on.
            out.albedo = vec3<f32>(0.6, 0.6, 0.6);
            out.roughness = 0.1;
            out.emission = vec3<f32>(3.0, 3.0, 3.2) * frame.diffuse.w;
        }
        default: { out.albedo = vec3<f32>(0.45, 0.44, 0.42); }
    }
    return out;
}

// ---------------------------------------------------------------------
// The far surfaces (FAR). Beyond the range where the water lets less
// than a few per cent of a surface's light through (passes.rs,
// `far_range_m`), a pattern's contrast in the picture is that fraction
// of its own: the paint's grain, the weld beads, a barnacle's shell and
// a stone on the seabed change a pixel there by well under a grey
// level, while a software rasteriser pays for every one of them in full
// on every pixel. So the far pipeline keeps each material's large
// patterns (the paint's zones and mottle, the growth field's patches,
// the seabed's sand and mud, the quay's tidal band) and puts the local
// mean of the fine ones in their place: their area-weighted colour and
// occlusion, and the normal unperturbed, which is what the near shading
// itself fades them to once a pixel spans their period (`detail`). The
// means are derived in the comments below from the near shaders'
// constants; `far_surfaces_match_the_near_ones_where_they_meet` checks
// the pictures agree.

fn far_surface(material: u32, world: vec3<f32>, n: vec3<f32>, c: Chart, niche: f32) -> Surface {
    var s: Surface;
    s.normal = n;
    s.specular = 1.0;
    s.emission = vec3<f32>(0.0);
    s.occlusion = 1.0;
    if (MATERIAL == 1u) {
        s = far_hull_plating(s, world, n, c, niche);
    } else if (MATERIAL == 3u) {
        s = far_seabed(s, world);
    } else if (MATERIAL == 4u) {
        s = far_concrete(s, world, c);
    } else {
        // Fittings and the table's materials are small or plain: the
        // near shading without its finest pattern (a large footprint
        // fades it).
        if (MATERIAL == 2u) {
            s = fitting(material, world, n, c, 1.0);
        } else {
            s = plain(material, world, n, 1.0);
        }
    }
    if (FOULING >= 1u && world.y < frame.attenuation.w && frame.fouling.y >= 0.5) {
        s = far_foul(s, world, c, niche);
    }
    return s;
}

// The plating's zones, mottle and plate-to-plate tone; the beads (about
// 1% of the area), rust runs and grain at their mean.
fn far_hull_plating(s0: Surface, world: vec3<f32>, n: vec3<f32>, c: Chart, niche: f32) -> Surface {
    var out = s0;
    let h = world.y - frame.attenuation.w;
    let s = seams(c);
    let tone = 1.0 + 0.35 * (fbm2_q(c.uv * vec2<f32>(0.9, 1.4)) - 0.5) + 0.12 * (s.plate - 0.5);
    let zone = paint(h, n, c, tone);
    var albedo = zone.albedo;
    out.roughness = zone.roughness;
    // The scrapes near the waterline (their coarse noise; the fine one
    // at its mean, 0.5).
    let rub = smoothstep(1.3, 0.3, abs(h + 0.2)) * select(1.0, 0.0, n.y > 0.6);
    let exposed = clamp(rub + 0.8 * niche, 0.0, 1.0);
    let scrape = noise2(c.uv * vec2<f32>(2.2, 16.0)) * 0.7 + 0.15;
    albedo = mix(albedo, vec3<f32>(0.3, 0.3, 0.28), smoothstep(0.74, 0.8, scrape) * exposed);
    albedo = mix(albedo, vec3<f32>(0.25, 0.11, 0.045), smoothstep(0.8, 0.86, scrape) * exposed);
    out.albedo = albedo;
    return out;
}

// Sand and mud, their patches and the organic film; the ripples (a
// cosine's mean), the stones and shell (2% of the area) and the burrows
// (under 1%) at their mean.
fn far_seabed(s0: Surface, world: vec3<f32>) -> Surface {
    var out = s0;
    let uv = world.xz;
    let sandy = smoothstep(0.38, 0.62, fbm2_q(uv * 0.09 + 2.0));
    let patches = fbm2_q(uv * 0.6) - 0.5;
    var albedo = mix(vec3<f32>(0.2, 0.185, 0.15), vec3<f32>(0.42, 0.38, 0.29), sandy) * (1.0 + 0.5 * patches);
    albedo = mix(albedo, vec3<f32>(0.1, 0.11, 0.07), 0.5 * smoothstep(0.6, 0.8, fbm2_q(uv * 0.35 + 7.0)) * (1.0 - sandy));
    out.albedo = albedo;
    out.roughness = 0.95;
    return out;
}

// The concrete's mottle, stains and tidal band; aggregate and joints at
// their mean; the crust's barnacles as `far_barnacles`.
fn far_concrete(s0: Surface, world: vec3<f32>, c: Chart) -> Surface {
    var out = s0;
    let h = world.y - frame.attenuation.w;
    let w = weathered_concrete(vec3<f32>(0.42, 0.41, 0.38) * (1.0 + 0.5 * (fbm2_q(c.uv * 0.8) - 0.5)), c, h);
    let crust = w.crust;
    out.albedo = w.albedo;
    out.roughness = 0.92;
    let b = far_barnacles(out, 0.7);
    out.albedo = mix(out.albedo, b.albedo, crust);
    out.occlusion = mix(1.0, b.occlusion, crust);
    return out;
}

// The barnacles' mean over their grid: a cell of the 26-a-metre grid
// holds a shell with probability min(crowd, 1), crowd = density·(0.4 +
// 1.2 u), u the crowding noise (mean 0.5): about 0.08 + 0.85·density.
// A shell's radius is 0.2 + 0.34 r² cells (r uniform), so its disc is
// π E[radius²] = 0.34 of a cell, and with the overlaps and the shells
// reaching over from neighbouring cells about 0.3 of the area per
// shell-bearing cell is shell. Of a shell, the aperture (ρ < 0.32, a
// tenth of the disc) is near black at occlusion 0.4; the wall is
// (0.8, 0.78, 0.7) × ridges (mean 0.8) × its tone (mean 1), occlusion
// 0.7 + 0.3 ρ (0.915 area-weighted over the wall). The contact and
// fallen shadows round the base fade with the footprint (`seen`) and
// are gone at these ranges.
fn far_barnacles(s: Surface, density: f32) -> Surface {
    var out = s;
    let shell = 0.3 * min(0.08 + 0.85 * density, 0.92);
    let wall = vec3<f32>(0.64, 0.624, 0.56);
    let shell_albedo = 0.9 * wall + 0.1 * vec3<f32>(0.06, 0.06, 0.055);
    out.albedo = mix(s.albedo, shell_albedo, shell);
    out.occlusion = mix(s.occlusion, 0.864, shell); // 0.9 · 0.915 + 0.1 · 0.4
    out.roughness = mix(s.roughness, 0.7, shell);
    return out;
}

// The fouled hull far off: the slime's film and tone (its flecks at
// their mean), the growth field and its coarse ragged edge as near, the
// weed as its turf and tufts at their mean cover (0.65, which the near
// weed fades to once a pixel spans a tuft), the barnacles as above and
// the mussel clumps with their shells at their mean.
fn far_foul(s0: Surface, world: vec3<f32>, c: Chart, niche: f32) -> Surface {
    let depth = frame.attenuation.w - world.y;
    let lof = frame.fouling.y;
    var s = s0;
    let film = fbm2_q(c.uv * vec2<f32>(0.9, 0.6) + 11.0);
    let amount = clamp((0.3 + 0.12 * min(lof, 4.0)) * (0.55 + 0.9 * film + 0.15), 0.0, 0.85);
    let tone = mix(vec3<f32>(0.13, 0.14, 0.06), vec3<f32>(0.2, 0.15, 0.07), noise2(c.uv * 0.5 + 3.0));
    s.albedo = mix(s0.albedo, tone, amount);
    s.roughness = mix(s0.roughness, 0.45, amount);
    if (FOULING < 2u) { return s; }
    let th = frame.fouling.x;
    let g = growth(world, niche, depth);
    let cover = smoothstep(th - 0.05, th + 0.05, g + (noise2(c.uv * 9.0) - 0.5) * 0.08);
    let weedy = select(smoothstep(2.8, 0.9, depth + 1.2 * niche), 1.0, FOULING == 2u);
    // The weed's turf and its tufts at their mean (weed(), far = 0;
    // the tips' lightening at its mean, 0.8 + 0.45 · 0.5).
    var m = s;
    let fresh = mix(vec3<f32>(0.12, 0.24, 0.05), vec3<f32>(0.2, 0.17, 0.06), clamp(depth / 3.0, 0.0, 1.0));
    m.albedo = mix(mix(s.albedo, fresh * 0.35, 0.8), fresh * 1.025, 0.65);
    m.roughness = 0.55;
    m.occlusion = 0.825; // mix(0.5, 1.0, 0.65)
    if (FOULING >= 3u) {
        let hard = far_barnacles(s, 0.7 + 0.5 * clamp((g - th) * 4.0, 0.0, 1.0));
        m.albedo = mix(hard.albedo, m.albedo, weedy);
        m.roughness = mix(hard.roughness, m.roughness, weedy);
        m.occlusion = mix(hard.occlusion, m.occlusion, weedy);
        if (FOULING >= 4u) {
            m = far_mussels(m, world, g - th);
        }
    }
    var out = s;
    out.albedo = mix(s.albedo, m.albedo, cover);
    out.roughness = mix(s.roughness, m.roughness, cover);
    out.occlusion = mix(s.occlusion, m.occlusion, cover);
    return out;
}

// The mussel clumps (their coarse field as near) with the shells at
// their mean: the nearest of the 17-a-metre grid's ellipses (0.62 × 0.3
// cells) lies within the shell's edge over about 0.45 of the area; its
// blue-black at the growth lines' mean (0.85); the tunicates, a value
// noise's top tenth, at their mean cover of 0.08.
fn far_mussels(s: Surface, world: vec3<f32>, cover: f32) -> Surface {
    var out = s;
    let clump = smoothstep(0.5, 0.62, noise(world * 2.6) + 0.3 * cover);
    if (clump <= 0.0) { return out; }
    let inside = 0.45 * clump;
    let blue = vec3<f32>(0.035, 0.04, 0.065) * 0.85 + vec3<f32>(0.05, 0.04, 0.02) * 0.15;
    out.albedo = mix(mix(s.albedo * 0.5, blue, inside), vec3<f32>(0.7, 0.62, 0.5), 0.08 * clump);
    out.roughness = mix(s.roughness, 0.28, inside);
    return out;
}

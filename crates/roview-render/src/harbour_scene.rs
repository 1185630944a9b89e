//! Render meshes from the vessel crate's geometry: the harbour, the vessel
//! and its fittings, with the materials they are made of.

use std::sync::Arc;

use glam::Vec3;
use roview_vessel::{Category, Harbour, HarbourPart, Mesh};

use crate::lettering::{Plate, Stroke, empty_mesh, lettering, paint};
use crate::scene::{Material, RenderMesh, box_render_mesh};

fn render_mesh(mesh: &Mesh, material: Material) -> Arc<RenderMesh> {
    Arc::new(RenderMesh {
        normals: mesh.normals(),
        positions: mesh.positions.clone(),
        niche: mesh.niche.clone(),
        triangles: mesh.triangles.clone(),
        material,
    })
}

/// Every mesh of the harbour: seabed, quay, pier, piles, fenders, the hull
/// and the vessel's parts (the same geometry the colliders are), and the
/// vessel's superstructure above its deck (drawn only: the vehicle never
/// reaches it).
pub fn harbour_meshes(harbour: &Harbour) -> Vec<Arc<RenderMesh>> {
    let mut out = Vec::new();
    for (part, mesh) in &harbour.structures {
        let material = match part {
            HarbourPart::Seabed => Material::Sand,
            HarbourPart::Fender => Material::Rubber,
            _ => Material::Concrete,
        };
        out.push(render_mesh(mesh, material));
    }
    let vessel = &harbour.vessel;
    out.push(render_mesh(&vessel.hull, Material::PaintedSteel));
    for p in &vessel.parts {
        if p.category == Category::Marking && p.name.starts_with("Draft marks") {
            let baseline_y = -vessel.description.hull.draft_m;
            out.push(Arc::new(draft_numerals(&p.mesh, baseline_y)));
            continue;
        }
        if p.category == Category::Marking && p.name.starts_with("Name ") {
            let d = &vessel.description;
            out.push(Arc::new(name_lettering(
                &p.mesh,
                &p.name,
                &d.hull_name,
                &d.imo,
            )));
        }
        let material = match p.category {
            Category::Hull => Material::PaintedSteel,
            Category::Marking => Material::WhitePaint,
            _ => Material::Fitting,
        };
        out.push(render_mesh(&p.mesh, material));
    }
    out.extend(superstructure_meshes(harbour));
    out
}

/// Metric draft marks (IACS Rec. 134; the common practice of ship
/// yards): numerals 10 cm high every 20 cm, the bottom of each at the
/// draft it reads, measured from the keel's baseline; the even
/// decimetres as their digit, whole metres as the metre and an M. The
/// vessel crate lays them as bars of a numeral's size (its colliders);
/// drawn, each bar becomes its numeral in seven strokes of white paint,
/// 12 mm wide, so a pilot reads the draft at a metre or two.
fn draft_numerals(bars: &Mesh, baseline_y: f32) -> RenderMesh {
    let mut out = empty_mesh(Material::WhitePaint);
    for corners in bars.positions.chunks_exact(8) {
        // A draft bar is as wide as its numeral; its height the numeral's.
        let plate = Plate::of_box(corners);
        let reading = plate.centre.y - 0.5 * plate.height_m - baseline_y;
        let strokes = glyph_strokes(reading, plate.height_m);
        paint(&mut out, &plate, &strokes, 0.0, Material::WhitePaint);
    }
    out
}

/// A name board's lettering: the hull's name on the bows' boards; on the
/// transom's the name over the IMO number (the vessel crate's part names
/// say which board is which). Black dot-matrix capitals 1 mm proud of
/// the white board.
fn name_lettering(board: &Mesh, part_name: &str, name: &str, imo: &str) -> RenderMesh {
    let mut out = empty_mesh(Material::BlackPaint);
    let Some(corners) = board.positions.get(..8) else {
        return out;
    };
    let plate = Plate::of_box(corners);
    let transom = part_name.ends_with("(transom)") && !imo.is_empty();
    let (lines, weights): (&[&str], &[f32]) = if transom {
        (&[name, imo], &[0.6, 0.4])
    } else {
        (&[name], &[1.0])
    };
    let strokes = lettering(lines, weights, plate.width_m, plate.height_m);
    paint(&mut out, &plate, &strokes, 0.001, Material::BlackPaint);
    out
}

/// What a draft mark at `reading_m` above the baseline shows: the digit
/// of the nearest decimetre (the vessel crate lays the bars 0.2 m apart
/// from where it puts the column, so a numeral's bottom can sit a few
/// centimetres off its reading), or at a whole metre the metre and an M.
fn draft_glyph(reading_m: f32) -> String {
    let dm = (reading_m * 10.0).round() as i32;
    if dm.rem_euclid(10) == 0 {
        format!("{}M", dm.div_euclid(10))
    } else {
        format!("{}", dm.rem_euclid(10))
    }
}

/// The strokes of a draft mark's glyph `height` m tall, centred on the
/// mark: (x, y, half length, half width, turn in the plate) each, m and
/// radians. Digits in seven segments (a top, b c right, d bottom, e f
/// left, g middle), two glyphs side by side for a metre mark.
fn glyph_strokes(reading_m: f32, height: f32) -> Vec<Stroke> {
    let glyph = draft_glyph(reading_m);
    let w = 0.6 * height;
    let t = 0.06 * height;
    let count = glyph.chars().count() as f32;
    let mut strokes = Vec::new();
    for (i, ch) in glyph.chars().enumerate() {
        let x0 = (i as f32 - 0.5 * (count - 1.0)) * (w + 2.0 * t);
        let (hw, hh) = (0.5 * w - t, 0.5 * height - t);
        if ch == 'M' {
            for sx in [-1.0f32, 1.0] {
                strokes.push((x0 + sx * hw, 0.0, t, 0.5 * height, 0.0));
                // The diagonals, from the top corners to the middle.
                let (dx, dy) = (hw, 0.5 * height);
                strokes.push((
                    x0 + sx * 0.5 * hw,
                    0.25 * height,
                    t,
                    0.5 * (dx * dx + dy * dy).sqrt(),
                    -sx * dx.atan2(dy),
                ));
            }
            continue;
        }
        let segments: &[u8] = match ch {
            '0' => b"abcdef",
            '1' => b"bc",
            '2' => b"abdeg",
            '3' => b"abcdg",
            '4' => b"bcfg",
            '5' => b"acdfg",
            '6' => b"acdefg",
            '7' => b"abc",
            '8' => b"abcdefg",
            _ => b"abcdfg",
        };
        for seg in segments {
            strokes.push(match seg {
                b'a' => (x0, hh, hw, t, 0.0),
                b'g' => (x0, 0.0, hw, t, 0.0),
                b'd' => (x0, -hh, hw, t, 0.0),
                b'f' => (x0 - hw, 0.5 * hh, t, 0.5 * hh + t, 0.0),
                b'b' => (x0 + hw, 0.5 * hh, t, 0.5 * hh + t, 0.0),
                b'e' => (x0 - hw, -0.5 * hh, t, 0.5 * hh + t, 0.0),
                _ => (x0 + hw, -0.5 * hh, t, 0.5 * hh + t, 0.0),
            });
        }
    }
    strokes
}

/// The vessel's superstructure, from its principal dimensions, for the
/// launch menu's fly-over and the chase camera near the surface: a
/// deckhouse on the deck forward of midships, the wheelhouse on it with
/// a band of windows all round, and a mast on the wheelhouse roof. The
/// proportions are those of small harbour craft's general arrangements
/// (tugs and workboats carry a deckhouse of about a third of the length
/// and 0.6 of the beam, with the wheelhouse one tier up, its eye some
/// 6–8 m above the water so the skipper sees over the bow). Vessel frame:
/// x forward (the bow at +L/2), y up, the deck edge at depth − draft.
fn superstructure_meshes(harbour: &Harbour) -> Vec<Arc<RenderMesh>> {
    let hull = &harbour.vessel.description.hull;
    let (l, b) = (hull.length_m, hull.beam_m);
    let deck = hull.depth_m - hull.draft_m;
    // One tier of accommodation: 2.4 m deck to deck.
    let tier = 2.4;
    let house_x = 0.08 * l;
    let house = Vec3::new(0.17 * l, 0.5 * tier, 0.3 * b);
    let wheel = Vec3::new(0.09 * l, 0.5 * tier, 0.26 * b);
    let wheel_c = Vec3::new(house_x + house.x - wheel.x, deck + 1.5 * tier, 0.0);
    // The windows: the upper 1.1 m of the wheelhouse's walls, set 2 cm
    // proud of them.
    let glass = Vec3::new(wheel.x + 0.02, 0.55, wheel.z + 0.02);
    let roof = deck + 2.0 * tier;
    let mast_h = 0.35 * b.max(8.0);
    vec![
        box_render_mesh(
            Vec3::new(house_x, deck + 0.5 * tier, 0.0),
            house,
            Material::WhitePaint,
        ),
        box_render_mesh(wheel_c, wheel, Material::WhitePaint),
        box_render_mesh(
            Vec3::new(wheel_c.x, roof - 0.2 - glass.y, 0.0),
            glass,
            Material::Glass,
        ),
        box_render_mesh(
            Vec3::new(wheel_c.x - 0.3 * wheel.x, roof + 0.5 * mast_h, 0.0),
            Vec3::new(0.1, 0.5 * mast_h, 0.1),
            Material::Aluminium,
        ),
        // The mast's yard for the lights and the radar.
        box_render_mesh(
            Vec3::new(wheel_c.x - 0.3 * wheel.x, roof + 0.8 * mast_h, 0.0),
            Vec3::new(0.08, 0.06, 0.3 * b),
            Material::Aluminium,
        ),
    ]
}

/// A flat seabed square of half-size `half_m` at `depth_m`, for open water.
pub fn flat_seabed(depth_m: f32, half_m: f32) -> Arc<RenderMesh> {
    let y = -depth_m;
    Arc::new(RenderMesh {
        positions: vec![
            Vec3::new(-half_m, y, -half_m),
            Vec3::new(half_m, y, -half_m),
            Vec3::new(half_m, y, half_m),
            Vec3::new(-half_m, y, half_m),
        ],
        normals: vec![Vec3::Y; 4],
        niche: vec![0.0; 4],
        triangles: vec![[0, 2, 1], [0, 3, 2]],
        material: Material::Sand,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use roview_vessel::Vessel;

    fn bounds(m: &RenderMesh) -> (Vec3, Vec3) {
        m.positions.iter().fold(
            (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        )
    }

    /// Each shipped vessel has a superstructure standing on its deck,
    /// inside the hull's outline, its top at least 4 m above the deck
    /// (two tiers) and under 20 m above the water, with windows.
    #[test]
    fn every_shipped_vessel_has_a_wheelhouse_and_mast_on_its_deck() {
        for name in ["harbour-tug", "patrol-boat", "supply-vessel"] {
            let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join(format!("../../assets/vessels/{name}.toml"));
            let harbour = Harbour::new(Vessel::load(&p).expect("a shipped vessel"));
            let hull = &harbour.vessel.description.hull;
            let deck = hull.depth_m - hull.draft_m;
            let (hull_lo, hull_hi) =
                bounds(&render_mesh(&harbour.vessel.hull, Material::PaintedSteel));
            let parts = superstructure_meshes(&harbour);
            let mut top = f32::MIN;
            for m in &parts {
                let (lo, hi) = bounds(m);
                assert!(
                    lo.y >= deck - 1e-3,
                    "{name}: {:?} below the deck",
                    m.material
                );
                assert!(
                    lo.x >= hull_lo.x
                        && hi.x <= hull_hi.x
                        && lo.z >= hull_lo.z
                        && hi.z <= hull_hi.z,
                    "{name}: {:?} outside the hull's outline",
                    m.material
                );
                top = top.max(hi.y);
            }
            assert!(
                top >= deck + 4.0 && top < 20.0,
                "{name}: top {top} m, deck {deck} m"
            );
            assert!(
                parts.iter().any(|m| m.material == Material::Glass),
                "{name}: windows"
            );
            assert!(harbour_meshes(&harbour).len() >= parts.len() + 2);
        }
    }

    #[test]
    fn draft_marks_read_their_decimetres_and_whole_metres() {
        assert_eq!(draft_glyph(3.8), "8");
        assert_eq!(draft_glyph(3.2), "2");
        assert_eq!(draft_glyph(4.0), "4M");
        assert_eq!(draft_glyph(0.6), "6");
        // Seven segments for an 8, four for a 4; a metre mark the 4's
        // four and the M's four strokes.
        assert_eq!(glyph_strokes(3.8, 0.1).len(), 7);
        assert_eq!(glyph_strokes(3.4, 0.1).len(), 4);
        assert_eq!(glyph_strokes(4.0, 0.1).len(), 8);
    }

    /// On the tug, each bar the vessel crate lays becomes a numeral of
    /// white strokes inside the bar's rectangle (a numeral's size), with
    /// under half the bar's paint.
    #[test]
    fn the_tugs_draft_marks_are_numerals_within_their_bars() {
        let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../assets/vessels/harbour-tug.toml");
        let harbour = Harbour::new(Vessel::load(&p).expect("the tug"));
        let marks: Vec<_> = harbour
            .vessel
            .parts
            .iter()
            .filter(|p| p.name.starts_with("Draft marks"))
            .collect();
        assert!(!marks.is_empty(), "the tug has draft marks");
        let baseline = -harbour.vessel.description.hull.draft_m;
        for part in marks {
            let numerals = draft_numerals(&part.mesh, baseline);
            assert_eq!(numerals.material, Material::WhitePaint);
            let (lo, hi) = bounds(&render_mesh(&part.mesh, Material::WhitePaint));
            let (nlo, nhi) = bounds(&numerals);
            let slack = Vec3::splat(0.012);
            assert!(
                nlo.cmpge(lo - slack).all() && nhi.cmple(hi + slack).all(),
                "{}: numerals {nlo}..{nhi} outside the bars {lo}..{hi}",
                part.name
            );
            // Seven bars, 4 to 8 strokes each.
            let strokes = numerals.triangles.len() / 12;
            assert!(
                (28..=56).contains(&strokes),
                "{}: {strokes} strokes",
                part.name
            );
        }
    }
}

//! The results screen's view model: everything the screen shows, already
//! formatted, so the egui code only lays it out and this text is tested.

use std::path::PathBuf;

use roview_mission::{CaptureRecord, Grade, MissionResults};

/// An image term below this is named in the verdict: it costs a quarter of
/// a strict capture's quality points, which a surveyor would notice.
pub const VERDICT_TERM_MIN: f32 = 0.75;

/// One photograph in the dive's gallery.
#[derive(Clone, Debug, PartialEq)]
pub struct GalleryImage {
    /// The image file.
    pub path: PathBuf,
    /// The components (points) it shows, by name.
    pub components: Vec<String>,
    /// When it was taken, s of mission time.
    pub time_s: f64,
}

/// A gallery tile: the image and its caption.
#[derive(Clone, Debug, PartialEq)]
pub struct GalleryTile {
    /// The image file.
    pub path: PathBuf,
    /// "Rudder stock, Anode 3 · 04:12".
    pub caption: String,
}

/// The top line of the results screen.
#[derive(Clone, Debug, PartialEq)]
pub struct Headline {
    /// "S", "A", "B", "C" or "D".
    pub grade: &'static str,
    /// "1234 / 1500".
    pub score: String,
    /// "12 / 15 (80%)"; the percent is rounded down so an incomplete survey
    /// never shows 100%.
    pub coverage: String,
    /// "mm:ss".
    pub dive_time: String,
}

/// What a surveyor would say of one capture's image.
#[derive(Clone, Debug, PartialEq)]
pub struct ImageSummary {
    /// Contrast through the water at that range, %.
    pub contrast_pct: u32,
    /// Motion blur during the exposure, px.
    pub blur_px: f32,
    /// The lighting term, 0..1.
    pub lighting_term: f32,
    /// "sharp, well lit", or what was wrong: "blurred: 3.2 px",
    /// "low contrast at 4.1 m", "poorly lit (lighting 0.40)", joined by ", ".
    pub verdict: String,
}

/// The capture of one point, as the table shows it.
#[derive(Clone, Debug, PartialEq)]
pub struct CaptureDetail {
    /// Points scored.
    pub score: u32,
    /// Framing quality, %.
    pub quality_pct: u32,
    /// The centring term, 0..1.
    pub c_centre: f32,
    /// The proximity term, 0..1.
    pub c_proximity: f32,
    /// Distance from the camera, m.
    pub distance_m: f32,
    /// When, "mm:ss" of mission time.
    pub time: String,
    /// The image report.
    pub image: ImageSummary,
}

/// One row per inspection point of the vessel.
#[derive(Clone, Debug, PartialEq)]
pub struct PointRow {
    /// The point's name.
    pub name: String,
    /// Its category.
    pub category: String,
    /// Its capture; `None` when it was missed.
    pub capture: Option<CaptureDetail>,
}

impl PointRow {
    /// Whether the point was captured.
    pub fn captured(&self) -> bool {
        self.capture.is_some()
    }
}

/// The results screen.
#[derive(Clone, Debug, PartialEq)]
pub struct ResultsView {
    /// Grade, score, coverage and dive time.
    pub headline: Headline,
    /// Every point of the vessel: the captured ones first, then the
    /// missed ones, each in point order (the trainee looks for what was
    /// photographed first, then for what to fly again).
    pub rows: Vec<PointRow>,
    /// The dive's photographs, in the order given.
    pub gallery: Vec<GalleryTile>,
    /// A drill's marks, judged (empty for a plain survey).
    pub marks: Vec<MarkRow>,
    /// The drill's name and whether every mark passed, when it had marks.
    pub drill: Option<(String, bool)>,
}

/// One of a drill's marks on the results screen.
#[derive(Clone, Debug, PartialEq)]
pub struct MarkRow {
    /// The metric, as files name it ("depth_rms_m").
    pub metric: String,
    /// Its value, to three places ("—" when the dive had none).
    pub value: String,
    /// The mark ("≤ 0.5", "≥ 12").
    pub mark: String,
    /// Whether it passed.
    pub passed: bool,
}

impl MarkRow {
    /// A mark's row from what the assessment says of it.
    pub fn new(
        metric: &str,
        value: Option<f64>,
        pass_below: Option<f64>,
        pass_above: Option<f64>,
        passed: bool,
    ) -> Self {
        Self {
            metric: metric.to_owned(),
            value: value.map_or("—".to_owned(), |v| format!("{v:.3}")),
            mark: match (pass_below, pass_above) {
                (Some(b), _) => format!("≤ {b}"),
                (_, Some(a)) => format!("≥ {a}"),
                _ => String::new(),
            },
            passed,
        }
    }
}

impl ResultsView {
    /// The view of `results` for a vessel whose points are `points`
    /// ((name, category), in point order) and whose photographs are
    /// `gallery`. A capture whose point index is outside `points` (results
    /// from a different version of the vessel) still gets a row, after the
    /// others, so no scored capture disappears from the table.
    pub fn new(
        results: &MissionResults,
        points: &[(String, String)],
        gallery: &[GalleryImage],
    ) -> ResultsView {
        let mut rows: Vec<PointRow> = points
            .iter()
            .map(|(name, category)| PointRow {
                name: name.clone(),
                category: category.clone(),
                capture: None,
            })
            .collect();
        for record in &results.captures {
            let detail = Some(capture_detail(record));
            // The guard keeps a stray index off rows appended below.
            match rows.get_mut(record.point) {
                Some(row) if record.point < points.len() => row.capture = detail,
                _ => rows.push(PointRow {
                    name: record.name.clone(),
                    category: record.category.name().to_owned(),
                    capture: detail,
                }),
            }
        }
        // Stable: point order within each group.
        rows.sort_by_key(|r| !r.captured());
        ResultsView {
            headline: headline(results),
            rows,
            gallery: gallery.iter().map(tile).collect(),
            marks: Vec::new(),
            drill: None,
        }
    }

    /// The view of a dive without a survey (an open-water drill): no
    /// grade, score or points, the dive's time; its marks are added with
    /// [`ResultsView::with_marks`].
    pub fn without_survey(dive_s: f64) -> ResultsView {
        ResultsView {
            headline: Headline {
                grade: "–",
                score: "no survey".to_owned(),
                coverage: "–".to_owned(),
                dive_time: mm_ss(dive_s),
            },
            rows: Vec::new(),
            gallery: Vec::new(),
            marks: Vec::new(),
            drill: None,
        }
    }

    /// The view with a drill's marks (its name, whether all passed).
    pub fn with_marks(mut self, drill: &str, passed: bool, marks: Vec<MarkRow>) -> Self {
        self.drill = Some((drill.to_owned(), passed));
        self.marks = marks;
        self
    }
}

/// Where the results screen's parts go on a screen of a given size: the
/// table gets what the headline, the gallery strip and the buttons leave,
/// so it never shrinks to a row or two; it scrolls beyond that.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ResultsLayout {
    /// The card's width, px.
    pub card_width_px: f32,
    /// The table's height (header row included), px.
    pub table_height_px: f32,
    /// One table row's height, px.
    pub row_height_px: f32,
    /// A gallery thumbnail's size, px (16:9).
    pub thumbnail_px: (f32, f32),
}

impl ResultsLayout {
    /// Heights of the fixed parts, px: the card's margins, the grade and
    /// score, two separators, the gallery's label, the buttons, spacing.
    const CARD_MARGIN_PX: f32 = 24.0;
    const HEADLINE_PX: f32 = 84.0;
    const SEPARATORS_PX: f32 = 30.0;
    /// The gallery's label and its horizontal scroll bar.
    const GALLERY_LABEL_PX: f32 = 34.0;
    const BUTTONS_PX: f32 = 40.0;
    const ROW_PX: f32 = 22.0;

    /// The layout for a `width` × `height` px screen.
    pub fn for_screen(width_px: f32, height_px: f32) -> Self {
        // Thumbnails about a seventh of the screen high, 54–108 px.
        let thumb_h = (height_px / 7.5).clamp(54.0, 108.0);
        let fixed = 2.0 * Self::CARD_MARGIN_PX
            + Self::HEADLINE_PX
            + Self::SEPARATORS_PX
            + Self::GALLERY_LABEL_PX
            + thumb_h
            + Self::BUTTONS_PX;
        Self {
            card_width_px: (width_px - 40.0).clamp(320.0, 1100.0),
            table_height_px: (height_px - fixed).max(3.0 * Self::ROW_PX),
            row_height_px: Self::ROW_PX,
            thumbnail_px: (thumb_h * 16.0 / 9.0, thumb_h),
        }
    }

    /// Table rows shown without scrolling, the header not counted.
    pub fn visible_rows(&self) -> usize {
        ((self.table_height_px / self.row_height_px).floor() as usize).saturating_sub(1)
    }
}

fn headline(results: &MissionResults) -> Headline {
    let pct = (results.captured * 100)
        .checked_div(results.total)
        .unwrap_or(0);
    Headline {
        grade: grade_letter(results.grade),
        score: format!("{} / {}", results.score, results.score_max),
        coverage: format!("{} / {} ({pct}%)", results.captured, results.total),
        dive_time: mm_ss(results.dive_s),
    }
}

fn grade_letter(grade: Grade) -> &'static str {
    match grade {
        Grade::S => "S",
        Grade::A => "A",
        Grade::B => "B",
        Grade::C => "C",
        Grade::D => "D",
    }
}

fn capture_detail(record: &CaptureRecord) -> CaptureDetail {
    let image = &record.image;
    let mut problems = Vec::new();
    if image.blur_term < VERDICT_TERM_MIN {
        problems.push(format!("blurred: {:.1} px", image.motion_blur_px));
    }
    if image.contrast_term < VERDICT_TERM_MIN {
        problems.push(format!(
            "low contrast at {:.1} m",
            record.framing.distance_m
        ));
    }
    if image.lighting_term < VERDICT_TERM_MIN {
        problems.push(format!("poorly lit (lighting {:.2})", image.lighting_term));
    }
    let verdict = if problems.is_empty() {
        "sharp, well lit".to_owned()
    } else {
        problems.join(", ")
    };
    CaptureDetail {
        score: record.score,
        quality_pct: percent(record.framing.quality),
        c_centre: record.framing.c_centre,
        c_proximity: record.framing.c_proximity,
        distance_m: record.framing.distance_m,
        time: mm_ss(record.time_s),
        image: ImageSummary {
            contrast_pct: percent(image.contrast),
            blur_px: image.motion_blur_px,
            lighting_term: image.lighting_term,
            verdict,
        },
    }
}

fn tile(image: &GalleryImage) -> GalleryTile {
    let shows = if image.components.is_empty() {
        "no inspection point".to_owned()
    } else {
        image.components.join(", ")
    };
    GalleryTile {
        path: image.path.clone(),
        caption: format!("{shows} · {}", mm_ss(image.time_s)),
    }
}

/// A 0..1 fraction as a rounded percent, 0 for nonsense.
fn percent(fraction: f32) -> u32 {
    if fraction.is_finite() {
        (fraction.clamp(0.0, 1.0) * 100.0).round() as u32
    } else {
        0
    }
}

/// Seconds as "mm:ss", rounded down (a 59.9 s dive is "00:59"); minutes go
/// past 59 rather than adding hours, since dives are short. Negative or
/// non-finite reads as "00:00".
pub fn mm_ss(seconds: f64) -> String {
    let whole = if seconds.is_finite() && seconds > 0.0 {
        seconds.floor() as u64
    } else {
        0
    };
    format!("{:02}:{:02}", whole / 60, whole % 60)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;
    use roview_mission::{
        CameraView, CaptureConditions, Framing, ImageQuality, Mission, MissionParams, Occluders,
    };
    use roview_vessel::{Category, InspectionPoint};

    fn image(contrast_term: f32, blur_px: f32, lighting_term: f32) -> ImageQuality {
        ImageQuality {
            contrast: 0.6,
            contrast_term,
            motion_blur_px: blur_px,
            blur_term: (1.0 - (blur_px - 1.0) / 4.0).clamp(0.0, 1.0),
            irradiance: lighting_term * 0.5,
            lighting_term,
            score: 1.0,
        }
    }

    fn record(point: usize, name: &str, score: u32, image: ImageQuality) -> CaptureRecord {
        CaptureRecord {
            point,
            name: name.to_owned(),
            category: Category::Anode,
            base: 100,
            framing: Framing {
                c_centre: 0.9,
                c_proximity: 0.5,
                quality: 0.74,
                distance_m: 4.1,
            },
            image,
            strict: false,
            score,
            time_s: 75.4,
        }
    }

    fn results(captures: Vec<CaptureRecord>, total: usize, dive_s: f64) -> MissionResults {
        let score = captures.iter().map(|c| c.score).sum();
        let score_max = 150 * total as u32;
        let rating = roview_mission::rating(captures.len(), total, score, score_max);
        MissionResults {
            total,
            captured: captures.len(),
            score,
            score_max,
            rating,
            grade: Grade::of(rating),
            dive_s,
            captures,
        }
    }

    fn points(n: usize) -> Vec<(String, String)> {
        (0..n)
            .map(|i| (format!("Point {i}"), "hull".to_owned()))
            .collect()
    }

    #[test]
    fn headline_formats_grade_score_coverage_and_time() {
        let r = results(
            vec![
                record(0, "Point 0", 130, image(1.0, 0.5, 1.0)),
                record(2, "Point 2", 120, image(1.0, 0.5, 1.0)),
            ],
            3,
            754.9,
        );
        let view = ResultsView::new(&r, &points(3), &[]);
        assert_eq!(view.headline.score, "250 / 450");
        assert_eq!(view.headline.coverage, "2 / 3 (66%)");
        assert_eq!(view.headline.dive_time, "12:34");
        assert_eq!(view.headline.grade, grade_letter(r.grade));
        assert_eq!(view.headline.grade, "C", "rating {}", r.rating);
    }

    /// The results of 15 points at 1280×720: every captured row is on
    /// screen without scrolling, above the missed ones; at 960×540 the
    /// table still shows most of a survey and scrolls for the rest.
    #[test]
    fn the_table_shows_every_captured_row_at_1280x720_above_the_missed() {
        let captured: Vec<usize> = (0..15).filter(|i| i % 4 != 1).collect();
        let r = results(
            captured
                .iter()
                .map(|&i| record(i, &format!("Point {i}"), 120, image(1.0, 0.5, 1.0)))
                .collect(),
            15,
            600.0,
        );
        let view = ResultsView::new(&r, &points(15), &[]);
        let first_missed = view.rows.iter().position(|r| !r.captured()).unwrap();
        assert_eq!(first_missed, captured.len(), "captured rows come first");
        assert!(view.rows[first_missed..].iter().all(|r| !r.captured()));
        let at_720p = ResultsLayout::for_screen(1280.0, 720.0);
        assert!(
            at_720p.visible_rows() >= captured.len(),
            "{} rows visible at 1280×720 for {} captured",
            at_720p.visible_rows(),
            captured.len()
        );
        let at_540p = ResultsLayout::for_screen(960.0, 540.0);
        assert!(at_540p.visible_rows() >= 6, "{}", at_540p.visible_rows());
        // The fixed parts and the table fit the screen.
        for (w, h) in [(1280.0, 720.0), (960.0, 540.0)] {
            let l = ResultsLayout::for_screen(w, h);
            let used = l.table_height_px
                + l.thumbnail_px.1
                + 2.0 * ResultsLayout::CARD_MARGIN_PX
                + ResultsLayout::HEADLINE_PX
                + ResultsLayout::SEPARATORS_PX
                + ResultsLayout::GALLERY_LABEL_PX
                + ResultsLayout::BUTTONS_PX;
            assert!(used <= h, "{used} px of {h}");
        }
    }

    #[test]
    fn one_row_per_point_captured_first_then_missed() {
        let r = results(
            vec![record(1, "Point 1", 137, image(1.0, 0.5, 1.0))],
            3,
            60.0,
        );
        let view = ResultsView::new(&r, &points(3), &[]);
        let names: Vec<_> = view.rows.iter().map(|r| r.name.as_str()).collect();
        assert_eq!(names, ["Point 1", "Point 0", "Point 2"]);
        let captured: Vec<_> = view.rows.iter().map(PointRow::captured).collect();
        assert_eq!(captured, [true, false, false]);
        let d = view.rows[0].capture.as_ref().unwrap();
        assert_eq!(d.score, 137);
        assert_eq!(d.quality_pct, 74);
        assert_eq!(d.c_centre, 0.9);
        assert_eq!(d.c_proximity, 0.5);
        assert_eq!(d.time, "01:15");
        assert_eq!(d.image.contrast_pct, 60);
        assert_eq!(d.image.verdict, "sharp, well lit");
        assert_eq!(view.rows[0].category, "hull");
    }

    #[test]
    fn verdicts_name_what_was_wrong() {
        let r = results(
            vec![
                record(0, "Point 0", 100, image(1.0, 3.2, 1.0)),
                record(1, "Point 1", 100, image(0.3, 0.5, 1.0)),
                record(2, "Point 2", 100, image(1.0, 0.5, 0.4)),
                record(3, "Point 3", 100, image(0.3, 4.0, 0.4)),
                record(4, "Point 4", 100, image(0.8, 1.9, 0.8)),
            ],
            5,
            60.0,
        );
        let view = ResultsView::new(&r, &points(5), &[]);
        let verdicts: Vec<_> = view
            .rows
            .iter()
            .map(|r| r.capture.as_ref().unwrap().image.verdict.clone())
            .collect();
        assert_eq!(verdicts[0], "blurred: 3.2 px");
        assert_eq!(verdicts[1], "low contrast at 4.1 m");
        assert_eq!(verdicts[2], "poorly lit (lighting 0.40)");
        assert_eq!(
            verdicts[3],
            "blurred: 4.0 px, low contrast at 4.1 m, poorly lit (lighting 0.40)"
        );
        assert_eq!(verdicts[4], "sharp, well lit", "mild losses are not named");
    }

    #[test]
    fn captures_outside_the_point_list_still_get_a_row() {
        let r = results(
            vec![
                record(0, "Point 0", 110, image(1.0, 0.5, 1.0)),
                record(7, "Anode 7", 120, image(1.0, 0.5, 1.0)),
            ],
            8,
            60.0,
        );
        let view = ResultsView::new(&r, &points(2), &[]);
        assert_eq!(view.rows.len(), 3);
        // Captured rows first: Point 0, then the appended Anode 7, then
        // the missed Point 1.
        assert_eq!(view.rows[1].name, "Anode 7");
        assert_eq!(view.rows[1].category, "anode");
        assert_eq!(view.rows[1].capture.as_ref().unwrap().score, 120);
        assert_eq!(view.rows[2].name, "Point 1");
    }

    #[test]
    fn gallery_tiles_caption_components_and_time() {
        let gallery = [
            GalleryImage {
                path: PathBuf::from("dive/0001.png"),
                components: vec!["Rudder".to_owned(), "Anode 3".to_owned()],
                time_s: 252.7,
            },
            GalleryImage {
                path: PathBuf::from("dive/0002.png"),
                components: Vec::new(),
                time_s: 9.0,
            },
        ];
        let view = ResultsView::new(&results(Vec::new(), 1, 0.0), &points(1), &gallery);
        assert_eq!(view.gallery.len(), 2);
        assert_eq!(view.gallery[0].path, PathBuf::from("dive/0001.png"));
        assert_eq!(view.gallery[0].caption, "Rudder, Anode 3 · 04:12");
        assert_eq!(view.gallery[1].caption, "no inspection point · 00:09");
    }

    #[test]
    fn empty_results_do_not_divide_by_zero() {
        let view = ResultsView::new(&results(Vec::new(), 0, f64::NAN), &[], &[]);
        assert_eq!(view.headline.coverage, "0 / 0 (0%)");
        assert_eq!(view.headline.dive_time, "00:00");
        assert_eq!(view.headline.grade, "D");
        assert!(view.rows.is_empty());
    }

    #[test]
    fn mm_ss_rounds_down_and_runs_past_an_hour() {
        assert_eq!(mm_ss(0.0), "00:00");
        assert_eq!(mm_ss(59.9), "00:59");
        assert_eq!(mm_ss(60.0), "01:00");
        assert_eq!(mm_ss(3725.0), "62:05");
        assert_eq!(mm_ss(-5.0), "00:00");
    }

    #[test]
    fn built_from_a_real_mission() {
        let point = |name: &str, x: f32| InspectionPoint {
            name: name.to_owned(),
            category: Category::Anode,
            position_m: Vec3::new(x, 0.0, -2.0),
            normal: Vec3::Z,
            capture_radius_m: 10.0,
            base_points: 100,
            part: None,
        };
        let mut mission = Mission::new(
            vec![point("Anode P", 0.0), point("Anode S", 40.0)],
            MissionParams::default(),
            10.0,
        );
        let camera = CameraView {
            position: Vec3::ZERO,
            forward: Vec3::NEG_Z,
            up: Vec3::Y,
            fov_y_deg: 60.0,
            aspect: 16.0 / 9.0,
        };
        let conditions = CaptureConditions {
            visibility_m: 15.0,
            velocity_mps: Vec3::ZERO,
            yaw_rate_rad_s: 0.0,
            lamps_on: true,
            target_depth_m: 3.0,
            image_height_px: 540.0,
            strict: false,
        };
        let new = mission.capture(&camera, &Occluders::new(Vec::new()), &conditions, 25.0);
        assert_eq!(new.len(), 1);
        let r = mission.results(70.0);
        let pts = vec![
            ("Anode P".to_owned(), "anode".to_owned()),
            ("Anode S".to_owned(), "anode".to_owned()),
        ];
        let view = ResultsView::new(&r, &pts, &[]);
        assert_eq!(view.headline.coverage, "1 / 2 (50%)");
        assert_eq!(view.headline.score, format!("{} / 300", r.score));
        assert_eq!(view.headline.dive_time, "01:00");
        assert!(view.rows[0].captured());
        assert!(!view.rows[1].captured());
        let d = view.rows[0].capture.as_ref().unwrap();
        assert_eq!(d.time, "00:15");
        assert_eq!(d.score, new[0].score);
        assert_eq!(d.image.verdict, "sharp, well lit");
    }
}

#[cfg(test)]
mod mark_rows {
    use super::MarkRow;

    #[test]
    fn a_dive_without_a_survey_still_has_a_results_view_with_its_marks() {
        let view = super::ResultsView::without_survey(125.4).with_marks(
            "Fly the box",
            false,
            vec![MarkRow::new(
                "depth_rms_m",
                Some(1.2),
                Some(0.5),
                None,
                false,
            )],
        );
        assert_eq!(view.headline.dive_time, super::mm_ss(125.4));
        assert!(view.rows.is_empty() && view.gallery.is_empty());
        assert_eq!(view.drill, Some(("Fly the box".to_owned(), false)));
        assert_eq!(view.marks.len(), 1);
    }

    #[test]
    fn a_marks_row_says_its_value_bound_and_verdict() {
        let below = MarkRow::new("depth_rms_m", Some(0.31234), Some(0.5), None, true);
        assert_eq!(
            (below.value.as_str(), below.mark.as_str(), below.passed),
            ("0.312", "≤ 0.5", true)
        );
        let above = MarkRow::new("captured", Some(9.0), None, Some(12.0), false);
        assert_eq!(
            (above.value.as_str(), above.mark.as_str()),
            ("9.000", "≥ 12")
        );
        let missing = MarkRow::new("path_rms_m", None, Some(1.0), None, false);
        assert_eq!(missing.value, "—");
    }
}

//! `DIR/report.html`: a dive report an assessor can file, one
//! self-contained file (styles, drawings and photographs inline, no
//! reference outside it): the drill, its metrics against the marks, the
//! track in plan and in depth, the umbilical over time, the gallery's
//! thumbnails and the command that replays the dive.

use std::fmt::Write as _;
use std::path::Path;

use base64::Engine as _;
use roview_sim::TetherState;

use crate::error::DiveError;
use crate::plan::Outline;
use crate::results::DiveResults;

/// Thumbnails a report carries at most (a survey has tens of points).
pub const MAX_THUMBNAILS: usize = 64;
/// A thumbnail's width, px (a quarter of the 960 px photographs).
const THUMB_W: u32 = 240;

/// What the report draws besides the results.
pub struct ReportData<'a> {
    /// The dive's results.
    pub results: &'a DiveResults,
    /// [t, east, north, depth] over the dive.
    pub track: &'a [[f64; 4]],
    /// [t, paid out m, state (0 slack, 1 reach limit, 2 snagged), strain].
    pub tether: &'a [[f64; 4]],
    /// The structure, on the plan.
    pub structures: &'a [Outline],
    /// The dive's folder (the replay command names its log).
    pub dir: &'a Path,
}

/// The code the tether trace keeps for a state.
pub fn state_code(s: TetherState) -> f64 {
    match s {
        TetherState::Slack => 0.0,
        TetherState::ReachLimit => 1.0,
        TetherState::Snagged => 2.0,
    }
}

/// Writes `dir/report.html`.
pub fn write_report(data: &ReportData<'_>) -> Result<(), DiveError> {
    let path = data.dir.join("report.html");
    std::fs::write(&path, html(data)).map_err(DiveError::write(&path))
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The whole page.
pub fn html(d: &ReportData<'_>) -> String {
    let r = d.results;
    let a = &r.assessment;
    let title = a.drill.clone().unwrap_or_else(|| r.source.clone());
    let mut out = String::new();
    let _ = write!(
        out,
        "<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>ROView dive report: {t}</title><style>{STYLE}</style></head><body>\
         <h1>{t}</h1><p class=\"meta\">{source} · {outcome} · {time:.0} s simulated · {vis:.0} m visibility · LoF {lof}</p>",
        t = escape(&title),
        source = escape(&r.source),
        outcome = format!("{:?}", r.outcome).to_lowercase(),
        time = r.summary.sim_time_s,
        vis = r.visibility_m,
        lof = r.fouling_lof,
    );
    if let Some(m) = &r.mission {
        let _ = write!(
            out,
            "<p class=\"meta\">Survey: grade {:?}, score {} of {}, {} of {} points photographed</p>",
            m.grade, m.score, m.score_max, m.captured, m.total
        );
    }
    out += &metrics_table(d);
    out += "<h2>Track</h2><div class=\"row\">";
    out += &plan_svg(d);
    out += &depth_svg(d.track);
    out += "</div>";
    if !d.tether.is_empty() {
        out += "<h2>Umbilical</h2>";
        out += &tether_svg(d.tether);
    }
    out += &gallery(d);
    let log = d.dir.join("inputs.log");
    let _ = writeln!(
        out,
        "<h2>Replay</h2><pre id=\"replay\">roview replay --log {} --out {}</pre></body></html>",
        escape(&log.display().to_string()),
        escape(&d.dir.join("replay").display().to_string())
    );
    out
}

const STYLE: &str = "body{font-family:system-ui,sans-serif;margin:24px;color:#111;max-width:1100px}\
h1{font-size:1.4rem;margin:0 0 4px}h2{font-size:1.1rem;margin:22px 0 8px}.meta{color:#444;margin:2px 0}\
table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:4px 10px;text-align:left;font-variant-numeric:tabular-nums}\
.pass{color:#166534;font-weight:600}.fail{color:#b91c1c;font-weight:600}.row{display:flex;gap:16px;flex-wrap:wrap}\
svg{border:1px solid #ccc;background:#f7fafb}.thumbs{display:flex;flex-wrap:wrap;gap:8px}.thumbs figure{margin:0}\
figcaption{font-size:.8rem;color:#444;max-width:240px}pre{background:#f2f2f2;padding:8px}";

fn metrics_table(d: &ReportData<'_>) -> String {
    let a = &d.results.assessment;
    let mut out = String::from("<h2>Assessment</h2>");
    if let Some(passed) = a.passed {
        let _ = write!(
            out,
            "<p class=\"{}\">{}</p>",
            if passed { "pass" } else { "fail" },
            if passed {
                "Passed every mark"
            } else {
                "Failed a mark"
            }
        );
    }
    out += "<table id=\"metrics\"><tr><th>metric</th><th>value</th><th>mark</th><th></th></tr>";
    for m in &a.metrics {
        let mark = a.thresholds.iter().find(|j| j.threshold.metric == m.metric);
        let (bound, verdict) = match mark {
            Some(j) => (
                match (j.threshold.pass_below, j.threshold.pass_above) {
                    (Some(b), _) => format!("≤ {b}"),
                    (_, Some(a)) => format!("≥ {a}"),
                    _ => String::new(),
                },
                if j.passed {
                    "<span class=\"pass\">pass</span>"
                } else {
                    "<span class=\"fail\">fail</span>"
                },
            ),
            None => (String::new(), ""),
        };
        let _ = write!(
            out,
            "<tr><td>{}</td><td>{:.3}</td><td>{bound}</td><td>{verdict}</td></tr>",
            m.metric.name(),
            m.value
        );
    }
    // A mark whose metric the dive could not compute fails.
    for j in a.thresholds.iter().filter(|j| j.value.is_none()) {
        let _ = write!(
            out,
            "<tr><td>{}</td><td>—</td><td></td><td><span class=\"fail\">fail</span></td></tr>",
            j.threshold.metric.name()
        );
    }
    out + "</table>"
}

/// A polyline's points attribute.
fn points_attr(pts: impl Iterator<Item = (f64, f64)>) -> String {
    let mut s = String::new();
    for (x, y) in pts {
        let _ = write!(s, "{x:.1},{y:.1} ");
    }
    s
}

fn plan_svg(d: &ReportData<'_>) -> String {
    let (w, h) = (520.0, 420.0);
    let mut xs: Vec<f64> = d.track.iter().map(|p| p[1]).collect();
    let mut ys: Vec<f64> = d.track.iter().map(|p| p[2]).collect();
    for s in d
        .structures
        .iter()
        .filter(|s| s.name.starts_with("vessel") || s.name == "obstacle")
    {
        xs.extend(s.polygon.iter().map(|p| p[0]));
        ys.extend(s.polygon.iter().map(|p| p[1]));
    }
    if xs.is_empty() {
        xs.push(0.0);
        ys.push(0.0);
    }
    let (x0, x1) = (
        xs.iter().copied().fold(f64::MAX, f64::min) - 5.0,
        xs.iter().copied().fold(f64::MIN, f64::max) + 5.0,
    );
    let (y0, y1) = (
        ys.iter().copied().fold(f64::MAX, f64::min) - 5.0,
        ys.iter().copied().fold(f64::MIN, f64::max) + 5.0,
    );
    let scale = (w / (x1 - x0)).min(h / (y1 - y0));
    let px = |e: f64, n: f64| {
        (
            w / 2.0 + (e - (x0 + x1) / 2.0) * scale,
            h / 2.0 - (n - (y0 + y1) / 2.0) * scale,
        )
    };
    let mut out = format!(
        "<svg id=\"track\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" role=\"img\" aria-label=\"the track in plan\">"
    );
    for s in d.structures {
        let _ = write!(
            out,
            "<polygon points=\"{}\" fill=\"#d5dde0\" stroke=\"#778\" stroke-width=\"1\"/>",
            points_attr(s.polygon.iter().map(|p| px(p[0], p[1])))
        );
    }
    let _ = write!(
        out,
        "<polyline points=\"{}\" fill=\"none\" stroke=\"#1d4ed8\" stroke-width=\"2\"/>",
        points_attr(d.track.iter().map(|p| px(p[1], p[2])))
    );
    if let (Some(a), Some(b)) = (d.track.first(), d.track.last()) {
        let (sx, sy) = px(a[1], a[2]);
        let (ex, ey) = px(b[1], b[2]);
        let _ = write!(
            out,
            "<circle cx=\"{sx:.1}\" cy=\"{sy:.1}\" r=\"4\" fill=\"#16a34a\"/><circle cx=\"{ex:.1}\" cy=\"{ey:.1}\" r=\"4\" fill=\"#dc2626\"/>"
        );
    }
    let _ = write!(
        out,
        "<text x=\"8\" y=\"16\" font-size=\"12\">plan, {:.0} m across; start green, end red</text></svg>",
        (x1 - x0).max(y1 - y0)
    );
    out
}

/// A strip over time: `value` of each sample against its time.
fn time_strip(
    id: &str,
    label: &str,
    samples: &[[f64; 4]],
    value: impl Fn(&[f64; 4]) -> f64,
    down: bool,
) -> String {
    let (w, h) = (520.0, 160.0);
    let mut out = format!(
        "<svg id=\"{id}\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" role=\"img\" aria-label=\"{label}\">"
    );
    if let (Some(first), Some(last)) = (samples.first(), samples.last()) {
        let (t0, t1) = (first[0], last[0].max(first[0] + 1.0));
        let vmax = samples.iter().map(&value).fold(1.0f64, f64::max);
        let y = |v: f64| {
            if down {
                20.0 + v / vmax * (h - 30.0)
            } else {
                h - 10.0 - v / vmax * (h - 30.0)
            }
        };
        let _ = write!(
            out,
            "<polyline points=\"{}\" fill=\"none\" stroke=\"#0f766e\" stroke-width=\"2\"/>",
            points_attr(
                samples
                    .iter()
                    .map(|s| (40.0 + (s[0] - t0) / (t1 - t0) * (w - 50.0), y(value(s))))
            )
        );
        let _ = write!(
            out,
            "<text x=\"8\" y=\"14\" font-size=\"12\">{label}: 0–{vmax:.1}, over {:.0} s</text>",
            t1 - t0
        );
    }
    out + "</svg>"
}

fn depth_svg(track: &[[f64; 4]]) -> String {
    time_strip("depth", "depth, m", track, |s| s[3].max(0.0), true)
}

fn tether_svg(tether: &[[f64; 4]]) -> String {
    let mut out = time_strip("tether", "umbilical paid out, m", tether, |s| s[1], false);
    // The states as bands under it.
    let (w, t0, t1) = (
        520.0,
        tether[0][0],
        tether[tether.len() - 1][0].max(tether[0][0] + 1.0),
    );
    out += &format!("<svg id=\"tether-state\" width=\"{w}\" height=\"18\" viewBox=\"0 0 {w} 18\">");
    for pair in tether.windows(2) {
        let colour = match pair[0][2] as u8 {
            0 => "#86efac",
            1 => "#fde047",
            _ => "#f87171",
        };
        let x = 40.0 + (pair[0][0] - t0) / (t1 - t0) * (w - 50.0);
        let x2 = 40.0 + (pair[1][0] - t0) / (t1 - t0) * (w - 50.0);
        let _ = write!(
            out,
            "<rect x=\"{x:.1}\" y=\"2\" width=\"{:.1}\" height=\"14\" fill=\"{colour}\"/>",
            (x2 - x).max(0.5)
        );
    }
    out + "</svg><p class=\"meta\">green slack, yellow at the reach limit, red snagged</p>"
}

fn gallery(d: &ReportData<'_>) -> String {
    let entries = &d.results.gallery;
    if entries.is_empty() {
        return String::new();
    }
    let mut out = String::from("<h2>Gallery</h2><div class=\"thumbs\">");
    for g in entries.iter().take(MAX_THUMBNAILS) {
        let Some(png) = thumbnail(&g.path) else {
            continue;
        };
        let b64 = base64::engine::general_purpose::STANDARD.encode(png);
        let _ = write!(
            out,
            "<figure><img alt=\"{alt}\" width=\"{THUMB_W}\" src=\"data:image/png;base64,{b64}\"><figcaption>{t:.0} s: {alt}</figcaption></figure>",
            alt = escape(&g.components.join(", ")),
            t = g.time_s
        );
    }
    out + "</div>"
}

/// A photograph shrunk to [`THUMB_W`] wide (a box filter), as PNG bytes;
/// none when it cannot be read.
fn thumbnail(path: &Path) -> Option<Vec<u8>> {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).ok()?));
    let mut reader = decoder.read_info().ok()?;
    let mut buf = vec![0; reader.output_buffer_size()?];
    let info = reader.next_frame(&mut buf).ok()?;
    let channels = match info.color_type {
        png::ColorType::Rgba => 4,
        png::ColorType::Rgb => 3,
        _ => return None,
    };
    let (w, h) = (info.width, info.height);
    let k = (w / THUMB_W).max(1);
    let (tw, th) = (w / k, h / k);
    let mut out = Vec::with_capacity((tw * th * 3) as usize);
    for y in 0..th {
        for x in 0..tw {
            for c in 0..3 {
                let mut s = 0u32;
                for dy in 0..k {
                    for dx in 0..k {
                        let i = (((y * k + dy) * w + x * k + dx) * channels + c) as usize;
                        s += u32::from(buf[i]);
                    }
                }
                out.push((s / (k * k)) as u8);
            }
        }
    }
    let mut png_bytes = Vec::new();
    let mut enc = png::Encoder::new(&mut png_bytes, tw, th);
    enc.set_color(png::ColorType::Rgb);
    enc.write_header().ok()?.write_image_data(&out).ok()?;
    Some(png_bytes)
}

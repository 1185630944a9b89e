//! The launch menu's progress window: a trainee's recorded dives (from
//! the record in the data folder) as a table, and each metric plotted
//! over the dives with its mark, so trainee and instructor see the
//! trend.

use egui::{Align2, Color32, RichText, Stroke, pos2, vec2};
use roview_record::{DiveEntry, Record, utc_minutes};

use crate::game::hud::ACCENT;

/// Metrics plotted at most (a drill has a handful).
const MAX_PLOTS: usize = 12;

/// A metric over the dives: its name, its value in each (a gap where a
/// dive lacks it) and its mark (the bound, whether it is an upper one).
type Series = (String, Vec<Option<f64>>, Option<(f64, bool)>);

/// What the window shows.
pub struct ProgressPanel {
    /// Whose.
    pub trainee: String,
    /// Their dives, oldest first.
    pub dives: Vec<DiveEntry>,
    /// Why nothing could be read, when it could not.
    pub problem: Option<String>,
}

impl ProgressPanel {
    /// Reads `trainee`'s dives from the record.
    pub fn load(trainee: &str) -> Self {
        let trainee = trainee.trim().to_owned();
        let mut panel = Self {
            trainee: trainee.clone(),
            dives: Vec::new(),
            problem: None,
        };
        if trainee.is_empty() {
            panel.problem = Some("Type a trainee's name first.".into());
            return panel;
        }
        let Some(path) = crate::record_cmd::record_path().filter(|p| p.exists()) else {
            panel.problem = Some("No dives recorded yet.".into());
            return panel;
        };
        match Record::open(&path).and_then(|r| r.dives(Some(&trainee))) {
            Ok(dives) => panel.dives = dives,
            Err(e) => panel.problem = Some(e.to_string()),
        }
        panel
    }

    /// The metrics to plot: those any dive judged against a mark, then
    /// the rest, each with its values over the dives (a gap where a dive
    /// lacks it) and its mark.
    fn series(&self) -> Vec<Series> {
        let mut names: Vec<String> = Vec::new();
        for judged in [true, false] {
            for d in &self.dives {
                for m in d.metrics.iter().filter(|m| m.passed.is_some() == judged) {
                    if !names.contains(&m.name) {
                        names.push(m.name.clone());
                    }
                }
            }
        }
        names.truncate(MAX_PLOTS);
        names
            .into_iter()
            .map(|name| {
                let values = self
                    .dives
                    .iter()
                    .map(|d| d.metrics.iter().find(|m| m.name == name).map(|m| m.value))
                    .collect();
                let mark = self.dives.iter().rev().find_map(|d| {
                    let m = d.metrics.iter().find(|m| m.name == name)?;
                    m.pass_below
                        .map(|b| (b, true))
                        .or(m.pass_above.map(|a| (a, false)))
                });
                (name, values, mark)
            })
            .collect()
    }
}

/// Draws the window; true when it is closed.
pub fn window(ctx: &egui::Context, panel: &ProgressPanel) -> bool {
    let mut open = true;
    egui::Window::new(format!("Progress: {}", panel.trainee))
        .collapsible(false)
        .open(&mut open)
        .anchor(Align2::RIGHT_TOP, vec2(-32.0, 24.0))
        .default_width(560.0)
        .show(ctx, |ui| {
            if let Some(p) = &panel.problem {
                ui.label(p);
                return;
            }
            if panel.dives.is_empty() {
                ui.label("No dives recorded for this trainee yet.");
                return;
            }
            egui::ScrollArea::vertical()
                .max_height(220.0)
                .show(ui, |ui| {
                    egui::Grid::new("progress-dives")
                        .striped(true)
                        .show(ui, |ui| {
                            for h in ["recorded (UTC)", "drill or scenario", "grade", "passed"] {
                                ui.label(RichText::new(h).strong());
                            }
                            ui.end_row();
                            for d in panel.dives.iter().rev() {
                                ui.label(utc_minutes(d.recorded_unix_s));
                                let what = d.drill.clone().unwrap_or_else(|| {
                                    std::path::Path::new(&d.source)
                                        .file_name()
                                        .map_or(d.source.clone(), |n| {
                                            n.to_string_lossy().into_owned()
                                        })
                                });
                                ui.label(what);
                                ui.label(d.grade.as_deref().unwrap_or("–"));
                                ui.label(match d.passed {
                                    Some(true) => "yes",
                                    Some(false) => "no",
                                    None => "–",
                                });
                                ui.end_row();
                            }
                        });
                });
            ui.separator();
            ui.label(RichText::new("Each metric over the dives (dashed: its mark)").strong());
            ui.horizontal_wrapped(|ui| {
                for (name, values, mark) in panel.series() {
                    plot(ui, &name, &values, mark);
                }
            });
        });
    !open
}

/// One metric's values over the dives, with its mark as a dashed line.
fn plot(ui: &mut egui::Ui, name: &str, values: &[Option<f64>], mark: Option<(f64, bool)>) {
    let (w, h) = (170.0, 78.0);
    let (rect, _) = ui.allocate_exact_size(vec2(w, h), egui::Sense::hover());
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 4.0, Color32::from_rgba_unmultiplied(12, 26, 32, 220));
    painter.text(
        rect.left_top() + vec2(4.0, 2.0),
        Align2::LEFT_TOP,
        name,
        egui::FontId::proportional(11.0),
        Color32::LIGHT_GRAY,
    );
    let present: Vec<f64> = values
        .iter()
        .flatten()
        .copied()
        .chain(mark.map(|m| m.0))
        .collect();
    if present.is_empty() {
        return;
    }
    let lo = present.iter().copied().fold(f64::MAX, f64::min).min(0.0);
    let hi = present
        .iter()
        .copied()
        .fold(f64::MIN, f64::max)
        .max(lo + 1e-9);
    let plot = egui::Rect::from_min_max(
        rect.left_top() + vec2(6.0, 18.0),
        rect.right_bottom() - vec2(6.0, 6.0),
    );
    let x = |i: usize| {
        plot.left()
            + plot.width()
                * if values.len() > 1 {
                    i as f32 / (values.len() - 1) as f32
                } else {
                    0.5
                }
    };
    let y = |v: f64| plot.bottom() - plot.height() * ((v - lo) / (hi - lo)) as f32;
    if let Some((m, _)) = mark {
        painter.add(egui::Shape::dashed_line(
            &[pos2(plot.left(), y(m)), pos2(plot.right(), y(m))],
            Stroke::new(1.0, Color32::from_rgb(253, 224, 71)),
            4.0,
            3.0,
        ));
    }
    let points: Vec<egui::Pos2> = values
        .iter()
        .enumerate()
        .filter_map(|(i, v)| v.map(|v| pos2(x(i), y(v))))
        .collect();
    painter.add(egui::Shape::line(points.clone(), Stroke::new(1.5, ACCENT)));
    for (p, v) in points.iter().zip(values.iter().flatten()) {
        let good = mark.is_none_or(|(m, below)| if below { *v <= m } else { *v >= m });
        painter.circle_filled(
            *p,
            2.5,
            if good {
                ACCENT
            } else {
                Color32::from_rgb(248, 113, 113)
            },
        );
    }
}

#[cfg(test)]
mod tests {
    use roview_record::MetricEntry;

    use super::*;

    fn dive(k: i64, depth: f64, with_mark: bool) -> DiveEntry {
        DiveEntry {
            trainee: "Ada".into(),
            recorded_unix_s: k,
            source: "box.toml".into(),
            drill: Some("Fly the box".into()),
            outcome: "completed".into(),
            grade: None,
            score: None,
            passed: Some(depth <= 0.5),
            sim_time_s: 100.0,
            folder: None,
            metrics: vec![
                MetricEntry {
                    name: "time_s".into(),
                    value: 100.0,
                    pass_below: None,
                    pass_above: None,
                    passed: None,
                },
                MetricEntry {
                    name: "depth_rms_m".into(),
                    value: depth,
                    pass_below: with_mark.then_some(0.5),
                    pass_above: None,
                    passed: with_mark.then_some(depth <= 0.5),
                },
            ],
        }
    }

    #[test]
    fn the_marked_metrics_are_plotted_first_with_their_mark_and_gaps() {
        let mut older = dive(1, 0.9, true);
        older.metrics.retain(|m| m.name == "time_s");
        let panel = ProgressPanel {
            trainee: "Ada".into(),
            dives: vec![older, dive(2, 0.7, true), dive(3, 0.3, true)],
            problem: None,
        };
        let series = panel.series();
        assert_eq!(series[0].0, "depth_rms_m");
        assert_eq!(series[0].1, vec![None, Some(0.7), Some(0.3)]);
        assert_eq!(series[0].2, Some((0.5, true)));
        assert_eq!(series[1].0, "time_s");
        assert_eq!(series[1].2, None);
    }
}

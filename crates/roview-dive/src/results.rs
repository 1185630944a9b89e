//! `results.json`: one schema for every front end.

use std::io::Write;
use std::path::Path;

use roview_mission::MissionResults;
use roview_sim::RunSummary;
use serde::Serialize;

use crate::assessment::Assessment;
use crate::error::DiveError;
use crate::gallery::GalleryEntry;
use crate::survey::AutopilotReport;

/// How a dive ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// The log or the scenario ran to its end, or every point was
    /// captured, or the autopilot handled every point.
    Completed,
    /// The pilot ended the dive (surfaced, or quit the game).
    Ended,
    /// SIGINT or SIGTERM ended it between two whole steps.
    Interrupted,
    /// The physics state went non-finite; the outputs cover the steps
    /// before it.
    NonFinite,
}

/// What `results.json` holds: the run's summary (flattened), where it
/// came from, how it ended, the water and fouling it was flown in, the
/// survey's score, the autopilot's report and the gallery.
#[derive(Clone, Debug, Serialize)]
pub struct DiveResults {
    /// Steps, distance, depth, the umbilical's figures.
    #[serde(flatten)]
    pub summary: RunSummary,
    /// The scenario or log, as the user named it.
    pub source: String,
    /// How it ended.
    pub outcome: Outcome,
    /// The vessel surveyed, if any.
    pub vessel: Option<String>,
    /// Horizontal visibility, m.
    pub visibility_m: f64,
    /// Level of Fouling, 0–5.
    pub fouling_lof: u8,
    /// The survey's results, when there was a vessel.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mission: Option<MissionResults>,
    /// The autopilot's plan and how it went, when it flew.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub autopilot: Option<AutopilotReport>,
    /// The photographs, in the order taken.
    pub gallery: Vec<GalleryEntry>,
    /// The metrics a school assesses a pilot on, and a drill's marks.
    pub assessment: Assessment,
}

impl DiveResults {
    /// The dive as the trainee's record keeps it: who, when (Unix
    /// seconds, the caller's clock), the outcome, the survey's grade and
    /// score, every metric with its mark, and the dive's folder.
    pub fn record_entry(
        &self,
        trainee: &str,
        recorded_unix_s: i64,
        folder: Option<&Path>,
    ) -> roview_record::DiveEntry {
        let a = &self.assessment;
        let metrics = a
            .metrics
            .iter()
            .map(|m| {
                let mark = a.thresholds.iter().find(|j| j.threshold.metric == m.metric);
                roview_record::MetricEntry {
                    name: m.metric.name().to_owned(),
                    value: m.value,
                    pass_below: mark.and_then(|j| j.threshold.pass_below),
                    pass_above: mark.and_then(|j| j.threshold.pass_above),
                    passed: mark.map(|j| j.passed),
                }
            })
            .collect();
        roview_record::DiveEntry {
            trainee: trainee.to_owned(),
            recorded_unix_s,
            source: self.source.clone(),
            drill: a.drill.clone(),
            outcome: serde_json::to_value(self.outcome)
                .ok()
                .and_then(|v| v.as_str().map(str::to_owned))
                .unwrap_or_default(),
            grade: self.mission.as_ref().map(|m| format!("{:?}", m.grade)),
            score: self.mission.as_ref().map(|m| i64::from(m.score)),
            passed: a.passed,
            sim_time_s: self.summary.sim_time_s,
            folder: folder.map(|f| f.display().to_string()),
            metrics,
        }
    }

    /// Writes the results as pretty JSON to `path`.
    pub fn write(&self, path: &Path) -> Result<(), DiveError> {
        let mut file = std::fs::File::create(path).map_err(DiveError::write(path))?;
        serde_json::to_writer_pretty(&mut file, self)
            .map_err(std::io::Error::from)
            .and_then(|()| file.write_all(b"\n"))
            .map_err(DiveError::write(path))
    }
}

/// Most bytes of a `results.json` read back (a survey of a few hundred
/// points with its captures is tens of kB).
pub const MAX_RESULTS_BYTES: u64 = 16 << 20;

/// A dive's results read back from its folder: what the results screen
/// needs to show it again.
#[derive(Clone, Debug, serde::Deserialize)]
pub struct SavedDive {
    /// The vessel surveyed.
    #[serde(default)]
    pub vessel: Option<String>,
    /// The survey's results.
    #[serde(default)]
    pub mission: Option<MissionResults>,
    /// The photographs.
    #[serde(default)]
    pub gallery: Vec<SavedImage>,
    /// The assessment (absent in results written before dives had one).
    #[serde(default)]
    pub assessment: Option<SavedAssessment>,
}

/// A dive's assessment read back: its drill's marks as judged.
#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
pub struct SavedAssessment {
    /// The drill's name.
    #[serde(default)]
    pub drill: Option<String>,
    /// The marks.
    #[serde(default)]
    pub thresholds: Vec<SavedMark>,
    /// Whether every mark passed.
    #[serde(default)]
    pub passed: Option<bool>,
}

/// One mark as judged.
#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize)]
pub struct SavedMark {
    /// Its metric.
    pub metric: roview_sim::Metric,
    /// Passes at or below.
    #[serde(default)]
    pub pass_below: Option<f64>,
    /// Passes at or above.
    #[serde(default)]
    pub pass_above: Option<f64>,
    /// The dive's value, when it had one.
    #[serde(default)]
    pub value: Option<f64>,
    /// Whether it passed.
    pub passed: bool,
}

impl Assessment {
    /// The marks as the results screen shows them (the saved shape).
    pub fn saved(&self) -> SavedAssessment {
        SavedAssessment {
            drill: self.drill.clone(),
            thresholds: self
                .thresholds
                .iter()
                .map(|j| SavedMark {
                    metric: j.threshold.metric,
                    pass_below: j.threshold.pass_below,
                    pass_above: j.threshold.pass_above,
                    value: j.value,
                    passed: j.passed,
                })
                .collect(),
            passed: self.passed,
        }
    }
}

/// One photograph of a saved dive.
#[derive(Clone, Debug, serde::Deserialize)]
pub struct SavedImage {
    /// The PNG's name in the gallery folder.
    pub image: String,
    /// The components it captured.
    #[serde(default)]
    pub components: Vec<String>,
    /// Sim time of the shutter, s.
    #[serde(default)]
    pub time_s: f64,
}

/// Why a saved dive cannot be shown.
#[derive(Debug, thiserror::Error)]
pub enum SavedDiveError {
    /// The file could not be read.
    #[error("cannot read {path}: {source}")]
    Read {
        /// The file.
        path: std::path::PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file is over [`MAX_RESULTS_BYTES`].
    #[error("{path}: larger than the {MAX_RESULTS_BYTES}-byte limit")]
    TooBig {
        /// The file.
        path: std::path::PathBuf,
    },
    /// Not the results of a dive.
    #[error("{path}:{line}:{column}: {message}")]
    Parse {
        /// The file.
        path: std::path::PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// A gallery entry names a file outside the gallery folder.
    #[error("{path}: gallery image {image:?} is not a plain file name")]
    BadImage {
        /// The file.
        path: std::path::PathBuf,
        /// The name.
        image: String,
    },
}

impl SavedDive {
    /// Reads `dir/results.json`; each photograph's path is then
    /// `dir/gallery/<image>`.
    pub fn load(dir: &Path) -> Result<Self, SavedDiveError> {
        use std::io::Read;
        let path = dir.join("results.json");
        let read = |source| SavedDiveError::Read {
            path: path.clone(),
            source,
        };
        let file = std::fs::File::open(&path).map_err(read)?;
        let mut text = Vec::new();
        file.take(MAX_RESULTS_BYTES + 1)
            .read_to_end(&mut text)
            .map_err(read)?;
        if text.len() as u64 > MAX_RESULTS_BYTES {
            return Err(SavedDiveError::TooBig { path });
        }
        let saved: Self = serde_json::from_slice(&text).map_err(|e| SavedDiveError::Parse {
            path: path.clone(),
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        })?;
        for g in &saved.gallery {
            let plain = Path::new(&g.image).file_name() == Some(std::ffi::OsStr::new(&g.image));
            if !plain || g.image.starts_with('.') {
                return Err(SavedDiveError::BadImage {
                    path,
                    image: roview_vessel::shorten(&g.image, 60),
                });
            }
        }
        Ok(saved)
    }
}

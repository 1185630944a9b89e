//! The trainee's record from the front ends: where it lives (the user's
//! data folder, or `$ROVIEW_DATA_DIR`), saving a finished dive into it
//! (a failure is a warning: the dive's own folder is kept whatever
//! happens), and `roview progress`.

use std::path::{Path, PathBuf};

use roview_dive::DiveResults;
use roview_record::{DiveEntry, Record, utc_minutes};

use crate::app_error::AppError;

/// The record's file: `$ROVIEW_DATA_DIR/record.sqlite`, else the
/// platform's data folder's.
pub fn record_path() -> Option<PathBuf> {
    std::env::var_os("ROVIEW_DATA_DIR")
        .map(PathBuf::from)
        .or_else(roview_game::data_dir)
        .map(|d| d.join("record.sqlite"))
}

/// The trainees the record knows, by name (none without a record).
pub fn known_trainees() -> Vec<String> {
    record_path()
        .filter(|p| p.exists())
        .and_then(|p| Record::open(&p).ok())
        .and_then(|r| r.trainees().ok())
        .unwrap_or_default()
}

/// Checks `--trainee NAME` as the record will.
pub fn parse_trainee_name(s: &str) -> Result<String, String> {
    let name = s.trim();
    if name.is_empty()
        || name.chars().count() > roview_record::MAX_NAME_CHARS
        || name.chars().any(char::is_control)
    {
        return Err(format!(
            "a trainee's name is 1..={} printable characters",
            roview_record::MAX_NAME_CHARS
        ));
    }
    Ok(name.to_owned())
}

/// Adds a finished dive to `trainee`'s record; says where, or warns why
/// not (the dive's folder `folder` is kept either way).
pub fn save(results: &DiveResults, trainee: &str, folder: Option<&Path>) {
    let Some(path) = record_path() else {
        tracing::warn!(
            "no data folder for the trainee's record: the dive is in its own folder only"
        );
        return;
    };
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs() as i64);
    let entry = results.record_entry(trainee, now, folder);
    let wait = std::time::Duration::from_secs(roview_record::BUSY_WAIT_S);
    match roview_record::save_dive(&path, &entry, wait) {
        Ok(_) => tracing::info!("recorded in {}'s record ({})", trainee, path.display()),
        Err(e) => tracing::warn!("the dive is not in the record ({e}); its folder keeps it"),
    }
}

/// How `roview progress` prints.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProgressFormat {
    /// A table for people.
    Table,
    /// JSON for scripts: every dive with its metrics.
    Json,
    /// CSV: a row per dive and metric.
    Csv,
}

/// `roview progress [--trainee NAME] [--json|--csv] [--record FILE]`.
pub fn progress(
    trainee: Option<&str>,
    format: ProgressFormat,
    record: Option<PathBuf>,
) -> Result<(), AppError> {
    let path = record
        .or_else(record_path)
        .ok_or_else(|| AppError::Usage("no data folder: give --record FILE".into()))?;
    if !path.exists() {
        return Err(AppError::Usage(format!(
            "no record at {} yet: fly a dive with --trainee NAME",
            path.display()
        )));
    }
    let record = Record::open(&path).map_err(|e| AppError::Usage(e.to_string()))?;
    for w in record.warnings() {
        eprintln!("warning: {w}");
    }
    let dives = record
        .dives(trainee)
        .map_err(|e| AppError::Usage(e.to_string()))?;
    let text = match format {
        ProgressFormat::Json => serde_json::to_string_pretty(&dives).unwrap_or_default() + "\n",
        ProgressFormat::Csv => csv_of(&dives),
        ProgressFormat::Table => table_of(&dives),
    };
    crate::live::say(text.trim_end());
    Ok(())
}

fn csv_of(dives: &[DiveEntry]) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    let _ = w.write_record([
        "trainee",
        "recorded_utc",
        "source",
        "drill",
        "outcome",
        "grade",
        "score",
        "passed",
        "sim_time_s",
        "metric",
        "value",
        "pass_below",
        "pass_above",
        "metric_passed",
    ]);
    let opt = |v: Option<String>| v.unwrap_or_default();
    for d in dives {
        for m in &d.metrics {
            let _ = w.write_record([
                d.trainee.clone(),
                utc_minutes(d.recorded_unix_s),
                d.source.clone(),
                opt(d.drill.clone()),
                d.outcome.clone(),
                opt(d.grade.clone()),
                opt(d.score.map(|s| s.to_string())),
                opt(d.passed.map(|p| p.to_string())),
                d.sim_time_s.to_string(),
                m.name.clone(),
                m.value.to_string(),
                opt(m.pass_below.map(|v| v.to_string())),
                opt(m.pass_above.map(|v| v.to_string())),
                opt(m.passed.map(|p| p.to_string())),
            ]);
        }
    }
    String::from_utf8(w.into_inner().unwrap_or_default()).unwrap_or_default()
}

fn table_of(dives: &[DiveEntry]) -> String {
    if dives.is_empty() {
        return "no dives recorded".into();
    }
    let mut out = format!(
        "{:<20} {:<16} {:<34} {:>6} {:>5} {:>7}  marks failed\n",
        "trainee", "recorded (UTC)", "drill or scenario", "time s", "grade", "passed"
    );
    for d in dives {
        let what = d.drill.clone().unwrap_or_else(|| short(&d.source));
        let failed: Vec<&str> = d
            .metrics
            .iter()
            .filter(|m| m.passed == Some(false))
            .map(|m| m.name.as_str())
            .collect();
        out += &format!(
            "{:<20} {:<16} {:<34} {:>6.0} {:>5} {:>7}  {}\n",
            short(&d.trainee),
            utc_minutes(d.recorded_unix_s),
            short(&what),
            d.sim_time_s,
            d.grade.as_deref().unwrap_or("-"),
            match d.passed {
                Some(true) => "yes",
                Some(false) => "no",
                None => "-",
            },
            failed.join(", ")
        );
    }
    out
}

fn short(s: &str) -> String {
    let name = Path::new(s)
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or(s);
    name.chars().take(34).collect()
}

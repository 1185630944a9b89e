//! The trainee's record: every dive a trainee flies (the game's, and
//! headless runs given `--trainee NAME`) with its outcome, grade and
//! assessment metrics, in one SQLite file in the user's data folder, for
//! `roview progress` and the launch menu's progress screen.
//!
//! - Migrations are versioned by SQLite's `user_version`; each runs once,
//!   in a transaction.
//! - A file that is not a database, is corrupt, or comes from a newer
//!   build is renamed aside (`record.sqlite.corrupt`, `-1`, …) with a
//!   warning and a fresh one made; a dive is never lost for it (and its
//!   own folder is the caller's, untouched either way).
//! - Several processes may write at once: WAL journalling and a 10 s busy
//!   wait, each dive one transaction. A record still locked past the wait
//!   (a writer stuck) is set aside too and the dive written to a fresh
//!   one ([`save_dive`]): both files are kept.
//!
//! May depend on rusqlite (SQLite bundled), serde, thiserror and tracing;
//! it takes plain rows and knows nothing of the sim.

use std::path::{Path, PathBuf};
use std::time::Duration;

use rusqlite::{Connection, OptionalExtension, params};
use serde::Serialize;

/// The schema's version this build writes.
pub const SCHEMA_VERSION: i64 = 1;
/// The longest trainee name, characters.
pub const MAX_NAME_CHARS: usize = 64;
/// Metrics one dive carries at most.
pub const MAX_METRICS: usize = 64;
/// How long a writer waits for another's transaction, s.
pub const BUSY_WAIT_S: u64 = 10;

/// The migrations, in order: migration k takes the schema to version k.
const MIGRATIONS: [&str; 1] = ["
    CREATE TABLE trainee (
        id INTEGER PRIMARY KEY,
        name TEXT NOT NULL UNIQUE
    );
    CREATE TABLE dive (
        id INTEGER PRIMARY KEY,
        trainee_id INTEGER NOT NULL REFERENCES trainee(id),
        recorded_unix_s INTEGER NOT NULL,
        source TEXT NOT NULL,
        drill TEXT,
        outcome TEXT NOT NULL,
        grade TEXT,
        score INTEGER,
        passed INTEGER,
        sim_time_s REAL NOT NULL,
        folder TEXT
    );
    CREATE INDEX dive_by_trainee ON dive(trainee_id, recorded_unix_s);
    CREATE TABLE metric (
        dive_id INTEGER NOT NULL REFERENCES dive(id) ON DELETE CASCADE,
        name TEXT NOT NULL,
        value REAL NOT NULL,
        pass_below REAL,
        pass_above REAL,
        passed INTEGER,
        PRIMARY KEY (dive_id, name)
    );
"];

/// What went wrong with the record.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// SQLite refused (locked past the wait, the disk full, …).
    #[error("{path}: {source}")]
    Sqlite {
        /// The database.
        path: String,
        /// Why.
        source: rusqlite::Error,
    },
    /// A bad entry.
    #[error("{0}")]
    Invalid(String),
    /// The file could not be set aside.
    #[error("{path}: cannot set the broken record aside: {source}")]
    Aside {
        /// The database.
        path: String,
        /// Why.
        source: std::io::Error,
    },
}

/// One metric of a dive, and its mark when the drill had one.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MetricEntry {
    /// Its name (`depth_rms_m`, …).
    pub name: String,
    /// Its value.
    pub value: f64,
    /// The mark below which it passes.
    pub pass_below: Option<f64>,
    /// The mark above which it passes.
    pub pass_above: Option<f64>,
    /// Whether it passed its mark (none without one).
    pub passed: Option<bool>,
}

/// One dive, as the record keeps it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DiveEntry {
    /// Who flew it.
    pub trainee: String,
    /// When it was recorded, Unix seconds (the wall clock: the record is
    /// outside the simulation).
    pub recorded_unix_s: i64,
    /// The scenario or log.
    pub source: String,
    /// The drill's name, when it was one.
    pub drill: Option<String>,
    /// How it ended.
    pub outcome: String,
    /// The survey's grade.
    pub grade: Option<String>,
    /// The survey's score.
    pub score: Option<i64>,
    /// Whether every mark passed (none without marks).
    pub passed: Option<bool>,
    /// Simulated time flown, s.
    pub sim_time_s: f64,
    /// The dive's folder (results, gallery, report).
    pub folder: Option<String>,
    /// Its metrics.
    pub metrics: Vec<MetricEntry>,
}

impl DiveEntry {
    fn validate(&self) -> Result<(), RecordError> {
        let name = self.trainee.trim();
        if name.is_empty()
            || name.chars().count() > MAX_NAME_CHARS
            || name.chars().any(char::is_control)
        {
            return Err(RecordError::Invalid(format!(
                "a trainee's name is 1..={MAX_NAME_CHARS} printable characters, got {:?}",
                self.trainee
            )));
        }
        if self.metrics.len() > MAX_METRICS {
            return Err(RecordError::Invalid(format!(
                "a dive has at most {MAX_METRICS} metrics"
            )));
        }
        if let Some(m) = self.metrics.iter().find(|m| !m.value.is_finite()) {
            return Err(RecordError::Invalid(format!(
                "metric {}: not a finite value",
                m.name
            )));
        }
        Ok(())
    }
}

/// The record, open.
pub struct Record {
    path: PathBuf,
    conn: Connection,
    warnings: Vec<String>,
}

impl Record {
    /// Opens (or makes) the record at `path`, migrating it to this
    /// build's schema. A broken file is set aside and a fresh one made;
    /// [`Record::warnings`] says so.
    pub fn open(path: &Path) -> Result<Self, RecordError> {
        Self::open_waiting(path, Duration::from_secs(BUSY_WAIT_S))
    }

    /// As [`Record::open`], waiting `wait` for other writers.
    pub fn open_waiting(path: &Path, wait: Duration) -> Result<Self, RecordError> {
        if let Some(dir) = path.parent() {
            let _ = std::fs::create_dir_all(dir);
        }
        let mut warnings = Vec::new();
        match Self::open_as_is(path, wait) {
            Ok(conn) => {
                return Ok(Self {
                    path: path.into(),
                    conn,
                    warnings,
                });
            }
            Err(Broken::Locked(e)) => return Err(sqlite(path, e)),
            Err(Broken::Unusable(why)) => {
                let kept = set_aside(path).map_err(|source| RecordError::Aside {
                    path: path.display().to_string(),
                    source,
                })?;
                let warning = format!(
                    "{}: {why}; kept as {} and a new record started",
                    path.display(),
                    kept.display()
                );
                tracing::warn!("{warning}");
                warnings.push(warning);
            }
        }
        match Self::open_as_is(path, wait) {
            Ok(conn) => Ok(Self {
                path: path.into(),
                conn,
                warnings,
            }),
            Err(Broken::Locked(e)) => Err(sqlite(path, e)),
            Err(Broken::Unusable(why)) => {
                Err(RecordError::Invalid(format!("{}: {why}", path.display())))
            }
        }
    }

    fn open_as_is(path: &Path, wait: Duration) -> Result<Connection, Broken> {
        let conn = Connection::open(path).map_err(Broken::from)?;
        conn.busy_timeout(wait).map_err(Broken::from)?;
        // Reading the schema is the first touch of the file: a file that
        // is not a database fails here.
        let version: i64 = conn
            .pragma_query_value(None, "user_version", |r| r.get(0))
            .map_err(Broken::from)?;
        let integrity: String = conn
            .pragma_query_value(None, "quick_check", |r| r.get(0))
            .map_err(Broken::from)?;
        if integrity != "ok" {
            return Err(Broken::Unusable(format!(
                "the database is damaged ({integrity})"
            )));
        }
        if version > SCHEMA_VERSION {
            return Err(Broken::Unusable(format!(
                "written by a newer ROView (schema {version}, this one knows {SCHEMA_VERSION})"
            )));
        }
        conn.pragma_update(None, "journal_mode", "WAL")
            .map_err(Broken::from)?;
        conn.pragma_update(None, "foreign_keys", "ON")
            .map_err(Broken::from)?;
        migrate(&conn).map_err(Broken::from)?;
        Ok(conn)
    }

    /// What opening it had to say (a broken file set aside).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Adds a dive (and its trainee, the first time), in one transaction;
    /// its row id.
    pub fn add(&mut self, dive: &DiveEntry) -> Result<i64, RecordError> {
        dive.validate()?;
        let path = self.path.clone();
        let fail = |e| sqlite(&path, e);
        let tx = self
            .conn
            .transaction_with_behavior(rusqlite::TransactionBehavior::Immediate)
            .map_err(fail)?;
        let name = dive.trainee.trim();
        tx.execute(
            "INSERT OR IGNORE INTO trainee (name) VALUES (?1)",
            params![name],
        )
        .map_err(fail)?;
        let trainee: i64 = tx
            .query_row(
                "SELECT id FROM trainee WHERE name = ?1",
                params![name],
                |r| r.get(0),
            )
            .map_err(fail)?;
        tx.execute(
            "INSERT INTO dive (trainee_id, recorded_unix_s, source, drill, outcome, grade, score, passed, sim_time_s, folder)
             VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)",
            params![
                trainee,
                dive.recorded_unix_s,
                dive.source,
                dive.drill,
                dive.outcome,
                dive.grade,
                dive.score,
                dive.passed,
                dive.sim_time_s,
                dive.folder
            ],
        )
        .map_err(fail)?;
        let id = tx.last_insert_rowid();
        for m in &dive.metrics {
            tx.execute(
                "INSERT OR REPLACE INTO metric (dive_id, name, value, pass_below, pass_above, passed) VALUES (?1, ?2, ?3, ?4, ?5, ?6)",
                params![id, m.name, m.value, m.pass_below, m.pass_above, m.passed],
            )
            .map_err(fail)?;
        }
        tx.commit().map_err(fail)?;
        Ok(id)
    }

    /// The trainees, by name.
    pub fn trainees(&self) -> Result<Vec<String>, RecordError> {
        let fail = |e| sqlite(&self.path, e);
        let mut q = self
            .conn
            .prepare("SELECT name FROM trainee ORDER BY name")
            .map_err(fail)?;
        let names = q.query_map([], |r| r.get(0)).map_err(fail)?;
        names.collect::<Result<_, _>>().map_err(fail)
    }

    /// Every dive (of `trainee`, or everyone's), oldest first, with its
    /// metrics.
    pub fn dives(&self, trainee: Option<&str>) -> Result<Vec<DiveEntry>, RecordError> {
        let fail = |e| sqlite(&self.path, e);
        let mut q = self
            .conn
            .prepare(
                "SELECT dive.id, trainee.name, recorded_unix_s, source, drill, outcome, grade, score, passed, sim_time_s, folder
                 FROM dive JOIN trainee ON trainee.id = dive.trainee_id
                 WHERE ?1 IS NULL OR trainee.name = ?1
                 ORDER BY recorded_unix_s, dive.id",
            )
            .map_err(fail)?;
        let rows = q
            .query_map(params![trainee.map(str::trim)], |r| {
                Ok((
                    r.get::<_, i64>(0)?,
                    DiveEntry {
                        trainee: r.get(1)?,
                        recorded_unix_s: r.get(2)?,
                        source: r.get(3)?,
                        drill: r.get(4)?,
                        outcome: r.get(5)?,
                        grade: r.get(6)?,
                        score: r.get(7)?,
                        passed: r.get(8)?,
                        sim_time_s: r.get(9)?,
                        folder: r.get(10)?,
                        metrics: Vec::new(),
                    },
                ))
            })
            .map_err(fail)?
            .collect::<Result<Vec<_>, _>>()
            .map_err(fail)?;
        let mut m = self
            .conn
            .prepare("SELECT name, value, pass_below, pass_above, passed FROM metric WHERE dive_id = ?1 ORDER BY rowid")
            .map_err(fail)?;
        let mut out = Vec::with_capacity(rows.len());
        for (id, mut dive) in rows {
            dive.metrics = m
                .query_map(params![id], |r| {
                    Ok(MetricEntry {
                        name: r.get(0)?,
                        value: r.get(1)?,
                        pass_below: r.get(2)?,
                        pass_above: r.get(3)?,
                        passed: r.get(4)?,
                    })
                })
                .map_err(fail)?
                .collect::<Result<_, _>>()
                .map_err(fail)?;
            out.push(dive);
        }
        Ok(out)
    }

    /// The schema version of the open file.
    pub fn schema_version(&self) -> Result<i64, RecordError> {
        self.conn
            .pragma_query_value(None, "user_version", |r| r.get(0))
            .optional()
            .map(|v| v.unwrap_or(0))
            .map_err(|e| sqlite(&self.path, e))
    }
}

/// Adds `dive` to the record at `path`, waiting `wait` for other writers;
/// a record locked past it is set aside (with a warning) and the dive
/// written to a fresh one. The warnings of what was set aside.
pub fn save_dive(
    path: &Path,
    dive: &DiveEntry,
    wait: Duration,
) -> Result<Vec<String>, RecordError> {
    let first = Record::open_waiting(path, wait).and_then(|mut r| r.add(dive).map(|_| r.warnings));
    match first {
        Err(RecordError::Sqlite { source, .. }) if is_locked(&source) => {
            let kept = set_aside(path).map_err(|source| RecordError::Aside {
                path: path.display().to_string(),
                source,
            })?;
            let warning = format!(
                "{}: locked by another writer for over {:.1} s; kept as {} and a new record started",
                path.display(),
                wait.as_secs_f64(),
                kept.display()
            );
            tracing::warn!("{warning}");
            let mut r = Record::open_waiting(path, wait)?;
            r.add(dive)?;
            let mut warnings = vec![warning];
            warnings.extend(r.warnings);
            Ok(warnings)
        }
        other => other,
    }
}

fn is_locked(e: &rusqlite::Error) -> bool {
    matches!(
        e.sqlite_error_code(),
        Some(rusqlite::ErrorCode::DatabaseBusy | rusqlite::ErrorCode::DatabaseLocked)
    )
}

/// Why a file could not be opened as it is.
enum Broken {
    /// Another writer holds it past the wait: try later, do not touch it.
    Locked(rusqlite::Error),
    /// Not a database, damaged, or from a newer build: set it aside.
    Unusable(String),
}

impl From<rusqlite::Error> for Broken {
    fn from(e: rusqlite::Error) -> Self {
        use rusqlite::ErrorCode::{DatabaseBusy, DatabaseLocked};
        match e.sqlite_error_code() {
            Some(DatabaseBusy | DatabaseLocked) => Broken::Locked(e),
            _ => Broken::Unusable(e.to_string()),
        }
    }
}

fn sqlite(path: &Path, source: rusqlite::Error) -> RecordError {
    RecordError::Sqlite {
        path: path.display().to_string(),
        source,
    }
}

/// Runs the migrations the file has not had, each in a transaction.
fn migrate(conn: &Connection) -> rusqlite::Result<()> {
    loop {
        let version: i64 = conn.pragma_query_value(None, "user_version", |r| r.get(0))?;
        let Some(sql) = MIGRATIONS.get(version as usize) else {
            return Ok(());
        };
        conn.execute_batch(&format!(
            "BEGIN IMMEDIATE; {sql}; PRAGMA user_version = {}; COMMIT;",
            version + 1
        ))
        .or_else(|e| {
            let _ = conn.execute_batch("ROLLBACK");
            // Another process migrated it meanwhile: look again.
            let now: i64 = conn.pragma_query_value(None, "user_version", |r| r.get(0))?;
            if now > version { Ok(()) } else { Err(e) }
        })?;
    }
}

/// Renames `path` to the first free `.corrupt`, `.corrupt-1`, … name, its
/// WAL and shared-memory files with it (a locked record's last commits may
/// still be in its WAL: they go along, not away).
fn set_aside(path: &Path) -> std::io::Result<PathBuf> {
    let with = |p: &Path, suffix: &str| {
        let mut name = p.as_os_str().to_owned();
        name.push(suffix);
        PathBuf::from(name)
    };
    for n in 0u32..10_000 {
        let suffix = if n == 0 {
            ".corrupt".to_string()
        } else {
            format!(".corrupt-{n}")
        };
        let candidate = with(path, &suffix);
        if std::fs::symlink_metadata(&candidate).is_ok() {
            continue;
        }
        std::fs::rename(path, &candidate)?;
        for side in ["-wal", "-shm"] {
            let from = with(path, side);
            if from.exists() {
                std::fs::rename(&from, with(&candidate, side))?;
            }
        }
        return Ok(candidate);
    }
    Err(std::io::Error::other("no free name to keep the file under"))
}

/// A Unix time as `YYYY-MM-DD HH:MM` UTC (civil-from-days, Hinnant 2013).
pub fn utc_minutes(unix_s: i64) -> String {
    let days = unix_s.div_euclid(86_400);
    let secs = unix_s.rem_euclid(86_400);
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02} {:02}:{:02}",
        secs / 3600,
        secs % 3600 / 60
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unix_times_read_as_utc_dates() {
        assert_eq!(utc_minutes(0), "1970-01-01 00:00");
        assert_eq!(utc_minutes(951_782_400), "2000-02-29 00:00");
        assert_eq!(utc_minutes(1_797_432_492), "2026-12-16 14:48");
    }
}

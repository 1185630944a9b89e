//! The dive's record on disk: `inputs.log` (every command change, written
//! as it happens, so a killed run keeps what it had) and, when asked,
//! `telemetry.csv` (one row per fixed step: the sim's truth, then what
//! the sensors read, side by side), and `events.jsonl` (the console's
//! event list, a JSON object a line, flushed as each comes).

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use roview_sim::{Command, InputLog, Telemetry};

use crate::error::DiveError;
use crate::navigation::NavigationRow;

/// Writes a dive's command log and telemetry as it goes.
pub struct Recorder {
    /// Every command the dive took, as changes (what replays it).
    flown: InputLog,
    /// `inputs.log` being written, when the dive has a folder.
    log: Option<(PathBuf, BufWriter<File>)>,
    written: usize,
    csv: Option<(PathBuf, csv::Writer<BufWriter<File>>)>,
    events: Option<(PathBuf, File)>,
}

impl Recorder {
    /// A record kept in memory only (a dive with no folder).
    pub fn in_memory(world: &InputLog) -> Self {
        let mut flown = InputLog::new(world.config.clone(), world.steps);
        flown.look = world.look.clone();
        Self {
            flown,
            log: None,
            written: 0,
            csv: None,
            events: None,
        }
    }

    /// Starts `dir/inputs.log` (the header of `world`, its look and its
    /// planned steps) and, with `telemetry`, `dir/telemetry.csv` with its
    /// header; makes `dir`.
    pub fn start(dir: &Path, world: &InputLog, telemetry: bool) -> Result<Self, DiveError> {
        std::fs::create_dir_all(dir).map_err(DiveError::write(dir))?;
        let mut record = Self::in_memory(world);
        let log_path = dir.join("inputs.log");
        let file = File::create(&log_path).map_err(DiveError::write(&log_path))?;
        let mut log = BufWriter::new(file);
        record
            .flown
            .write_header(&mut log)
            .map_err(DiveError::write(&log_path))?;
        record.log = Some((log_path, log));
        let events_path = dir.join("events.jsonl");
        let events = File::create(&events_path).map_err(DiveError::write(&events_path))?;
        record.events = Some((events_path, events));
        if telemetry {
            let path = dir.join("telemetry.csv");
            let file = File::create(&path).map_err(DiveError::write(&path))?;
            let mut csv = csv::WriterBuilder::new()
                .has_headers(false)
                .from_writer(BufWriter::new(file));
            csv.write_record(Telemetry::COLUMNS.iter().chain(&NavigationRow::COLUMNS))
                .map_err(|e| DiveError::write(&path)(e.into()))?;
            record.csv = Some((path, csv));
        }
        Ok(record)
    }

    /// Records the step's command (a change is appended to the log) and
    /// its telemetry row: the sim's truth, then the sensors' readings.
    pub fn record(
        &mut self,
        step: u64,
        command: Command,
        row: &Telemetry,
        navigation: &NavigationRow,
    ) -> Result<(), DiveError> {
        self.flown.record(step, command);
        if let Some((path, log)) = self.log.as_mut() {
            while let Some((at, c)) = self.flown.commands.get(self.written) {
                InputLog::write_entry(&mut *log, *at, c).map_err(DiveError::write(path))?;
                self.written += 1;
            }
        }
        if let Some((path, csv)) = self.csv.as_mut() {
            csv.serialize((row, navigation))
                .map_err(|e| DiveError::write(path)(e.into()))?;
        }
        Ok(())
    }

    /// Appends an event to `events.jsonl`, written through at once (an
    /// event is rare; a killed run keeps every one).
    pub fn event(&mut self, event: &crate::lesson::DiveEvent) -> Result<(), DiveError> {
        if let Some((path, file)) = self.events.as_mut() {
            let mut line =
                serde_json::to_vec(event).map_err(|e| DiveError::write(path)(e.into()))?;
            line.push(b'\n');
            file.write_all(&line).map_err(DiveError::write(path))?;
        }
        Ok(())
    }

    /// The commands so far.
    pub fn flown(&self) -> &InputLog {
        &self.flown
    }

    /// Closes the record of a dive of `steps` steps: the telemetry is
    /// flushed and the log rewritten with the steps flown (what a replay
    /// runs), so it replays this dive bit for bit.
    pub fn finish(&mut self, steps: u64) -> Result<InputLog, DiveError> {
        if let Some((path, csv)) = self.csv.as_mut() {
            csv.flush().map_err(DiveError::write(path))?;
        }
        self.flown.steps = steps;
        if let Some((path, mut log)) = self.log.take() {
            log.flush().map_err(DiveError::write(&path))?;
            drop(log);
            let file = File::create(&path).map_err(DiveError::write(&path))?;
            self.flown
                .write(BufWriter::new(file))
                .map_err(DiveError::write(&path))?;
        }
        Ok(self.flown.clone())
    }
}

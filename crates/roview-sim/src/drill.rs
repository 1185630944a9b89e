//! A drill's track and its pass marks: what a scenario's `[drill]` asks
//! the pilot to fly (a depth, a heading, a path, a station to hold) and
//! its `[[assessment]]` thresholds, each on a [`Metric`] of the dive.
//! The metrics themselves are computed by the dive (roview-dive's
//! `assessment`); the drill rides in the log's look so a replay is
//! assessed the same.

use serde::{Deserialize, Serialize};

/// Waypoints a drill's path has at most.
pub const MAX_PATH_POINTS: usize = 64;
/// `[[assessment]]` entries a scenario has at most.
pub const MAX_ASSESSMENTS: usize = 32;

/// What a drill asks to be flown. Every field is optional: a metric
/// whose reference is missing is not computed.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DrillSpec {
    /// The drill's name, for the results and the record.
    pub name: String,
    /// Assessed from this time on, s (the run-in before it is free).
    pub from_s: f64,
    /// The depth to hold, m.
    pub depth_m: Option<f64>,
    /// The heading to hold, degrees.
    pub heading_deg: Option<f64>,
    /// The track to follow: waypoints, world frame, m (a closed box
    /// repeats its first).
    pub path_m: Vec<[f64; 3]>,
    /// The station to hold, world frame, m.
    pub station_m: Option<[f64; 3]>,
    /// Where the drill ends (a recovery point, world frame, m): the dive
    /// is over once the vehicle is within `finish_radius_m` of it, after
    /// `from_s`.
    pub finish_m: Option<[f64; 3]>,
    /// How close counts as there, m (default 2).
    pub finish_radius_m: Option<f64>,
}

impl DrillSpec {
    /// Whether a vehicle at `p` at `t_s` has finished the drill.
    pub fn finished(&self, t_s: f64, p: [f64; 3]) -> bool {
        let Some(f) = self.finish_m else {
            return false;
        };
        let r = self.finish_radius_m.unwrap_or(2.0);
        t_s >= self.from_s && (0..3).map(|k| (p[k] - f[k]).powi(2)).sum::<f64>() <= r * r
    }
}

/// A metric of a dive, as `[[assessment]] metric = …` names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Metric {
    /// RMS horizontal distance from the drill's path, m.
    PathRmsM,
    /// RMS error to the drill's depth, m.
    DepthRmsM,
    /// RMS error to the drill's heading, degrees.
    HeadingRmsDeg,
    /// The 95th percentile of the horizontal distance from the drill's
    /// station, m.
    StationRadiusP95M,
    /// The dive's time, s.
    TimeS,
    /// Contacts with structure or the seabed.
    Contacts,
    /// The hardest contact's impact speed, m/s (0 without one).
    WorstImpactMps,
    /// Net turns of the heading one way at the end (its magnitude).
    NetTurns,
    /// The most net turns one way at any time (its magnitude).
    MaxNetTurns,
    /// Time the umbilical was snagged, s.
    SnaggedS,
    /// Inspection points photographed.
    Captured,
    /// The survey's score.
    Score,
}

impl Metric {
    /// Every metric, in the results' order.
    pub const ALL: [Metric; 12] = [
        Self::PathRmsM,
        Self::DepthRmsM,
        Self::HeadingRmsDeg,
        Self::StationRadiusP95M,
        Self::TimeS,
        Self::Contacts,
        Self::WorstImpactMps,
        Self::NetTurns,
        Self::MaxNetTurns,
        Self::SnaggedS,
        Self::Captured,
        Self::Score,
    ];

    /// Its name as files spell it.
    pub fn name(self) -> &'static str {
        match self {
            Self::PathRmsM => "path_rms_m",
            Self::DepthRmsM => "depth_rms_m",
            Self::HeadingRmsDeg => "heading_rms_deg",
            Self::StationRadiusP95M => "station_radius_p95_m",
            Self::TimeS => "time_s",
            Self::Contacts => "contacts",
            Self::WorstImpactMps => "worst_impact_mps",
            Self::NetTurns => "net_turns",
            Self::MaxNetTurns => "max_net_turns",
            Self::SnaggedS => "snagged_s",
            Self::Captured => "captured",
            Self::Score => "score",
        }
    }
}

/// One pass mark: the metric below or above a value (one of the two).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Threshold {
    /// The metric.
    pub metric: Metric,
    /// Passes when the metric is at most this.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pass_below: Option<f64>,
    /// Passes when the metric is at least this.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pass_above: Option<f64>,
}

impl Threshold {
    /// Whether `value` passes.
    pub fn passes(&self, value: f64) -> bool {
        self.pass_below.is_none_or(|b| value <= b) && self.pass_above.is_none_or(|a| value >= a)
    }

    /// Checks it has exactly one finite bound.
    pub fn validate(&self) -> Result<(), String> {
        match (self.pass_below, self.pass_above) {
            (Some(v), None) | (None, Some(v)) if v.is_finite() => Ok(()),
            (Some(_), None) | (None, Some(_)) => {
                Err(format!("{}: the bound must be finite", self.metric.name()))
            }
            _ => Err(format!(
                "{}: give one of pass_below and pass_above",
                self.metric.name()
            )),
        }
    }
}

impl DrillSpec {
    /// Checks its values and bounds.
    pub fn validate(&self) -> Result<(), String> {
        if self.name.chars().count() > 80 {
            return Err("drill.name: at most 80 characters".into());
        }
        if !(self.from_s.is_finite() && self.from_s >= 0.0) {
            return Err("drill.from_s must be a time of 0 s or more".into());
        }
        if self.path_m.len() > MAX_PATH_POINTS {
            return Err(format!("drill.path_m: at most {MAX_PATH_POINTS} waypoints"));
        }
        let finite = |p: &[f64; 3]| p.iter().all(|x| x.is_finite());
        if !self.path_m.iter().all(finite)
            || !self.station_m.as_ref().is_none_or(finite)
            || !self.finish_m.as_ref().is_none_or(finite)
        {
            return Err("drill.path_m, station_m and finish_m must be finite".into());
        }
        if self
            .finish_radius_m
            .is_some_and(|r| !(r.is_finite() && r > 0.0 && r <= 100.0))
        {
            return Err("drill.finish_radius_m must be over 0 and at most 100 m".into());
        }
        for (name, v) in [("depth_m", self.depth_m), ("heading_deg", self.heading_deg)] {
            if v.is_some_and(|x| !x.is_finite()) {
                return Err(format!("drill.{name} must be finite"));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_threshold_passes_on_its_side_of_the_bound() {
        let below = Threshold {
            metric: Metric::DepthRmsM,
            pass_below: Some(0.3),
            pass_above: None,
        };
        assert!(below.passes(0.3) && !below.passes(0.31));
        let above = Threshold {
            metric: Metric::Captured,
            pass_below: None,
            pass_above: Some(10.0),
        };
        assert!(above.passes(12.0) && !above.passes(9.0));
        assert!(
            Threshold {
                pass_above: Some(1.0),
                ..below
            }
            .validate()
            .is_err()
        );
    }

    #[test]
    fn every_metric_has_its_files_name() {
        for m in Metric::ALL {
            let json = serde_json::to_string(&m).unwrap();
            assert_eq!(json, format!("\"{}\"", m.name()));
        }
    }
}

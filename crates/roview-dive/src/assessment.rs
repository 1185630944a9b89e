//! The dive's assessment: the metrics a training school assesses a pilot
//! on, computed from every dive (`results.json` under `assessment`), and
//! a drill's pass marks judged against them.
//!
//! Every dive: its time, contacts with structure and the worst impact
//! speed, the heading's net turns, time snagged, captures and score. A
//! drill (`[drill]`) adds the errors against what it asks, from its
//! `from_s` on: RMS horizontal distance from its path, RMS depth and
//! heading errors, and the 95th percentile of the distance from its
//! station (from a histogram of 1 cm bins, so memory stays flat however
//! long the dive). The accumulation is a few operations a step.

use roview_mission::MissionResults;
use roview_sim::{DrillSpec, Look, Metric, RunSummary, Telemetry, Threshold};
use serde::Serialize;

/// The station histogram's bin, m, and its reach (beyond it, the last
/// bin).
const STATION_BIN_M: f64 = 0.01;
const STATION_BINS: usize = 10_000;

/// One metric's value.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MetricValue {
    /// Which.
    pub metric: Metric,
    /// Its value.
    pub value: f64,
}

/// A pass mark judged.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Judged {
    /// The mark.
    #[serde(flatten)]
    pub threshold: Threshold,
    /// The dive's value (none: the metric could not be computed, which
    /// fails).
    pub value: Option<f64>,
    /// Whether it passed.
    pub passed: bool,
}

/// `results.json`'s `assessment`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Assessment {
    /// The drill's name, when the dive was one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub drill: Option<String>,
    /// Every metric the dive has.
    pub metrics: Vec<MetricValue>,
    /// The drill's marks, judged.
    pub thresholds: Vec<Judged>,
    /// Whether every mark passed (none without marks).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub passed: Option<bool>,
}

impl Assessment {
    /// A metric's value, when the dive has it.
    pub fn value(&self, metric: Metric) -> Option<f64> {
        self.metrics
            .iter()
            .find(|m| m.metric == metric)
            .map(|m| m.value)
    }

    /// The marks that failed.
    pub fn failed(&self) -> Vec<Metric> {
        self.thresholds
            .iter()
            .filter(|j| !j.passed)
            .map(|j| j.threshold.metric)
            .collect()
    }
}

/// Accumulates a dive's metrics step by step.
pub struct Assessor {
    drill: Option<DrillSpec>,
    thresholds: Vec<Threshold>,
    samples: u64,
    depth_sq: f64,
    heading_sq: f64,
    path_sq: f64,
    station: Vec<u32>,
    contacts: u32,
    worst_impact_mps: f64,
}

impl Assessor {
    /// An assessor for the dive's look (its drill and marks).
    pub fn new(look: &Look) -> Self {
        Self {
            station: if look.drill.as_ref().is_some_and(|d| d.station_m.is_some()) {
                vec![0; STATION_BINS]
            } else {
                Vec::new()
            },
            drill: look.drill.clone(),
            thresholds: look.assessment.clone(),
            samples: 0,
            depth_sq: 0.0,
            heading_sq: 0.0,
            path_sq: 0.0,
            contacts: 0,
            worst_impact_mps: 0.0,
        }
    }

    /// After each step: its row and a contact that began on it.
    pub fn record(&mut self, row: &Telemetry, impact_mps: Option<f64>) {
        if let Some(v) = impact_mps {
            self.contacts += 1;
            self.worst_impact_mps = self.worst_impact_mps.max(v);
        }
        let Some(d) = &self.drill else {
            return;
        };
        if row.t_s < d.from_s {
            return;
        }
        self.samples += 1;
        if let Some(depth) = d.depth_m {
            self.depth_sq += (row.depth_m - depth).powi(2);
        }
        if let Some(heading) = d.heading_deg {
            let e = (row.heading_deg - heading + 180.0).rem_euclid(360.0) - 180.0;
            self.heading_sq += e * e;
        }
        if d.path_m.len() >= 2 {
            self.path_sq += distance_to_path_sq(&d.path_m, row.x_m, row.z_m);
        }
        if let Some(s) = d.station_m {
            let r = ((row.x_m - s[0]).powi(2) + (row.z_m - s[2]).powi(2)).sqrt();
            let bin = ((r / STATION_BIN_M) as usize).min(STATION_BINS - 1);
            self.station[bin] += 1;
        }
    }

    /// The metrics of the dive so far and its marks judged.
    pub fn report(&self, summary: &RunSummary, mission: Option<&MissionResults>) -> Assessment {
        let mut metrics = vec![
            (Metric::TimeS, summary.sim_time_s),
            (Metric::Contacts, self.contacts as f64),
            (Metric::WorstImpactMps, self.worst_impact_mps),
            (Metric::NetTurns, summary.net_turns.abs()),
            (Metric::MaxNetTurns, summary.max_net_turns.abs()),
            (Metric::SnaggedS, summary.tether_snagged_s.unwrap_or(0.0)),
        ];
        if let Some(m) = mission {
            metrics.push((Metric::Captured, m.captured as f64));
            metrics.push((Metric::Score, m.score as f64));
        }
        if let Some(d) = &self.drill
            && self.samples > 0
        {
            let rms = |sq: f64| (sq / self.samples as f64).sqrt();
            if d.path_m.len() >= 2 {
                metrics.push((Metric::PathRmsM, rms(self.path_sq)));
            }
            if d.depth_m.is_some() {
                metrics.push((Metric::DepthRmsM, rms(self.depth_sq)));
            }
            if d.heading_deg.is_some() {
                metrics.push((Metric::HeadingRmsDeg, rms(self.heading_sq)));
            }
            if d.station_m.is_some() {
                metrics.push((Metric::StationRadiusP95M, self.station_p95_m()));
            }
        }
        metrics.sort_by_key(|(m, _)| Metric::ALL.iter().position(|x| x == m));
        let metrics: Vec<MetricValue> = metrics
            .into_iter()
            .map(|(metric, value)| MetricValue { metric, value })
            .collect();
        let value_of = |m: Metric| metrics.iter().find(|v| v.metric == m).map(|v| v.value);
        let thresholds: Vec<Judged> = self
            .thresholds
            .iter()
            .map(|t| {
                let value = value_of(t.metric);
                Judged {
                    threshold: *t,
                    value,
                    passed: value.is_some_and(|v| t.passes(v)),
                }
            })
            .collect();
        Assessment {
            drill: self.drill.as_ref().map(|d| d.name.clone()),
            passed: (!thresholds.is_empty()).then(|| thresholds.iter().all(|j| j.passed)),
            metrics,
            thresholds,
        }
    }

    /// The distance from the station below which 95% of the samples lie,
    /// m (to the histogram's centimetre).
    fn station_p95_m(&self) -> f64 {
        let total: u64 = self.station.iter().map(|&c| c as u64).sum();
        let want = (0.95 * total as f64).ceil() as u64;
        let mut seen = 0u64;
        for (i, &c) in self.station.iter().enumerate() {
            seen += c as u64;
            if seen >= want {
                return (i as f64 + 1.0) * STATION_BIN_M;
            }
        }
        STATION_BINS as f64 * STATION_BIN_M
    }
}

/// The squared horizontal (x, z) distance from a point to a polyline.
fn distance_to_path_sq(path: &[[f64; 3]], x: f64, z: f64) -> f64 {
    path.windows(2)
        .map(|w| {
            let (ax, az, bx, bz) = (w[0][0], w[0][2], w[1][0], w[1][2]);
            let (dx, dz) = (bx - ax, bz - az);
            let len_sq = dx * dx + dz * dz;
            let t = if len_sq > 0.0 {
                (((x - ax) * dx + (z - az) * dz) / len_sq).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (x - ax - t * dx).powi(2) + (z - az - t * dz).powi(2)
        })
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn look_with(drill: DrillSpec, thresholds: Vec<Threshold>) -> Look {
        Look {
            drill: Some(drill),
            assessment: thresholds,
            ..Look::default()
        }
    }

    fn row(t_s: f64, x: f64, z: f64, depth: f64, heading: f64) -> Telemetry {
        Telemetry {
            t_s,
            x_m: x,
            z_m: z,
            depth_m: depth,
            heading_deg: heading,
            ..Telemetry::default()
        }
    }

    #[test]
    fn the_distance_to_a_box_is_to_its_nearest_side() {
        let square = [
            [0.0, 0.0, 0.0],
            [10.0, 0.0, 0.0],
            [10.0, 0.0, 10.0],
            [0.0, 0.0, 10.0],
            [0.0, 0.0, 0.0],
        ];
        assert!((distance_to_path_sq(&square, 5.0, 1.0) - 1.0).abs() < 1e-12);
        assert!((distance_to_path_sq(&square, 12.0, 5.0) - 4.0).abs() < 1e-12);
        assert!((distance_to_path_sq(&square, -3.0, -4.0) - 25.0).abs() < 1e-12);
    }

    #[test]
    fn rms_errors_and_the_station_radius_from_known_samples() {
        let drill = DrillSpec {
            name: "test".into(),
            from_s: 1.0,
            depth_m: Some(5.0),
            heading_deg: Some(350.0),
            station_m: Some([0.0, -5.0, 0.0]),
            ..DrillSpec::default()
        };
        let mark = Threshold {
            metric: Metric::DepthRmsM,
            pass_below: Some(0.5),
            pass_above: None,
        };
        let mut a = Assessor::new(&look_with(drill, vec![mark]));
        // Before from_s: not counted (a wild sample that would dominate).
        a.record(&row(0.5, 100.0, 0.0, 50.0, 90.0), None);
        // Depth errors ±0.3 → RMS 0.3; heading 10° either side of 350°
        // across north → RMS 10°; distances 0.00..0.99 m, p95 ≈ 0.95 m.
        for k in 0..100 {
            let depth = if k % 2 == 0 { 5.3 } else { 4.7 };
            let heading = if k % 2 == 0 { 0.0 } else { 340.0 };
            a.record(
                &row(1.0 + k as f64, k as f64 * 0.01 + 0.005, 0.0, depth, heading),
                None,
            );
        }
        a.record(&row(200.0, 0.0, 0.0, 5.0, 350.0), Some(0.7));
        let summary = RunSummary::begin(
            &roview_sim::SimConfig::open_water(roview_marine::VehicleParameters::roview()),
            0,
            glam::DVec3::ZERO,
        );
        let r = a.report(&summary, None);
        assert!(
            (r.value(Metric::DepthRmsM).unwrap() - 0.3 * (100.0f64 / 101.0).sqrt()).abs() < 1e-9
        );
        assert!(
            (r.value(Metric::HeadingRmsDeg).unwrap() - 10.0 * (100.0f64 / 101.0).sqrt()).abs()
                < 1e-9
        );
        let p95 = r.value(Metric::StationRadiusP95M).unwrap();
        assert!((p95 - 0.95).abs() <= 0.011, "{p95}");
        assert_eq!(r.value(Metric::Contacts), Some(1.0));
        assert_eq!(r.value(Metric::WorstImpactMps), Some(0.7));
        assert_eq!(r.passed, Some(true));
        assert!(
            r.value(Metric::PathRmsM).is_none(),
            "no path, no path metric"
        );
    }
}

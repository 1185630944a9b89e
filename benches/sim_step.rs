//! One fixed sim step without tether (pilot law, actuator, Fossen model,
//! rapier step, altimeter ray), in inspection seas with a current.
//! Target: ≤ 50 µs, i.e. a headless run ≥ 80× real time at 240 Hz; the
//! same through the Dive driver within 10% of it; the assessment's metrics
//! under 1 µs of it.

use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, criterion_group, criterion_main};
use roview_dive::{Dive, DiveSetup};
use roview_marine::{Sticks, VehicleParameters};
use roview_ocean::{Current, Ocean, SeaPreset};
use roview_sim::{Command, InputLog, Sim, SimConfig};

fn sim() -> Sim {
    let mut config = SimConfig::open_water(VehicleParameters::roview());
    config.ocean = Ocean::new(SeaPreset::Inspection);
    config.ocean.current = Current::from_knots(0.5, 90.0);
    Sim::new(config).expect("valid config")
}

fn command() -> Command {
    Command {
        sticks: Sticks {
            surge: 0.8,
            yaw: 0.3,
            ..Default::default()
        },
        thrust_n: None,
        ..Default::default()
    }
}

/// The same world flown through the Dive driver (the log's schedule, the
/// command record kept in memory, the run summary, the survey): what
/// `headless` and `replay` pay per step on top of the sim.
fn dive(steps: u64) -> Dive {
    let config = sim().config().clone();
    let mut log = InputLog::new(config, steps);
    log.record(0, command());
    Dive::new(log, DiveSetup::quiet("bench")).expect("valid world")
}

fn bench(c: &mut Criterion) {
    let mut s = sim();
    let cmd = command();
    c.bench_function("sim/step_no_tether", |b| b.iter(|| s.step(black_box(&cmd))));
    // The assessment's share of a step (a drill with every track metric):
    // target under 1 µs.
    let drill_look = roview_sim::Look {
        drill: Some(roview_sim::DrillSpec {
            name: "bench".into(),
            depth_m: Some(5.0),
            heading_deg: Some(0.0),
            path_m: vec![
                [0.0, -5.0, 0.0],
                [0.0, -5.0, -10.0],
                [10.0, -5.0, -10.0],
                [10.0, -5.0, 0.0],
                [0.0, -5.0, 0.0],
            ],
            station_m: Some([0.0, -5.0, 0.0]),
            ..Default::default()
        }),
        ..Default::default()
    };
    let mut assessor = roview_dive::Assessor::new(&drill_look);
    let row = s.step(&cmd).expect("a step");
    c.bench_function("assessment/record_one_step_drill", |b| {
        b.iter(|| assessor.record(black_box(&row), None))
    });
    let mut d = dive(8_000_000);
    c.bench_function("dive/step_no_tether", |b| {
        b.iter(|| d.step(None, None).expect("no outputs to fail"))
    });

    // The figure the README quotes: real-time factor of a 100 s headless run.
    let mut s = sim();
    let steps = 24_000;
    let t0 = Instant::now();
    for _ in 0..steps {
        let _ = s.step(&cmd);
    }
    let wall = t0.elapsed().as_secs_f64();
    let per_step_us = wall / steps as f64 * 1e6;
    println!(
        "sim/realtime_factor: {:.0}x real time at 240 Hz ({per_step_us:.2} µs/step)",
        steps as f64 * s.dt_s() / wall
    );
    let mut d = dive(steps);
    let t0 = Instant::now();
    while !d.is_over() {
        let _ = d.step(None, None);
    }
    let wall = t0.elapsed().as_secs_f64();
    println!(
        "dive/realtime_factor: {:.0}x real time at 240 Hz through the driver ({:.2} µs/step)",
        steps as f64 * d.sim().dt_s() / wall,
        wall / steps as f64 * 1e6
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);

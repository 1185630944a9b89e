//! One fixed sim step without tether (pilot law, actuator, Fossen model,
//! rapier step, altimeter ray), in inspection seas with a current.
//! Target (issue 2): ≤ 50 µs, i.e. a headless run ≥ 80× real time at 240 Hz.

use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, criterion_group, criterion_main};
use roview_marine::{Sticks, VehicleParameters};
use roview_ocean::{Current, Ocean, SeaPreset};
use roview_sim::{Command, Sim, SimConfig};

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

fn bench(c: &mut Criterion) {
    let mut s = sim();
    let cmd = command();
    c.bench_function("sim/step_no_tether", |b| b.iter(|| s.step(black_box(&cmd))));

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
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! Generating the largest shipped vessel (the 80 m supply vessel) with its
//! colliders, and the whole harbour round it. Target (issue 4): ≤ 200 ms
//! in release, so the launch menu can switch vessels without a pause.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use roview_vessel::{Harbour, Vessel, VesselDescription};

fn description() -> VesselDescription {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/vessels/supply-vessel.toml"
    );
    let text = std::fs::read_to_string(path).expect("the shipped supply vessel");
    VesselDescription::parse(&text, path).expect("valid").0
}

fn bench(c: &mut Criterion) {
    let d = description();
    let mut group = c.benchmark_group("vessel");
    group
        .measurement_time(Duration::from_secs(4))
        .sample_size(20);
    group.bench_function("build_supply_vessel_with_colliders", |b| {
        b.iter(|| {
            let v = Vessel::build(black_box(d.clone())).expect("builds");
            v.colliders().len()
        })
    });
    group.bench_function("build_harbour_round_supply_vessel", |b| {
        b.iter(|| {
            Harbour::new(Vessel::build(black_box(d.clone())).expect("builds"))
                .colliders()
                .len()
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! Writing one dive (a drill's dozen metrics) to the record: the target is
//! under 20 ms, the time a results screen can wait unnoticed.

use criterion::{Criterion, criterion_group, criterion_main};
use roview_record::{DiveEntry, MetricEntry, Record};

fn entry(k: i64) -> DiveEntry {
    DiveEntry {
        trainee: "Bench".into(),
        recorded_unix_s: k,
        source: "drill.toml".into(),
        drill: Some("Fly the box".into()),
        outcome: "completed".into(),
        grade: Some("A".into()),
        score: Some(120),
        passed: Some(true),
        sim_time_s: 120.0,
        folder: None,
        metrics: (0..12)
            .map(|m| MetricEntry {
                name: format!("metric_{m}"),
                value: m as f64,
                pass_below: Some(1.0),
                pass_above: None,
                passed: Some(true),
            })
            .collect(),
    }
}

fn write_a_dive(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let mut record = Record::open(&dir.path().join("record.sqlite")).unwrap();
    let mut k = 0;
    c.bench_function("record/write_one_dive_12_metrics", |b| {
        b.iter(|| {
            k += 1;
            record.add(&entry(k)).unwrap()
        })
    });
}

criterion_group!(benches, write_a_dive);
criterion_main!(benches);

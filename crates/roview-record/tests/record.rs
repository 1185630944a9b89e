//! The record as a school uses it: ten dives of two trainees read back
//! as they were written; a corrupt or foreign file is set aside, a new
//! one made and the dive still saved; writers at once lose nothing; a
//! bad entry is refused with a reason.

use roview_record::{DiveEntry, MetricEntry, Record, SCHEMA_VERSION, save_dive};

fn dive(trainee: &str, k: i64) -> DiveEntry {
    DiveEntry {
        trainee: trainee.into(),
        recorded_unix_s: 1_800_000_000 + k * 60,
        source: "assets/scenarios/drills/fly-the-box.toml".into(),
        drill: Some("Fly the box".into()),
        outcome: "completed".into(),
        grade: (k % 2 == 0).then(|| "A".into()),
        score: Some(100 + k),
        passed: Some(k % 3 != 0),
        sim_time_s: 120.0 + k as f64,
        folder: Some(format!("/data/dives/{k}")),
        metrics: vec![
            MetricEntry {
                name: "depth_rms_m".into(),
                value: 0.1 * k as f64,
                pass_below: Some(0.5),
                pass_above: None,
                passed: Some(0.1 * (k as f64) <= 0.5),
            },
            MetricEntry {
                name: "contacts".into(),
                value: (k % 2) as f64,
                pass_below: None,
                pass_above: None,
                passed: None,
            },
        ],
    }
}

#[test]
fn ten_dives_of_two_trainees_read_back_as_written() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("record.sqlite");
    let mut written = Vec::new();
    {
        let mut r = Record::open(&path).unwrap();
        assert!(r.warnings().is_empty());
        for k in 0..10 {
            let d = dive(if k % 2 == 0 { "Ada" } else { "Brunel" }, k);
            r.add(&d).unwrap();
            written.push(d);
        }
    }
    let r = Record::open(&path).unwrap();
    assert_eq!(r.schema_version().unwrap(), SCHEMA_VERSION);
    assert_eq!(r.trainees().unwrap(), ["Ada", "Brunel"]);
    assert_eq!(r.dives(None).unwrap(), written);
    let ada = r.dives(Some("Ada")).unwrap();
    assert_eq!(ada.len(), 5);
    assert!(ada.iter().all(|d| d.trainee == "Ada"));
    assert_eq!(ada[2], written[4]);
    assert!(r.dives(Some("Nobody")).unwrap().is_empty());
}

#[test]
fn a_corrupt_file_is_set_aside_and_the_dive_still_saved() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("record.sqlite");
    std::fs::write(
        &path,
        b"this is not a database, it is a shopping list\n".repeat(200),
    )
    .unwrap();
    let mut r = Record::open(&path).unwrap();
    assert_eq!(r.warnings().len(), 1, "{:?}", r.warnings());
    assert!(
        r.warnings()[0].contains("record.sqlite.corrupt"),
        "{:?}",
        r.warnings()
    );
    r.add(&dive("Ada", 1)).unwrap();
    assert_eq!(r.dives(None).unwrap().len(), 1);
    let kept = std::fs::read(dir.path().join("record.sqlite.corrupt")).unwrap();
    assert!(
        kept.starts_with(b"this is not a database"),
        "the old file is kept as it was"
    );
}

#[test]
fn a_record_from_a_newer_build_is_kept_aside_not_overwritten() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("record.sqlite");
    {
        let c = rusqlite::Connection::open(&path).unwrap();
        c.execute_batch("CREATE TABLE future (x); PRAGMA user_version = 99;")
            .unwrap();
    }
    let r = Record::open(&path).unwrap();
    assert!(
        r.warnings()[0].contains("newer ROView"),
        "{:?}",
        r.warnings()
    );
    let kept = rusqlite::Connection::open(dir.path().join("record.sqlite.corrupt")).unwrap();
    let v: i64 = kept
        .pragma_query_value(None, "user_version", |r| r.get(0))
        .unwrap();
    assert_eq!(v, 99);
}

#[test]
fn writers_at_once_lose_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("record.sqlite");
    let writers: Vec<_> = (0..4)
        .map(|w| {
            let path = path.clone();
            std::thread::spawn(move || {
                let mut r = Record::open(&path).unwrap();
                for k in 0..25 {
                    r.add(&dive(&format!("Writer {w}"), k)).unwrap();
                }
            })
        })
        .collect();
    for w in writers {
        w.join().unwrap();
    }
    let r = Record::open(&path).unwrap();
    assert_eq!(r.dives(None).unwrap().len(), 100);
    assert_eq!(r.trainees().unwrap().len(), 4);
}

#[test]
fn a_bad_entry_is_refused_with_a_reason() {
    let dir = tempfile::tempdir().unwrap();
    let mut r = Record::open(&dir.path().join("record.sqlite")).unwrap();
    for (bad, says) in [
        (
            DiveEntry {
                trainee: "  ".into(),
                ..dive("x", 0)
            },
            "name",
        ),
        (
            DiveEntry {
                trainee: "a\nb".into(),
                ..dive("x", 0)
            },
            "name",
        ),
        (
            DiveEntry {
                trainee: "x".repeat(65),
                ..dive("x", 0)
            },
            "name",
        ),
    ] {
        let e = r.add(&bad).unwrap_err().to_string();
        assert!(e.contains(says), "{e}");
    }
    let mut nan = dive("x", 0);
    nan.metrics[0].value = f64::NAN;
    assert!(r.add(&nan).unwrap_err().to_string().contains("depth_rms_m"));
    assert!(r.dives(None).unwrap().is_empty());
}

#[test]
fn a_record_locked_past_the_wait_is_set_aside_and_the_dive_saved() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("record.sqlite");
    Record::open(&path).unwrap().add(&dive("Ada", 0)).unwrap();
    // A writer that never lets go.
    let stuck = rusqlite::Connection::open(&path).unwrap();
    stuck.execute_batch("BEGIN EXCLUSIVE;").unwrap();
    let warnings = save_dive(
        &path,
        &dive("Brunel", 1),
        std::time::Duration::from_millis(200),
    )
    .unwrap();
    assert!(
        warnings[0].contains("locked") && warnings[0].contains("record.sqlite.corrupt"),
        "{warnings:?}"
    );
    drop(stuck);
    let fresh = Record::open(&path).unwrap();
    assert_eq!(fresh.dives(None).unwrap().len(), 1);
    assert_eq!(fresh.dives(None).unwrap()[0].trainee, "Brunel");
    let kept = Record::open(&dir.path().join("record.sqlite.corrupt")).unwrap();
    assert_eq!(
        kept.dives(None).unwrap()[0].trainee,
        "Ada",
        "the locked record is kept whole"
    );
}

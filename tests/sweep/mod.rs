//! The sweep engine against itself: ordering under scheduling, sharding + merge against the
//! unsharded sweep (byte for byte), resume against a fresh run, and its error messages.

#![allow(clippy::err_expect)] // the row types are not Debug, so expect_err is not available

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;

use serde::{Deserialize, Serialize};
use smartdust::sweep::{merge, run, run_chains, Cancel, Shard, SweepError, SweepOptions};

/// A row with every supported field kind, units in the names.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Row {
    n: f64,
    a_pmin_mm_s2: f64,
    cost_m_s: f64,
    iterations: usize,
    converged: bool,
    label: String,
    margin_km: Option<f64>,
}

/// A 6 × 4 grid over `(n, a_pmin)`.
fn grid() -> Vec<(f64, f64)> {
    let mut g = Vec::new();
    for i in 0..6 {
        for j in 0..4 {
            g.push((1.0 + 0.1 * i as f64, 0.0794 * (1.0 + j as f64) / 3.0));
        }
    }
    g
}

/// A deterministic stand-in for a solve, with awkward values: irrational floats, NaN,
/// infinity, None, strings that need quoting.
fn solve(k: usize, &(n, a): &(f64, f64)) -> Row {
    Row {
        n,
        a_pmin_mm_s2: a,
        cost_m_s: match k % 7 {
            3 => f64::NAN,
            5 => f64::INFINITY,
            _ => (n * a).sqrt() / 3.0,
        },
        iterations: 3 + k % 5,
        converged: k % 7 != 3,
        label: if k % 4 == 1 {
            format!("point \"{k}\", hard")
        } else {
            format!("p{k}")
        },
        margin_km: (!k.is_multiple_of(3)).then_some(1e-3 * k as f64 + 0.1),
    }
}

/// Rows compare equal with NaN == NaN (bitwise on floats).
fn same(a: &Row, b: &Row) -> bool {
    a.n.to_bits() == b.n.to_bits()
        && a.a_pmin_mm_s2.to_bits() == b.a_pmin_mm_s2.to_bits()
        && a.cost_m_s.to_bits() == b.cost_m_s.to_bits()
        && (a.iterations, a.converged, &a.label) == (b.iterations, b.converged, &b.label)
        && a.margin_km.map(f64::to_bits) == b.margin_km.map(f64::to_bits)
}

/// A fresh directory under the system temp dir, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(name: &str) -> Self {
        static N: AtomicUsize = AtomicUsize::new(0);
        let dir = std::env::temp_dir().join(format!(
            "smartdust-sweep-{name}-{}-{}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("create temp dir");
        TempDir(dir)
    }
    fn path(&self, file: &str) -> PathBuf {
        self.0.join(file)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn opts(out: Option<&Path>, shard: Option<&str>, threads: Option<usize>) -> SweepOptions {
    SweepOptions {
        shard: shard.map(|s| s.parse().expect("valid shard")),
        out_csv: out.map(Path::to_path_buf),
        progress: false,
        threads,
        description: String::new(),
        cancel: None,
    }
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).expect("read file")
}

fn journal(out: &Path) -> PathBuf {
    PathBuf::from(format!("{}.journal", out.display()))
}

/// Runs a sweep on one thread whose function panics from its `fail_at`-th call on, leaving
/// a partial journal of `fail_at - 1` rows; returns that number.
fn interrupted_run(points: &[(f64, f64)], out: &Path, fail_at: usize) -> usize {
    let calls = AtomicUsize::new(0);
    let result = catch_unwind(AssertUnwindSafe(|| {
        run(points, &opts(Some(out), None, Some(1)), |k, p| {
            // From the `fail_at`-th call on, every call dies (rayon finishes the other
            // halves of a join before it propagates a panic).
            if calls.fetch_add(1, Ordering::SeqCst) + 1 >= fail_at {
                panic!("simulated interruption at point {k}");
            }
            solve(k, p)
        })
    }));
    assert!(result.is_err(), "the run should have been interrupted");
    assert!(!out.exists(), "an interrupted run must not write the CSV");
    // Header line + one line per finished row.
    let rows = read(&journal(out)).lines().count() - 1;
    assert_eq!(rows, fail_at - 1);
    rows
}

#[test]
fn regress_cancelled_sweep_stops_journals_what_finished_and_resumes_to_the_same_csv() {
    let dir = TempDir::new("cancel");
    let points = grid();
    let (out, fresh) = (dir.path("cancelled.csv"), dir.path("fresh.csv"));
    let cancel = Cancel::default();
    let stop_after = 5;
    let calls = AtomicUsize::new(0);
    let o = SweepOptions {
        cancel: Some(cancel.clone()),
        ..opts(Some(&out), None, Some(1))
    };
    let err = run(&points, &o, |k, p| {
        if calls.fetch_add(1, Ordering::SeqCst) + 1 == stop_after {
            cancel.set();
        }
        solve(k, p)
    })
    .err()
    .expect("a cancelled sweep is an error");
    match err {
        SweepError::Cancelled { done, total } => {
            assert_eq!((done, total), (stop_after, points.len()));
        }
        other => panic!("expected Cancelled, got {other}"),
    }
    // No point is evaluated after the flag: one thread, the flag raised inside point 5.
    assert_eq!(calls.load(Ordering::SeqCst), stop_after);
    assert!(!out.exists(), "a cancelled run must not write the CSV");
    assert_eq!(read(&journal(&out)).lines().count() - 1, stop_after);
    // The rerun (no flag) evaluates only the rest and writes the uninterrupted CSV.
    let rest = AtomicUsize::new(0);
    run(&points, &opts(Some(&out), None, Some(1)), |k, p| {
        rest.fetch_add(1, Ordering::SeqCst);
        solve(k, p)
    })
    .expect("resumed run");
    assert_eq!(rest.load(Ordering::SeqCst), points.len() - stop_after);
    run(&points, &opts(Some(&fresh), None, Some(1)), solve).expect("fresh run");
    assert_eq!(read(&out), read(&fresh));
}

#[test]
fn regress_results_in_point_order_whatever_the_scheduling() {
    let points = grid();
    // Later points finish first: any order-by-completion would come out reversed.
    let slow = |k: usize, p: &(f64, f64)| {
        std::thread::sleep(Duration::from_micros(200 * (points.len() - k) as u64));
        solve(k, p)
    };
    for threads in [Some(1), Some(3), Some(8), None] {
        let rows = run(&points, &opts(None, None, threads), slow).expect("sweep");
        let indices: Vec<usize> = rows.iter().map(|(k, _)| *k).collect();
        assert_eq!(indices, (0..points.len()).collect::<Vec<_>>());
        for (k, r) in &rows {
            assert!(same(r, &solve(*k, &points[*k])), "row {k}");
        }
        let rows = run(&points, &opts(None, Some("2/5"), threads), slow).expect("shard");
        let indices: Vec<usize> = rows.iter().map(|(k, _)| *k).collect();
        assert_eq!(indices, [2, 7, 12, 17, 22]);
    }
}

#[test]
fn regress_three_shards_merged_equal_the_unsharded_csv_byte_for_byte() {
    let dir = TempDir::new("shards");
    let points = grid();
    let all = dir.path("all.csv");
    run(&points, &opts(Some(&all), None, Some(2)), solve).expect("unsharded");
    let parts: Vec<PathBuf> = (0..3)
        .map(|i| {
            let out = dir.path(&format!("part{i}.csv"));
            let rows = run(
                &points,
                &opts(Some(&out), Some(&format!("{i}/3")), Some(2)),
                solve,
            )
            .expect("shard");
            assert_eq!(rows.len(), 8);
            assert!(!journal(&out).exists(), "journal removed after success");
            out
        })
        .collect();
    let expected = read(&all);
    assert!(expected
        .starts_with("index,n,a_pmin_mm_s2,cost_m_s,iterations,converged,label,margin_km\n"));
    assert!(expected.contains(",NaN,") && expected.contains(",inf,"));
    assert!(expected.contains("\"point \"\"1\"\", hard\""));

    let merged = dir.path("merged.csv");
    let report = merge(&parts, &merged).expect("merge");
    assert_eq!(read(&merged), expected);
    assert_eq!((report.files, report.rows, report.duplicates), (3, 24, 0));
    assert!(report.missing.is_empty());

    // Input order does not matter; a repeated input is an identical duplicate.
    let reordered = [
        parts[2].clone(),
        parts[0].clone(),
        parts[1].clone(),
        parts[0].clone(),
    ];
    let report = merge(&reordered, &merged).expect("merge reordered");
    assert_eq!(read(&merged), expected);
    assert_eq!((report.rows, report.duplicates), (24, 8));

    // A missing shard shows up in the report.
    let report = merge(&parts[..2], &merged).expect("merge two shards");
    assert_eq!(report.rows, 16);
    assert_eq!(report.missing, [2, 5, 8, 11, 14, 17, 20]);
}

#[test]
fn regress_shard_with_no_points_writes_an_empty_file_that_merge_skips() {
    let dir = TempDir::new("empty");
    let points = &grid()[..2];
    let all = dir.path("all.csv");
    run(points, &opts(Some(&all), None, None), solve).expect("unsharded");
    let parts: Vec<PathBuf> = (0..3)
        .map(|i| {
            let out = dir.path(&format!("part{i}.csv"));
            run(
                points,
                &opts(Some(&out), Some(&format!("{i}/3")), None),
                solve,
            )
            .expect("shard");
            out
        })
        .collect();
    assert_eq!(read(&parts[2]), "");
    let merged = dir.path("merged.csv");
    let report = merge(&parts, &merged).expect("merge");
    assert_eq!(report.empty_files, 1);
    assert_eq!(read(&merged), read(&all));
}

#[test]
fn regress_resume_does_not_recompute_journalled_points_and_matches_a_fresh_run() {
    let dir = TempDir::new("resume");
    let points = grid();
    let fresh = dir.path("fresh.csv");
    let fresh_rows = run(&points, &opts(Some(&fresh), None, Some(2)), solve).expect("fresh");

    let out = dir.path("resumed.csv");
    let journalled = interrupted_run(&points, &out, 10);
    assert!(
        (1..10).contains(&journalled),
        "{journalled} rows journalled"
    );

    let calls = AtomicUsize::new(0);
    let rows = run(&points, &opts(Some(&out), None, Some(2)), |k, p| {
        calls.fetch_add(1, Ordering::SeqCst);
        solve(k, p)
    })
    .expect("resumed");
    assert_eq!(calls.load(Ordering::SeqCst), points.len() - journalled);
    assert_eq!(read(&out), read(&fresh));
    assert!(!journal(&out).exists());
    assert_eq!(rows.len(), fresh_rows.len());
    for ((k, a), (l, b)) in rows.iter().zip(&fresh_rows) {
        assert!(k == l && same(a, b), "row {k}");
    }

    // A complete CSV is resumed too: nothing is recomputed and the file is unchanged.
    let calls = AtomicUsize::new(0);
    run(&points, &opts(Some(&out), None, None), |k, p| {
        calls.fetch_add(1, Ordering::SeqCst);
        solve(k, p)
    })
    .expect("rerun");
    assert_eq!(calls.load(Ordering::SeqCst), 0);
    assert_eq!(read(&out), read(&fresh));
}

#[test]
fn regress_truncated_last_journal_line_is_tolerated() {
    let dir = TempDir::new("truncated");
    let points = grid();
    let fresh = dir.path("fresh.csv");
    run(&points, &opts(Some(&fresh), None, None), solve).expect("fresh");

    let out = dir.path("out.csv");
    let journalled = interrupted_run(&points, &out, 8);
    // Cut the last row in half, as if the process died mid-write.
    let text = read(&journal(&out));
    let last_start = text[..text.len() - 1].rfind('\n').expect("two lines") + 1;
    let cut = last_start + (text.len() - last_start) / 2;
    std::fs::write(journal(&out), &text[..cut]).expect("truncate journal");

    let calls = AtomicUsize::new(0);
    run(&points, &opts(Some(&out), None, Some(2)), |k, p| {
        calls.fetch_add(1, Ordering::SeqCst);
        solve(k, p)
    })
    .expect("resume over a truncated journal");
    assert_eq!(
        calls.load(Ordering::SeqCst),
        points.len() - (journalled - 1)
    );
    assert_eq!(read(&out), read(&fresh));
}

#[test]
fn regress_truncated_journal_is_repaired_before_appending() {
    // Interrupt twice: the second run appends after the cut, and the third must parse it.
    let dir = TempDir::new("repair");
    let points = grid();
    let fresh = dir.path("fresh.csv");
    run(&points, &opts(Some(&fresh), None, None), solve).expect("fresh");
    let out = dir.path("out.csv");
    interrupted_run(&points, &out, 5);
    let text = read(&journal(&out));
    std::fs::write(journal(&out), &text[..text.len() - 7]).expect("truncate");
    let calls = AtomicUsize::new(0);
    let second = catch_unwind(AssertUnwindSafe(|| {
        run(&points, &opts(Some(&out), None, Some(1)), |k, p| {
            if calls.fetch_add(1, Ordering::SeqCst) >= 4 {
                panic!("second interruption");
            }
            solve(k, p)
        })
    }));
    assert!(second.is_err());
    let lines = read(&journal(&out)).lines().count();
    let calls = AtomicUsize::new(0);
    run(&points, &opts(Some(&out), None, None), |k, p| {
        calls.fetch_add(1, Ordering::SeqCst);
        solve(k, p)
    })
    .expect("third run");
    assert_eq!(calls.load(Ordering::SeqCst), points.len() - (lines - 1));
    assert_eq!(read(&out), read(&fresh));
}

#[test]
fn regress_journal_of_other_points_or_shard_is_refused() {
    let dir = TempDir::new("fingerprint");
    let points = grid();
    let out = dir.path("out.csv");
    interrupted_run(&points, &out, 6);
    let err = run(&points[..20], &opts(Some(&out), None, None), solve)
        .err()
        .expect("fewer points must be refused");
    assert!(matches!(err, SweepError::JournalMismatch { .. }), "{err}");
    let msg = err.to_string();
    assert!(
        msg.contains("out.csv.journal") && msg.contains("24 points") && msg.contains("20 points"),
        "{msg}"
    );
    let err = run(&points, &opts(Some(&out), Some("0/2"), None), solve)
        .err()
        .expect("another shard must be refused");
    assert!(err.to_string().contains("shard 0/2"), "{err}");
}

#[test]
fn regress_journal_rows_of_indices_not_owned_are_ignored() {
    let dir = TempDir::new("foreign");
    let points = grid();
    let out = dir.path("out.csv");
    // A shard 1/2 journal into which an unowned row (index 0, garbage values) was pasted.
    let header = format!(
        "{{\"format\":\"smartdust-sweep-journal/1\",\"points\":24,\"shard\":\"1/2\",\"columns\":{}}}",
        r#"["n","a_pmin_mm_s2","cost_m_s","iterations","converged","label","margin_km"]"#
    );
    let row0 = r#"{"index":0,"values":["9","9","9","9","true","bogus",""]}"#;
    std::fs::write(journal(&out), format!("{header}\n{row0}\n")).expect("write journal");
    let calls = AtomicUsize::new(0);
    let rows = run(&points, &opts(Some(&out), Some("1/2"), None), |k, p| {
        calls.fetch_add(1, Ordering::SeqCst);
        solve(k, p)
    })
    .expect("resume");
    assert_eq!(calls.load(Ordering::SeqCst), 12);
    assert!(rows.iter().all(|(k, _)| k % 2 == 1));
    assert!(!read(&out).contains("bogus"));
}

#[test]
fn regress_existing_csv_of_another_sweep_is_not_overwritten() {
    let dir = TempDir::new("othercsv");
    let points = grid();
    let out = dir.path("out.csv");
    run(&points, &opts(Some(&out), None, None), solve).expect("unsharded");
    let before = read(&out);
    let err = run(&points, &opts(Some(&out), Some("0/2"), None), solve)
        .err()
        .expect("a shard must not resume from the unsharded CSV");
    assert!(matches!(err, SweepError::Foreign { index: 1, .. }), "{err}");
    assert_eq!(read(&out), before);
}

#[test]
fn regress_merge_rejects_mismatched_headers() {
    let dir = TempDir::new("headers");
    let a = dir.path("a.csv");
    let b = dir.path("b.csv");
    std::fs::write(&a, "index,n,cost_m_s\n0,1.0,2.0\n").expect("write");
    std::fs::write(&b, "index,n,cost_km_s\n1,1.1,0.002\n").expect("write");
    let err = merge(&[a.clone(), b.clone()], &dir.path("m.csv")).expect_err("mismatch");
    assert!(
        matches!(&err, SweepError::HeaderMismatch { file, .. } if *file == b),
        "{err}"
    );
    assert!(err.to_string().contains("b.csv"), "{err}");
    assert!(!dir.path("m.csv").exists());

    std::fs::write(&b, "n,cost_m_s\n1.1,2.2\n").expect("write");
    let err = merge(std::slice::from_ref(&b), &dir.path("m.csv")).expect_err("no index column");
    assert!(err.to_string().contains("b.csv"), "{err}");

    std::fs::write(&b, "index,n,cost_m_s\nseven,1.1,2.2\n").expect("write");
    let err = merge(&[a, b], &dir.path("m.csv")).expect_err("bad index");
    assert!(matches!(err, SweepError::BadIndex { line: 2, .. }), "{err}");
}

#[test]
fn regress_merge_rejects_conflicting_duplicates() {
    let dir = TempDir::new("conflict");
    let a = dir.path("a.csv");
    let b = dir.path("b.csv");
    std::fs::write(&a, "index,n,cost_m_s\n0,1.0,2.0\n3,1.3,2.6\n").expect("write");
    std::fs::write(&b, "index,n,cost_m_s\n3,1.3,2.6\n1,1.1,2.2\n").expect("write");
    let out = dir.path("m.csv");
    let report = merge(&[a.clone(), b.clone()], &out).expect("identical duplicates merge");
    assert_eq!((report.rows, report.duplicates), (3, 1));
    assert_eq!(report.missing, [2]);
    assert_eq!(
        read(&out),
        "index,n,cost_m_s\n0,1.0,2.0\n1,1.1,2.2\n3,1.3,2.6\n"
    );

    std::fs::write(&b, "index,n,cost_m_s\n3,1.3,2.7\n").expect("write");
    let err = merge(&[a, b], &out).expect_err("conflict");
    assert!(
        matches!(err, SweepError::Conflict { index: 3, .. }),
        "{err}"
    );
    let msg = err.to_string();
    assert!(msg.contains("a.csv") && msg.contains("b.csv"), "{msg}");
}

#[test]
fn regress_bad_shard_strings_give_one_line_errors_naming_shard() {
    for (bad, bound) in [
        ("3/3", "< N = 3"),
        ("7/3", "< N = 3"),
        ("1/0", "≥ 1"),
        ("a/b", "0 ≤ i < N"),
        ("", "0 ≤ i < N"),
        ("2", "0 ≤ i < N"),
        ("-1/3", "0 ≤ i < N"),
        ("1/2/3", "0 ≤ i < N"),
    ] {
        let msg = bad.parse::<Shard>().expect_err(bad).to_string();
        assert!(msg.starts_with("--shard "), "{bad}: {msg}");
        assert!(msg.contains(bound), "{bad}: {msg}");
        assert!(!msg.contains('\n'), "{bad}: {msg}");
    }
    let s: Shard = " 2 / 5 ".parse().expect("whitespace is allowed");
    assert_eq!(s, Shard { index: 2, count: 5 });
    assert_eq!(s.to_string().parse::<Shard>().expect("round trip"), s);
    assert!(Shard::new(0, 0).is_err());
    assert!(!Shard { index: 0, count: 0 }.owns(0));
    // A hand-built invalid shard is refused by run, not a panic.
    let bad = SweepOptions {
        shard: Some(Shard { index: 4, count: 4 }),
        ..SweepOptions::default()
    };
    let err = run(&grid(), &bad, solve).err().expect("invalid shard");
    assert!(err.to_string().starts_with("--shard \"4/4\""), "{err}");
}

/// A continuation stand-in: each link depends on every link before it in its chain (the
/// grid's 6 chains of 4), so a link evaluated with the wrong history gives another row.
fn chained(k: usize, p: &(f64, f64), prev: &[&Row]) -> Row {
    let mut r = solve(k, p);
    let history: f64 = prev.iter().map(|q| q.a_pmin_mm_s2 * q.n).sum();
    r.cost_m_s = prev.last().map_or(1.0, |q| q.iterations as f64) + history.sqrt();
    r.label = format!("{}:{}", prev.len(), r.label);
    r
}

#[test]
fn regress_chains_see_their_own_history_in_order_whatever_the_scheduling() {
    let points = grid();
    // Reference: each chain evaluated by hand, sequentially.
    let mut expected = Vec::new();
    for c in points.chunks(4).enumerate() {
        let mut rows: Vec<Row> = Vec::new();
        for (j, p) in c.1.iter().enumerate() {
            let prev: Vec<&Row> = rows.iter().collect();
            let r = chained(4 * c.0 + j, p, &prev);
            rows.push(r);
        }
        expected.extend(rows);
    }
    for threads in [Some(1), Some(3), None] {
        let rows = run_chains(&points, 4, &opts(None, None, threads), chained).expect("chains");
        assert_eq!(rows.len(), points.len());
        for ((k, r), e) in rows.iter().zip(&expected) {
            assert!(
                same(r, e),
                "point {k} with {threads:?} threads: {r:?} vs {e:?}"
            );
        }
    }
    // A chain's first link sees no history; the last sees three rows.
    let rows = run_chains(&points, 4, &SweepOptions::default(), chained).expect("chains");
    assert!(rows[4].1.label.starts_with("0:") && rows[7].1.label.starts_with("3:"));
    // chain_len = 1 is the plain sweep.
    let one = run_chains(&points, 1, &SweepOptions::default(), chained).expect("singletons");
    let plain = run(&points, &SweepOptions::default(), |k, p| chained(k, p, &[])).expect("run");
    assert!(one
        .iter()
        .zip(&plain)
        .all(|(a, b)| a.0 == b.0 && same(&a.1, &b.1)));
    let err = run_chains(&points, 0, &SweepOptions::default(), chained)
        .err()
        .expect("chain length 0");
    assert!(matches!(err, SweepError::ChainLength), "{err}");
}

#[test]
fn regress_chain_shards_own_whole_chains_and_merge_to_the_unsharded_csv() {
    let dir = TempDir::new("chain-shards");
    let points = grid();
    let all = dir.path("all.csv");
    run_chains(&points, 4, &opts(Some(&all), None, Some(2)), chained).expect("unsharded");
    let mut parts = Vec::new();
    for i in 0..4 {
        let part = dir.path(&format!("part{i}.csv"));
        let rows = run_chains(
            &points,
            4,
            &opts(Some(&part), Some(&format!("{i}/4")), Some(2)),
            chained,
        )
        .expect("shard");
        // Shard i owns chains i and i + 4 (of 6), each whole.
        let want: Vec<usize> = (0..points.len()).filter(|k| (k / 4) % 4 == i).collect();
        assert_eq!(rows.iter().map(|(k, _)| *k).collect::<Vec<_>>(), want);
        parts.push(part);
    }
    let merged = dir.path("merged.csv");
    let report = merge(&parts, &merged).expect("merge");
    assert_eq!((report.rows, report.missing.len()), (points.len(), 0));
    assert_eq!(read(&merged), read(&all));
}

#[test]
fn regress_interrupted_chain_resumes_from_its_journalled_links() {
    let dir = TempDir::new("chain-resume");
    let points = grid();
    let fresh = dir.path("fresh.csv");
    run_chains(&points, 4, &opts(Some(&fresh), None, Some(2)), chained).expect("fresh");

    // One thread, dies at the 7th call: chain 0 done, chain 1 has links 4 and 5 journalled.
    let out = dir.path("resumed.csv");
    let calls = AtomicUsize::new(0);
    let result = catch_unwind(AssertUnwindSafe(|| {
        run_chains(
            &points,
            4,
            &opts(Some(&out), None, Some(1)),
            |k, p, prev| {
                if calls.fetch_add(1, Ordering::SeqCst) + 1 >= 7 {
                    panic!("simulated interruption at point {k}");
                }
                chained(k, p, prev)
            },
        )
    }));
    assert!(result.is_err());
    let journalled = read(&journal(&out)).lines().count() - 1;
    assert_eq!(journalled, 6);
    assert!(read(&journal(&out))
        .lines()
        .next()
        .unwrap()
        .contains("\"chain_len\":4"));

    // The rerun evaluates only the missing links, with the journalled ones as history.
    let calls = AtomicUsize::new(0);
    run_chains(
        &points,
        4,
        &opts(Some(&out), None, Some(2)),
        |k, p, prev| {
            calls.fetch_add(1, Ordering::SeqCst);
            chained(k, p, prev)
        },
    )
    .expect("resumed");
    assert_eq!(calls.load(Ordering::SeqCst), points.len() - journalled);
    assert_eq!(read(&out), read(&fresh));

    // A journal of chains of another length is another sweep.
    let out2 = dir.path("other.csv");
    let _ = catch_unwind(AssertUnwindSafe(|| {
        run_chains(
            &points,
            4,
            &opts(Some(&out2), None, Some(1)),
            |k, p, prev| {
                if k == 2 {
                    panic!("stop");
                }
                chained(k, p, prev)
            },
        )
    }));
    let err = run_chains(&points, 3, &opts(Some(&out2), None, None), chained)
        .err()
        .expect("chain length changed");
    assert!(
        matches!(err, SweepError::JournalMismatch { .. })
            && err.to_string().contains("chains of 4"),
        "{err}"
    );
}

#[test]
fn regress_resume_refuses_a_changed_sweep_definition() {
    // Same points and shard, another definition (in `region`: another case, dynamics or
    // n range). Before the fix the rerun returned the first sweep's rows unchanged.
    let dir = TempDir::new("definition");
    let out = dir.path("r.csv");
    let with = |d: &str| SweepOptions {
        description: d.to_string(),
        ..opts(Some(&out), None, Some(1))
    };
    let first = run(&grid(), &with("dynamics paper"), solve).expect("first run");
    assert!(dir.path("r.csv.sweep").exists());
    // The same definition resumes from the complete CSV, bit for bit.
    let again = run(&grid(), &with("dynamics paper"), |_, _| -> Row {
        panic!("a complete CSV of the same sweep is not re-evaluated")
    })
    .expect("resume");
    assert!(first
        .iter()
        .zip(&again)
        .all(|((i, a), (j, b))| i == j && same(a, b)));
    // Another definition is refused, from the CSV ...
    let err = run(&grid(), &with("dynamics exact"), solve).expect_err("other definition");
    assert!(
        matches!(err, SweepError::DefinitionMismatch { .. }),
        "{err}"
    );
    assert_eq!(err.exit_code(), 2);
    assert!(!err.to_string().contains('\n'), "{err}");
    // ... and from a journal of an interrupted run.
    std::fs::remove_file(&out).expect("remove csv");
    std::fs::remove_file(dir.path("r.csv.sweep")).expect("remove definition");
    let calls = AtomicUsize::new(0);
    let interrupted = catch_unwind(AssertUnwindSafe(|| {
        run(&grid(), &with("dynamics paper"), |k, p| {
            if calls.fetch_add(1, Ordering::SeqCst) == 3 {
                panic!("interrupted");
            }
            solve(k, p)
        })
    }));
    assert!(interrupted.is_err());
    assert!(dir.path("r.csv.journal").exists());
    let err = run(&grid(), &with("dynamics exact"), solve).expect_err("journal of another sweep");
    assert!(matches!(err, SweepError::JournalMismatch { .. }), "{err}");
    assert_eq!(err.exit_code(), 2);
}

#[test]
fn regress_merge_of_a_huge_index_is_bounded() {
    // Before: the missing-index list was materialised, ~8 bytes per index up to
    // 99999999999 (the process was killed). Now the count is exact and the list is cut.
    let dir = TempDir::new("huge-index");
    let a = dir.path("a.csv");
    std::fs::write(&a, "index,n\n0,1.0\n99999999999,2.0\n").expect("write");
    let report = merge(&[a], &dir.path("m.csv")).expect("merge");
    assert_eq!(report.rows, 2);
    assert_eq!(report.missing_count, 99_999_999_998);
    assert_eq!(report.missing.len(), smartdust::sweep::MISSING_LISTED);
    assert_eq!(report.missing[..3], [1, 2, 3]);
}

#[cfg(unix)]
#[test]
fn regress_merge_out_refuses_special_files() {
    // Before: the atomic rename replaced a symlink (or FIFO, device) by a regular file.
    let dir = TempDir::new("special");
    let a = dir.path("a.csv");
    std::fs::write(&a, "index,n\n0,1.0\n").expect("write");
    let target = dir.path("target.csv");
    std::fs::write(&target, "keep").expect("write");
    let link = dir.path("link.csv");
    std::os::unix::fs::symlink(&target, &link).expect("symlink");
    let err = merge(std::slice::from_ref(&a), &link).expect_err("symlink out");
    assert!(matches!(err, SweepError::NotRegularFile { .. }), "{err}");
    assert!(err.to_string().contains("symbolic link"), "{err}");
    assert!(std::fs::symlink_metadata(&link)
        .expect("link")
        .file_type()
        .is_symlink());
    assert_eq!(read(&target), "keep");
    let err = merge(std::slice::from_ref(&a), Path::new("/dev/null")).expect_err("device out");
    assert!(err.to_string().contains("a device"), "{err}");
    // A device as input is refused too, instead of being read without bound.
    let err = merge(&[PathBuf::from("/dev/zero")], &dir.path("m.csv")).expect_err("device in");
    assert!(matches!(err, SweepError::NotRegularFile { .. }), "{err}");
}

#[test]
fn regress_header_mismatch_names_expected_and_found_right() {
    // A CSV with columns (n, other) resumed by a sweep whose rows have Row's columns: the
    // file's columns are expected, the row type's are found. Before the fix they were swapped.
    let dir = TempDir::new("swap");
    let out = dir.path("r.csv");
    std::fs::write(&out, "index,n,other\n").expect("write");
    let err = run(&grid(), &opts(Some(&out), None, Some(1)), solve).expect_err("mismatch");
    match err {
        SweepError::HeaderMismatch {
            expected, found, ..
        } => {
            assert_eq!(expected, "n,other");
            assert!(found.starts_with("n,a_pmin_mm_s2,cost_m_s"), "{found}");
        }
        e => panic!("{e}"),
    }
}

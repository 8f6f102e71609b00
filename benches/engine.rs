//! Criterion benchmarks of the exact engine on the workloads of `benches/README.md`.
//!
//! W1 (|q1 … qn|² = |q1|² … |qn|²), W2 ((q1 … qn)* = qn* … q1*), W3 (the lecture's q p q*
//! derivation), W4 (every file of `proofs/`) and W5 (exact numbers) are checked in-process
//! through `quatlab::check::check_source`, so the times exclude process start-up and output.
//!
//!     cargo bench --bench engine                 # all
//!     cargo bench --bench engine -- w1/          # one group
//!
//! Kept short on purpose: ten samples per benchmark, about a second of measurement each.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use quatlab::check::{check_source, Verdict};
use quatlab::exact::coeff::Q;
use quatlab::exact::ex::Ex;
use quatlab::geom::Quat;
use quatlab::scalar::Scalar;
use std::path::{Path, PathBuf};
use std::time::Duration;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn workload(name: &str) -> (String, String) {
    let path = root().join("benches").join("workloads").join(name);
    let src = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    (path.display().to_string(), src)
}

/// Checks a source (a literate document when the path ends in `.md`, as the lecture's files of
/// W4 do) and insists that nothing is refuted or in error (errata are expected in W3 and W4 and
/// count as checked).
fn check_ok(path: &str, src: &str) -> usize {
    let tr = if path.ends_with(".md") {
        quatlab::driver::check_literate(path, src)
    } else {
        check_source(path, src)
    };
    assert!(
        tr.syntax_errors.is_empty(),
        "{path}: {:?}",
        tr.syntax_errors
    );
    let mut steps = 0;
    for it in &tr.items {
        if let quatlab::check::Item::Step(s) = it {
            assert!(
                !matches!(s.verdict, Verdict::Refuted | Verdict::Error),
                "{path}:{}: {}",
                s.line,
                s.message
            );
            steps += 1;
        }
    }
    steps
}

fn config<'a>(
    c: &'a mut Criterion,
    group: &str,
    sample_secs: f64,
) -> criterion::BenchmarkGroup<'a, criterion::measurement::WallTime> {
    let mut g = c.benchmark_group(group);
    g.sample_size(10);
    g.warm_up_time(Duration::from_millis(300));
    g.measurement_time(Duration::from_secs_f64(sample_secs));
    g
}

fn bench_file_group(
    c: &mut Criterion,
    group: &str,
    prefix: &str,
    ns: std::ops::RangeInclusive<usize>,
) {
    let mut g = config(c, group, 1.0);
    for n in ns {
        let (path, src) = workload(&format!("{prefix}-n{n}.proof"));
        g.bench_with_input(BenchmarkId::from_parameter(n), &src, |b, src| {
            b.iter(|| black_box(check_ok(&path, src)))
        });
    }
    g.finish();
}

fn w1(c: &mut Criterion) {
    bench_file_group(c, "w1", "w1", 3..=6);
    // n = 7 takes seconds per run: ten samples, no more.
    let mut g = config(c, "w1-large", 1.0);
    let (path, src) = workload("w1-n7.proof");
    g.bench_function(BenchmarkId::from_parameter(7), |b| {
        b.iter(|| black_box(check_ok(&path, &src)))
    });
    g.finish();
}

fn w2(c: &mut Criterion) {
    bench_file_group(c, "w2", "w2", 4..=9);
}

fn w3(c: &mut Criterion) {
    let mut g = config(c, "w3", 1.0);
    let (path, src) = workload("w3-qpq.proof");
    g.bench_function("qpq-rodrigues", |b| {
        b.iter(|| black_box(check_ok(&path, &src)))
    });
    g.finish();
}

fn w4(c: &mut Criterion) {
    let dir = root().join("proofs");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("proofs/")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    files.sort();
    let sources: Vec<(String, String)> = files
        .iter()
        .map(|p: &PathBuf| {
            (
                p.display().to_string(),
                std::fs::read_to_string(Path::new(p)).expect("read"),
            )
        })
        .collect();
    let mut g = config(c, "w4", 2.0);
    g.bench_function("proofs", |b| {
        b.iter(|| black_box(sources.iter().map(|(p, s)| check_ok(p, s)).sum::<usize>()))
    });
    g.finish();
}

/// A small deterministic generator (64-bit LCG, high bits).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0 >> 33
    }
    /// A rational `a/b` with |a| ≤ 9 and 1 ≤ b ≤ 9.
    fn small_ratio(&mut self) -> (i64, i64) {
        let a = (self.next() % 19) as i64 - 9;
        let b = (self.next() % 9) as i64 + 1;
        (a, b)
    }
}

/// A rational point of S³ by inverse stereographic projection of a random rational point t of
/// ℝ³: q = (2t, |t|² - 1) / (|t|² + 1).
fn unit_quat(rng: &mut Lcg) -> Quat<Ex> {
    let t: Vec<Ex> = (0..3)
        .map(|_| {
            let (a, b) = rng.small_ratio();
            Ex::rational(Q::ratio(a, b))
        })
        .collect();
    let s = t
        .iter()
        .fold(Ex::zero(), |acc, x| acc + x.clone() * x.clone());
    let den = s.clone() + Ex::one();
    let two = Ex::from_int(2);
    let c = |x: Ex| (two.clone() * x).div(den.clone());
    Quat::new(
        c(t[0].clone()),
        c(t[1].clone()),
        c(t[2].clone()),
        (s - Ex::one()).div(den.clone()),
    )
}

fn w5(c: &mut Criterion) {
    let mut rng = Lcg(0x5eed_1234);
    let qs: Vec<Quat<Ex>> = (0..1001).map(|_| unit_quat(&mut rng)).collect();
    // Every product of unit quaternions is a unit quaternion, exactly.
    for w in qs.windows(2).take(20) {
        let p = w[0].clone() * w[1].clone();
        assert_eq!(p.norm2().as_rational(), Some(Q::ONE));
    }
    let mut g = config(c, "w5", 1.0);
    g.bench_function("1000-rational-unit-products", |b| {
        b.iter(|| {
            let mut ok = 0usize;
            for w in qs.windows(2) {
                let p = w[0].clone() * w[1].clone();
                ok += usize::from(p.norm2().as_rational() == Some(Q::ONE));
            }
            assert_eq!(ok, 1000);
            black_box(ok)
        })
    });
    let (path, src) = workload("w5-euler.proof");
    g.bench_function("euler-product-and-quaternion", |b| {
        b.iter(|| black_box(check_ok(&path, &src)))
    });
    g.finish();
}

criterion_group!(benches, w1, w2, w3, w4, w5);
criterion_main!(benches);

//! Findings of the engine fuzz target (`fuzz/fuzz_targets/exact.rs`, see `fuzz/README.md`),
//! replayed on the exact engine itself. Findings of the checker target live as data files
//! (`tests/data/err/fuzz-*.proof`).

use num_bigint::BigInt;
use num_rational::BigRational;
use quatlab::exact::ctx::Ctx;
use quatlab::exact::ex::{with_ctx, Ex};
use quatlab::exact::trig::cos_sin_degrees;
use quatlab::scalar::Scalar;
use std::rc::Rc;
use std::time::{Duration, Instant};

fn degrees(n: i64, d: i64) -> BigRational {
    BigRational::new(BigInt::from(n), BigInt::from(d))
}

/// The exact cosines and sines of angles with deep halvings, built one after another in one
/// context, with the identity `cos² + sin² = 1` checked for each and the `f64` values
/// compared with `f64::cos`/`f64::sin`.
fn special_angles(angles: &[(i64, i64)]) {
    let ctx = Rc::new(Ctx::new());
    with_ctx(&ctx, || {
        for &(n, d) in angles {
            let (c, s) = cos_sin_degrees(&ctx, &degrees(n, d)).expect("a supported angle");
            let (c, s) = (Ex::poly(&ctx, c), Ex::poly(&ctx, s));
            let one = c.clone() * c.clone() + s.clone() * s.clone() - Ex::one();
            assert_eq!(one.zero_status(), Some(true), "cos² + sin² = 1 at {n}/{d}°");
            let rad = (n as f64 / d as f64).to_radians();
            assert!((c.to_f64() - rad.cos()).abs() < 1e-12);
            assert!((s.to_f64() - rad.sin()).abs() < 1e-12);
        }
    });
}

/// The fuzzer's input (`Trig(21845, 85)`, `Trig(12163, 166)`: 65535/32° and then
/// 36489/64°) took 13.9 s in the instrumented target and about 2 s here: the second angle's
/// square roots are searched for in the tower the first one built.
#[test]
fn two_deep_halvings_in_one_context() {
    let t = Instant::now();
    special_angles(&[(65535, 32), (36489, 64)]);
    eprintln!("two angles: {:?}", t.elapsed());
}

/// With a third angle the same search takes about 20 s; as a claim it now ends at the
/// statement's time limit (here set to 1 s) with an error that names the limit.
#[test]
fn three_deep_halvings_end_at_the_time_limit() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fuzz-halvings");
    std::fs::create_dir_all(&dir).ok();
    let file = dir.join("halvings.proof");
    std::fs::write(
        &file,
        "claim cos(7935°/32) + cos(13449°/64) + cos(33°/128) = 0\n",
    )
    .ok();
    let t = Instant::now();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_quatlab"))
        .args(["check", "--max-seconds", "1"])
        .arg(&file)
        .output()
        .unwrap_or_else(|e| panic!("cannot run quatlab: {e}"));
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{text}");
    assert!(text.contains("time limit of 1 s"), "{text}");
    assert!(t.elapsed() < Duration::from_secs(10), "{:?}", t.elapsed());
}

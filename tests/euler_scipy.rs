//! Cross-check of the Euler conventions against `scipy.spatial.transform.Rotation`.
//!
//! quatlab's `f64` evaluation of `euler`, `euler_quat` and `to_euler` (the same generic formulas
//! the exact domain runs) is written for 1,000 seeded random angle triples in each of the 24
//! sequences (12 axis orders, intrinsic and extrinsic) to a file that
//! `tests/scipy_crosscheck.py` compares with `from_euler`, `as_matrix`, `as_quat` and `as_euler`.
//! Without scipy the test prints a notice and passes, except under CI (the `CI` variable set),
//! where a missing scipy is a failure.

use quatlab::geom::{euler, euler_quat, to_euler, to_euler_quat, Angle, EulerSeq};
use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;

/// SplitMix64: a seeded generator, so the triples are the same on every run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `(-π, π)`.
    fn angle(&mut self) -> f64 {
        let u = (self.next() >> 11) as f64 / (1u64 << 53) as f64;
        (2.0 * u - 1.0) * std::f64::consts::PI
    }
}

const TRIPLES: usize = 1000;

fn angles_field(r: &Result<[Angle<f64>; 3], quatlab::geom::EulerError<f64>>) -> String {
    match r {
        Ok(t) => t
            .iter()
            .map(|x| format!("{:e}", x.radians()))
            .collect::<Vec<_>>()
            .join(","),
        Err(_) => "nan,nan,nan".into(),
    }
}

fn scipy_available() -> bool {
    Command::new("python3")
        .args(["-c", "import scipy.spatial.transform"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

#[test]
fn euler_conventions_agree_with_scipy() {
    if !scipy_available() {
        if std::env::var_os("CI").is_some() {
            panic!("CI is set but python3 with scipy is not available: the scipy cross-check cannot run (install it with `pip install scipy`)");
        }
        eprintln!("notice: python3 with scipy not found; the scipy cross-check of the Euler conventions is skipped (`pip install scipy` to run it)");
        return;
    }
    let mut rng = Rng(0x5EED_0013);
    let mut out = String::from(
        "seq,a,b,c,m00,m01,m02,m10,m11,m12,m20,m21,m22,qx,qy,qz,qw,ma,mb,mc,qa,qb,qc\n",
    );
    for seq in EulerSeq::all() {
        for _ in 0..TRIPLES {
            let t = [rng.angle(), rng.angle(), rng.angle()];
            let full = t.map(Angle::of);
            let half = t.map(|x| Angle::of(x / 2.0));
            let m = euler(seq, &full);
            let q = euler_quat(seq, &half);
            let from_m = to_euler(seq, &m);
            let from_q = to_euler_quat(seq, &q);
            let _ = write!(out, "{seq},{:e},{:e},{:e}", t[0], t[1], t[2]);
            for x in m.entries() {
                let _ = write!(out, ",{x:e}");
            }
            let _ = writeln!(
                out,
                ",{:e},{:e},{:e},{:e},{},{}",
                q.x,
                q.y,
                q.z,
                q.w,
                angles_field(&from_m),
                angles_field(&from_q)
            );
        }
    }
    let dir = std::env::temp_dir().join(format!("quatlab-euler-scipy-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temporary directory");
    let data = dir.join("quatlab-euler.csv");
    std::fs::write(&data, out).expect("write the quatlab values");
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scipy_crosscheck.py");
    let run = Command::new("python3")
        .arg(&script)
        .arg(&data)
        .output()
        .expect("run python3");
    let _ = std::fs::remove_dir_all(&dir);
    let stdout = String::from_utf8_lossy(&run.stdout);
    let stderr = String::from_utf8_lossy(&run.stderr);
    println!("{stdout}");
    assert!(
        run.status.success(),
        "the scipy cross-check failed:\n{stdout}\n{stderr}"
    );
    // The script reports how many triples it compared; all of them must have been read.
    assert!(
        stdout.contains(&format!("compared {} triples", 24 * TRIPLES)),
        "unexpected report: {stdout}"
    );
}

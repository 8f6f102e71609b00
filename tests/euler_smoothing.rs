//! Animation smoothing: the Catmull–Rom segment against the cubic Hermite form written out
//! here (which shows the tangents `(p2 - p0)/2` and `(p3 - p1)/2` at the ends, the same tangent
//! at a keyframe shared by two segments), and Shoemake's squad at dyadic parameters against
//! values computed by hand (turns about one axis, where squad's three slerps add angles).

use quatlab::check::{check_source, Verdict};

fn verdicts(src: &str) -> Vec<(usize, Verdict, String)> {
    let t = check_source("smoothing-test.proof", src);
    assert!(t.syntax_errors.is_empty(), "{:?}", t.syntax_errors);
    t.steps()
        .map(|s| (s.line, s.verdict, s.message.to_string()))
        .collect()
}

fn all(src: &str, want: Verdict) {
    let v = verdicts(src);
    assert!(!v.is_empty());
    for (line, got, msg) in v {
        assert_eq!(got, want, "line {line}: {msg}");
    }
}

#[test]
fn catmull_rom_is_the_hermite_curve_with_catmull_rom_tangents() {
    all(
        "scalar t, a, b, c, d, z\nvector p0, p1, p2, p3\n\
claim catmull_rom(a, b, c, d, 0) = b\n\
claim catmull_rom(a, b, c, d, 1) = c\n\
claim catmull_rom(a, b, c, d, t) = (2 t³ - 3 t² + 1) b + (t³ - 2 t² + t) (c - a)/2 + (-2 t³ + 3 t²) c + (t³ - t²) (d - b)/2\n\
claim catmull_rom(z, a, b, c, t) = (2 t³ - 3 t² + 1) a + (t³ - 2 t² + t) (b - z)/2 + (-2 t³ + 3 t²) b + (t³ - t²) (c - a)/2\n\
claim catmull_rom(p0, p1, p2, p3, t) = (2 t³ - 3 t² + 1) p1 + (t³ - 2 t² + t) (p2 - p0)/2 + (-2 t³ + 3 t²) p2 + (t³ - t²) (p3 - p1)/2\n\
claim catmull_rom(p0, p1, p2, p3, 1/2) = (-p0 + 9 p1 + 9 p2 - p3)/16\n\
claim catmull_rom(p0, p1, p2, p3, 1/3) = (-4 p0 + 42 p1 + 18 p2 - 2 p3)/54\n\
claim catmull_rom(0, 1, 2, 3, t) = 1 + t\n",
        Verdict::Verified,
    );
    // Linear interpolation is not Catmull–Rom: the claim is refuted with a witness.
    all(
        "scalar t, a, b, c, d\nclaim catmull_rom(a, b, c, d, t) = lerp(b, c, t)\n",
        Verdict::Refuted,
    );
}

#[test]
fn squad_at_dyadic_parameters() {
    let z = |deg: &str| format!("axis_angle([0, 0, 1], {deg})");
    let (q1, q2, s1, s2) = ("(0, 0, 0, 1)".to_string(), z("90°"), z("30°"), z("60°"));
    let sq = |t: &str| format!("squad({q1}, {q2}, {s1}, {s2}, {t})");
    // About one axis: slerp(0°, 90°, t) = 90t, slerp(30°, 60°, t) = 30 + 30t, then the fraction
    // 2t(1 - t) of the way between them.
    let src = format!(
        "quaternion q\nassume |q| = 1\n\
claim {} = {q1}\nclaim {} = {q2}\nclaim {} = {}\nclaim {} = {}\nclaim {} = {}\n\
claim squad(q, q, q, q, 1/4) = q\n",
        sq("0"),
        sq("1"),
        sq("1/2"),
        z("45°"),
        sq("1/4"),
        z("28.125°"),
        sq("3/4"),
        z("61.875°"),
    );
    all(&src, Verdict::Verified);
    // Not dyadic: an error, never an approximation.
    all(&format!("claim {} = {q1}\n", sq("1/3")), Verdict::Error);
    // squad is not slerp between the keyframes.
    all(
        &format!("claim {} = slerp({q1}, {q2}, 1/4)\n", sq("1/4")),
        Verdict::Refuted,
    );
}

//! Euler angles in every convention, through the language: each sequence's matrix against its
//! product of `R_x`, `R_y`, `R_z` (built here from the definition, not by quatlab), intrinsic
//! against extrinsic reversed, `matrix(euler_quat(…)) = euler(…)`, `to_euler` round trips at
//! exact angles with scipy's ranges and normalisations, gimbal lock (the identities, the error),
//! the convention detector's hints, and the parser's errors for bad sequences.

use quatlab::check::{check_source, exit_code, FileTrace, Item, StepTrace, Verdict};

const AXES: [char; 3] = ['x', 'y', 'z'];

/// The 12 axis orders, lower case.
fn orders() -> Vec<String> {
    let mut out = Vec::new();
    for a in AXES {
        for b in AXES {
            for c in AXES {
                if a != b && b != c {
                    out.push(format!("{a}{b}{c}"));
                }
            }
        }
    }
    out
}

/// Every sequence: 12 extrinsic, 12 intrinsic.
fn sequences() -> Vec<String> {
    let mut out = orders();
    out.extend(orders().iter().map(|s| s.to_uppercase()));
    out
}

fn is_intrinsic(seq: &str) -> bool {
    seq.chars().all(|c| c.is_ascii_uppercase())
}

/// The product that defines a sequence: intrinsic `R_i(a) R_j(b) R_k(c)`, extrinsic
/// `R_k(c) R_j(b) R_i(a)`.
fn product(seq: &str, angles: [&str; 3]) -> String {
    let axes: Vec<char> = seq.to_lowercase().chars().collect();
    let f: Vec<String> = (0..3)
        .map(|i| format!("R_{}({})", axes[i], angles[i]))
        .collect();
    if is_intrinsic(seq) {
        format!("{} {} {}", f[0], f[1], f[2])
    } else {
        format!("{} {} {}", f[2], f[1], f[0])
    }
}

fn run(src: &str) -> FileTrace {
    check_source("euler-test.proof", src)
}

fn steps(t: &FileTrace) -> Vec<&StepTrace> {
    t.steps().collect()
}

fn all_verified(t: &FileTrace, expected: usize) {
    let s = steps(t);
    assert_eq!(s.len(), expected, "{:#?}", s);
    for st in &s {
        assert_eq!(
            st.verdict,
            Verdict::Verified,
            "line {}: {} {} {}: {}",
            st.line,
            st.lhs,
            st.relation,
            st.rhs,
            st.message
        );
    }
    assert!(t.syntax_errors.is_empty(), "{:?}", t.syntax_errors);
}

#[test]
fn every_sequence_is_its_product_of_axis_rotations() {
    let mut src = String::from("angle a, b, c\n");
    for s in sequences() {
        src += &format!(
            "claim euler(\"{s}\", a, b, c) = {}\n",
            product(&s, ["a", "b", "c"])
        );
    }
    all_verified(&run(&src), 24);
}

#[test]
fn intrinsic_is_extrinsic_reversed() {
    let mut src = String::from("angle a, b, c\n");
    for s in orders() {
        let rev: String = s.chars().rev().collect();
        // Intrinsic "XYZ" at (a, b, c) is extrinsic "zyx" at (c, b, a).
        src += &format!(
            "claim euler(\"{}\", a, b, c) = euler(\"{rev}\", c, b, a)\n",
            s.to_uppercase()
        );
    }
    all_verified(&run(&src), 12);
    // And the two frames differ in general: intrinsic "XYZ" is not extrinsic "xyz".
    let t = run("angle a, b, c\nclaim euler(\"XYZ\", a, b, c) = euler(\"xyz\", a, b, c)\n");
    assert_eq!(steps(&t)[0].verdict, Verdict::Refuted);
}

#[test]
fn the_quaternion_of_each_sequence_has_its_matrix() {
    let mut src = String::from("angle a, b, c\n");
    for s in sequences() {
        src += &format!("claim matrix(euler_quat(\"{s}\", a, b, c)) = euler(\"{s}\", a, b, c)\n");
        src += &format!("claim |euler_quat(\"{s}\", a, b, c)|² = 1\n");
    }
    all_verified(&run(&src), 48);
}

#[test]
fn to_euler_round_trips_at_exact_angles_in_every_sequence() {
    let mut src = String::new();
    for s in sequences() {
        let proper = s.chars().next() == s.chars().nth(2);
        // Angles inside scipy's ranges come back as they went in, from the matrix and from
        // the quaternion.
        for (a, b, c) in [(60, 30, 45), (-150, 75, 120), (180, 15, -90), (0, 60, 0)] {
            src += &format!(
                "claim to_euler(\"{s}\", euler(\"{s}\", {a}°, {b}°, {c}°)) = [{a}°, {b}°, {c}°]\n"
            );
            src += &format!("claim to_euler(\"{s}\", euler_quat(\"{s}\", {a}°, {b}°, {c}°)) = [{a}°, {b}°, {c}°]\n");
        }
        if proper {
            // A negative middle angle: (a, −b, c) is (a ± 180°, b, c ± 180°).
            src += &format!(
                "claim to_euler(\"{s}\", euler(\"{s}\", 60°, -30°, 45°)) = [-120°, 30°, -135°]\n"
            );
        } else {
            // A middle angle beyond 90°: (a, 180° − b, c) is (a ± 180°, b, c ± 180°).
            src += &format!(
                "claim to_euler(\"{s}\", euler(\"{s}\", 60°, 120°, 45°)) = [-120°, 60°, -135°]\n"
            );
        }
        // Angles are compared by cosine and sine: 405° is 45°.
        src +=
            &format!("claim to_euler(\"{s}\", euler(\"{s}\", 60°, 30°, 405°)) = [60°, 30°, 45°]\n");
    }
    all_verified(&run(&src), 24 * 10);
}

#[test]
fn to_euler_picks_scipy_ranges_not_other_solutions() {
    // The same rotation has the angles (a + 180°, 180° − b, c + 180°) too; they are not the
    // answer, and the claim that they are is refuted.
    let t = run("claim to_euler(\"ZYX\", euler(\"ZYX\", 60°, 30°, 45°)) = [-120°, 150°, -135°]\nclaim euler(\"ZYX\", 60°, 30°, 45°) = euler(\"ZYX\", -120°, 150°, -135°)\n");
    let s = steps(&t);
    assert_eq!(s[0].verdict, Verdict::Refuted);
    assert_eq!(s[1].verdict, Verdict::Verified);
}

#[test]
fn gimbal_lock_identities() {
    let t = run("angle a, c, d\nclaim R_z(a) R_y(90°) R_x(c) = R_z(a + d) R_y(90°) R_x(c + d)\nclaim R_z(a) R_y(90°) R_x(c) = R_z(a + d) R_y(90°) R_x(c - d)\nclaim euler(\"ZYX\", a, 90°, c) = euler(\"ZYX\", a + d, 90°, c + d)\nclaim euler(\"XYZ\", a, 90°, c) = euler(\"XYZ\", a + d, 90°, c - d)\nclaim euler(\"ZXZ\", a, 0°, c) = euler(\"ZXZ\", a + d, 0°, c - d)\nclaim euler(\"ZXZ\", a, 180°, c) = euler(\"ZXZ\", a + d, 180°, c + d)\n");
    let v: Vec<Verdict> = steps(&t).iter().map(|s| s.verdict).collect();
    assert_eq!(
        v,
        [
            Verdict::Verified,
            Verdict::Refuted,
            Verdict::Verified,
            Verdict::Verified,
            Verdict::Verified,
            Verdict::Verified
        ]
    );
    // The refutation has an exact witness.
    assert!(steps(&t)[1].witness.is_some());
}

fn error_message(src: &str) -> String {
    let t = run(src);
    let s = steps(&t);
    assert_eq!(s.len(), 1, "{s:#?}");
    assert_eq!(s[0].verdict, Verdict::Error, "{}", s[0].message);
    s[0].message.to_string()
}

#[test]
fn gimbal_lock_is_an_error_naming_the_lost_freedom_and_the_family() {
    let m =
        error_message("claim to_euler(\"ZYX\", euler(\"ZYX\", 60°, 90°, 45°)) = [60°, 90°, 45°]\n");
    assert!(m.contains("gimbal lock"), "{m}");
    assert!(m.contains("only a − c = 15° is determined"), "{m}");
    assert!(m.contains("a + c is free"), "{m}");
    assert!(m.contains("[15° + t, 90°, t]"), "{m}");
    let m = error_message(
        "claim to_euler(\"XYZ\", euler(\"XYZ\", 60°, -90°, 45°)) = [60°, -90°, 45°]\n",
    );
    assert!(m.contains("only a − c = 15° is determined"), "{m}");
    let m =
        error_message("claim to_euler(\"XYZ\", euler(\"XYZ\", 60°, 90°, 45°)) = [60°, 90°, 45°]\n");
    assert!(m.contains("only a + c = 105° is determined"), "{m}");
    assert!(m.contains("[105° − t, 90°, t]"), "{m}");
    let m =
        error_message("claim to_euler(\"zxz\", euler(\"zxz\", 30°, 0°, 45°)) = [30°, 0°, 45°]\n");
    assert!(m.contains("only a + c = 75° is determined"), "{m}");
    let m = error_message(
        "claim to_euler(\"ZXZ\", euler_quat(\"ZXZ\", 30°, 180°, 45°)) = [30°, 180°, 45°]\n",
    );
    assert!(m.contains("only a − c = -15° is determined"), "{m}");
    assert!(m.contains("[-15° + t, 180°, t]"), "{m}");
}

#[test]
fn every_gimbal_lock_family_holds() {
    // For every sequence and locking middle angle, the family the error names is checked: the
    // rotation at (first ∓ t, b, t) is the locked one for a symbolic t.
    let mut src = String::from("angle t\n");
    let mut claims = 0;
    for s in sequences() {
        let proper = s.chars().next() == s.chars().nth(2);
        let locks: &[i32] = if proper { &[0, 180] } else { &[90, -90] };
        for &b in locks {
            let t = run(&format!(
                "show to_euler(\"{s}\", euler(\"{s}\", 51°, {b}°, 21°))\n"
            ));
            let msg = match t.items.first() {
                Some(Item::Step(st)) => st.message.clone(),
                other => panic!("{s} {b}: {other:?}"),
            };
            // "[φ ∓ t, b°, t]"
            let fam = msg
                .rsplit_once("the angles are [")
                .and_then(|(_, r)| r.split_once(']'))
                .map(|(f, _)| f.to_string())
                .unwrap_or_else(|| panic!("{s} {b}: {msg}"));
            let fam = fam.replace('−', "-");
            src += &format!("claim euler(\"{s}\", {fam}) = euler(\"{s}\", 51°, {b}°, 21°)\n");
            claims += 1;
        }
    }
    all_verified(&run(&src), claims);
}

#[test]
fn detector_names_the_convention() {
    let cases = [
        (
            "claim euler(\"ZYX\", a, b, c) = R_x(c) R_y(b) R_z(a)",
            "\"zyx\" (extrinsic, about the fixed axes) in place of \"ZYX\"",
        ),
        (
            "claim euler(\"ZYX\", a, b, c) = R_z(a) R_x(b) R_y(c)",
            "another axis order: the step holds with \"ZXY\" in place of \"ZYX\"",
        ),
        (
            "claim euler(\"ZYX\", a, b, c) = R_x(-c) R_y(-b) R_z(-a)",
            "passive for active",
        ),
        (
            "claim R_x(a) R_y(b) R_z(c) = R_z(c) R_y(b) R_x(a)",
            "the order of rotation",
        ),
        (
            "claim euler_quat(\"ZYX\", 60°, 0°, 0°) = (√3/2, 0, 0, 1/2)",
            "written scalar first",
        ),
    ];
    for (claim, want) in cases {
        let t = run(&format!("angle a, b, c\n{claim}\n"));
        let s = steps(&t);
        assert_eq!(s[0].verdict, Verdict::Refuted, "{claim}");
        assert!(
            s[0].hints.iter().any(|h| h.text().contains(want)),
            "{claim}: {:?}",
            s[0].hints
        );
    }
    // A true claim gets no hints, and a claim that holds in no convention gets none of these.
    let t = run("angle a, b, c\nclaim euler(\"ZYX\", a, b, c) = R_x(a)\n");
    assert!(steps(&t)[0]
        .hints
        .iter()
        .all(|h| !h.text().contains("frame") && !h.text().contains("axis order")));
}

#[test]
fn bad_sequences_are_syntax_errors_with_line_and_column() {
    for (seq, want) in [
        ("zzx", "no two neighbouring axes may be equal"),
        ("xyy", "no two neighbouring axes may be equal"),
        ("zyxz", "three axes"),
        ("Zyx", "mixes cases"),
        ("abc", "the axes are x, y and z"),
    ] {
        let t = run(&format!("angle a, b, c\nshow euler(\"{seq}\", a, b, c)\n"));
        assert_eq!(exit_code(std::slice::from_ref(&t)), 2);
        let e = &t.syntax_errors[0];
        assert!(e.message.contains(want), "{seq}: {}", e.message);
        assert_eq!((e.line, e.column), (2, 12), "{seq}");
    }
    let t = run("angle a, b, c\nshow euler(zyx, a, b, c)\nshow to_euler(\"ZYX\")\nshow euler(\"ZYX\", a, b)\n");
    assert_eq!(t.syntax_errors.len(), 3, "{:?}", t.syntax_errors);
    assert!(t.syntax_errors[0].message.contains("Euler sequence"));
}

#[test]
fn to_euler_rejects_what_is_not_a_rotation() {
    let m = error_message(
        "claim to_euler(\"ZYX\", [[2, 0, 0], [0, 1, 0], [0, 0, 1]]) = [0°, 0°, 0°]\n",
    );
    assert!(m.contains("not a rotation"), "{m}");
    let m = error_message("claim to_euler(\"ZYX\", (1, 1, 0, 0)) = [0°, 0°, 0°]\n");
    assert!(m.contains("unit quaternion"), "{m}");
    let m = error_message("claim to_euler(\"ZYX\", [1, 2, 3]) = [0°, 0°, 0°]\n");
    assert!(m.contains("type error"), "{m}");
}

#[test]
fn angle_lists_show_in_degrees() {
    let t = run("show to_euler(\"ZXZ\", euler(\"ZXZ\", 60°, -30°, 22.5°))\n");
    match t.items.first() {
        Some(Item::Show(s)) => {
            assert_eq!(s.exact, "[-120°, 30°, -157.5°]");
            assert_eq!(s.float.as_deref(), Some("[-120°, 30°, -157.5°]"));
        }
        other => panic!("{other:?}"),
    }
}

"""The float check of the gallery: each bug's witness against the library's formula in numpy.

Usage: python3 float_check.py REPORT.json, where the report is `quatlab check --format json`
of examples/gallery. For each gallery file one refuted step (an erratum) is named by its two
sides; its witness point is read from the report. The buggy float port (ports.py, the library's
formula as written) is evaluated there and must be wrong by far more than rounding, and the
fixed port must be right there. Where the port computes what the step's left side computes,
it must also agree with quatlab's exact value of that side at the witness. Where the step has
no free symbol, its witness is its own input (the issue's matrix or quaternions), written in
the case below as the file writes it, and the exact values of both sides are still read from
the report.

Prints one line per file and exits non-zero on the first failure.
"""
import json
import math
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ports  # noqa: E402

# Far more than rounding: the f64 errors here are below 1e-14.
WRONG = 1e-6
RIGHT = 1e-9


def exact(text):
    """An exact value of the report ("-3/25", "(√3 - 1)/4", "[[1, 0], [0, 1]]") as floats."""
    t = text.replace("−", "-")
    t = re.sub(r"√(\d+)", r"sqrt(\1)", t)
    t = t.replace("√(", "sqrt(")
    t = re.sub(r"(?<=[\d)])\s+(?=[\d(s])", "*", t)
    v = eval(t, {"__builtins__": {}}, {"sqrt": math.sqrt})  # noqa: S307 (the report's numbers)
    return np.array(v, dtype=float)


def err(a, b):
    return float(np.max(np.abs(np.asarray(a, float) - np.asarray(b, float))))


def angle_err(a, b):
    d = (a - b) % (2 * math.pi)
    return min(d, 2 * math.pi - d)


def point(step):
    return {k: exact(v) for k, v in step["witness"]["point"].items()}


def vec(p, name):
    return np.array([p[f"{name}_x"], p[f"{name}_y"], p[f"{name}_z"]], float)


def quat(p, name):
    return np.array([p[f"{name}_x"], p[f"{name}_y"], p[f"{name}_z"], p[f"{name}_w"]], float)


def angle(p, name):
    """The angle of the witness from its cosine and sine (`cos θ` or `cos(θ/d)`)."""
    for k in p:
        n = re.escape(name)
        m = re.fullmatch(r"cos(?: " + n + r"|\(" + n + r"(?:/(\d+))?\))", k)
        if m:
            d = int(m.group(1) or 1)
            s = k.replace("cos", "sin", 1)
            return d * math.atan2(float(p[s]), float(p[k]))
    raise KeyError(f"no cosine of {name} in the witness {sorted(p)}")


def wxyz_to_xyzw(q):
    return np.r_[q[1:], q[0]]


H = np.array([[0, -1, 0], [-1, 0, 0], [0, 0, -1]], float)


def case_01(step):
    q = quat(point(step), "q")
    x, y, z, w = q
    return (ports.sympy_to_rotation_matrix(w, x, y, z, False),
            ports.sympy_to_rotation_matrix(w, x, y, z, True), ports.q2m(q), True)


def case_02(step):
    return (ports.q2m(wxyz_to_xyzw(ports.p3d_matrix_to_quaternion_buggy(H))),
            ports.q2m(wxyz_to_xyzw(ports.p3d_matrix_to_quaternion_fixed(H))), H, True)


def case_03(step):
    u = vec(point(step), "u")
    M = ports.q2m(np.r_[u, 0.0])
    return (ports.q2m(wxyz_to_xyzw(ports.r2q_8c5fdd75(M))),
            ports.q2m(wxyz_to_xyzw(ports.r2q_argmax(M, False))), M, True)


def case_04(step):
    M = ports.q2m(np.array([1, 2, 4, 2]) / 5)
    return (ports.q2m(wxyz_to_xyzw(ports.r2q_argmax(M, True))),
            ports.q2m(wxyz_to_xyzw(ports.r2q_argmax(M, False))), M, True)


def case_05(step):
    s = math.sqrt(3) / 2
    A = np.array([[-s, -0.5, 0], [0, 0, 1], [-0.5, s, 0]])
    return (ports.q2m(ports.ase_quat_from_rotation_matrix(A)),
            ports.q2m(ports.robust_quat_from_matrix(A)), A, True)


def case_06(step):
    phi = angle(point(step), "φ")
    qu = ports.orix_eu2qu(np.array([phi, math.pi, 0.0]))
    return (ports.orix_qu2eu(qu, False)[0], ports.orix_qu2eu(qu, True)[0], phi, "angle")


def case_07(step):
    g = angle(point(step), "γ")
    M = ports.bt_setEulerZYX(g, -math.pi / 2, 0.0)
    M[2, 0] = 1.0  # -sin(-π/2), exactly 1 as the exact matrix has it
    yb, pb, rb = ports.bt_getEulerZYX(M, False)
    yf, pf, rf = ports.bt_getEulerZYX(M, True)
    return (ports.bt_setEulerZYX(rb, pb, yb), ports.bt_setEulerZYX(rf, pf, yf), M, True)


def case_08(step):
    p = point(step)
    q, t = quat(p, "q"), float(p["t"])
    return (ports.glm_slerp(q, -q, t, False), ports.glm_slerp(q, -q, t, True), q, True)


def case_09(step):
    a = np.array([0, 0, 0, 1.0])
    b = ports.axis_angle([0, 0, 1], math.radians(240))
    return (ports.q2m(ports.fastgltf_slerp(a, b, 0.5, False)),
            ports.q2m(ports.fastgltf_slerp(a, b, 0.5, True)), ports.Rz(math.radians(-60)), True)


def case_10(step):
    u = vec(point(step), "u")
    s, e = np.array([0, 0, 0, 1.0]), np.r_[u, 0.0]
    return (ports.shvdn_slerp(s, e, 1 / 3, False), ports.shvdn_slerp(s, e, 1 / 3, True),
            ports.axis_angle(u, math.radians(60)), True)


def case_11(step):
    th = angle(point(step), "θ")
    return ports.sympy_rot_axis3(th), ports.sympy_rot_ccw_axis3(th), ports.Rz(th), True


# file → (the step's left side, its right side, the check)
CASES = {
    "01-sympy-to-rotation-matrix.md": ("sympy_buggy(q)", "matrix(q)", case_01),
    "02-pytorch3d-matrix-to-quaternion.md": ("matrix(p3d_buggy(H))", "H", case_02),
    "03-spatialmath-r2q-half-turn.md": ("matrix(r2q_old(matrix((u, 0))))", "matrix((u, 0))", case_03),
    "04-spatialmath-r2q-copy-paste.md": ("matrix(r2q_6cb34ec7(matrix(p)))", "matrix(p)", case_04),
    "05-ase-poselib-quat-from-rotation-matrix.md": ("matrix(ase)", "A", case_05),
    "06-orix-qu2eu-phi-pi.md": ("[phi1_buggy(P_w, P_x, P_y, P_z), 180°, 0°]", "[φ, 180°, 0°]", case_06),
    "07-bullet3-getEulerZYX-gimbal-lock.md": ('bt_rebuilt(euler("ZYX", 0°, -90°, γ))', 'euler("ZYX", 0°, -90°, γ)', case_07),
    "08-glm-slerp-lerp-fallback.md": ("glm_buggy(q, -q, t)", "q", case_08),
    "09-fastgltf-slerp-negates-both.md": ("matrix(fg_buggy((0, 0, 0, 1), b240, 1/2))", "matrix(slerp_shortest((0, 0, 0, 1), b240, 1/2))", case_09),
    "10-shvdn-slerp-sign-zero.md": ("sh_buggy((0, 0, 0, 1), (u, 0), 1/3)", "axis_angle(u, 60°)", case_10),
    "11-sympy-rot-axis3-convention.md": ("rot_axis3(θ)", "R_z(θ)", case_11),
}


def main():
    report = json.load(open(sys.argv[1], encoding="utf-8"))
    seen = set()
    for f in report["files"]:
        name = os.path.basename(f["path"])
        if name not in CASES:
            continue
        lhs, rhs, check = CASES[name]
        steps = [s for s in f["steps"] if s["lhs"] == lhs and s["rhs"] == rhs]
        assert len(steps) == 1, f"{name}: the step {lhs} = {rhs} is not in the report once"
        step = steps[0]
        assert step["verdict"] == "erratum", f"{name}: {step['verdict']}"
        buggy, fixed, right, same_form = check(step)
        if same_form == "angle":
            eb, ef = angle_err(buggy, right), angle_err(fixed, right)
        else:
            eb, ef = err(buggy, right), err(fixed, right)
            # The ports compute what the two sides compute: quatlab's exact values agree.
            w = step["witness"]
            assert err(buggy, exact(w["lhs"])) < RIGHT, f"{name}: the buggy port is not the transcription"
            assert err(right, exact(w["rhs"])) < RIGHT, f"{name}: the right value is not the right side"
        assert eb > WRONG, f"{name}: the buggy port is right at the witness (error {eb:.3g})"
        assert ef < RIGHT, f"{name}: the fixed port is wrong at the witness (error {ef:.3g})"
        print(f"{name}: line {step['line']}, witness {step['witness']['point']}: "
              f"buggy off by {eb:.6g}, fixed off by {ef:.3g}")
        seen.add(name)
    missing = sorted(set(CASES) - seen)
    assert not missing, f"not in the report: {missing}"
    print(f"{len(seen)} gallery bugs checked in float")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Compare quatlab's Euler conventions with scipy.spatial.transform.Rotation.

Input: the CSV that tests/euler_scipy.rs writes, one row per (sequence, angle triple) with
quatlab's f64 values of euler(seq, a, b, c) (row by row), euler_quat(seq, a, b, c) (x, y, z, w)
and to_euler(seq, ·) of that matrix and of that quaternion (radians).

Checked for every row, with the stated tolerances:
  - the matrix equals Rotation.from_euler(seq, [a, b, c]).as_matrix()      (|diff| <= 1e-12)
  - the quaternion equals from_euler(...).as_quat() (scalar last), with the same sign
                                                                            (|diff| <= 1e-12)
  - to_euler of the matrix and of the quaternion equals from_euler(...).as_euler(seq)
    as angles (the difference reduced modulo 2 pi)                          (|diff| <= 1e-9)
Triples within 1e-6 of gimbal lock are compared by matrix and quaternion only (scipy warns there
and chooses the third angle 0; quatlab reports an error) and counted separately.
Exit status 0 when every comparison holds, 1 otherwise.
"""
import csv
import math
import sys
import warnings

import numpy as np
from scipy.spatial.transform import Rotation

MAT_TOL = 1e-12
QUAT_TOL = 1e-12
ANGLE_TOL = 1e-9
LOCK_MARGIN = 1e-6


def angle_diff(x, y):
    d = (x - y) % (2 * math.pi)
    return min(d, 2 * math.pi - d)


def main(path):
    rows = list(csv.DictReader(open(path, newline="")))
    failures = []
    worst = {"matrix": 0.0, "quat": 0.0, "angles": 0.0}
    near_lock = 0
    for r in rows:
        seq = r["seq"]
        t = [float(r["a"]), float(r["b"]), float(r["c"])]
        rot = Rotation.from_euler(seq, t)
        m = np.array([float(r[f"m{i}{j}"]) for i in range(3) for j in range(3)]).reshape(3, 3)
        q = np.array([float(r[k]) for k in ("qx", "qy", "qz", "qw")])
        dm = float(np.max(np.abs(m - rot.as_matrix())))
        dq = float(np.max(np.abs(q - rot.as_quat())))
        worst["matrix"] = max(worst["matrix"], dm)
        worst["quat"] = max(worst["quat"], dq)
        if dm > MAT_TOL:
            failures.append(f"{seq} {t}: matrix differs by {dm:.3e}")
        if dq > QUAT_TOL:
            failures.append(f"{seq} {t}: quaternion differs by {dq:.3e}")
        proper = seq[0].lower() == seq[2].lower()
        b = t[1]
        if (abs(math.sin(b)) if proper else abs(math.cos(b))) < LOCK_MARGIN:
            near_lock += 1
            continue
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            ref = rot.as_euler(seq)
        for key in ("m", "q"):
            got = [float(r[key + s]) for s in ("a", "b", "c")]
            if any(math.isnan(g) for g in got):
                failures.append(f"{seq} {t}: to_euler of the {key} failed")
                continue
            d = max(angle_diff(g, e) for g, e in zip(got, ref))
            worst["angles"] = max(worst["angles"], d)
            if d > ANGLE_TOL:
                failures.append(f"{seq} {t}: to_euler ({key}) {got} but scipy {list(ref)}")
            # The ranges: the middle angle in [-90°, 90°] or [0°, 180°].
            mid = got[1]
            lo, hi = (0.0, math.pi) if proper else (-math.pi / 2, math.pi / 2)
            if not (lo - ANGLE_TOL <= mid <= hi + ANGLE_TOL):
                failures.append(f"{seq} {t}: middle angle {mid} outside [{lo}, {hi}]")
    seqs = sorted({r["seq"] for r in rows})
    print(f"scipy {__import__('scipy').__version__}: compared {len(rows)} triples "
          f"in {len(seqs)} sequences ({near_lock} near gimbal lock compared by matrix and quaternion only)")
    print(f"largest differences: matrix {worst['matrix']:.3e} (tolerance {MAT_TOL:g}), "
          f"quaternion {worst['quat']:.3e} (tolerance {QUAT_TOL:g}), "
          f"angles {worst['angles']:.3e} rad (tolerance {ANGLE_TOL:g})")
    if len(seqs) != 24:
        failures.append(f"expected 24 sequences, found {len(seqs)}")
    for f in failures[:20]:
        print("FAIL", f)
    if failures:
        print(f"{len(failures)} failures")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))

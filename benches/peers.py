#!/usr/bin/env python3
"""quatlab against SymPy and python-flint on W1 and W2, in one run.

W1: |q1 q2 ... qn|^2 = |q1|^2 |q2|^2 ... |qn|^2       (n = 3 ... 9)
W2: (q1 q2 ... qn)*  = qn* ... q1*                     (n = 4 ... 9)

Every peer builds the quaternion product component by component with its own polynomials
(the lecture's Hamilton product formula), expands, and compares the two sides the way its users
would: SymPy `expand(lhs - rhs) == 0` on expressions, SymPy sparse `ring()` polynomials over QQ
and python-flint `fmpq_mpoly` over QQ with `lhs == rhs`. quatlab is timed as a whole process:
`target/release/quatlab check benches/workloads/w1-nN.proof` (parse, exact evaluation,
comparison, f64 sample and report included).

Each measurement runs in its own subprocess with a timeout; a fast one is repeated and the best
time kept. The ratio column is quatlab time / peer time (below 1 means quatlab is faster).

    pip install sympy python-flint
    cargo build --release
    python3 benches/peers.py                 # everything (SymPy expand only for W1 n <= 5)
    python3 benches/peers.py --quick         # W1 n <= 6, W2 n <= 8, shorter timeouts
    python3 benches/peers.py --timeout 300   # per-measurement timeout in seconds
    python3 benches/peers.py --cyclo         # SymPy on the cyclotomic values of W6–W9
    python3 benches/peers.py --laws          # the shapes the laws of the algebra decide (W1, W2
                                             # large n, W11 matrix of 8, W12 rotation by 16),
                                             # each true one and a one-letter mutation
"""

import argparse
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
QUATLAB = os.path.join(ROOT, "target", "release", "quatlab")
WORKLOADS = os.path.join(ROOT, "benches", "workloads")


# ----- the identities, written once over any polynomial type -----

def hamilton(p, q):
    """The lecture's Hamilton product; quaternions are (x, y, z, w)."""
    px, py, pz, pw = p
    qx, qy, qz, qw = q
    return (
        px * qw + py * qz - pz * qy + pw * qx,
        -px * qz + py * qw + pz * qx + pw * qy,
        px * qy - py * qx + pz * qw + pw * qz,
        -px * qx - py * qy - pz * qz + pw * qw,
    )


def conj(q):
    return (-q[0], -q[1], -q[2], q[3])


def norm2(q):
    return q[0] ** 2 + q[1] ** 2 + q[2] ** 2 + q[3] ** 2


def product(qs):
    acc = qs[0]
    for q in qs[1:]:
        acc = hamilton(acc, q)
    return acc


def names(n, work=None):
    out = [f"q{i}_{c}" for i in range(1, n + 1) for c in "xyzw"]
    if work == "rot":
        out += ["v_x", "v_y", "v_z"]
    return out


def quats(gens):
    return [tuple(gens[4 * i: 4 * i + 4]) for i in range(len(gens) // 4)]


def hmatrix(q):
    """The rotation matrix of a quaternion in its homogeneous form (equal to the lecture's on
    unit quaternions, and multiplicative everywhere: no reduction modulo |q| = 1 needed)."""
    x, y, z, w = q
    return [
        [w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z],
    ]


def matmul(a, b):
    return [[sum((a[i][k] * b[k][j] for k in range(1, 3)), a[i][0] * b[0][j]) for j in range(3)] for i in range(3)]


def sides(work, qs, extra=None):
    if work == "mat":
        lhs = hmatrix(product(qs))
        rhs = hmatrix(qs[0])
        for q in qs[1:]:
            rhs = matmul(rhs, hmatrix(q))
        return tuple(c for row in lhs for c in row), tuple(c for row in rhs for c in row)
    if work == "rot":
        v = (extra[0], extra[1], extra[2], extra[0] - extra[0])
        p = product(qs)
        lhs = hamilton(hamilton(p, v), conj(p))
        rhs = v
        for q in reversed(qs):
            rhs = hamilton(hamilton(q, rhs), conj(q))
        return lhs, rhs
    if work == "w1":
        lhs = norm2(product(qs))
        rhs = norm2(qs[0])
        for q in qs[1:]:
            rhs = rhs * norm2(q)
        return lhs, rhs
    lhs = conj(product(qs))
    rhs = product([conj(q) for q in reversed(qs)])
    return lhs, rhs


def terms_of(x):
    if isinstance(x, tuple):
        return sum(terms_of(c) for c in x)
    return len(x)


# ----- one measurement (run in a subprocess) -----

def run_flint(work, n):
    import flint

    t0 = time.perf_counter()
    ctx = flint.fmpq_mpoly_ctx.get(tuple(names(n, work)), "lex")
    gens = list(ctx.gens())
    lhs, rhs = sides(work, quats(gens[: 4 * n]), gens[4 * n:])
    ok = lhs == rhs
    t = time.perf_counter() - t0
    return t, ok, terms_of(lhs)


def run_ring(work, n):
    from sympy import QQ
    from sympy.polys.rings import ring

    t0 = time.perf_counter()
    _, *gens = ring(",".join(names(n, work)), QQ)
    lhs, rhs = sides(work, quats(gens[: 4 * n]), gens[4 * n:])
    ok = lhs == rhs
    t = time.perf_counter() - t0
    return t, ok, terms_of(lhs)


def run_expand(work, n):
    import sympy

    t0 = time.perf_counter()
    gens = sympy.symbols(" ".join(names(n)), real=True)
    lhs, rhs = sides(work, quats(list(gens)))
    if work == "w1":
        d = sympy.expand(lhs - rhs)
        ok = d == 0
        terms = len(sympy.Add.make_args(sympy.expand(lhs)))
    else:
        ds = [sympy.expand(a - b) for a, b in zip(lhs, rhs)]
        ok = all(d == 0 for d in ds)
        terms = sum(len(sympy.Add.make_args(sympy.expand(a))) for a in lhs)
    t = time.perf_counter() - t0
    return t, ok, terms


def run_quatlab(work, n):
    path = os.path.join(WORKLOADS, f"{work}-n{n}.proof")
    t0 = time.perf_counter()
    out = subprocess.run([QUATLAB, "check", path], capture_output=True, text=True)
    t = time.perf_counter() - t0
    ok = out.returncode == 0 and "1 verified, 0 refuted" in out.stdout
    return t, ok, None


LAWS_FILES = {"mat": "w11-matrix-8", "rot": "w12-rotate-16"}


def run_quatlab_laws(work, n, mutation):
    """The whole process on a workload of the laws table: the true claim must be verified, the
    mutation refuted (at a point)."""
    base = LAWS_FILES.get(work, f"{work}-n{n}")
    path = os.path.join(WORKLOADS, base + ("-mut.proof" if mutation else ".proof"))
    t0 = time.perf_counter()
    out = subprocess.run([QUATLAB, "check", path], capture_output=True, text=True)
    t = time.perf_counter() - t0
    want = "0 verified, 1 refuted" if mutation else "1 verified, 0 refuted"
    return t, want in out.stdout, out.stdout


def laws_table(timeout):
    rows = [("w2", n) for n in (8, 16, 32, 64)] + [("w1", n) for n in (6, 12, 16, 32)]
    rows += [("mat", 8), ("rot", 16)]
    label = {"w1": "W1", "w2": "W2", "mat": "W11 matrix", "rot": "W12 q v q*"}
    header = ("work", "n", "quatlab true", "quatlab mutation", "sympy ring", "flint")
    print("  ".join(f"{h:>16}" for h in header), flush=True)
    for work, n in rows:
        cells = []
        for mutation in (False, True):
            best, note = None, None
            for _ in range(5):
                t, ok, out = run_quatlab_laws(work, n, mutation)
                if not ok:
                    last = [l for l in out.splitlines() if "|     " in l][:1]
                    note = "not decided: " + (last[0].strip(" |") if last else "?")
                    break
                best = t if best is None else min(best, t)
            cells.append(fmt_t(best, note) if note is None else note)
        r, _, rn = measure("ring", work, n, timeout, 3)
        f, _, fn = measure("flint", work, n, timeout, 3)
        row = (label[work], str(n), cells[0], cells[1], fmt_t(r, rn), fmt_t(f, fn))
        print("  ".join(f"{c:>16}" for c in row), flush=True)
    print()
    print("quatlab: the whole `quatlab check FILE` process (best of five), the true claim verified and")
    print("the mutation refuted; peers: expanding and comparing the true identity in-process.")


RUNNERS = {"quatlab": run_quatlab, "flint": run_flint, "ring": run_ring, "expand": run_expand}


def measure(peer, work, n, timeout, repeat):
    """Best of up to `repeat` runs (a run above 1 s is not repeated); None on timeout."""
    best = None
    terms = None
    for _ in range(repeat):
        try:
            out = subprocess.run(
                [sys.executable, __file__, "--one", peer, work, str(n)],
                capture_output=True, text=True, timeout=timeout,
            )
        except subprocess.TimeoutExpired:
            return None, None, f">{timeout:g}s"
        if out.returncode != 0:
            return None, None, "failed: " + out.stderr.strip().splitlines()[-1]
        t, ok, tm = out.stdout.split()
        if ok != "True":
            return None, None, "WRONG ANSWER"
        t = float(t)
        terms = None if tm == "None" else int(tm)
        best = t if best is None else min(best, t)
        if t > 1.0:
            break
    return best, terms, None


def fmt_t(t, note):
    if t is None:
        return note or "skipped"
    if t < 0.01:
        return f"{t * 1000:.2f} ms"
    return f"{t:.3f} s"


def fmt_r(q, p, note=None):
    if q is not None and p is None and note and note.startswith(">") and note.endswith("s"):
        # The peer timed out: the ratio is below quatlab's time over the time-out.
        r = q / float(note[1:-1])
        return f"<{r:.3g}" if r >= 0.01 else f"<{r:.2e}"
    if q is None or p is None:
        return "-"
    r = q / p
    return f"{r:.3g}" if r >= 0.01 else f"{r:.2e}"


def cyclo_peers():
    """SymPy on the values of W6–W9: minimal_polynomial and nsimplify of the same identities."""
    import sympy as sp
    x = sp.Symbol("x")
    d = sp.pi / 180
    c = lambda a: sp.cos(a * d)
    s = lambda a: sp.sin(a * d)
    t = lambda a: sp.tan(a * d)
    w7 = [
        c(20) * c(40) * c(80) - sp.Rational(1, 8),
        8 * c(20) ** 3 - 6 * c(20) - 1,
        t(20) * t(40) * t(80) - sp.sqrt(3),
        s(10) * s(50) * s(70) - sp.Rational(1, 8),
        c(20) - c(40) - c(80),
        s(20) * s(40) * s(80) - sp.sqrt(3) / 8,
        1 / c(10) ** 2 + 1 / c(50) ** 2 + 1 / c(70) ** 2 - 12,
    ]
    t0 = time.perf_counter()
    mp = sp.minimal_polynomial(sp.cos(sp.pi / 9), x)
    t1 = time.perf_counter()
    print(f"sympy minimal_polynomial(cos(pi/9)) = {mp}: {t1 - t0:.3f} s")
    t0 = time.perf_counter()
    ok = [sp.minimal_polynomial(e, x) == x for e in w7]
    t1 = time.perf_counter()
    print(f"sympy minimal_polynomial(lhs - rhs) == x on {len(w7)} W7 identities: {sum(ok)} decided zero, {t1 - t0:.3f} s")
    t0 = time.perf_counter()
    ns = [sp.nsimplify(sp.N(e, 50), tolerance=1e-40) == 0 for e in w7]
    t1 = time.perf_counter()
    print(f"sympy nsimplify (50 digits, numeric only) on {len(w7)} W7 identities: {sum(ns)} zero, {t1 - t0:.3f} s")
    limit = int(os.environ.get("CYCLO_TIMEOUT", "120"))

    def timed(label, f):
        # SymPy cannot be interrupted from outside a call: an alarm ends the ones that run long.
        import signal

        def stop(_sig, _frame):
            raise TimeoutError

        old = signal.signal(signal.SIGALRM, stop)
        signal.alarm(limit)
        t0 = time.perf_counter()
        try:
            v = f()
            print(f"sympy {label} = {v}: {time.perf_counter() - t0:.3f} s")
        except TimeoutError:
            print(f"sympy {label}: not finished in {limit} s")
        finally:
            signal.alarm(0)
            signal.signal(signal.SIGALRM, old)

    rz = sp.Matrix([[c(1), -s(1), 0], [s(1), c(1), 0], [0, 0, 1]])
    # W8: R_z(1°)^360 = I (W6 writes it as (R_z(1°)^60)^6).
    timed("minimal_polynomial(R_z(1°)^360[0,0] - 1)",
          lambda: sp.minimal_polynomial((rz ** 360)[0, 0] - 1, x))
    # W9: half degrees, degree 96.
    timed("minimal_polynomial(cos(pi/360)) degree",
          lambda: sp.degree(sp.minimal_polynomial(sp.cos(sp.pi / 360), x), x))
    timed("minimal_polynomial(2 sin(0.5°) cos(0.5°) - sin(1°)) == x",
          lambda: sp.minimal_polynomial(2 * s(sp.Rational(1, 2)) * c(sp.Rational(1, 2)) - s(1), x) == x)
    timed("nsimplify (50 digits, numeric only) of 2 sin(0.5°) cos(0.5°) - sin(1°) == 0",
          lambda: sp.nsimplify(sp.N(2 * s(sp.Rational(1, 2)) * c(sp.Rational(1, 2)) - s(1), 50),
                               tolerance=1e-40) == 0)


def main():
    if "--cyclo" in sys.argv:
        cyclo_peers()
        return
    if "--laws" in sys.argv:
        if not os.path.exists(QUATLAB):
            sys.exit("build first: cargo build --release")
        t = [a for a in sys.argv if a.startswith("--timeout=")]
        laws_table(float(t[0].split("=")[1]) if t else 60.0)
        return
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--one", nargs=3, metavar=("PEER", "WORK", "N"), help=argparse.SUPPRESS)
    ap.add_argument("--quick", action="store_true", help="W1 n <= 6, W2 n <= 8, timeout 60 s")
    ap.add_argument("--timeout", type=float, default=None, help="per-measurement timeout (default 180 s)")
    ap.add_argument("--repeat", type=int, default=5, help="runs per fast measurement (best kept)")
    ap.add_argument("--expand-max", type=int, default=5, help="largest W1 n for SymPy expand")
    ap.add_argument("--ring-max-w1", type=int, default=6, help="largest W1 n for SymPy ring()")
    args = ap.parse_args()
    if args.one:
        peer, work, n = args.one
        t, ok, terms = RUNNERS[peer](work, int(n))
        print(t, ok, terms)
        return
    if not os.path.exists(QUATLAB):
        sys.exit("build first: cargo build --release")
    timeout = args.timeout or (60.0 if args.quick else 180.0)
    w1 = range(3, 7 if args.quick else 10)
    w2 = range(4, 9 if args.quick else 10)
    header = ("work", "n", "terms", "quatlab", "sympy expand", "q/expand", "sympy ring", "q/ring", "flint", "q/flint")
    rows = []
    print("  ".join(f"{h:>12}" for h in header), flush=True)
    for work, ns in (("w1", w1), ("w2", w2)):
        for n in ns:
            q, _, qn = measure("quatlab", work, n, timeout, args.repeat)
            f, terms, fn = measure("flint", work, n, timeout, args.repeat)
            if work == "w1" and n > args.ring_max_w1:
                r, rn = None, f"skipped (n > {args.ring_max_w1})"
            else:
                r, _, rn = measure("ring", work, n, timeout, args.repeat)
            if work == "w1" and n <= args.expand_max:
                e, _, en = measure("expand", work, n, timeout, 1)
            else:
                e, en = None, "skipped"
            row = (work, str(n), str(terms or "?"), fmt_t(q, qn), fmt_t(e, en), fmt_r(q, e, en), fmt_t(r, rn), fmt_r(q, r, rn), fmt_t(f, fn), fmt_r(q, f, fn))
            rows.append(row)
            print("  ".join(f"{c:>12}" for c in row), flush=True)
    print()
    print("terms: terms of the expanded left side (W1: the sum of the four squares after cancellation;")
    print("W2: all four components). Ratios are quatlab / peer: 0.01 means quatlab is 100x faster.")


if __name__ == "__main__":
    main()

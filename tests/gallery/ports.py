"""Float ports of the gallery's library formulas, as the libraries wrote them (numpy).

Each bug has its buggy port and its fixed port. Quaternions are numpy arrays; where a library
orders them differently from quatlab's (x, y, z, w), the port says so and converts at its edge.
"""
import math

import numpy as np


def q2m(q):
    """quatlab's matrix(q) of q = (x, y, z, w), column-vector convention."""
    x, y, z, w = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def axis_angle(u, theta):
    u = np.asarray(u, float)
    return np.r_[math.sin(theta / 2) * u, math.cos(theta / 2)]


def Rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def Rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


# 01 SymPy Quaternion.to_rotation_matrix; SymPy's Quaternion(a, b, c, d) is scalar first.
def sympy_to_rotation_matrix(a, b, c, d, fixed):
    s = (a * a + b * b + c * c + d * d) ** -1
    m12 = 2 * s * (c * d - b * a) if fixed else 2 * s * (c * d + b * a)
    return np.array([
        [1 - 2 * s * (c ** 2 + d ** 2), 2 * s * (b * c - d * a), 2 * s * (b * d + c * a)],
        [2 * s * (b * c + d * a), 1 - 2 * s * (b ** 2 + d ** 2), m12],
        [2 * s * (b * d - c * a), 2 * s * (c * d + b * a), 1 - 2 * s * (b ** 2 + c ** 2)],
    ])


# 02 PyTorch3D matrix_to_quaternion; returns (w, x, y, z).
def _p3d_copysign(a, b):
    return -a if (a < 0) != (b < 0) else a


def _p3d_spp(x):
    return math.sqrt(x) if x > 0 else 0.0


def p3d_matrix_to_quaternion_buggy(m):
    m00, m11, m22 = m[0, 0], m[1, 1], m[2, 2]
    o0 = 0.5 * _p3d_spp(1 + m00 + m11 + m22)
    x = 0.5 * _p3d_spp(1 + m00 - m11 - m22)
    y = 0.5 * _p3d_spp(1 - m00 + m11 - m22)
    z = 0.5 * _p3d_spp(1 - m00 - m11 + m22)
    return np.array([o0, _p3d_copysign(x, m[2, 1] - m[1, 2]),
                     _p3d_copysign(y, m[0, 2] - m[2, 0]), _p3d_copysign(z, m[1, 0] - m[0, 1])])


def p3d_matrix_to_quaternion_fixed(m):
    (m00, m01, m02), (m10, m11, m12), (m20, m21, m22) = m
    q_abs = np.array([_p3d_spp(1 + m00 + m11 + m22), _p3d_spp(1 + m00 - m11 - m22),
                      _p3d_spp(1 - m00 + m11 - m22), _p3d_spp(1 - m00 - m11 + m22)])
    cand = np.array([
        [q_abs[0] ** 2, m21 - m12, m02 - m20, m10 - m01],
        [m21 - m12, q_abs[1] ** 2, m10 + m01, m02 + m20],
        [m02 - m20, m10 + m01, q_abs[2] ** 2, m12 + m21],
        [m10 - m01, m20 + m02, m21 + m12, q_abs[3] ** 2],
    ]) / (2 * np.maximum(q_abs, 0.1))[:, None]
    return cand[int(np.argmax(q_abs))]


# 03, 04 spatialmath-python r2q (Cayley's magnitudes); returns sxyz = (w, x, y, z).
def _cayley(R):
    t12p = (R[0, 1] + R[1, 0]) ** 2
    t13p = (R[0, 2] + R[2, 0]) ** 2
    t23p = (R[1, 2] + R[2, 1]) ** 2
    t12m = (R[0, 1] - R[1, 0]) ** 2
    t13m = (R[0, 2] - R[2, 0]) ** 2
    t23m = (R[1, 2] - R[2, 1]) ** 2
    d1 = (R[0, 0] + R[1, 1] + R[2, 2] + 1) ** 2
    d2 = (R[0, 0] - R[1, 1] - R[2, 2] + 1) ** 2
    d3 = (-R[0, 0] + R[1, 1] - R[2, 2] + 1) ** 2
    d4 = (-R[0, 0] - R[1, 1] + R[2, 2] + 1) ** 2
    return np.array([math.sqrt(d1 + t23m + t13m + t12m) / 4, math.sqrt(t23m + d2 + t12p + t13p) / 4,
                     math.sqrt(t13m + t12p + d3 + t23p) / 4, math.sqrt(t12m + t13p + t23p + d4) / 4])


def r2q_8c5fdd75(R):
    """Before the fix of #65: signs from element differences."""
    e0, e1, e2, e3 = _cayley(R)
    if R[2, 1] < R[1, 2]:
        e1 = -e1
    if R[0, 2] < R[2, 0]:
        e2 = -e2
    if R[1, 0] < R[0, 1]:
        e3 = -e3
    return np.array([e0, e1, e2, e3])


def r2q_argmax(R, typo):
    """6cb34ec7 (typo=True: the z branch copies e[1] into e[2]) and da9e422f (typo=False)."""
    e = _cayley(R)
    i = int(np.argmax(e))
    if i == 0:
        e[1] = math.copysign(e[1], R[2, 1] - R[1, 2])
        e[2] = math.copysign(e[2], R[0, 2] - R[2, 0])
        e[3] = math.copysign(e[3], R[1, 0] - R[0, 1])
    elif i == 1:
        e[0] = math.copysign(e[0], R[2, 1] - R[1, 2])
        e[2] = math.copysign(e[2], R[1, 0] + R[0, 1])
        e[3] = math.copysign(e[3], R[0, 2] + R[2, 0])
    elif i == 2:
        e[0] = math.copysign(e[0], R[0, 2] - R[2, 0])
        e[1] = math.copysign(e[1], R[1, 0] + R[0, 1])
        e[3] = math.copysign(e[3], R[2, 1] + R[1, 2])
    else:
        e[0] = math.copysign(e[0], R[1, 0] - R[0, 1])
        e[1] = math.copysign(e[1], R[0, 2] + R[2, 0])
        e[2] = math.copysign(e[1] if typo else e[2], R[2, 1] + R[1, 2])
    return e


# 05 ASE poselib quat_from_rotation_matrix; returns (x, y, z, w), normalised.
def ase_quat_from_rotation_matrix(m):
    sign = lambda v: float(np.sign(v))  # torch.sign: 0 at 0
    d0, d1, d2 = m[0, 0], m[1, 1], m[2, 2]
    w = max((d0 + d1 + d2 + 1) / 4, 0) ** 0.5
    x = max((d0 - d1 - d2 + 1) / 4, 0) ** 0.5
    y = max((-d0 + d1 - d2 + 1) / 4, 0) ** 0.5
    z = max((-d0 - d1 + d2 + 1) / 4, 0) ** 0.5
    if w >= x and w >= y and w >= z:
        x *= sign(m[2, 1] - m[1, 2]); y *= sign(m[0, 2] - m[2, 0]); z *= sign(m[1, 0] - m[0, 1])
    if x >= w and x >= y and x >= z:
        w *= sign(m[2, 1] - m[1, 2]); y *= sign(m[1, 0] + m[0, 1]); z *= sign(m[0, 2] + m[2, 0])
    if y >= w and y >= x and y >= z:
        w *= sign(m[0, 2] - m[2, 0]); x *= sign(m[1, 0] + m[0, 1]); z *= sign(m[2, 1] + m[1, 2])
    if z >= w and z >= x and z >= y:
        w *= sign(m[1, 0] - m[0, 1]); x *= sign(m[2, 0] + m[0, 2]); y *= sign(m[2, 1] + m[1, 2])
    q = np.array([x, y, z, w])
    return q / np.linalg.norm(q)


def robust_quat_from_matrix(m):
    """The one-branch extraction (the largest component by a square root); (x, y, z, w)."""
    (m00, m01, m02), (m10, m11, m12), (m20, m21, m22) = m
    sel = [1 + m00 + m11 + m22, 1 + m00 - m11 - m22, 1 - m00 + m11 - m22, 1 - m00 - m11 + m22]
    i = int(np.argmax(sel))
    r = math.sqrt(sel[i]) / 2
    if i == 0:
        return np.array([(m21 - m12) / (4 * r), (m02 - m20) / (4 * r), (m10 - m01) / (4 * r), r])
    if i == 1:
        return np.array([r, (m01 + m10) / (4 * r), (m02 + m20) / (4 * r), (m21 - m12) / (4 * r)])
    if i == 2:
        return np.array([(m01 + m10) / (4 * r), r, (m12 + m21) / (4 * r), (m02 - m20) / (4 * r)])
    return np.array([(m02 + m20) / (4 * r), (m12 + m21) / (4 * r), r, (m10 - m01) / (4 * r)])


# 06 orix; quaternions (a, b, c, d) = (w, x, y, z), Bunge angles.
def orix_eu2qu(e):
    s_ = 0.5 * (e[0] + e[2]); d_ = 0.5 * (e[0] - e[2])
    c = np.cos(e[1] / 2); s = np.sin(e[1] / 2)
    q = np.array([c * np.cos(s_), -s * np.cos(d_), -s * np.sin(d_), -c * np.sin(s_)])
    return -q if q[0] < 0 else q


def orix_qu2eu(qu, fixed):
    eu = np.zeros(3)
    q_ad = qu[0] ** 2 + qu[3] ** 2
    q_bc = qu[1] ** 2 + qu[2] ** 2
    chi = np.sqrt(q_ad * q_bc)
    if chi < 1e-9:
        if q_bc < 1e-9:
            a = -2 * qu[0] * qu[3]; b = qu[0] ** 2 - qu[3] ** 2
        else:
            a = (2 if fixed else -2) * qu[1] * qu[2]; b = qu[1] ** 2 - qu[2] ** 2; eu[1] = np.pi
        eu[0] = np.arctan2(a, b)
        return np.mod(eu, 2 * np.pi)
    eu[0] = np.arctan2((qu[1] * qu[3] - qu[0] * qu[2]) / chi, (-qu[0] * qu[1] - qu[2] * qu[3]) / chi)
    eu[1] = np.arctan2(2 * chi, q_ad - q_bc)
    eu[2] = np.arctan2((qu[0] * qu[2] + qu[1] * qu[3]) / chi, (qu[2] * qu[3] - qu[0] * qu[1]) / chi)
    return np.mod(eu, 2 * np.pi)


# 07 Bullet btMatrix3x3; rows m_el[r], m_el[r].x() is column 0.
def bt_setEulerZYX(eX, eY, eZ):
    ci, cj, ch = math.cos(eX), math.cos(eY), math.cos(eZ)
    si, sj, sh = math.sin(eX), math.sin(eY), math.sin(eZ)
    cc, cs, sc, ss = ci * ch, ci * sh, si * ch, si * sh
    return np.array([[cj * ch, sj * sc - cs, sj * cc + ss],
                     [cj * sh, sj * ss + cc, sj * cs - sc],
                     [-sj, cj * si, cj * ci]])


def bt_getEulerZYX(m, fixed):
    """(yaw, pitch, roll), solution 1; fixed=True is the derived fix of the lock branch."""
    if abs(m[2, 0]) >= 1:
        yaw = 0.0
        if fixed:
            if m[2, 0] > 0:
                pitch = -math.pi / 2; roll = math.atan2(-m[0, 1], -m[0, 2])
            else:
                pitch = math.pi / 2; roll = math.atan2(m[0, 1], m[0, 2])
        else:
            delta = math.atan2(m[0, 0], m[0, 2])
            if m[2, 0] > 0:
                pitch = math.pi / 2; roll = pitch + delta
            else:
                pitch = -math.pi / 2; roll = -pitch + delta
    else:
        pitch = -math.asin(m[2, 0]); c = math.cos(pitch)
        roll = math.atan2(m[2, 1] / c, m[2, 2] / c)
        yaw = math.atan2(m[1, 0] / c, m[0, 0] / c)
    return yaw, pitch, roll


# 08 GLM slerp; quaternions (x, y, z, w) here, epsilon<float>().
def glm_slerp(x, y, a, fixed):
    eps = float(np.finfo(np.float32).eps)
    z = y.copy(); cos_t = float(np.dot(x, y))
    if cos_t < 0:
        z = -y; cos_t = -cos_t
    if cos_t > 1 - eps:
        other = z if fixed else y
        return (1 - a) * x + a * other
    ang = math.acos(cos_t)
    return (math.sin((1 - a) * ang) * x + math.sin(a * ang) * z) / math.sin(ang)


# 09 fastgltf math::slerp; quat<T> is (x, y, z, w).
def fastgltf_slerp(a, b, t, fixed):
    d = float(np.dot(a, b))
    if d < 0:
        a = -a
        if fixed:
            d = -d
        else:
            b = -b
    if d > 0.9995:
        r = a + (b - a) * t
        return r / np.linalg.norm(r)
    th0 = math.acos(d); s0 = math.sin(th0); th = t * th0; s = math.sin(th)
    return a * (math.cos(th) - d * s / s0) + b * (s / s0)


# 10 ScriptHookVDotNet Quaternion.Slerp; fields X, Y, Z, W.
def shvdn_slerp(start, end, amount, fixed):
    k_eps = 1.192093e-07
    dot = float(np.dot(start, end))
    sgn = (1.0 if dot >= 0 else -1.0) if fixed else float(np.sign(dot))  # Math.Sign(0f) == 0
    if abs(dot) > 1 - k_eps:
        inv = 1 - amount; opp = amount * sgn
    else:
        ac = math.acos(abs(dot)); inv_s = 1 / math.sin(ac)
        inv = math.sin((1 - amount) * ac) * inv_s; opp = math.sin(amount * ac) * inv_s * sgn
    return inv * start + opp * end


# 11 SymPy rot_axis3 and rot_ccw_axis3.
def sympy_rot_axis3(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])


def sympy_rot_ccw_axis3(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


# The functions under test of the regression tests that `quatlab check --emit-tests pytest`
# writes for 01-sympy-to-rotation-matrix.md: one per refuted step, each computing the step's
# left side with SymPy's formula, fixed and as it was. Quaternions come as [x, y, z, w].
def _sympy_rx(theta, fixed):
    return sympy_to_rotation_matrix(math.cos(theta / 2), math.sin(theta / 2), 0.0, 0.0, fixed)


def sympy_rx_fixed(theta):
    return _sympy_rx(theta, True)


def sympy_rx_buggy(theta):
    return _sympy_rx(theta, False)


def sympy_rx_det_fixed(theta):
    return float(np.linalg.det(_sympy_rx(theta, True)))


def sympy_rx_det_buggy(theta):
    return float(np.linalg.det(_sympy_rx(theta, False)))


def sympy_matrix_fixed(q):
    x, y, z, w = q
    return sympy_to_rotation_matrix(w, x, y, z, True)


def sympy_matrix_buggy(q):
    x, y, z, w = q
    return sympy_to_rotation_matrix(w, x, y, z, False)


def sympy_test_quaternion_fixed():
    """The corrected unit test's input, SymPy's Quaternion(1, 2, 3, 4)."""
    return sympy_to_rotation_matrix(1.0, 2.0, 3.0, 4.0, True)


def sympy_test_quaternion_buggy():
    return sympy_to_rotation_matrix(1.0, 2.0, 3.0, 4.0, False)

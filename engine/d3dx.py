"""D3DX math in NumPy: (4,4) float32 matrices in D3DX row-vector layout, v' = v·M, left-handed.
Translation lives in row 4 (m[3, 0:3]); quaternions are (x, y, z, w); planes are (a, b, c, d).

Computed in float64, returned as float32. Functions taking vectors, quaternions or planes
broadcast over leading axes: (N, 4) quaternions give (N, 4, 4) matrices. D3DX behaviour is kept
where it is observable (e.g. RotationQuaternion does not normalise), since the reference vectors
come from D3DX; the one deliberate difference is noted in quaternion_slerp.
"""

from __future__ import annotations

import numpy as np

# 1 - dot below which slerp's sin(theta) is too small to divide by; D3DX uses the same cut.
_SLERP_PARALLEL = 1e-3


def _f64(x) -> np.ndarray:
    return np.asarray(x, dtype=np.float64)


def _out(x: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(x, dtype=np.float32)


def _normalize3(v: np.ndarray) -> np.ndarray:
    # D3DXVec3Normalize returns the zero vector for a zero input instead of NaNs.
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.where(n > 0.0, n, 1.0)


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    # np.cross is general (and ~20 us a call); a camera's frame needs two of these
    return np.stack([a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1],
                     a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
                     a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]], axis=-1)


def _eye(batch: tuple[int, ...]) -> np.ndarray:
    m = np.zeros(batch + (4, 4))
    m[..., (0, 1, 2, 3), (0, 1, 2, 3)] = 1.0  # broadcast_to + copy costs ~5x this per call
    return m


# -- basic matrices ------------------------------------------------------------------------------

def identity() -> np.ndarray:
    return np.eye(4, dtype=np.float32)


def translation(x: float, y: float, z: float) -> np.ndarray:
    m = np.eye(4)
    m[3, :3] = (x, y, z)
    return _out(m)


def scaling(x: float, y: float, z: float) -> np.ndarray:
    return _out(np.diag([x, y, z, 1.0]))


def _rotation_plane(angle: float, i: int, j: int) -> np.ndarray:
    # Row-vector layout: the +sin sits at [i, j], so v·M turns axis i towards axis j.
    c, s = np.cos(angle), np.sin(angle)
    m = np.eye(4)
    m[i, i], m[i, j], m[j, i], m[j, j] = c, s, -s, c
    return _out(m)


def rotation_x(angle: float) -> np.ndarray:
    return _rotation_plane(angle, 1, 2)


def rotation_y(angle: float) -> np.ndarray:
    return _rotation_plane(angle, 2, 0)


def rotation_z(angle: float) -> np.ndarray:
    return _rotation_plane(angle, 0, 1)


def rotation_axis(axis, angle: float) -> np.ndarray:
    x, y, z = _normalize3(_f64(axis))
    c, s = np.cos(angle), np.sin(angle)
    k = 1.0 - c
    m = np.eye(4)
    m[:3, :3] = [
        [k * x * x + c, k * x * y + s * z, k * x * z - s * y],
        [k * x * y - s * z, k * y * y + c, k * y * z + s * x],
        [k * x * z + s * y, k * y * z - s * x, k * z * z + c],
    ]
    return _out(m)


# D3DXMatrixRotationQuaternion's nine entries, each c + 2 (q_i q_j + sign q_k q_l) with the
# products indexing the flattened outer product q q^T: the same operations in the same order as
# written out entry by entry (a - b is a + (-1) b exactly), in a handful of array calls
_ROT_A = np.array([5, 4, 2, 4, 0, 6, 2, 6, 0])    # yy xy xz | xy xx yz | xz yz xx
_ROT_B = np.array([10, 11, 7, 11, 10, 3, 7, 3, 5])  # zz zw yw | zw zz xw | yw xw yy
_ROT_SIGN = np.array([1.0, 1.0, -1.0, -1.0, 1.0, 1.0, 1.0, -1.0, 1.0])


def _rotation_quaternion64(q: np.ndarray) -> np.ndarray:
    # D3DXMatrixRotationQuaternion does not normalise q: a non-unit q also scales, and Wine's
    # reference vector (q = (1, -4, 7, -11) -> -129, -162, ...) depends on that.
    # m00 = 1 - 2 (yy + zz), m01 = 2 (xy + zw), m02 = 2 (xz - yw), m10 = 2 (xy - zw), ...
    products = (q[..., :, None] * q[..., None, :]).reshape(q.shape[:-1] + (16,))
    pairs = products[..., _ROT_A] + products[..., _ROT_B] * _ROT_SIGN
    pairs *= 2.0
    diagonal = pairs[..., ::4]  # entries 0, 4, 8
    np.subtract(1.0, diagonal, out=diagonal)
    m = np.zeros(q.shape[:-1] + (4, 4))
    m[..., :3, :3] = pairs.reshape(q.shape[:-1] + (3, 3))
    m[..., 3, 3] = 1.0
    return m


def rotation_quaternion(q) -> np.ndarray:
    """(..., 4) quaternions (x, y, z, w) -> (..., 4, 4) rotation matrices."""
    return _out(_rotation_quaternion64(_f64(q)))


def multiply(a, b) -> np.ndarray:
    """a then b: D3DXMatrixMultiply(a, b) = a @ b in the row-vector convention."""
    return _out(np.matmul(_f64(a), _f64(b)))


def inverse(m) -> np.ndarray:
    """Inverse of one or more (4, 4) matrices; ValueError when singular (D3DX returns NULL)."""
    m = _f64(m)
    det = np.linalg.det(m)
    # An exact zero test misses rounding residue, so compare against the size of the entries.
    size = np.max(np.abs(m), axis=(-2, -1)) ** 4
    if np.any(~np.isfinite(det)) or np.any(np.abs(det) <= 1e-12 * size):
        raise ValueError("matrix is singular")
    return _out(np.linalg.inv(m))


def matrix_from_srt(scale, quat, trans) -> np.ndarray:
    """S·R·T like D3DXMatrixTransformation without centres; broadcasts to (..., 4, 4)."""
    s, q, t = _f64(scale), _f64(quat), _f64(trans)
    batch = s.shape[:-1]  # np.broadcast_shapes costs more than the common case's test
    if not batch == q.shape[:-1] == t.shape[:-1]:
        batch = np.broadcast_shapes(s.shape[:-1], q.shape[:-1], t.shape[:-1])
    m = _rotation_quaternion64(q)  # fresh: broadcast (a copy) only when s or t have more axes
    if m.shape[:-2] != batch:
        m = np.broadcast_to(m, batch + (4, 4)).copy()
    # S·R scales row i of R by s_i; T only adds the bottom row.
    m[..., :3, :3] *= s[..., :, None]
    m[..., 3, :3] = t
    return _out(m)


# -- projection and view ------------------------------------------------------------------------

def perspective_fov_lh(fovy: float, aspect: float, zn: float, zf: float) -> np.ndarray:
    """z in [zn, zf] maps to depth [0, 1] (the D3D9 and WebGPU clip range)."""
    ys = 1.0 / np.tan(fovy / 2.0)
    m = np.zeros((4, 4))
    m[0, 0] = ys / aspect
    m[1, 1] = ys
    m[2, 2] = zf / (zf - zn)
    m[2, 3] = 1.0
    m[3, 2] = -zn * zf / (zf - zn)
    return _out(m)


def ortho_lh(w: float, h: float, zn: float, zf: float) -> np.ndarray:
    m = np.eye(4)
    m[0, 0] = 2.0 / w
    m[1, 1] = 2.0 / h
    m[2, 2] = 1.0 / (zf - zn)
    m[3, 2] = zn / (zn - zf)
    return _out(m)


def look_at_lh(eye, at, up) -> np.ndarray:
    eye = _f64(eye)
    zaxis = _normalize3(_f64(at) - eye)
    xaxis = _normalize3(_cross(_f64(up), zaxis))
    yaxis = _cross(zaxis, xaxis)
    m = np.eye(4)
    # The basis goes in the columns so that v·M gives view-space coordinates.
    m[:3, 0], m[:3, 1], m[:3, 2] = xaxis, yaxis, zaxis
    m[3, :3] = -np.array([xaxis @ eye, yaxis @ eye, zaxis @ eye])
    return _out(m)


# -- planes --------------------------------------------------------------------------------------

def _plane_normalize64(p: np.ndarray) -> np.ndarray:
    # Like D3DXPlaneNormalize, a plane with a zero normal becomes all zeros.
    n = np.linalg.norm(p[..., :3], axis=-1, keepdims=True)
    return np.where(n > 0.0, p / np.where(n > 0.0, n, 1.0), 0.0)


def plane_normalize(p) -> np.ndarray:
    return _out(_plane_normalize64(_f64(p)))


def plane_from_point_normal(point, normal) -> np.ndarray:
    n = _f64(normal)
    d = -np.sum(_f64(point) * n, axis=-1, keepdims=True)
    return _out(np.concatenate([n, d], axis=-1))


def plane_from_points(a, b, c) -> np.ndarray:
    """Normalised plane through a, b, c; the normal is (b - a) x (c - a)."""
    a = _f64(a)
    n = _normalize3(np.cross(_f64(b) - a, _f64(c) - a))
    d = -np.sum(n * a, axis=-1, keepdims=True)
    return _out(np.concatenate([n, d], axis=-1))


def plane_transform(plane, m) -> np.ndarray:
    """plane · m, as D3DXPlaneTransform: pass the inverse transpose of the point matrix."""
    return _out(np.einsum("...i,...ij->...j", _f64(plane), _f64(m)))


def plane_dot_coord(plane, v) -> np.ndarray:
    """a*x + b*y + c*z + d: signed distance (times |n|) of points v from the plane."""
    p = _f64(plane)
    return _out(np.sum(p[..., :3] * _f64(v), axis=-1) + p[..., 3])


def reflect(plane) -> np.ndarray:
    """Mirror through a plane: I - 2 P (n, 0) with P normalised."""
    p = _plane_normalize64(_f64(plane))
    n0 = np.concatenate([p[..., :3], np.zeros(p.shape[:-1] + (1,))], axis=-1)
    return _out(_eye(p.shape[:-1]) - 2.0 * p[..., :, None] * n0[..., None, :])


def shadow(light, plane) -> np.ndarray:
    """D3DXMatrixShadow: v·M = (P·L) v - (P·v) L, P normalised; light w=0 directional, 1 point.

    P·L < 0 (light behind the plane) gives every shadow vertex w < 0, as in D3DX.
    """
    p = _plane_normalize64(_f64(plane))
    lt = _f64(light)
    dot = np.sum(p * lt, axis=-1)
    batch = np.broadcast_shapes(p.shape[:-1], lt.shape[:-1])
    return _out(dot[..., None, None] * _eye(batch) - p[..., :, None] * lt[..., None, :])


def transform_coord(v, m) -> np.ndarray:
    """(..., 3) points through (..., 4, 4) matrices with w = 1, divided by the resulting w."""
    v = _f64(v)
    v4 = np.concatenate([v, np.ones(v.shape[:-1] + (1,))], axis=-1)
    r = np.einsum("...i,...ij->...j", v4, _f64(m))
    return _out(r[..., :3] / r[..., 3:])


# -- quaternions ---------------------------------------------------------------------------------

def quaternion_normalize(q) -> np.ndarray:
    q = _f64(q)
    n = np.linalg.norm(q, axis=-1, keepdims=True)
    return _out(q / np.where(n > 0.0, n, 1.0))


def quaternion_multiply(a, b) -> np.ndarray:
    """D3DX order: the rotation a then b, i.e. the Hamilton product b * a.

    So rotation_quaternion(quaternion_multiply(a, b)) equals multiply(R(a), R(b)).
    """
    a, b = _f64(a), _f64(b)
    av, aw = a[..., :3], a[..., 3:]
    bv, bw = b[..., :3], b[..., 3:]
    v = bw * av + aw * bv + np.cross(bv, av)
    w = bw * aw - np.sum(bv * av, axis=-1, keepdims=True)
    return _out(np.concatenate([v, w], axis=-1))


def quaternion_slerp(a, b, t) -> np.ndarray:
    """Slerp along the shorter arc; a, b (..., 4), t scalar or (...,).

    b is negated when a·b < 0 (q and -q are the same rotation). Nearly parallel inputs fall back
    to lerp because sin(theta) ~ 0; unlike D3DX that lerp is normalised, so unit keys stay unit.
    The slerp branch uses D3DX's weights unchanged and, like D3DX, does not normalise inputs.
    """
    a, b = _f64(a), _f64(b)
    t = _f64(t)[..., None]
    dot = np.add.reduce(a * b, axis=-1, keepdims=True)  # np.sum's sum, without its wrapper
    b = np.where(dot < 0.0, -b, b)
    dot = np.abs(dot)
    near = 1.0 - dot <= _SLERP_PARALLEL
    theta = np.arccos(np.minimum(dot, 1.0))
    sin_theta = np.where(near, 1.0, np.sin(theta))
    wa = np.where(near, 1.0 - t, np.sin((1.0 - t) * theta) / sin_theta)
    wb = np.where(near, t, np.sin(t * theta) / sin_theta)
    q = wa * a + wb * b
    n = np.sqrt(np.add.reduce(q * q, axis=-1, keepdims=True))  # np.linalg.norm's own formula
    q = np.where(near & (n > 0.0), q / np.where(n > 0.0, n, 1.0), q)
    return _out(q)


def quaternion_rotation_matrix(m) -> np.ndarray:
    """D3DXQuaternionRotationMatrix on the upper 3x3 of (..., 4, 4) or (..., 3, 3) matrices.

    Non-rotation input is not orthonormalised, and the sign of the result follows D3DX.
    """
    m = _f64(m)
    r = [[m[..., i, j] for j in range(3)] for i in range(3)]
    trace = r[0][0] + r[1][1] + r[2][2]
    # D3DX takes the w-dominant form only for trace > 0, else the largest diagonal element,
    # ties going to the lower index. In each chosen branch the sqrt argument is >= 1.
    big = np.where(r[1][1] > r[0][0], 1, 0)
    big = np.where(r[2][2] > np.choose(big, [r[0][0], r[1][1]]), 2, big)
    branch = np.where(trace > 0.0, 3, big)

    def _s(arg, which):
        return 2.0 * np.sqrt(np.where(branch == which, arg, 1.0))

    s3 = _s(trace + 1.0, 3)
    s0 = _s(1.0 + r[0][0] - r[1][1] - r[2][2], 0)
    s1 = _s(1.0 + r[1][1] - r[0][0] - r[2][2], 1)
    s2 = _s(1.0 + r[2][2] - r[0][0] - r[1][1], 2)
    xy, xz, yz = r[0][1] + r[1][0], r[0][2] + r[2][0], r[1][2] + r[2][1]
    wx, wy, wz = r[1][2] - r[2][1], r[2][0] - r[0][2], r[0][1] - r[1][0]
    cands = [
        (0.25 * s0, xy / s0, xz / s0, wx / s0),
        (xy / s1, 0.25 * s1, yz / s1, wy / s1),
        (xz / s2, yz / s2, 0.25 * s2, wz / s2),
        (wx / s3, wy / s3, wz / s3, 0.25 * s3),
    ]
    q = np.stack([np.choose(branch, [c[k] for c in cands]) for k in range(4)], axis=-1)
    return _out(q)


def decompose(m):
    """D3DXMatrixDecompose: (scale (3,), rotation (x,y,z,w), translation (3,)); broadcasts.

    Scale is the length of each of the first three rows, so it is never negative: a mirrored
    matrix does not decompose faithfully (same as D3DX). A zero row raises ValueError where
    D3DX returns D3DERR_INVALIDCALL.
    """
    m = _f64(m)
    scale = np.linalg.norm(m[..., :3, :3], axis=-1)
    if np.any(scale == 0.0):
        raise ValueError("matrix has a zero scale axis and cannot be decomposed")
    rot = m[..., :3, :3] / scale[..., :, None]
    return _out(scale), quaternion_rotation_matrix(rot), _out(m[..., 3, :3])

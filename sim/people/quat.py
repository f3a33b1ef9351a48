"""Quaternion helpers on plain tuples (w, x, y, z), the MuJoCo order.

Posing a person touches about a dozen small rotations per tick; plain floats are several times faster than numpy
at that size, which keeps `People.update` well under its 0.2 ms per person budget.
"""

from __future__ import annotations

import math

Quat = tuple[float, float, float, float]
Vec = tuple[float, float, float]

IDENTITY: Quat = (1.0, 0.0, 0.0, 0.0)


def mul(a: Quat, b: Quat) -> Quat:
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw)


def rotate(q: Quat, v: Vec) -> Vec:
    """q v q*, for a unit q."""
    w, x, y, z = q
    vx, vy, vz = v
    # t = 2 (q_vec x v); v' = v + w t + q_vec x t
    tx = 2.0 * (y * vz - z * vy)
    ty = 2.0 * (z * vx - x * vz)
    tz = 2.0 * (x * vy - y * vx)
    return (vx + w * tx + (y * tz - z * ty),
            vy + w * ty + (z * tx - x * tz),
            vz + w * tz + (x * ty - y * tx))


def about_x(angle_rad: float) -> Quat:
    return (math.cos(0.5 * angle_rad), math.sin(0.5 * angle_rad), 0.0, 0.0)


def about_y(angle_rad: float) -> Quat:
    return (math.cos(0.5 * angle_rad), 0.0, math.sin(0.5 * angle_rad), 0.0)


def about_z(angle_rad: float) -> Quat:
    return (math.cos(0.5 * angle_rad), 0.0, 0.0, math.sin(0.5 * angle_rad))


def from_matrix(m: "list[float] | tuple[float, ...]") -> Quat:
    """Unit quaternion of a row-major 3x3 rotation (9 numbers, as MuJoCo's xmat), w >= 0."""
    m00, m01, m02, m10, m11, m12, m20, m21, m22 = (float(v) for v in m)
    trace = m00 + m11 + m22
    if trace > 0.0:
        s = 2.0 * math.sqrt(trace + 1.0)
        q = (0.25 * s, (m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s)
    elif m00 > m11 and m00 > m22:
        s = 2.0 * math.sqrt(1.0 + m00 - m11 - m22)
        q = ((m21 - m12) / s, 0.25 * s, (m01 + m10) / s, (m02 + m20) / s)
    elif m11 > m22:
        s = 2.0 * math.sqrt(1.0 + m11 - m00 - m22)
        q = ((m02 - m20) / s, (m01 + m10) / s, 0.25 * s, (m12 + m21) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + m22 - m00 - m11)
        q = ((m10 - m01) / s, (m02 + m20) / s, (m12 + m21) / s, 0.25 * s)
    return q if q[0] >= 0.0 else (-q[0], -q[1], -q[2], -q[3])


def between(u: Vec, v: Vec) -> Quat:
    """The shortest rotation taking unit vector u to unit vector v."""
    ux, uy, uz = u
    vx, vy, vz = v
    d = ux * vx + uy * vy + uz * vz
    if d < -0.999999:  # opposite: any axis perpendicular to u
        axis = (0.0, -uz, uy) if abs(ux) < 0.9 else (-uy, ux, 0.0)
        n = math.sqrt(axis[0] ** 2 + axis[1] ** 2 + axis[2] ** 2)
        return (0.0, axis[0] / n, axis[1] / n, axis[2] / n)
    cx, cy, cz = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx
    w = 1.0 + d
    n = math.sqrt(w * w + cx * cx + cy * cy + cz * cz)
    return (w / n, cx / n, cy / n, cz / n)


def slerp(a: Quat, b: Quat, t: float) -> Quat:
    d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
    if d < 0.0:
        b, d = (-b[0], -b[1], -b[2], -b[3]), -d
    if d > 0.9995:  # nearly equal: normalised lerp is exact enough and avoids dividing by sin(~0)
        q = tuple(a[i] + t * (b[i] - a[i]) for i in range(4))
    else:
        theta = math.acos(d)
        sa, sb = math.sin((1.0 - t) * theta), math.sin(t * theta)
        q = tuple(sa * a[i] + sb * b[i] for i in range(4))
    n = math.sqrt(sum(c * c for c in q))
    return (q[0] / n, q[1] / n, q[2] / n, q[3] / n)

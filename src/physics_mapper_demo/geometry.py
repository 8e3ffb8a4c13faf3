"""Quaternions, poses and primitive bounds, in numpy, with ROS conventions.

Quaternions are ``[x, y, z, w]`` (the order of ``geometry_msgs/Quaternion``). Functions that
take arrays broadcast over leading dimensions, so one call handles a whole particle set.
A rotation vector is the axis times the angle (rad).
"""

import math

import numpy as np


def normalise_quaternion(q):
    """Return ``q / |q|`` with the sign chosen so that ``w >= 0`` (one representative)."""
    q = np.asarray(q, dtype=float)
    n = np.linalg.norm(q, axis=-1, keepdims=True)
    if np.any(n < 1e-12):
        raise ValueError("cannot normalise a zero quaternion")
    q = q / n
    sign = np.where(q[..., 3:4] < 0.0, -1.0, 1.0)
    return q * sign


def quaternion_multiply(a, b):
    """Hamilton product ``a * b`` (apply ``b`` first, then ``a``), both ``[x, y, z, w]``."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    ax, ay, az, aw = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    bx, by, bz, bw = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    return np.stack(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ],
        axis=-1,
    )


def quaternion_conjugate(q):
    """The inverse of a unit quaternion."""
    q = np.asarray(q, dtype=float)
    return q * np.array([-1.0, -1.0, -1.0, 1.0])


def quaternion_from_rotation_vector(v):
    """Unit quaternion of the rotation vector ``v`` (axis * angle, rad)."""
    v = np.asarray(v, dtype=float)
    angle = np.linalg.norm(v, axis=-1, keepdims=True)
    half = 0.5 * angle
    # sin(half) / angle, with its limit 1/2 at angle 0.
    scale = np.where(angle > 1e-12, np.sin(half) / np.where(angle > 1e-12, angle, 1.0), 0.5)
    return np.concatenate([v * scale, np.cos(half)], axis=-1)


def rotation_vector_from_quaternion(q):
    """Rotation vector (axis * angle, angle in [0, pi]) of a unit quaternion."""
    q = normalise_quaternion(q)
    xyz = q[..., :3]
    s = np.linalg.norm(xyz, axis=-1, keepdims=True)
    angle = 2.0 * np.arctan2(s, q[..., 3:4])
    scale = np.where(s > 1e-12, angle / np.where(s > 1e-12, s, 1.0), 2.0)
    return xyz * scale


def quaternion_from_rpy(roll, pitch, yaw):
    """Quaternion of fixed-axis roll (x), pitch (y), yaw (z), as tf2's ``setRPY``."""
    cr, sr = math.cos(0.5 * roll), math.sin(0.5 * roll)
    cp, sp = math.cos(0.5 * pitch), math.sin(0.5 * pitch)
    cy, sy = math.cos(0.5 * yaw), math.sin(0.5 * yaw)
    return np.array(
        [
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy,
        ]
    )


def rotation_matrix(q):
    """3x3 rotation matrix of a unit quaternion ``[x, y, z, w]``."""
    x, y, z, w = normalise_quaternion(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def rotation_angle(q_a, q_b):
    """Angle (rad, in [0, pi]) of the rotation between two orientations."""
    q_a = normalise_quaternion(q_a)
    q_b = normalise_quaternion(q_b)
    dot = np.abs(np.sum(q_a * q_b, axis=-1))
    return 2.0 * np.arccos(np.clip(dot, 0.0, 1.0))


def compose(position_a, orientation_a, position_b, orientation_b):
    """Pose ``a * b``: ``b`` expressed in ``a``'s parent frame. Returns (position, quaternion)."""
    position = np.asarray(position_a, dtype=float) + rotation_matrix(orientation_a).dot(position_b)
    return position, normalise_quaternion(quaternion_multiply(orientation_a, orientation_b))


def primitive_half_extents(primitive, orientation):
    """Half extents along the world axes of one primitive of a model, rotated by ``orientation``.

    ``primitive`` is a dict as in ``object_models`` (``type``, ``dimensions``): box
    ``[x, y, z]`` full sides, sphere ``[r]``, cylinder and capsule ``[r, length]`` along z.
    The bound is exact for boxes, spheres and cylinders (not just conservative), so it can
    test resting contacts.
    """
    kind = primitive["type"]
    if kind == "mesh":
        return np.zeros(3)  # the demo does not read mesh files: their origin only
    dims = [float(d) for d in primitive["dimensions"]]
    r = rotation_matrix(orientation)
    if kind == "box":
        return np.abs(r).dot(0.5 * np.array(dims))
    if kind == "sphere":
        return np.full(3, dims[0])
    if kind in ("cylinder", "capsule"):
        radius, length = dims
        axis = r[:, 2]
        disc = radius * np.sqrt(np.clip(1.0 - axis * axis, 0.0, 1.0))
        if kind == "capsule":
            return np.abs(axis) * 0.5 * length + radius
        return np.abs(axis) * 0.5 * length + disc
    raise ValueError("unknown primitive type '%s'" % kind)


def primitive_pose(primitive):
    """(position, quaternion) of a primitive in its object frame (both optional in the yaml)."""
    position = np.array(primitive.get("position", [0.0, 0.0, 0.0]), dtype=float)
    if "orientation" in primitive:
        orientation = normalise_quaternion(primitive["orientation"])
    elif "rpy" in primitive:
        orientation = quaternion_from_rpy(*primitive["rpy"])
    else:
        orientation = np.array([0.0, 0.0, 0.0, 1.0])
    return position, orientation


def model_bounds(primitives, position, orientation):
    """Axis-aligned bounds ``(lower, upper)`` in the world of a model's primitives at a pose."""
    lower = np.full(3, np.inf)
    upper = np.full(3, -np.inf)
    for primitive in primitives:
        p_local, q_local = primitive_pose(primitive)
        p, q = compose(position, orientation, p_local, q_local)
        half = primitive_half_extents(primitive, q)
        lower = np.minimum(lower, p - half)
        upper = np.maximum(upper, p + half)
    return lower, upper


def wireframe_segments(primitive, position, orientation, circle_points=24):
    """Line segments (pairs of world points) that outline one primitive at a pose.

    Boxes give their 12 edges, cylinders two circles and four generators, spheres three
    great circles. Used for the ground-truth markers (a LINE_LIST per object).
    """
    kind = primitive["type"]
    if kind == "mesh":
        return []  # drawn by the node (MESH_RESOURCE); the demo does not read mesh files
    dims = [float(d) for d in primitive["dimensions"]]
    r = rotation_matrix(orientation)
    p = np.asarray(position, dtype=float)

    def world(local):
        return p + r.dot(local)

    def circle(radius, height, axes):
        a, b = axes
        points = []
        for k in range(circle_points + 1):
            t = 2.0 * math.pi * k / circle_points
            local = np.zeros(3)
            local[a] = radius * math.cos(t)
            local[b] = radius * math.sin(t)
            if height is not None:
                local[2] = height
            points.append(world(local))
        return [(points[k], points[k + 1]) for k in range(circle_points)]

    if kind == "box":
        h = 0.5 * np.array(dims)
        corners = [np.array([sx * h[0], sy * h[1], sz * h[2]]) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
        segments = []
        for i in range(8):
            for j in range(i + 1, 8):
                if np.sum(np.abs(corners[i] - corners[j]) > 1e-12) == 1:
                    segments.append((world(corners[i]), world(corners[j])))
        return segments
    if kind == "sphere":
        radius = dims[0]
        return circle(radius, None, (0, 1)) + circle(radius, None, (1, 2)) + circle(radius, None, (0, 2))
    if kind in ("cylinder", "capsule"):
        radius, length = dims
        half = 0.5 * length
        segments = circle(radius, -half, (0, 1)) + circle(radius, half, (0, 1))
        for k in range(4):
            t = 0.5 * math.pi * k
            bottom = np.array([radius * math.cos(t), radius * math.sin(t), -half])
            top = bottom + np.array([0.0, 0.0, length])
            segments.append((world(bottom), world(top)))
        return segments
    raise ValueError("unknown primitive type '%s'" % kind)

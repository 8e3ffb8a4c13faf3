"""A simulated depth camera on a stand: the TRUE scene as a consumer depth sensor sees it.

The camera ray-casts the ground-truth scene (every object at its true pose, the static world and
the ground plane) with numpy and degrades the clean image the way structured-light and
stereo sensors do:

- noise growing with distance: sigma(z) = ``noise_m_per_m2`` * z^2 (about 1.5 mm at 1 m and
  6 mm at 2 m, the order of a Kinect v1 / RealSense D4xx at those ranges);
- no return at grazing angles (the surface normal more than ``max_incidence_rad`` from the ray),
  at depth edges (a 4-neighbour more than ``edge_jump_m`` nearer or farther: the mixed pixels
  that sensors drop), outside [``min_range_m``, ``max_range_m``], and a random
  ``dropout_probability`` of the rest;
- occlusion is the ray casting's: each pixel keeps the nearest hit.

Depth is the z coordinate in the camera's optical frame (REP 103 optical: z forward, x right,
y down; REP 118: 32FC1 in metres, NaN where there is no return). Boxes, spheres, cylinders and
capsules are rendered, with the node's square_hole_block and v_groove generators; mesh
primitives are not (the demo does not read mesh files).
"""

import math

import numpy as np

from .geometry import compose, primitive_pose, rotation_matrix
from .scene import parse_pose


class DepthCameraSettings(object):
    """Intrinsics, placement and sensor model. Attribute names are the node's parameter names
    (prefixed ``depth_``)."""

    #: name -> (default, meaning)
    FIELDS = {
        "width": (160, "image columns, >= 8"),
        "height": (120, "image rows, >= 8"),
        "horizontal_fov_rad": (1.0, "full horizontal field of view (rad), in (0.1, 3)"),
        "position": (None, "camera position [x, y, z] in the world (m); None: on a stand beside the scene"),
        "target": (None, "point the camera looks at (m); None: the centre of the scene's objects"),
        "noise_m_per_m2": (0.0015, "depth noise sigma = this * z^2 (m at 1 m), >= 0"),
        "max_incidence_rad": (math.radians(75.0), "no return beyond this angle of incidence (rad), in (0, pi/2]"),
        "edge_jump_m": (0.03, "no return next to a depth jump larger than this (m), > 0"),
        "dropout_probability": (0.005, "random missing pixels, in [0, 1)"),
        "min_range_m": (0.2, "nearest measured depth (m), >= 0"),
        "max_range_m": (6.0, "farthest measured depth (m), > min_range_m"),
        "seed": (0, "seed of the noise, int >= 0"),
    }

    def __init__(self, **values):
        for name, (default, _) in self.FIELDS.items():
            setattr(self, name, values.pop(name, default))
        if values:
            raise ValueError("unknown depth camera setting(s): %s" % ", ".join(sorted(values)))

    def validate(self):
        """Return self; raise ValueError naming the setting when a value is out of range."""
        self.width, self.height, self.seed = int(self.width), int(self.height), int(self.seed)
        if self.width < 8 or self.height < 8 or self.width > 4096 or self.height > 4096:
            raise ValueError("width and height must be in [8, 4096], got %d x %d" % (self.width, self.height))
        checks = [
            ("horizontal_fov_rad", 0.1 < self.horizontal_fov_rad < 3.0),
            ("noise_m_per_m2", self.noise_m_per_m2 >= 0.0),
            ("max_incidence_rad", 0.0 < self.max_incidence_rad <= 0.5 * math.pi),
            ("edge_jump_m", self.edge_jump_m > 0.0),
            ("dropout_probability", 0.0 <= self.dropout_probability < 1.0),
            ("min_range_m", self.min_range_m >= 0.0),
            ("max_range_m", self.max_range_m > self.min_range_m),
            ("seed", self.seed >= 0),
        ]
        for name, ok in checks:
            if not ok:
                raise ValueError("%s is %r: %s" % (name, getattr(self, name), self.FIELDS[name][1]))
        for name in ("position", "target"):
            value = getattr(self, name)
            if value is not None:
                value = np.asarray(value, dtype=float)
                if value.shape != (3,) or not np.all(np.isfinite(value)):
                    raise ValueError("%s must be 3 finite numbers [x, y, z], got %r" % (name, getattr(self, name)))
                setattr(self, name, value)
        return self


def look_at(eye, target):
    """Rotation (3 x 3, columns = optical x, y, z in the world) of a camera at ``eye`` looking at
    ``target`` with its image rows horizontal (world z up)."""
    forward = np.asarray(target, dtype=float) - np.asarray(eye, dtype=float)
    forward /= np.linalg.norm(forward)
    up = np.array([0.0, 0.0, 1.0])
    right = np.cross(forward, up)
    if np.linalg.norm(right) < 1e-6:  # looking straight down or up
        right = np.array([1.0, 0.0, 0.0])
    right /= np.linalg.norm(right)
    down = np.cross(forward, right)
    return np.column_stack([right, down, forward])


def quaternion_from_matrix(r):
    """(x, y, z, w) of a rotation matrix."""
    trace = r[0, 0] + r[1, 1] + r[2, 2]
    if trace > 0.0:
        s = 2.0 * math.sqrt(trace + 1.0)
        q = [(r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s, 0.25 * s]
    else:
        i = int(np.argmax([r[0, 0], r[1, 1], r[2, 2]]))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * math.sqrt(1.0 + r[i, i] - r[j, j] - r[k, k])
        q = [0.0, 0.0, 0.0, (r[k, j] - r[j, k]) / s]
        q[i] = 0.25 * s
        q[j] = (r[j, i] + r[i, j]) / s
        q[k] = (r[k, i] + r[i, k]) / s
    q = np.array(q)
    return q / np.linalg.norm(q)


def generator_primitives(model):
    """Box primitives of the node's generator models (as the core builds them), else the model's
    own primitives."""
    generator = model.get("generator")
    if generator == "square_hole_block":
        outer, hole, height = float(model["outer_size"]), float(model["hole_size"]), float(model["height"])
        wall = 0.5 * (outer - hole)
        offset = 0.5 * (hole + wall)
        z = 0.5 * height
        return [{"type": "box", "dimensions": [outer, wall, height], "position": [0.0, offset, z]},
                {"type": "box", "dimensions": [outer, wall, height], "position": [0.0, -offset, z]},
                {"type": "box", "dimensions": [wall, hole, height], "position": [offset, 0.0, z]},
                {"type": "box", "dimensions": [wall, hole, height], "position": [-offset, 0.0, z]}]
    if generator == "v_groove":
        slope, length = float(model["slope_rad"]), float(model["face_length"])
        width, thickness = float(model["width"]), float(model["thickness"])
        boxes = []
        for side in (-1, 1):
            angle = side * slope
            c, s = math.cos(angle), math.sin(angle)
            along = np.array([0.0, side * c, side * s])
            normal = np.array([0.0, -s, c])
            centre = along * (0.5 * length) - normal * (0.5 * thickness)
            boxes.append({"type": "box", "dimensions": [width, length, thickness], "position": centre.tolist(),
                          "orientation": [math.sin(0.5 * angle), 0.0, 0.0, math.cos(0.5 * angle)]})
        return boxes
    return list(model.get("primitives", []))


class Shape(object):
    """One primitive in the world: type, centre, rotation (local -> world) and dimensions."""

    def __init__(self, kind, centre, rotation, dimensions):
        self.kind = kind
        self.centre = np.asarray(centre, dtype=float)
        self.rotation = np.asarray(rotation, dtype=float)
        self.dimensions = [float(d) for d in dimensions]


def scene_shapes(scene, models):
    """Every renderable primitive of the scene's objects (true poses) and static world."""
    shapes = []

    def add(model_primitives, position, orientation):
        for primitive in model_primitives:
            if primitive.get("type") not in ("box", "sphere", "cylinder", "capsule"):
                continue
            p_local, q_local = primitive_pose(primitive)
            p, q = compose(position, orientation, p_local, q_local)
            shapes.append(Shape(primitive["type"], p, rotation_matrix(q), primitive["dimensions"]))

    for obj in scene.objects:
        add(generator_primitives(models[obj.model]), obj.position, obj.orientation)
    for entry in scene.static_world:
        position, orientation = parse_pose(entry.get("pose", {"position": [0.0, 0.0, 0.0]}), entry["id"])
        primitives = entry["primitives"] if "primitives" in entry else generator_primitives(models[entry["model"]])
        add(primitives, position, orientation)
    return shapes


def _hit_box(origins, dirs, shape):
    half = 0.5 * np.array(shape.dimensions)
    o = (origins - shape.centre).dot(shape.rotation)
    d = dirs.dot(shape.rotation)
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / d
        t1 = (-half - o) * inv
        t2 = (half - o) * inv
    t_near = np.minimum(t1, t2)
    t_far = np.maximum(t1, t2)
    t_near = np.where(np.isnan(t_near), -np.inf, t_near)
    t_far = np.where(np.isnan(t_far), np.inf, t_far)
    t0 = t_near.max(axis=1)
    t1m = t_far.min(axis=1)
    hit = (t0 <= t1m) & (t0 > 1e-9)
    axis = t_near.argmax(axis=1)
    normal_local = np.zeros_like(o)
    rows = np.arange(len(o))
    normal_local[rows, axis] = -np.sign(d[rows, axis])
    return np.where(hit, t0, np.inf), normal_local.dot(shape.rotation.T)


def _hit_sphere(origins, dirs, centre, radius):
    oc = origins - centre
    b = np.einsum("ij,ij->i", oc, dirs)
    a = np.einsum("ij,ij->i", dirs, dirs)
    c = np.einsum("ij,ij->i", oc, oc) - radius * radius
    disc = b * b - a * c
    with np.errstate(invalid="ignore"):
        t = (-b - np.sqrt(disc)) / a
    hit = (disc >= 0.0) & (t > 1e-9)
    t = np.where(hit, t, np.inf)
    points = origins + dirs * np.where(hit, t, 0.0)[:, None]
    return t, (points - centre) / radius


def _hit_cylinder(origins, dirs, shape, caps=True):
    radius, length = shape.dimensions[0], shape.dimensions[1]
    half = 0.5 * length
    o = (origins - shape.centre).dot(shape.rotation)
    d = dirs.dot(shape.rotation)
    a = d[:, 0] ** 2 + d[:, 1] ** 2
    b = o[:, 0] * d[:, 0] + o[:, 1] * d[:, 1]
    c = o[:, 0] ** 2 + o[:, 1] ** 2 - radius * radius
    disc = b * b - a * c
    with np.errstate(divide="ignore", invalid="ignore"):
        t_side = (-b - np.sqrt(disc)) / a
    z_side = o[:, 2] + t_side * d[:, 2]
    side = (disc >= 0.0) & (a > 1e-12) & (t_side > 1e-9) & (np.abs(z_side) <= half)
    t = np.where(side, t_side, np.inf)
    normal = np.zeros_like(o)
    p_side = o + d * np.where(side, t_side, 0.0)[:, None]
    normal[:, 0], normal[:, 1] = p_side[:, 0] / radius, p_side[:, 1] / radius
    if caps:
        for z_cap in (-half, half):
            with np.errstate(divide="ignore", invalid="ignore"):
                t_cap = (z_cap - o[:, 2]) / d[:, 2]
            p = o + d * np.where(np.isfinite(t_cap), t_cap, 0.0)[:, None]
            cap = np.isfinite(t_cap) & (t_cap > 1e-9) & (p[:, 0] ** 2 + p[:, 1] ** 2 <= radius * radius) & (t_cap < t)
            t = np.where(cap, t_cap, t)
            normal[cap] = np.array([0.0, 0.0, np.sign(z_cap)])
    return t, normal.dot(shape.rotation.T)


def intersect(origins, dirs, shape):
    """(t, normal) of each ray's first hit with one shape (t = inf where it misses)."""
    if shape.kind == "box":
        return _hit_box(origins, dirs, shape)
    if shape.kind == "sphere":
        return _hit_sphere(origins, dirs, shape.centre, shape.dimensions[0])
    if shape.kind == "cylinder":
        return _hit_cylinder(origins, dirs, shape)
    if shape.kind == "capsule":
        t, normal = _hit_cylinder(origins, dirs, shape, caps=False)
        axis = shape.rotation[:, 2] * 0.5 * shape.dimensions[1]
        for end in (shape.centre - axis, shape.centre + axis):
            t_end, n_end = _hit_sphere(origins, dirs, end, shape.dimensions[0])
            nearer = t_end < t
            t = np.where(nearer, t_end, t)
            normal[nearer] = n_end[nearer]
        return t, normal
    raise ValueError("unknown primitive type '%s'" % shape.kind)


class SimulatedDepthCamera(object):
    """Renders a scene once (it is static) and draws a new noisy image per :meth:`capture`."""

    def __init__(self, scene, models, settings=None, ground_plane=True, ground_height_m=0.0):
        self.settings = (settings or DepthCameraSettings()).validate()
        s = self.settings
        self.fx = self.fy = 0.5 * s.width / math.tan(0.5 * s.horizontal_fov_rad)
        self.cx, self.cy = 0.5 * (s.width - 1), 0.5 * (s.height - 1)
        positions = scene.true_positions()
        target = s.target if s.target is not None else positions.mean(axis=0)
        if s.position is not None:
            eye = s.position
        else:
            # On a stand in front of and beside the scene, 40 degrees down, far enough to see it all.
            extent = max(0.3, float(np.max(np.linalg.norm(positions - target, axis=1))) + 0.2)
            distance = max(1.0, 1.3 * extent / math.tan(0.5 * s.horizontal_fov_rad))
            direction = np.array([0.55, -0.55, 0.62])
            eye = target + distance * direction / np.linalg.norm(direction)
        self.position = np.asarray(eye, dtype=float)
        self.rotation = look_at(self.position, target)
        self.orientation = quaternion_from_matrix(self.rotation)
        self.shapes = scene_shapes(scene, models)
        self.ground_plane, self.ground_height_m = ground_plane, float(ground_height_m)
        self.clean, self.normals, self.valid = self._render()
        self.rng = np.random.RandomState(s.seed)

    def _rays(self):
        s = self.settings
        u, v = np.meshgrid(np.arange(s.width, dtype=float), np.arange(s.height, dtype=float))
        optical = np.stack([(u - self.cx) / self.fx, (v - self.cy) / self.fy, np.ones_like(u)], axis=-1).reshape(-1, 3)
        dirs = optical.dot(self.rotation.T)  # z_optical = 1: t is the depth
        origins = np.broadcast_to(self.position, dirs.shape)
        return origins, dirs

    def _render(self):
        s = self.settings
        origins, dirs = self._rays()
        depth = np.full(len(dirs), np.inf)
        normals = np.zeros_like(dirs)
        for shape in self.shapes:
            t, n = intersect(origins, dirs, shape)
            nearer = t < depth
            depth[nearer] = t[nearer]
            normals[nearer] = n[nearer]
        if self.ground_plane:
            with np.errstate(divide="ignore", invalid="ignore"):
                t = (self.ground_height_m - origins[:, 2]) / dirs[:, 2]
            nearer = np.isfinite(t) & (t > 1e-9) & (t < depth)
            depth[nearer] = t[nearer]
            normals[nearer] = np.array([0.0, 0.0, 1.0])
        # Grazing angles: cos(incidence) between the surface normal and the ray back to the camera.
        unit = dirs / np.linalg.norm(dirs, axis=1)[:, None]
        cos_incidence = np.abs(np.einsum("ij,ij->i", normals, unit))
        valid = np.isfinite(depth) & (cos_incidence >= math.cos(s.max_incidence_rad))
        valid &= (depth >= s.min_range_m) & (depth <= s.max_range_m)
        depth = depth.reshape(s.height, s.width)
        valid = valid.reshape(s.height, s.width)
        # Depth edges: a neighbour more than edge_jump_m away in depth (mixed pixels).
        finite = np.where(np.isfinite(depth), depth, 1e6)
        edge = np.zeros_like(valid)
        for axis in (0, 1):
            jump = np.abs(np.diff(finite, axis=axis)) > s.edge_jump_m
            if axis == 0:
                edge[1:, :] |= jump
                edge[:-1, :] |= jump
            else:
                edge[:, 1:] |= jump
                edge[:, :-1] |= jump
        valid &= ~edge
        return depth, normals.reshape(s.height, s.width, 3), valid

    def capture(self):
        """A new noisy 32FC1 image (H x W float32, metres, NaN: no return)."""
        s = self.settings
        noise = self.rng.normal(0.0, 1.0, self.clean.shape) * s.noise_m_per_m2 * np.where(self.valid, self.clean, 0.0) ** 2
        keep = self.valid & (self.rng.uniform(size=self.clean.shape) >= s.dropout_probability)
        return np.where(keep, self.clean + noise, np.nan).astype(np.float32)

    def intrinsics(self):
        """K as in sensor_msgs/CameraInfo (row-major 3 x 3)."""
        return [self.fx, 0.0, self.cx, 0.0, self.fy, self.cy, 0.0, 0.0, 1.0]

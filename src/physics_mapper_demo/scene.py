"""Ground-truth scenes of the demo (``config/scenes/<name>.yaml``) and the object models.

A scene file is two things at once:

- loaded into ``physics_mapper_node``'s private namespace (``demo.launch`` passes it as the
  node's overlay parameter file) its top-level keys are node parameters: ``object_topics``,
  ``static_world`` and any other override;
- its ``ground_truth`` key is read by the simulated perception (and by the evaluation tool):
  ``description``, ``objects`` (list of ``{id, model, topic, pose}``) and optionally
  ``perception`` (overrides of the simulated perception's defaults).

Poses are ``{position: [x, y, z], orientation: [x, y, z, w]}`` or ``{position, rpy: [r, p, y]}``
(m, rad), in the world frame, as in the node's ``static_world`` parameter.
"""

import os

import numpy as np
import yaml

from .geometry import normalise_quaternion, quaternion_from_rpy

#: The package root when this module runs from the source tree or devel space
#: (``src/physics_mapper_demo/`` is two levels below it).
SOURCE_PACKAGE_DIR = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

#: Scene names shipped in ``config/scenes``.
SCENE_NAMES = ("stack", "pyramid", "peg_in_hole", "sphere_groove", "table")


class SceneError(ValueError):
    """A scene or model file is malformed; the message names the file, object and field."""


class SceneObject(object):
    """One dynamic object of a scene with its true pose."""

    def __init__(self, object_id, model, topic, position, orientation):
        self.object_id = object_id
        self.model = model
        self.topic = topic
        self.position = np.asarray(position, dtype=float)
        self.orientation = normalise_quaternion(orientation)

    def __repr__(self):
        return "SceneObject(%s, %s, %s, %s)" % (self.object_id, self.model, self.position.tolist(),
                                                self.orientation.tolist())


class Scene(object):
    """A ground-truth scene: dynamic objects, the node's overlay, perception overrides."""

    def __init__(self, name, description, objects, node_parameters, perception_overrides, path=None):
        self.name = name
        self.description = description
        self.objects = list(objects)
        #: Every top-level key except ``ground_truth``: the parameter overlay of the node.
        self.node_parameters = dict(node_parameters)
        self.perception_overrides = dict(perception_overrides)
        self.path = path

    @property
    def object_ids(self):
        return [o.object_id for o in self.objects]

    @property
    def static_world(self):
        return list(self.node_parameters.get("static_world", []))

    @property
    def object_topics(self):
        return list(self.node_parameters.get("object_topics", []))

    def true_positions(self):
        """N x 3 array of the true object positions, in scene order."""
        return np.array([o.position for o in self.objects])

    def true_orientations(self):
        """N x 4 array of the true object orientations, in scene order."""
        return np.array([o.orientation for o in self.objects])


def parse_pose(pose, where):
    """(position, quaternion) of a ``{position, orientation | rpy}`` dict; ``where`` names it."""
    if not isinstance(pose, dict) or "position" not in pose:
        raise SceneError("%s: 'pose' must be a dict with 'position'" % where)
    position = np.asarray(pose["position"], dtype=float)
    if position.shape != (3,) or not np.all(np.isfinite(position)):
        raise SceneError("%s: pose.position must be 3 finite numbers" % where)
    if "orientation" in pose and "rpy" in pose:
        raise SceneError("%s: give pose.orientation or pose.rpy, not both" % where)
    if "orientation" in pose:
        q = np.asarray(pose["orientation"], dtype=float)
        if q.shape != (4,) or not np.all(np.isfinite(q)) or abs(float(q.dot(q)) - 1.0) > 0.01:
            raise SceneError("%s: pose.orientation must be a unit quaternion [x, y, z, w]" % where)
    elif "rpy" in pose:
        rpy = np.asarray(pose["rpy"], dtype=float)
        if rpy.shape != (3,) or not np.all(np.isfinite(rpy)):
            raise SceneError("%s: pose.rpy must be 3 finite angles (rad)" % where)
        q = quaternion_from_rpy(*rpy)
    else:
        q = np.array([0.0, 0.0, 0.0, 1.0])
    return position, normalise_quaternion(q)


def scene_path(name_or_path, package_dir=SOURCE_PACKAGE_DIR):
    """Path of a scene given its name (``pyramid``) or a path to a yaml file."""
    if name_or_path.endswith(".yaml") or os.sep in name_or_path:
        return name_or_path
    return os.path.join(package_dir, "config", "scenes", name_or_path + ".yaml")


def load_object_models(path=None):
    """The ``object_models`` dict of a parameter file (default: the package's default.yaml)."""
    if path is None:
        path = os.path.join(SOURCE_PACKAGE_DIR, "config", "default.yaml")
    with open(path) as f:
        data = yaml.safe_load(f) or {}
    models = data.get("object_models")
    if not isinstance(models, dict) or not models:
        raise SceneError("%s: no 'object_models' dict" % path)
    return models


def load_scene(name_or_path, models=None, package_dir=SOURCE_PACKAGE_DIR):
    """Load and check a scene file.

    @param name_or_path scene name (``config/scenes/<name>.yaml``) or a yaml path
    @param models object models (dict, as in default.yaml) to check the objects' models
        against; ``None`` skips that check. Models in the scene's own ``object_models`` key
        are added to them.
    @return Scene
    @raise SceneError naming the file, object and field
    """
    path = scene_path(name_or_path, package_dir)
    with open(path) as f:
        data = yaml.safe_load(f)
    if not isinstance(data, dict) or not isinstance(data.get("ground_truth"), dict):
        raise SceneError("%s: no 'ground_truth' dict" % path)
    truth = data["ground_truth"]
    node_parameters = {k: v for k, v in data.items() if k != "ground_truth"}
    if models is not None:
        models = dict(models)
        models.update(data.get("object_models", {}) or {})

    objects = []
    seen = set()
    for index, entry in enumerate(truth.get("objects") or []):
        where = "%s: ground_truth.objects[%d]" % (path, index)
        if not isinstance(entry, dict):
            raise SceneError("%s: must be a dict" % where)
        for key in ("id", "model", "topic", "pose"):
            if key not in entry:
                raise SceneError("%s: missing '%s'" % (where, key))
        object_id = str(entry["id"])
        where = "%s (%s)" % (where, object_id)
        if not object_id or object_id.startswith("/"):
            raise SceneError("%s: id must be a non-empty frame name without a leading '/'" % where)
        if object_id in seen:
            raise SceneError("%s: duplicate id" % where)
        seen.add(object_id)
        if models is not None and entry["model"] not in models:
            raise SceneError("%s: unknown model '%s'" % (where, entry["model"]))
        position, orientation = parse_pose(entry["pose"], where)
        objects.append(SceneObject(object_id, str(entry["model"]), str(entry["topic"]), position, orientation))
    if not objects:
        raise SceneError("%s: ground_truth.objects is empty" % path)

    topics = list(node_parameters.get("object_topics") or [])
    used = [o.topic for o in objects]
    if sorted(topics) != sorted(used) or len(set(used)) != len(used):
        raise SceneError("%s: object_topics %s must list each object's topic exactly once (%s)" % (path, topics, used))

    for index, entry in enumerate(node_parameters.get("static_world") or []):
        where = "%s: static_world[%d]" % (path, index)
        if not isinstance(entry, dict) or "id" not in entry:
            raise SceneError("%s: must be a dict with 'id'" % where)
        if ("model" in entry) == ("primitives" in entry):
            raise SceneError("%s (%s): give 'model' or 'primitives'" % (where, entry["id"]))
        if models is not None and "model" in entry and entry["model"] not in models:
            raise SceneError("%s (%s): unknown model '%s'" % (where, entry["id"], entry["model"]))
        parse_pose(entry.get("pose", {"position": [0.0, 0.0, 0.0]}), where)

    name = os.path.splitext(os.path.basename(path))[0]
    return Scene(name, str(truth.get("description", "")), objects, node_parameters,
                 truth.get("perception") or {}, path)

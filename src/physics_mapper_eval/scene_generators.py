"""Scenes of 3 to 20 objects for the step beyond the report (stacks, pyramids, cluttered
tables), as the demo's ``Scene`` objects so that its simulated perception runs on them.

Every resting contact is exact (bottom faces on z = 0, on the table top or on the face below),
so the ground truth is itself a valid configuration.
"""

import copy

import numpy as np

from physics_mapper_demo.scene import Scene, SceneObject, load_scene

CUBE = 0.2  # m, the report's cubes (model cube_20cm)
GAP = 0.001  # m between neighbouring cubes of a row, as config/scenes/pyramid.yaml


def _scene(name, description, objects, static_world=()):
    return Scene(name, description, objects, {"static_world": list(static_world), "object_topics": []}, {})


def _cube(object_id, x, y, z):
    return SceneObject(object_id, "cube_20cm", "", [x, y, z], [0.0, 0.0, 0.0, 1.0])


def stacks(heights, spacing=0.4):
    """Columns of 20 cm cubes on the ground, ``heights[k]`` cubes in column k, along x."""
    objects = []
    for k, height in enumerate(heights):
        x = (k - 0.5 * (len(heights) - 1)) * spacing
        for level in range(height):
            objects.append(_cube("s%d_%d" % (k, level), x, 0.0, 0.5 * CUBE + level * CUBE))
    return _scene("stacks_%d" % len(objects), "columns of %s cubes" % "+".join(map(str, heights)), objects)


def pyramids(base, count=1, spacing=0.5):
    """``count`` 2-D pyramids (base, base - 1, ..., 1 cubes per row) side by side along y."""
    objects = []
    pitch = CUBE + GAP
    for p in range(count):
        y = (p - 0.5 * (count - 1)) * spacing
        for row in range(base):
            n = base - row
            for k in range(n):
                x = (k - 0.5 * (n - 1)) * pitch
                objects.append(_cube("p%d_r%d_%d" % (p, row, k), x, y, 0.5 * CUBE + row * CUBE))
    return _scene("pyramids_%d" % len(objects), "%d pyramid(s) of base %d" % (count, base), objects)


def tables(count, objects_per_table=10):
    """``count`` copies of config/scenes/table.yaml (10 mixed objects on and beside a table)
    1.4 m apart along y, keeping the first ``objects_per_table`` objects of each (the file lists
    supports before what stands on them, so every prefix is physically consistent)."""
    table = load_scene("table")
    objects = []
    static_world = []
    for t in range(count):
        dy = (t - 0.5 * (count - 1)) * 1.4
        for entry in table.static_world:
            moved = copy.deepcopy(entry)
            moved["id"] = "%s_%d" % (entry["id"], t)
            moved["pose"]["position"] = list(np.add(entry["pose"]["position"], [0.0, dy, 0.0]))
            static_world.append(moved)
        for obj in table.objects[:objects_per_table]:
            objects.append(SceneObject("%s_%d" % (obj.object_id, t), obj.model, "", obj.position + [0.0, dy, 0.0],
                                       obj.orientation))
    return _scene("tables_%d" % len(objects), "%d table(s) of config/scenes/table.yaml" % count, objects, static_world)


def scaling_scenes():
    """{N: [scenes]} for N = 3, 6, 10, 20 objects."""
    return {
        3: [stacks([3]), pyramids(2), tables(1, 3)],
        6: [stacks([3, 3]), pyramids(3), tables(1, 6)],
        10: [stacks([4, 3, 3]), pyramids(4), tables(1)],
        20: [stacks([4, 4, 4, 4, 4]), pyramids(4, 2), tables(2)],
    }

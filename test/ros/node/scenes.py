"""The report's scenes (Sec. IV) as physics_mapper messages, for the node's rostests.

Every scene is built so that exactly one configuration is valid: the most probable hypotheses
hover, interpenetrate or overhang, and a lower-ranked one rests exactly on its support (ODE's
contact surface layer is 1 mm; 20 cm cubes on the ground at z = 0.1, 0.3, 0.5). EXPECTED maps
each scene to the hypothesis index (as sent) of every object in that configuration.
"""
import math

from geometry_msgs.msg import Pose
from shape_msgs.msg import SolidPrimitive

from physics_mapper.msg import ObjectHypotheses, PoseHypothesis, SceneHypotheses, StaticObject

WORLD = 'map'


def pose(x, y, z, q=(0.0, 0.0, 0.0, 1.0)):
    p = Pose()
    p.position.x, p.position.y, p.position.z = x, y, z
    p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w = q
    return p


def obj(object_id, model, hypotheses, frame=''):
    """hypotheses: list of ((x, y, z), probability)."""
    o = ObjectHypotheses()
    o.header.frame_id = frame
    o.object_id = object_id
    o.model = model
    for xyz, p in hypotheses:
        h = PoseHypothesis()
        h.pose = pose(*xyz)
        h.probability = p
        o.hypotheses.append(h)
    return o


def scene(objects, static_objects=(), frame=WORLD):
    s = SceneHypotheses()
    s.header.frame_id = frame
    s.objects = list(objects)
    s.static_objects = list(static_objects)
    return s


def static(object_id, model, xyz):
    s = StaticObject()
    s.object_id = object_id
    s.model = model
    s.pose = pose(*xyz)
    return s


def box(x, y, z):
    shape = SolidPrimitive()
    shape.type = SolidPrimitive.BOX
    shape.dimensions = [x, y, z]
    return shape


# --- Stack of three 20 cm cubes (Sec. IV-B, Fig. 4) ---
def stack(frame=WORLD, offset=(0.0, 0.0, 0.0)):
    dx, dy, dz = offset

    def at(x, y, z):
        return (x + dx, y + dy, z + dz)

    return scene([
        # rank 1 rests on the ground; rank 2 hovers 5 cm (and collides with cube_1)
        obj('cube_0', 'cube_20cm', [(at(0, 0, 0.1), 0.6), (at(0, 0, 0.15), 0.4)]),
        # rank 1 penetrates cube_0 by 3 cm; rank 2 rests on it; rank 3 hovers 10 cm
        obj('cube_1', 'cube_20cm', [(at(0, 0, 0.27), 0.5), (at(0, 0, 0.3), 0.3), (at(0, 0, 0.4), 0.2)]),
        # rank 1 hovers 5 cm; rank 2 rests on cube_1; rank 3 overhangs by 5 cm and topples
        obj('cube_2', 'cube_20cm', [(at(0, 0, 0.55), 0.5), (at(0, 0, 0.5), 0.3), (at(0.15, 0, 0.5), 0.2)]),
    ], frame=frame)


STACK_SELECTED = [0, 1, 1]


# --- Pyramid of three 20 cm cubes (Sec. IV-B, Fig. 5): two on the ground 1 cm apart ---
def pyramid():
    return scene([
        # hovers 5 cm; rests; penetrates cube_right by 4.5 cm
        obj('cube_left', 'cube_20cm', [((-0.105, 0, 0.15), 0.5), ((-0.105, 0, 0.1), 0.4), ((-0.05, 0, 0.1), 0.1)]),
        # rests; hovers 3 cm
        obj('cube_right', 'cube_20cm', [((0.105, 0, 0.1), 0.7), ((0.105, 0, 0.13), 0.3)]),
        # penetrates both by 3 cm; rests on both; overhangs cube_right by 4.5 cm and topples
        obj('cube_top', 'cube_20cm', [((0, 0, 0.27), 0.5), ((0, 0, 0.3), 0.3), ((0.25, 0, 0.3), 0.2)]),
    ])


PYRAMID_SELECTED = [1, 0, 1]


# --- Peg in a hole (Sec. IV-A, Fig. 3): a 4 cm peg, a 5 cm hole in a 20 cm block 10 cm high ---
def peg_in_hole(block_x, send_block):
    statics = [static('hole_block_request', 'square_hole_block', (block_x, 0, 0))] if send_block else []
    return scene([
        # inside the wall (2.5 cm overlap); upright in the hole on the ground; 30 cm up (falls in)
        obj('peg', 'peg', [((block_x + 0.03, 0, 0.075), 0.5), ((block_x, 0, 0.075), 0.3),
                           ((block_x, 0, 0.3), 0.2)]),
    ], static_objects=statics)


PEG_SELECTED = [1]
# The configured block of test/ros/node/config/report_scenes.yaml, and one sent in the request.
CONFIGURED_BLOCK_X = 1.0
REQUEST_BLOCK_X = 2.0

# --- A 5 cm sphere in a V-groove (Sec. IV-C, Fig. 7), groove sent in the request ---
GROOVE_XYZ = (-1.0, 0.0, 0.2)
GROOVE_SLOPE = 0.3
SPHERE_R = 0.05


def groove_height(y):
    """Height of the sphere's centre touching the face at lateral offset y (|y| small)."""
    return GROOVE_XYZ[2] + abs(y) * math.tan(GROOVE_SLOPE) + SPHERE_R / math.cos(GROOVE_SLOPE)


def sphere_in_groove(only_slope=False):
    gx, _, _ = GROOVE_XYZ
    on_slope = ((gx, 0.15, groove_height(0.15)), 0.6)
    resting = ((gx, 0.0, groove_height(0.0)), 0.3)
    hovering = ((gx, 0.0, groove_height(0.0) + 0.1), 0.1)
    hypotheses = [on_slope] if only_slope else [on_slope, resting, hovering]
    return scene([obj('sphere', 'sphere_5cm', hypotheses)],
                 static_objects=[static('groove', 'v_groove', GROOVE_XYZ)])


SPHERE_SELECTED = [1]

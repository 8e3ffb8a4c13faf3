"""Seeded mutations of physics_mapper inputs for the fuzzer (test/fuzz/fuzz_node.py).

Each mutation takes a copy of a valid ValidateConfiguration request (scene, overrides) and an
rng, spoils one field and returns a Spoiled: what it did, whether the input is certainly bad
(then the node must answer a non-SUCCESS status whose message contains every word of `words`)
or may be accepted (then any clear answer will do), and for the topic path whether the spoiled
scene can be sent on topics at all (request overrides cannot).
"""
import copy
import math

from geometry_msgs.msg import Pose
from shape_msgs.msg import SolidPrimitive

from physics_mapper.msg import ObjectHypotheses, PoseHypothesis, StaticObject

NAN = float('nan')
INF = float('inf')
END_OF_TIME = 4294967295


class Spoiled(object):
    def __init__(self, what, bad, words=(), topic_ok=True, scene_level=False):
        self.what = what
        self.bad = bad
        self.words = list(words)
        self.topic_ok = topic_ok
        # Bad only as a whole scene (duplicate ids, the scene's stamp, counts, static objects):
        # on the object topics each object alone would be fine.
        self.scene_level = scene_level


class Limits(object):
    """Counts of the large-count mutations (configurable: until the core's budget is hard, big
    allowed counts can take longer than time_budget_sec)."""

    def __init__(self, allowed_objects=60, allowed_hypotheses=300, max_objects=1000, max_hypotheses=100000,
                 max_primitives=256):
        self.allowed_objects = allowed_objects
        self.allowed_hypotheses = allowed_hypotheses
        self.max_objects = max_objects
        self.max_hypotheses = max_hypotheses
        self.max_primitives = max_primitives


def pick_object(request, rng):
    k = rng.randrange(len(request.scene.objects))
    return k, request.scene.objects[k]


def ensure_hypothesis(obj):
    """A second mutation may find the list a first one emptied."""
    if not obj.hypotheses:
        hyp = PoseHypothesis(pose=pose_msg(0.0, 0.0, 0.1), probability=1.0)
        obj.hypotheses.append(hyp)


def pick_hypothesis(obj, rng):
    ensure_hypothesis(obj)
    h = rng.randrange(len(obj.hypotheses))
    return h, obj.hypotheses[h]


def bad_number(rng):
    return rng.choice([NAN, INF, -INF, 1e7, -1e7, 1e300, -1e300])


def pose_msg(x=0.0, y=0.0, z=0.0):
    p = Pose()
    p.position.x, p.position.y, p.position.z = x, y, z
    p.orientation.w = 1.0
    return p


def box(*dims):
    s = SolidPrimitive()
    s.type = SolidPrimitive.BOX
    s.dimensions = list(dims)
    return s


# --- hypotheses --------------------------------------------------------------------------
def position(request, rng, limits):
    k, obj = pick_object(request, rng)
    h, hyp = pick_hypothesis(obj, rng)
    axis = rng.choice('xyz')
    value = bad_number(rng)
    setattr(hyp.pose.position, axis, value)
    return Spoiled('objects[%d] hypothesis %d position.%s = %r' % (k, h, axis, value), True,
                   [obj.object_id, 'hypothesis %d' % h, 'position.' + axis])


def orientation(request, rng, limits):
    k, obj = pick_object(request, rng)
    h, hyp = pick_hypothesis(obj, rng)
    o = hyp.pose.orientation
    kind = rng.choice(['nan', 'inf', 'zero', 'scaled', 'huge'])
    if kind == 'nan':
        o.x = NAN
    elif kind == 'inf':
        o.w = INF
    elif kind == 'zero':
        o.x = o.y = o.z = o.w = 0.0
    elif kind == 'scaled':
        o.x, o.y, o.z, o.w = o.x * 2, o.y * 2, o.z * 2, o.w * 2
    else:
        o.z = 1e300
    return Spoiled('objects[%d] hypothesis %d orientation %s' % (k, h, kind), True,
                   [obj.object_id, 'hypothesis %d' % h, 'orientation'])


def probability(request, rng, limits):
    k, obj = pick_object(request, rng)
    h, hyp = pick_hypothesis(obj, rng)
    value = rng.choice([NAN, INF, -INF, -1.0, -1e-300, 1e300, 1e-300, 0.0, 1e-320])
    hyp.probability = value
    bad = math.isnan(value) or math.isinf(value) or value < 0
    if not bad and all(x.probability == 0.0 for x in obj.hypotheses):
        bad = True
    words = [obj.object_id, 'probability'] if bad else []
    return Spoiled('objects[%d] hypothesis %d probability = %r' % (k, h, value), bad, words)


def all_probabilities_zero(request, rng, limits):
    k, obj = pick_object(request, rng)
    for hyp in obj.hypotheses:
        hyp.probability = 0.0
    return Spoiled('objects[%d] all probabilities 0' % k, True, [obj.object_id, 'probability'])


def hypothesis_count(request, rng, limits):
    k, obj = pick_object(request, rng)
    kind = rng.choice(['empty', 'too_many', 'many'])
    if kind == 'empty':
        obj.hypotheses = []
        return Spoiled('objects[%d] no hypotheses' % k, True, [obj.object_id, 'hypotheses'])
    ensure_hypothesis(obj)
    template = obj.hypotheses[0]
    count = limits.max_hypotheses + 1 if kind == 'too_many' else rng.randint(2, limits.allowed_hypotheses)
    obj.hypotheses = [copy.deepcopy(template) for _ in range(count)]
    for n, hyp in enumerate(obj.hypotheses):
        hyp.pose.position.z += 0.001 * (n % 50)
        hyp.probability = 1.0 / (n + 1)
    if kind == 'too_many':
        return Spoiled('objects[%d] %d hypotheses' % (k, count), True, [obj.object_id, 'hypotheses', str(count)])
    return Spoiled('objects[%d] %d hypotheses (allowed)' % (k, count), False)


# --- ids, models, geometry, mass ---------------------------------------------------------
def object_id(request, rng, limits):
    k, obj = pick_object(request, rng)
    kind = rng.choice(['empty', 'nul', 'slash', 'world', 'ground', 'duplicate', 'newline', 'long'])
    old = obj.object_id
    if kind == 'empty':
        obj.object_id = ''
        return Spoiled('objects[%d] empty id' % k, True, ['objects[%d]' % k, 'object_id'])
    if kind == 'nul':
        obj.object_id = old[:2] + '\x00' + old[2:]
        return Spoiled('objects[%d] id with NUL' % k, True, ['\\x00', 'object_id', 'control character'])
    if kind == 'newline':
        obj.object_id = old + '\n'
        return Spoiled('objects[%d] id with newline' % k, True, ['\\x0a', 'object_id'])
    if kind == 'slash':
        obj.object_id = '/' + old
        return Spoiled('objects[%d] id with leading slash' % k, True, ['object_id'])
    if kind == 'world':
        obj.object_id = 'map'
        return Spoiled('objects[%d] id = world frame' % k, True, ['object_id', 'world_frame'])
    if kind == 'ground':
        obj.object_id = 'ground'
        return Spoiled('objects[%d] id = ground' % k, True, ['ground', 'object_id'])
    if kind == 'long':
        obj.object_id = old + '_' + 'x' * rng.choice([100, 1000, 10000])
        return Spoiled('objects[%d] long id' % k, False)
    if len(request.scene.objects) < 2:
        request.scene.objects.append(copy.deepcopy(obj))
    else:
        other = (k + 1) % len(request.scene.objects)
        request.scene.objects[other].object_id = old
    return Spoiled('duplicate id %s' % old, True, [old, 'object_id', 'duplicated'], scene_level=True)


def model(request, rng, limits):
    k, obj = pick_object(request, rng)
    kind = rng.choice(['unknown', 'none', 'both', 'nul'])
    if kind == 'unknown':
        obj.model = 'no_such_model_%d' % rng.randrange(1000)
        return Spoiled('objects[%d] unknown model' % k, True, [obj.object_id, 'model', obj.model])
    if kind == 'nul':
        obj.model = 'cube\x0020cm'
        return Spoiled('objects[%d] model with NUL' % k, True, [obj.object_id, 'model', '\\x00'])
    if kind == 'none':
        obj.model = ''
        obj.shapes, obj.shape_poses = [], []
        return Spoiled('objects[%d] no geometry' % k, True, [obj.object_id, 'model'])
    obj.shapes, obj.shape_poses = [box(0.2, 0.2, 0.2)], [pose_msg()]
    return Spoiled('objects[%d] model and shapes' % k, True, [obj.object_id, 'shapes'])


def shapes(request, rng, limits):
    k, obj = pick_object(request, rng)
    obj.model = ''
    kind = rng.choice(['mismatch', 'dimension', 'count', 'type', 'cone', 'pose', 'too_many', 'ok'])
    obj.shapes, obj.shape_poses = [box(0.2, 0.2, 0.2)], [pose_msg()]
    if kind == 'mismatch':
        obj.shape_poses = obj.shape_poses * rng.choice([0, 2, 3])
        return Spoiled('objects[%d] shapes/shape_poses lengths differ' % k, True, [obj.object_id, 'shape_poses'])
    if kind == 'dimension':
        obj.shapes[0].dimensions[rng.randrange(3)] = rng.choice([NAN, INF, -0.2, 0.0, 1e-9, 1e6])
        return Spoiled('objects[%d] bad box size' % k, True, [obj.object_id, 'shapes[0].dimensions'])
    if kind == 'count':
        obj.shapes[0].dimensions = [0.2] * rng.choice([0, 1, 2, 4])
        return Spoiled('objects[%d] box with wrong number of sizes' % k, True, [obj.object_id, 'shapes[0].dimensions'])
    if kind == 'type':
        obj.shapes[0].type = rng.choice([0, 5, 9, 255])
        return Spoiled('objects[%d] unknown shape type' % k, True, [obj.object_id, 'shapes[0].type'])
    if kind == 'cone':
        obj.shapes[0].type = SolidPrimitive.CONE
        obj.shapes[0].dimensions = [0.2, 0.1]
        return Spoiled('objects[%d] cone' % k, True, [obj.object_id, 'CONE'])
    if kind == 'pose':
        obj.shape_poses[0].orientation.w = rng.choice([0.0, NAN, 5.0])
        return Spoiled('objects[%d] bad shape pose' % k, True, [obj.object_id, 'shapes[0]_pose'])
    if kind == 'too_many':
        count = limits.max_primitives + 1
        obj.shapes = [box(0.01, 0.01, 0.01) for _ in range(count)]
        obj.shape_poses = [pose_msg() for _ in range(count)]
        return Spoiled('objects[%d] %d shapes' % (k, count), True, [obj.object_id, 'shapes'])
    return Spoiled('objects[%d] inline box' % k, False)


def mass(request, rng, limits):
    k, obj = pick_object(request, rng)
    value = rng.choice([NAN, INF, -1.0, 1e-9, 1e12, 2.5])
    obj.mass = value
    if value == 2.5:
        return Spoiled('objects[%d] mass 2.5' % k, False)
    return Spoiled('objects[%d] mass = %r' % (k, value), True, [obj.object_id, 'mass'])


# --- frames and stamps -------------------------------------------------------------------
def frame(request, rng, limits):
    k, obj = pick_object(request, rng)
    kind = rng.choice(['unknown', 'slash', 'empty', 'nul'])
    if kind == 'unknown':
        obj.header.frame_id = 'nowhere_%d' % rng.randrange(1000)
        return Spoiled('objects[%d] unknown frame' % k, True, [obj.object_id, obj.header.frame_id])
    if kind == 'slash':
        obj.header.frame_id = '/map'
        return Spoiled('objects[%d] frame with leading slash' % k, True, [obj.object_id, 'header.frame_id'])
    if kind == 'nul':
        obj.header.frame_id = 'ma\x00p'
        return Spoiled('objects[%d] frame with NUL' % k, True, [obj.object_id, 'header.frame_id', '\\x00'])
    request.scene.header.frame_id = ''
    for o in request.scene.objects:
        o.header.frame_id = ''
    return Spoiled('no frame anywhere', True, ['header.frame_id'])


def stamp(request, rng, limits):
    kind = rng.choice(['end_scene', 'end_object', 'near_end', 'nsec', 'zero', 'past'])
    k, obj = pick_object(request, rng)
    if kind == 'end_scene':
        request.scene.header.stamp.secs = END_OF_TIME
        return Spoiled('scene stamp at the end of ROS time', True, ['scene.header.stamp'], scene_level=True)
    if kind == 'end_object':
        obj.header.stamp.secs = END_OF_TIME
        return Spoiled('objects[%d] stamp at the end of ROS time' % k, True, [obj.object_id, 'header.stamp'])
    if kind == 'near_end':
        obj.header.stamp.secs = rng.randint(4294967286, END_OF_TIME)
        return Spoiled('objects[%d] stamp near the end of ROS time' % k, True, [obj.object_id, 'header.stamp'])
    if kind == 'nsec':
        obj.header.stamp.secs = 100
        obj.header.stamp.nsecs = rng.choice([1000000000, 4294967295])
        return Spoiled('objects[%d] nsec >= 1e9' % k, True, [obj.object_id, 'header.stamp'])
    if kind == 'zero':
        obj.header.stamp.secs = obj.header.stamp.nsecs = 0
        return Spoiled('objects[%d] zero stamp' % k, False)
    obj.header.stamp.secs = rng.randint(1, 1000)
    return Spoiled('objects[%d] stamp long ago' % k, False, topic_ok=False)


# --- counts, static objects, overrides ---------------------------------------------------
def object_count(request, rng, limits):
    kind = rng.choice(['none', 'too_many', 'many'])
    if kind == 'none':
        request.scene.objects = []
        request.scene.static_objects = [StaticObject(object_id='x', model='no_such_model', pose=pose_msg())]
        # With no objects the service searches the topics' scene: either problem may be named.
        return Spoiled('no objects, a bad static object', True, [], topic_ok=False)
    template = copy.deepcopy(request.scene.objects[0])
    # A first mutation may have given the template 100,001 hypotheses: copies of it would make a
    # message of millions (gigabytes in the fuzzer), which tests nothing more.
    template.hypotheses = template.hypotheses[:max(1, min(len(template.hypotheses), 3))]
    count = limits.max_objects + 1 if kind == 'too_many' else rng.randint(2, limits.allowed_objects)
    objects = []
    for n in range(count):
        o = copy.deepcopy(template)
        o.object_id = 'fuzz_%d' % n
        for hyp in o.hypotheses:
            hyp.pose.position.x += 10.0 + 0.5 * (n % 40)
            hyp.pose.position.y += 0.5 * (n // 40)
        objects.append(o)
    request.scene.objects = objects
    if kind == 'too_many':
        return Spoiled('%d objects' % count, True, ['objects', str(count)], scene_level=True)
    return Spoiled('%d objects (allowed)' % count, False, scene_level=True)


def static_object(request, rng, limits):
    kind = rng.choice(['unknown_model', 'clash', 'ground', 'nan_pose', 'empty_id', 'shapes_mismatch'])
    s = StaticObject(object_id='fuzz_static', model='cube_20cm', pose=pose_msg(20.0, 0.0, 0.1))
    words = ['static']
    if kind == 'unknown_model':
        s.model = 'no_such_model'
        words = ['fuzz_static', 'model']
    elif kind == 'clash':
        s.object_id = request.scene.objects[0].object_id
        words = [s.object_id, 'static_objects[0].object_id']
    elif kind == 'ground':
        s.object_id = 'ground'
        words = ['ground', 'static_objects[0].object_id']
    elif kind == 'nan_pose':
        s.pose.position.y = NAN
        words = ['fuzz_static', 'pose.position.y']
    elif kind == 'empty_id':
        s.object_id = ''
        words = ['static_objects[0]', 'object_id']
    else:
        s.model = ''
        s.shapes = [box(0.1, 0.1, 0.1)]
        words = ['fuzz_static', 'shape_poses']
    request.scene.static_objects.append(s)
    return Spoiled('static object: %s' % kind, True, words, scene_level=True)


def overrides(request, rng, limits):
    kind = rng.choice(['budget_nan', 'budget_inf', 'budget_huge', 'settle_tiny', 'selection', 'strategy',
                       'threshold_inf', 'negative', 'max_configurations'])
    if kind == 'budget_nan':
        request.time_budget_sec = NAN
        return Spoiled('time_budget_sec NaN', True, ['time_budget_sec'], topic_ok=False)
    if kind == 'budget_inf':
        request.time_budget_sec = INF
        return Spoiled('time_budget_sec inf', True, ['time_budget_sec'], topic_ok=False)
    if kind == 'budget_huge':
        request.time_budget_sec = 1e6
        return Spoiled('time_budget_sec 1e6', True, ['time_budget_sec'], topic_ok=False)
    if kind == 'settle_tiny':
        request.settle_time_sec = 1e-5
        return Spoiled('settle_time_sec below the step', True, ['settle_time_sec'], topic_ok=False)
    if kind == 'selection':
        request.selection = 'best\x00'
        return Spoiled('unknown selection', True, ['selection'], topic_ok=False)
    if kind == 'strategy':
        request.strategy = 'greedy'
        return Spoiled('unknown strategy', True, ['strategy', 'greedy'], topic_ok=False)
    if kind == 'threshold_inf':
        request.probability_threshold = INF
        return Spoiled('probability_threshold inf', True, ['probability_threshold'], topic_ok=False)
    if kind == 'negative':
        request.penetration_threshold_m = -1.0
        request.jitter_threshold = -5.0
        return Spoiled('negative overrides (the node parameters)', False, topic_ok=False)
    request.max_configurations = rng.choice([-5, 1, 2147483647])
    return Spoiled('max_configurations %d' % request.max_configurations, False, topic_ok=False)


MUTATIONS = [position, orientation, probability, all_probabilities_zero, hypothesis_count, object_id, model,
             shapes, mass, frame, stamp, object_count, static_object, overrides]


def spoil(request, rng, limits):
    """One or (a tenth of the time) two mutations. A pair is certainly bad when the second is (the
    second may undo the first, e.g. replace the hypotheses the first spoiled); the node may
    report either, so no words are required of a pair."""
    first = rng.choice(MUTATIONS)(request, rng, limits)
    if rng.random() < 0.1 and request.scene.objects:
        second = rng.choice(MUTATIONS)(request, rng, limits)
        return Spoiled(first.what + ' + ' + second.what, second.bad, [], first.topic_ok and second.topic_ok,
                       first.scene_level or second.scene_level)
    return first

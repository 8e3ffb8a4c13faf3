#!/usr/bin/python3
"""Simulated perception for the physics_mapper demo.

Loads a ground-truth scene (config/scenes/<name>.yaml), observes every object with Gaussian
noise, runs one particle filter per object and publishes each object's best M particles as
physics_mapper/ObjectHypotheses on the object's own topic, at a fixed rate. The maths is the
ROS-free package physics_mapper_demo beside this script; this node only converts and publishes.

Published topics
  <topic of each object> (physics_mapper/ObjectHypotheses): the object's best ~num_hypotheses
      particles, best first, probability = posterior particle weight. header.frame_id =
      ~frame_id, header.stamp = the cycle's time (the same for all objects of one cycle).
  ~ground_truth (physics_mapper/SceneHypotheses, latched): one hypothesis of probability 1 per
      object at its true pose (objects in scene order) and the scene's static objects.
      Republished every cycle with the cycle's stamp.
  ~ground_truth_markers (visualization_msgs/MarkerArray, latched): wireframes and labels of
      the true poses in magenta (a colour no model nor outcome uses), ns "ground_truth" /
      "ground_truth_labels", id = object index.

Parameters (private)
  ~scene_file (string, required): path of the scene yaml.
  ~object_models_file (string, default: the package's config/default.yaml): object_models.
  ~frame_id (string, default "map"): frame of the published poses.
  ~rate_hz (double, default 1.0, > 0): perception cycles per second.
  ~max_cycles (int, default 0 = unlimited): stop publishing hypotheses after this many cycles.
  ~send_estimate (bool, default true): send each filter's weighted mean and covariance over all its
      particles as ObjectHypotheses.estimate (the refinement's target).
  ~seed, ~num_particles, ~num_hypotheses, ~position_sigma_m, ~rotation_sigma_rad,
  ~diffusion_position_m, ~diffusion_rotation_rad, ~resample_threshold, ~initial_spread,
  ~normalise_hypotheses: see physics_mapper_demo.perception.PerceptionSettings (docs/demo.md).
      Precedence: this parameter if set, else the scene's ground_truth.perception, else the
      default.

Detections (~output: detections; class DetectionPublisher below): instead of the per-object
topics, one vision_msgs/Detection3DArray per cycle on ~detections_topic (default
/perception/detections), as a 3D object detector publishes (vision_msgs need not be installed:
physics_mapper_adapters.message_classes). One Detection3D per object, in a seeded random order;
its results are the object's best particles (id: the object's class in ~class_models, score: the
particle weight, covariance: the filter's own with ~send_estimate); the detection_adapter turns
them back into hypotheses (docs/connect_your_detector.md).
  ~class_models (dict, required with detections): class id -> model, as the adapter's.

Depth camera (~depth_camera: true; class DepthCameraPublisher below): the true scene rendered
from a camera on a stand (physics_mapper_demo.depth_camera), published each cycle before the
hypotheses, with the cycle's stamp, on camera/depth/image_rect (sensor_msgs/Image, 32FC1 in m,
NaN: no return) and camera/depth/camera_info (sensor_msgs/CameraInfo); the camera's optical frame
~depth_frame_id (default "depth_camera_optical") is a static transform from ~frame_id.
  ~depth_<name>: the settings of physics_mapper_demo.depth_camera.DepthCameraSettings
      (depth_width, depth_height, depth_position, depth_target, depth_noise_m_per_m2, ...).
"""

import math
import threading
import os
import sys

import rospkg  # noqa: E402
import rospy  # noqa: E402
import numpy as np  # noqa: E402
from geometry_msgs.msg import Point, Pose, PoseWithCovariance  # noqa: E402
from shape_msgs.msg import SolidPrimitive  # noqa: E402
from std_msgs.msg import ColorRGBA, Header  # noqa: E402
from visualization_msgs.msg import Marker, MarkerArray  # noqa: E402

from physics_mapper.msg import ObjectHypotheses, PoseHypothesis, SceneHypotheses, StaticObject  # noqa: E402
from physics_mapper_demo.depth_camera import DepthCameraSettings, SimulatedDepthCamera  # noqa: E402
from physics_mapper_demo.geometry import compose, model_bounds, primitive_pose, wireframe_segments  # noqa: E402
from physics_mapper_demo.perception import PerceptionSettings, SimulatedPerception  # noqa: E402
from physics_mapper_demo.scene import SceneError, load_object_models, load_scene, parse_pose  # noqa: E402


def to_pose(position, orientation):
    pose = Pose()
    pose.position.x, pose.position.y, pose.position.z = (float(v) for v in position)
    (pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w) = (float(v) for v in orientation)
    return pose


def to_solid_primitive(primitive):
    """SolidPrimitive of an object_models primitive dict, or None for a type it cannot hold."""
    shape = SolidPrimitive()
    dims = [float(d) for d in primitive["dimensions"]]
    if primitive["type"] == "box":
        shape.type, shape.dimensions = SolidPrimitive.BOX, dims
    elif primitive["type"] == "sphere":
        shape.type, shape.dimensions = SolidPrimitive.SPHERE, dims[:1]
    elif primitive["type"] == "cylinder":
        shape.type = SolidPrimitive.CYLINDER
        shape.dimensions = [0.0, 0.0]
        shape.dimensions[SolidPrimitive.CYLINDER_RADIUS] = dims[0]
        shape.dimensions[SolidPrimitive.CYLINDER_HEIGHT] = dims[1]
    else:
        return None
    return shape


class SimulatedPerceptionNode(object):
    """Owns the ROS-free SimulatedPerception and publishes its estimates."""

    def __init__(self):
        self.ok = self.read_parameters()
        if not self.ok:
            return
        self.perception = SimulatedPerception(self.scene, self.settings)
        self.detections = None
        if rospy.get_param("~output", "hypotheses") == "detections":
            self.detections = DetectionPublisher(self)
            if not self.detections.ok:
                self.ok = False
                return
        elif rospy.get_param("~output", "hypotheses") != "hypotheses":
            self.ok = self.fail("%s is '%s': must be hypotheses or detections" %
                                (rospy.resolve_name("~output"), rospy.get_param("~output")))
            return
        self.publishers = [] if self.detections else [
            rospy.Publisher(o.topic, ObjectHypotheses, queue_size=5) for o in self.scene.objects]
        self.truth_pub = rospy.Publisher("~ground_truth", SceneHypotheses, queue_size=1, latch=True)
        self.marker_pub = rospy.Publisher("~ground_truth_markers", MarkerArray, queue_size=1, latch=True)
        self.cycles = 0
        self.depth_camera = DepthCameraPublisher(self) if rospy.get_param("~depth_camera", False) else None
        if self.depth_camera is not None and not self.depth_camera.ok:
            self.ok = False
            return
        self.publish_markers()
        # Latched before the first cycle, so that error measurements can start with it.
        self.truth_pub.publish(self.ground_truth(rospy.Time.now()))
        rospy.loginfo("simulated_perception: scene '%s' (%d objects: %s), %d particles, M = %d, seed %d, %.2f Hz",
                      self.scene.name, len(self.scene.objects), ", ".join(self.scene.object_ids),
                      self.settings.num_particles, self.settings.num_hypotheses, self.settings.seed, self.rate_hz)
        self.feedback = None
        if rospy.get_param("~feedback", False):
            self.start_feedback()
        self.timer = rospy.Timer(rospy.Duration(1.0 / self.rate_hz), self.cycle)

    def start_feedback(self):
        """The loop closed (physics_mapper_demo.feedback): the node's results reweight and re-seed
        the filters. ~feedback_result_topic, ~feedback_floor, ~feedback_reseed_fraction, ..."""
        from physics_mapper.msg import ConfigurationResult
        from physics_mapper_demo.feedback import FeedbackLoop, FeedbackSettings
        values = {k: rospy.get_param("~feedback_" + k) for k in FeedbackSettings.FIELDS if rospy.has_param("~feedback_" + k)}
        self.feedback = FeedbackLoop(self.perception, FeedbackSettings(**values), self.settings.seed)
        self.feedback_lock = threading.Lock()
        rospy.Subscriber(rospy.get_param("~feedback_result_topic", "/physics_mapper/result"), ConfigurationResult,
                         self.on_result, queue_size=5)

    def on_result(self, r):
        posteriors = [list(p.probabilities) for p in r.posteriors]
        refined = [([p.position.x, p.position.y, p.position.z],
                    [p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w]) for p in r.refined_poses]
        with self.feedback_lock:
            done = self.feedback.on_result(r.header.stamp.to_nsec(), list(r.object_ids), posteriors, refined,
                                           r.refined_valid)
        if done is not None:
            rospy.loginfo_once("simulated_perception: feedback from the node's results (first: %s)" % done)

    def fail(self, message):
        rospy.logfatal("simulated_perception: %s", message)
        return False

    def read_parameters(self):
        """Read and check every parameter; log the parameter's full name on a bad value."""
        if not rospy.has_param("~scene_file"):
            return self.fail("missing required parameter %s" % rospy.resolve_name("~scene_file"))
        scene_file = rospy.get_param("~scene_file")
        models_file = rospy.get_param("~object_models_file", "")
        if not models_file:
            models_file = os.path.join(rospkg.RosPack().get_path("physics_mapper"), "config", "default.yaml")
        try:
            self.models = load_object_models(models_file)
            self.scene = load_scene(scene_file, self.models)
        except (IOError, OSError, SceneError) as e:
            return self.fail("cannot load %s: %s" % (rospy.resolve_name("~scene_file"), e))
        self.models.update(self.scene.node_parameters.get("object_models", {}) or {})
        self.frame_id = rospy.get_param("~frame_id", "map")
        if not self.frame_id or self.frame_id.startswith("/"):
            return self.fail("%s must be a non-empty frame id without a leading '/', got '%s'" %
                             (rospy.resolve_name("~frame_id"), self.frame_id))
        self.rate_hz = float(rospy.get_param("~rate_hz", 1.0))
        # ObjectHypotheses.estimate: each filter's weighted mean and covariance (the refinement's target).
        self.send_estimate = bool(rospy.get_param("~send_estimate", True))
        if not (math.isfinite(self.rate_hz) and self.rate_hz > 0.0):
            return self.fail("%s must be > 0, got %s" % (rospy.resolve_name("~rate_hz"), self.rate_hz))
        self.max_cycles = int(rospy.get_param("~max_cycles", 0))
        if self.max_cycles < 0:
            return self.fail("%s must be >= 0, got %d" % (rospy.resolve_name("~max_cycles"), self.max_cycles))
        settings = PerceptionSettings()
        try:
            settings.update(self.scene.perception_overrides)
        except ValueError as e:
            return self.fail("%s: ground_truth.perception: %s" % (self.scene.path, e))
        for name in PerceptionSettings.FIELDS:
            if rospy.has_param("~" + name):
                setattr(settings, name, rospy.get_param("~" + name))
        try:
            self.settings = settings.validate()
        except (ValueError, TypeError) as e:
            return self.fail("bad perception parameter under %s: %s" % (rospy.resolve_name("~"), e))
        return True

    def header(self, stamp):
        return Header(stamp=stamp, frame_id=self.frame_id)

    def cycle(self, _event):
        if self.max_cycles and self.cycles >= self.max_cycles:
            return
        stamp = rospy.Time.now()
        if self.depth_camera is not None:
            self.depth_camera.publish(stamp)  # before the hypotheses: a search finds its image
        if self.feedback is not None:
            with self.feedback_lock:
                estimates = self.perception.step()
                self.feedback.remember(stamp.to_nsec(), estimates)
        else:
            estimates = self.perception.step()
        if self.detections is not None:
            self.detections.publish(self.header(stamp), estimates)
        for publisher, estimate in zip(self.publishers, estimates):
            msg = ObjectHypotheses(header=self.header(stamp), object_id=estimate.object_id, model=estimate.model)
            msg.hypotheses = [
                PoseHypothesis(pose=to_pose(p, q), probability=float(w))
                for p, q, w in zip(estimate.positions, estimate.orientations, estimate.probabilities)
            ]
            if self.send_estimate and estimate.distribution is not None:
                # The filter's own weighted mean and covariance over all its particles.
                position, orientation, covariance = estimate.distribution
                msg.estimate = [PoseWithCovariance(pose=to_pose(position, orientation),
                                                   covariance=[float(v) for v in np.reshape(covariance, 36)])]
            publisher.publish(msg)
        self.truth_pub.publish(self.ground_truth(stamp))
        self.cycles += 1

    def ground_truth(self, stamp):
        msg = SceneHypotheses(header=self.header(stamp))
        for obj in self.scene.objects:
            msg.objects.append(ObjectHypotheses(
                header=self.header(stamp), object_id=obj.object_id, model=obj.model,
                hypotheses=[PoseHypothesis(pose=to_pose(obj.position, obj.orientation), probability=1.0)]))
        for entry in self.scene.static_world:
            static = StaticObject(object_id=str(entry["id"]), model=str(entry.get("model", "")))
            static.pose = to_pose(*parse_pose(entry.get("pose", {"position": [0.0, 0.0, 0.0]}), entry["id"]))
            for primitive in entry.get("primitives", []):
                shape = to_solid_primitive(primitive)
                if shape is not None:
                    static.shapes.append(shape)
                    static.shape_poses.append(to_pose(*primitive_pose(primitive)))
            msg.static_objects.append(static)
        return msg

    def publish_markers(self):
        """Wireframe and label of every true pose: DELETEALL first, then stable (ns, id)."""
        array = MarkerArray()
        array.markers.append(Marker(action=Marker.DELETEALL))
        header = Header(frame_id=self.frame_id)  # stamp 0: the latest transform
        for index, obj in enumerate(self.scene.objects):
            model = self.models[obj.model]
            lines = Marker(header=header, ns="ground_truth", id=index, type=Marker.LINE_LIST, action=Marker.ADD)
            lines.pose.orientation.w = 1.0
            lines.scale.x = 0.004
            lines.color = ColorRGBA(1.0, 0.0, 1.0, 1.0)
            for primitive in model.get("primitives", []):
                p_local, q_local = primitive_pose(primitive)
                position, orientation = compose(obj.position, obj.orientation, p_local, q_local)
                for a, b in wireframe_segments(primitive, position, orientation):
                    lines.points.append(Point(*a))
                    lines.points.append(Point(*b))
            if lines.points:  # mesh models have no outline here (rviz rejects an empty LINE_LIST)
                array.markers.append(lines)
            label = Marker(header=header, ns="ground_truth_labels", id=index, type=Marker.TEXT_VIEW_FACING,
                           action=Marker.ADD, text="%s (truth)" % obj.object_id)
            _, upper = model_bounds(model.get("primitives", []), obj.position, obj.orientation)
            label.pose = to_pose([obj.position[0], obj.position[1], upper[2] + 0.03], [0.0, 0.0, 0.0, 1.0])
            label.scale.z = 0.03
            label.color = ColorRGBA(1.0, 0.0, 1.0, 1.0)
            array.markers.append(label)
        self.marker_pub.publish(array)


class DetectionPublisher(object):
    """The demo as a 3D object detector: one vision_msgs/Detection3DArray per cycle."""

    def __init__(self, node):
        from physics_mapper_adapters.message_classes import vision_msgs_classes  # noqa: E402
        self.ok = False
        class_models = rospy.get_param("~class_models", {})
        self.class_ids = dict((str(model), int(class_id)) for class_id, model in class_models.items())
        missing = sorted(set(o.model for o in node.scene.objects) - set(self.class_ids))
        if missing:
            node.fail("%s has no class id for the models %s of scene '%s'" %
                      (rospy.resolve_name("~class_models"), missing, node.scene.name))
            return
        self.types = vision_msgs_classes()
        # A detector's order is its own: shuffled every cycle by the stream after the objects' own
        # (SimulatedPerception spawns keys 0 .. n-1 of SeedSequence(seed)).
        self.rng = np.random.default_rng(np.random.SeedSequence(int(node.settings.seed),
                                                                spawn_key=(len(node.scene.objects),)))
        self.send_covariance = node.send_estimate
        self.publisher = rospy.Publisher(rospy.get_param("~detections_topic", "/perception/detections"),
                                         self.types["vision_msgs/Detection3DArray"], queue_size=5)
        self.ok = True

    def detection(self, header, estimate):
        """One Detection3D: the object's hypotheses as results, the filter's covariance on each
        (with ~send_estimate; else none, all zero)."""
        detection = self.types["vision_msgs/Detection3D"](header=header)
        covariance = [0.0] * 36
        if self.send_covariance and estimate.distribution is not None:
            covariance = [float(v) for v in np.reshape(estimate.distribution[2], 36)]
        for p, q, w in zip(estimate.positions, estimate.orientations, estimate.probabilities):
            result = self.types["vision_msgs/ObjectHypothesisWithPose"](id=self.class_ids[estimate.model],
                                                                       score=float(w))
            result.pose = PoseWithCovariance(pose=to_pose(p, q), covariance=covariance)
            detection.results.append(result)
        detection.bbox.center = to_pose(estimate.positions[0], estimate.orientations[0])
        return detection

    def publish(self, header, estimates):
        array = self.types["vision_msgs/Detection3DArray"](header=header)
        array.detections = [self.detection(header, estimates[k]) for k in self.rng.permutation(len(estimates))]
        self.publisher.publish(array)


class DepthCameraPublisher(object):
    """The demo's depth camera: image, camera info and the camera's static tf."""

    def __init__(self, node):
        import tf2_ros  # noqa: E402 (only with a depth camera)
        from geometry_msgs.msg import TransformStamped  # noqa: E402
        from sensor_msgs.msg import CameraInfo, Image  # noqa: E402
        self.ok = False
        self.image_type, self.info_type = Image, CameraInfo
        values = {}
        for name in DepthCameraSettings.FIELDS:
            if rospy.has_param("~depth_" + name):
                values[name] = rospy.get_param("~depth_" + name)
        self.frame_id = rospy.get_param("~depth_frame_id", "depth_camera_optical")
        parameters = node.scene.node_parameters
        try:
            self.camera = SimulatedDepthCamera(node.scene, node.models, DepthCameraSettings(**values),
                                               bool(parameters.get("ground_plane", True)),
                                               float(parameters.get("ground_height_m", 0.0)))
        except (ValueError, TypeError, KeyError) as e:
            node.fail("bad depth camera parameter under %s (depth_<setting>): %s" % (rospy.resolve_name("~"), e))
            return
        self.image_pub = rospy.Publisher("camera/depth/image_rect", Image, queue_size=2)
        self.info_pub = rospy.Publisher("camera/depth/camera_info", CameraInfo, queue_size=2)
        transform = TransformStamped()
        transform.header.frame_id, transform.header.stamp = node.frame_id, rospy.Time.now()
        transform.child_frame_id = self.frame_id
        t, q = transform.transform.translation, transform.transform.rotation
        t.x, t.y, t.z = (float(v) for v in self.camera.position)
        q.x, q.y, q.z, q.w = (float(v) for v in self.camera.orientation)
        self.tf_broadcaster = tf2_ros.StaticTransformBroadcaster()
        self.tf_broadcaster.sendTransform(transform)
        s = self.camera.settings
        rospy.loginfo("simulated_perception: depth camera %dx%d at %s looking at the scene, frame '%s'",
                      s.width, s.height, self.camera.position.round(3).tolist(), self.frame_id)
        self.ok = True

    def publish(self, stamp):
        depth = self.camera.capture()
        header = Header(stamp=stamp, frame_id=self.frame_id)
        image = self.image_type(header=header, height=depth.shape[0], width=depth.shape[1], encoding="32FC1",
                                is_bigendian=0, step=4 * depth.shape[1])
        image.data = depth.astype("<f4").tobytes()
        info = self.info_type(header=header, height=depth.shape[0], width=depth.shape[1], distortion_model="plumb_bob")
        info.D = [0.0] * 5
        info.K = self.camera.intrinsics()
        info.R = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
        info.P = [info.K[0], 0.0, info.K[2], 0.0, 0.0, info.K[4], info.K[5], 0.0, 0.0, 0.0, 1.0, 0.0]
        self.info_pub.publish(info)
        self.image_pub.publish(image)


def main():
    rospy.init_node("simulated_perception")
    node = SimulatedPerceptionNode()
    if not node.ok:
        rospy.signal_shutdown("bad parameters")
        sys.exit(1)
    rospy.spin()


if __name__ == "__main__":
    main()

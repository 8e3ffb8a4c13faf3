# Scene "sphere_groove": the report's sphere at the minimum of a V-shaped groove (Sec. IV-C,
# Figs. 7-8).
#
# One file, two readers (src/physics_mapper_demo/scene.py):
# - demo.launch loads it into physics_mapper_node's private namespace as its overlay parameter
#   file: every top-level key below except `ground_truth` is a node parameter (config/default.yaml
#   documents them);
# - simulated_perception.py reads `ground_truth`: the objects' true poses (m, rad, in the world
#   frame `map`), each with the topic its hypotheses are published on.
# Geometry (model v_groove: faces inclined by 0.3 rad, 0.05 m thick; frame on the groove's
# minimum line along x): the groove's frame is raised by thickness * cos(slope) = 0.047767 m so
# that its lowest edges touch the ground. The sphere (model sphere_5cm, radius 0.05 m) touches
# both faces: its centre is radius / cos(slope) = 0.052338 m above the minimum, at
# z = 0.047767 + 0.052338 = 0.100105 m.

# Per-object hypothesis topics (physics_mapper/ObjectHypotheses).
object_topics:
  - /perception/sphere
# One search per perception cycle: the simulated perception stamps every object of a cycle
# alike (README, "Synchronised input").
sync: stamp
# The groove is static.
static_world:
  - {id: groove, model: v_groove, pose: {position: [0.0, 0.0, 0.047767]}}

ground_truth:
  description: "A 5 cm radius sphere resting at the minimum of a static V-groove"
  objects:
    - {id: sphere, model: sphere_5cm, topic: /perception/sphere, pose: {position: [0.0, 0.0, 0.100105]}}

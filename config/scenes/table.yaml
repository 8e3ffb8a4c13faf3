# Scene "table": a cluttered table of ten mixed objects (boxes, cans, spheres), some stacked,
# seven on a static table top and three on the ground beside it.
#
# One file, two readers (src/physics_mapper_demo/scene.py):
# - demo.launch loads it into physics_mapper_node's private namespace as its overlay parameter
#   file: every top-level key below except `ground_truth` is a node parameter (config/default.yaml
#   documents them);
# - simulated_perception.py reads `ground_truth`: the objects' true poses (m, rad, in the world
#   frame `map`), each with the topic its hypotheses are published on.
# The table: a 0.8 x 0.6 x 0.04 m top whose upper face is at z = 0.40 m on four 0.04 m legs.
# Resting contacts are exact: every bottom face is at z = 0 (ground), 0.40 (table top) or the
# top face of the object below (cube_20cm 0.2 m, cube_10cm 0.1 m, can 0.12 m long, sphere_5cm
# radius 0.05 m).

# Per-object hypothesis topics (physics_mapper/ObjectHypotheses), one per object.
object_topics:
  - /perception/box_large
  - /perception/box_on_large
  - /perception/can_back
  - /perception/can_front
  - /perception/ball_table
  - /perception/box_small
  - /perception/can_on_box
  - /perception/crate
  - /perception/box_on_crate
  - /perception/ball_floor
# One search per perception cycle: the simulated perception stamps every object of a cycle
# alike (README, "Synchronised input").
sync: stamp
# The table is static: inline primitives in its frame (at the floor under its centre).
static_world:
  - id: table
    pose: {position: [0.0, 0.0, 0.0]}
    primitives:
      - {type: box, dimensions: [0.8, 0.6, 0.04], position: [0.0, 0.0, 0.38]}
      - {type: box, dimensions: [0.04, 0.04, 0.36], position: [0.36, 0.26, 0.18]}
      - {type: box, dimensions: [0.04, 0.04, 0.36], position: [-0.36, 0.26, 0.18]}
      - {type: box, dimensions: [0.04, 0.04, 0.36], position: [0.36, -0.26, 0.18]}
      - {type: box, dimensions: [0.04, 0.04, 0.36], position: [-0.36, -0.26, 0.18]}

ground_truth:
  description: "Ten objects: a cluttered table top with two stacks, and a stack and a ball on the floor"
  # Not a scene of the report: perceived as by a good RGB-D pipeline, 1 cm per axis (with the
  # report's 3 cm, all ten objects rarely have a physically possible hypothesis at once).
  perception:
    position_sigma_m: [0.01, 0.01, 0.01]
  objects:
    # On the table top (z = 0.40).
    - {id: box_large, model: cube_20cm, topic: /perception/box_large, pose: {position: [-0.22, 0.08, 0.50], rpy: [0.0, 0.0, 0.2]}}
    - {id: box_on_large, model: cube_10cm, topic: /perception/box_on_large, pose: {position: [-0.22, 0.08, 0.65], rpy: [0.0, 0.0, -0.3]}}
    - {id: can_back, model: can, topic: /perception/can_back, pose: {position: [0.02, 0.16, 0.46]}}
    - {id: can_front, model: can, topic: /perception/can_front, pose: {position: [0.04, -0.14, 0.46]}}
    - {id: ball_table, model: sphere_5cm, topic: /perception/ball_table, pose: {position: [0.25, 0.16, 0.45]}}
    - {id: box_small, model: cube_10cm, topic: /perception/box_small, pose: {position: [0.25, -0.13, 0.45], rpy: [0.0, 0.0, 0.4]}}
    - {id: can_on_box, model: can, topic: /perception/can_on_box, pose: {position: [0.25, -0.13, 0.56]}}
    # On the floor, beside the table (x > 0.4).
    - {id: crate, model: cube_20cm, topic: /perception/crate, pose: {position: [0.62, 0.0, 0.1]}}
    - {id: box_on_crate, model: cube_10cm, topic: /perception/box_on_crate, pose: {position: [0.62, 0.0, 0.25], rpy: [0.0, 0.0, 0.5]}}
    - {id: ball_floor, model: sphere_5cm, topic: /perception/ball_floor, pose: {position: [0.6, 0.3, 0.05]}}

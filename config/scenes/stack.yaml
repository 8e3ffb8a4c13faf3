# Scene "stack": the report's three 20 cm cubes stacked vertically (Sec. IV-B, Fig. 4).
#
# One file, two readers (src/physics_mapper_demo/scene.py):
# - demo.launch loads it into physics_mapper_node's private namespace as its overlay parameter
#   file: every top-level key below except `ground_truth` is a node parameter (config/default.yaml
#   documents them);
# - simulated_perception.py reads `ground_truth`: the objects' true poses (m, rad, in the world
#   frame `map`), each with the topic its hypotheses are published on.
# Resting contacts are exact: each cube's bottom face is at the top face of the one below (or z = 0).

# Volume separation tolerance for this demo (m): the simulated perception's particle filters
# leave centimetre errors, against which the 5 mm default rejects most configurations (the
# evaluation uses the same 2 cm, docs/results.md "Penetration threshold").
penetration_threshold_m: 0.02

# Per-object hypothesis topics (physics_mapper/ObjectHypotheses), one per cube.
object_topics:
  - /perception/cube_bottom
  - /perception/cube_middle
  - /perception/cube_top
# One search per perception cycle: the simulated perception stamps every object of a cycle
# alike (README, "Synchronised input").
sync: stamp
# No static objects besides the ground plane of default.yaml.
static_world: []

ground_truth:
  description: "Three 20 cm cubes stacked vertically at z = 0.1, 0.3, 0.5 m"
  objects:
    - {id: cube_bottom, model: cube_20cm, topic: /perception/cube_bottom, pose: {position: [0.0, 0.0, 0.1]}}
    - {id: cube_middle, model: cube_20cm, topic: /perception/cube_middle, pose: {position: [0.0, 0.0, 0.3]}}
    - {id: cube_top, model: cube_20cm, topic: /perception/cube_top, pose: {position: [0.0, 0.0, 0.5]}}

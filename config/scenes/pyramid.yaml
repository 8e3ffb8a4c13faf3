# Scene "pyramid": the report's pyramid of three 20 cm cubes (Sec. IV-B, Figs. 5-6): two on the
# ground 1 mm apart, the third centred on top of both.
#
# One file, two readers (src/physics_mapper_demo/scene.py):
# - demo.launch loads it into physics_mapper_node's private namespace as its overlay parameter
#   file: every top-level key below except `ground_truth` is a node parameter (config/default.yaml
#   documents them);
# - simulated_perception.py reads `ground_truth`: the objects' true poses (m, rad, in the world
#   frame `map`), each with the topic its hypotheses are published on.
# Resting contacts are exact: bottom faces at z = 0, the top cube's bottom face at z = 0.2.

# Volume separation tolerance for this demo (m): the simulated perception's particle filters
# leave centimetre errors, against which the 5 mm default rejects most configurations (the
# evaluation uses the same 2 cm, docs/results.md "Penetration threshold").
penetration_threshold_m: 0.02

# Per-object hypothesis topics (physics_mapper/ObjectHypotheses), one per cube.
object_topics:
  - /perception/cube_left
  - /perception/cube_right
  - /perception/cube_top
# One search per perception cycle: the simulated perception stamps every object of a cycle
# alike (README, "Synchronised input").
sync: stamp
# No static objects besides the ground plane of default.yaml.
static_world: []

ground_truth:
  description: "Pyramid of three 20 cm cubes: two on the ground 1 mm apart, one centred on top"
  objects:
    - {id: cube_left, model: cube_20cm, topic: /perception/cube_left, pose: {position: [-0.1005, 0.0, 0.1]}}
    - {id: cube_right, model: cube_20cm, topic: /perception/cube_right, pose: {position: [0.1005, 0.0, 0.1]}}
    - {id: cube_top, model: cube_20cm, topic: /perception/cube_top, pose: {position: [0.0, 0.0, 0.3]}}

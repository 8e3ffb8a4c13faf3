# Scene "peg_in_hole": the report's peg in a square hole (Sec. IV-A, Figs. 3 and 9).
#
# One file, two readers (src/physics_mapper_demo/scene.py):
# - demo.launch loads it into physics_mapper_node's private namespace as its overlay parameter
#   file: every top-level key below except `ground_truth` is a node parameter (config/default.yaml
#   documents them);
# - simulated_perception.py reads `ground_truth`: the objects' true poses (m, rad, in the world
#   frame `map`), each with the topic its hypotheses are published on.
# The block (model square_hole_block: 0.2 m square, 0.1 m high, 0.05 m hole; frame at its bottom
# centre) stands on the ground. The 0.04 x 0.04 x 0.15 m peg stands in the hole on the ground
# (bottom face at z = 0, 5 mm clearance to each wall), sticking out 5 cm: with 3 cm noise most
# of its hypotheses overlap the walls and are rejected (Fig. 3).

# Per-object hypothesis topics (physics_mapper/ObjectHypotheses).
object_topics:
  - /perception/peg
# One search per perception cycle: the simulated perception stamps every object of a cycle
# alike (README, "Synchronised input").
sync: stamp
# The block with the hole is static (it never moves).
static_world:
  - {id: hole_block, model: square_hole_block, pose: {position: [0.0, 0.0, 0.0]}}

ground_truth:
  description: "A 4 cm square peg standing in the 5 cm square hole of a static block"
  objects:
    - {id: peg, model: peg, topic: /perception/peg, pose: {position: [0.0, 0.0, 0.075]}}

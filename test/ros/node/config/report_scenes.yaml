# Overlay of the node's rostests (loaded after config/default.yaml): the peg's block as a
# configured static object, far from the other test scenes.
static_world:
  - {id: hole_block, model: square_hole_block, pose: {position: [1.0, 0.0, 0.0]}}
# Generous budget: every test scene is exhausted in well under a second, and a slow CI machine
# must not turn an exhausted search into a timed-out one.
time_budget_sec: 20.0
# These tests check the report's verdicts in the trace (Sec. IV, e.g. the sphere on the slope is
# unstable): every configuration must get one, so without the jitter bound (a bounded entry has
# no verdict; the bound's exactness is JitterBoundTest's).
jitter_bound: false

# Node overlay of the soak test (tools/soak.launch): the live stack's three topics and the
# bag's three pyramid topics; the pyramid's contact tolerance.
object_topics:
  - /soak/cube_0
  - /soak/cube_1
  - /soak/cube_2
  - /perception/cube_left
  - /perception/cube_right
  - /perception/cube_top
penetration_threshold_m: 0.02
static_world: []

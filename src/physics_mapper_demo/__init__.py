"""ROS-free maths of the physics_mapper demo, reusable without a ROS graph.

- :mod:`.geometry`: quaternions (x, y, z, w, as geometry_msgs), poses, primitive bounds.
- :mod:`.scene`: ground-truth scenes (``config/scenes/*.yaml``) and object models.
- :mod:`.particle_filter`: the Gaussian observation model and a per-object SIR particle filter.
- :mod:`.perception`: one particle filter per scene object, as the simulated perception runs.
- :mod:`.errors`: errors of a configuration against the ground truth (report Sec. IV-B).
- :mod:`.private_venv`: the virtual environment of PyPI packages that the optional tools
  (scripts/convex_decompose.py, scripts/prepare_ycb.py, src/benchmark/mujoco_peer.py) create
  for themselves on first use (standard library only).

Only numpy and PyYAML are needed. The ROS nodes are ``simulated_perception.py`` and
``demo_console.py`` beside this package.
"""

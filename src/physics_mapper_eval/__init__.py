"""The evaluation: the report's experiments (Sec. IV, Figs. 3-9) and one step beyond.

``scripts/evaluate.py`` is the one command; this package holds its parts:

- :mod:`.solver`: the ``physics_mapper_solve`` process that problems stream through.
- :mod:`.problem`: JSON problems from the demo's scenes, object models and particle filters.
- :mod:`.perception_rounds`: the seeded particle-filter runs whose hypotheses every protocol
  searches.
- :mod:`.scene_generators`: stacks, pyramids and tables of 3 to 20 objects.
- :mod:`.box_overlap`: an independent box-box penetration depth (separating axes) for Fig. 3.
- :mod:`.statistics`: confidence intervals and tests.
- one module per experiment: :mod:`.tree_experiment` (Fig. 4), :mod:`.pyramid_experiment`
  (Figs. 5-6), :mod:`.sphere_experiment` (Figs. 7-8), :mod:`.peg_experiment` (Figs. 3, 9),
  :mod:`.scaling_experiment` (beyond the report);
- :mod:`.results_page`: ``docs/results.md``.

It reuses the demo's particle filter and scenes (``src/physics_mapper_demo``) unchanged.
ROS-free: numpy, scipy, matplotlib (Agg) and PyYAML for /usr/bin/python3.
"""

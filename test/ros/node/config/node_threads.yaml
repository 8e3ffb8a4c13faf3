# Overlay of node_threads.test (loaded after config/default.yaml): settings under which one
# cube with thousands of falling hypotheses keeps a search busy for about 30 s (every
# configuration is simulated in full with the `paper` strategy, none is valid).
strategy: paper
time_budget_sec: 30.0
max_configurations: 0
settle_time_sec: 2.0
# The newer input of test_2 comes seconds after the long scene, which is then dropped as stale.
max_hypothesis_age_sec: 1.0

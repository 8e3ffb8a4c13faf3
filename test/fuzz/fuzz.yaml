# Overlay of the fuzzer's node (loaded after config/default.yaml): three object topics for the
# topic mutations, searches often enough to see each rejection and recovery quickly, the
# default 1 s budget (the fuzzer's hang bound is budget + 1 s).
object_topics:
  - /perception/cube_0
  - /perception/cube_1
  - /perception/cube_2
max_rate_hz: 50.0
time_budget_sec: 1.0
max_hypothesis_age_sec: 5.0

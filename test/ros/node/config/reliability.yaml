# Overlay of the reliability rostests (loaded after config/default.yaml): three per-object
# topics, searches often enough for a test that waits for each rejection and each recovery.
object_topics:
  - /perception/cube_0
  - /perception/cube_1
  - /perception/cube_2
max_hypothesis_age_sec: 5.0
max_rate_hz: 20.0
time_budget_sec: 5.0
# Short, so that a burst of messages overflows it and the drops show in the diagnostics.
object_queue_size: 2

# Overlay of sync_stamp.test (loaded after config/default.yaml): three per-object topics
# searched once per perception stamp; a rate limit far above the test's cycle rate, so that
# only the synchronisation decides how many searches run.
object_topics:
  - /perception/cube_0
  - /perception/cube_1
  - /perception/cube_2
sync: stamp
sync_slop_sec: 0.01
max_rate_hz: 50.0
time_budget_sec: 20.0
max_hypothesis_age_sec: 60.0

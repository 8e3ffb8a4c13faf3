# Overlay of topics.test (loaded after config/default.yaml): one hypothesis topic per cube, as
# per-object particle filters would publish them.
object_topics:
  - /perception/cube_0
  - /perception/cube_1
  - /perception/cube_2
# The test's inputs span its whole run; only the deliberately stale array must be dropped.
max_hypothesis_age_sec: 60.0
time_budget_sec: 20.0
# Deliberately far above the test's input rate: test_4 checks that the "input rate" diagnostic
# then warns.
expected_input_rate_hz: 1000.0

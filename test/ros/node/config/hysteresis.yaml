# Overlay of hysteresis.test (loaded after config/default.yaml).
prefer_previous: true
max_rate_hz: 50.0
time_budget_sec: 20.0

# The scenario of the docker compose deployment (mounted at /etc/nadc/scenario.yaml in every
# container). A scenario file replaces nadc's default (deploy/scenarios/nadc.yaml) and applies
# onto the paper's scenario: this one is nadc's default with the deployment's own timing and
# disturbances (tests/unit/scenario_test.cpp checks that nothing else differs).
timing:
  mode: realtime        # the plant samples on the wall clock every T
  duration_s: 86400     # [s] one day of figure-8 laps, then the plant holds and idles
disturbance:
  # No scheduled disturbance: inject them while it runs (nadc inject payload|friction).
  payload_enabled: false
  fault_enabled: false
# nadc's estimator, as deploy/scenarios/nadc.yaml (the reasons and the Monte Carlo study are
# there). For the paper's estimator, mount a copy of deploy/scenarios/paper.yaml with these
# timing and disturbance keys (NADC_SCENARIO).
estimator:
  q_weights: 2e-5
  adaptive_r: true
  adaptive_r_window: 200
  gate_nis: 13.8
  reset_after_rejections: 3

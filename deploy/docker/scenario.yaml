# The scenario of the docker compose deployment (mounted at /etc/nadc/scenario.yaml in every
# container). Anything not set here is the paper's default scenario.
timing:
  mode: realtime        # the plant samples on the wall clock every T
  duration_s: 86400     # [s] one day of figure-8 laps, then the plant holds and idles
disturbance:
  # No scheduled disturbance: inject them while it runs (nadc inject payload|friction).
  payload_enabled: false
  fault_enabled: false

disturbance:
  fault_factor: 4
montecarlo:
  vary:
    disturbance.fault_factor: uniform(2, 10)
    disturbance.payload_time_s: same(disturbance.fault_time_s)

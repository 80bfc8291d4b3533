# The paper scenario with the estimator's innovation gating and parameter resetting on
# (the paper's "future work"): an update whose NIS exceeds the chi-square(2) 99.9 % bound
# (13.8) is held back, and 5 such rejections in a row mean the robot changed, so the
# covariance is reopened to P_0 instead of rejecting forever.
# Measured with `nadc sim --scenario deploy/scenarios/resetting.yaml --controller adaptive`
# (see README "Results").
estimator:
  gate_nis: 13.8
  reset_after_rejections: 5

# nadc's candidate estimator (issue 13): the paper scenario with an estimator whose uncertainty
# is true (docs/MODEL.md "Discrete inverse dynamics and the estimator"). Not the default yet: the
# Monte Carlo study chooses; this is the candidate of a 5-seed sweep.
# - q_weights: the weights are a slow random walk (P <- P + q I before each update), so P never
#   collapses and the gain never fades (the paper's P only shrinks).
# - adaptive_r: R is estimated from the residuals (covariance matching over ~200 updates)
#   instead of the guessed r = 0.1: the innovations' size is then what S says (NIS ~ 2).
# - gate_nis / reset_after_rejections: as resetting.yaml, the fault is a run of rejections
#   that reopens P to P_0 (trace(P) rises when the robot changes).
# Measured (seed 1; t_d = 10 s; figures and their definitions: scripts/estimator_figures.py):
#   python3 scripts/estimator_figures.py --nadc build/bin/nadc \
#     --scenario deploy/scenarios/nadc.yaml --seeds 1,2,3,4,5
#   mean NIS [60, 180] s after the fault 2.021 in [1.912, 2.090] (chi2(2) mean, 95 %, n_eff
#   = 2401 / 1.2, tau from the NIS autocorrelation); without the disturbance 2.018 in
#   [1.904, 2.099]; trace(P) 8412 -> 10000 at the fault (reset); back within 1.5x the
#   no-disturbance error 6.2 s after the fault (2x: 6.0 s); RMS [40, 180] s 0.00135 m.
#   Seeds 1-5: NIS inside its interval in all 10 windows, recovery 6.0-6.2 s, RMS 0.00130-
#   0.00142 m (resetting.yaml, same seeds: NIS 2.22-2.31 after, 0.59-0.63 without: outside;
#   recovery 6.0-23.3 s; RMS 0.00130-0.00141 m). The issue's RMS <= 0.00133 m is NOT met on
#   seed 1 (0.00135 m, +1.5 %; per seed at most 0.00002 m above resetting.yaml's).
estimator:
  q_weights: 3e-5
  adaptive_r: true
  adaptive_r_window: 200
  gate_nis: 13.8
  reset_after_rejections: 5

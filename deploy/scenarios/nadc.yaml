# nadc's estimator (issue 13): the paper scenario with an estimator whose uncertainty is true
# (docs/MODEL.md "Discrete inverse dynamics and the estimator"), chosen by a Monte Carlo study
# of 100 randomised faults (README "Monte Carlo"), not by one seed.
# - q_weights: the weights are a slow random walk (P <- P + q I before each update), so P never
#   collapses and the gain never fades (the paper's P only shrinks).
# - adaptive_r: R is estimated from the residuals (covariance matching over ~200 updates)
#   instead of the guessed r = 0.1: the innovations' size is then what S says (NIS ~ 2).
# - gate_nis / reset_after_rejections: as resetting.yaml, but 3 rejections in a row (not 5)
#   mean the robot changed and reopen P to P_0 (trace(P) rises when the robot changes).
# Chosen among q in {1e-5, 2e-5, 3e-5} x resets after {3, 5}, each paired against
# resetting.yaml over the same 100 draws:
#   nadc mc --runs 100 --compare deploy/scenarios/resetting.yaml deploy/scenarios/nadc.yaml
# This one, minus resetting.yaml (mean [95 % CI], Wilcoxon p): peak error in the 5 s after the
# fault -3.2 mm [-3.6, -2.7] (p 3e-29), RMS over [t_f, t_f + 30] s -0.39 mm [-0.45, -0.33]
# (p 6e-28), recovery -9.9 s [-18.8, -1.1] (p 3e-12; median 5.7 s), RMS over [40, 180] s
# -0.004 mm [-0.012, +0.005] (p 0.06: no worse; mean 0.001314 m), mean NIS over [60, 180] s
# 2.026 [2.022, 2.031] (resetting.yaml 1.44). Resets after 5 lose the peak and RMS-after
# gains; q = 1e-5 recovered slower on the paper's seed (20.5 s), q = 3e-5 had a higher RMS.
# On the paper's disturbance (t_d = 10 s; figures and their definitions:
# scripts/estimator_figures.py):
#   python3 scripts/estimator_figures.py --nadc build/bin/nadc \
#     --scenario deploy/scenarios/nadc.yaml --seeds 1,2,3,4,5
#   seed 1: mean NIS [60, 180] s after the fault 2.023 in [1.912, 2.090] (chi2(2) mean, 95 %,
#   n_eff = 2401 / 1.2, tau from the NIS autocorrelation); without the disturbance 2.021 in
#   [1.904, 2.099]; trace(P) 8402 -> 10000 at the fault (reset); back within 1.5x the
#   no-disturbance error 5.95 s after the fault (2x: 5.70 s); RMS [40, 180] s 0.00134 m.
#   Seeds 1-5: NIS inside its interval in all 10 windows; recovery 5.9-5.95 s on seeds 1, 2,
#   3, 5 and 23.1 s on seed 4 (a late excursion of the 5 s RMS above 1.5x); RMS 0.00131-
#   0.00142 m. The issue's RMS <= 0.00133 m on seed 1 is NOT met (0.0013419 m against
#   resetting.yaml's 0.0013319 m); over the 100 Monte Carlo runs the mean is 0.001314 m against
#   resetting.yaml's 0.001318 m.
# Also tried, over the same 100 draws and on seed 1: resets after 2 rejections (q 2e-6 to
# 2e-5), or q = 1e-5 with gate_nis 11 or 12.5. Several meet RMS <= 0.00133 m on seed 1 and
# improve the fault figures (q = 5e-6, resets after 2: peak -5.5 mm, recovery -13 s against
# resetting.yaml), but each resets the estimator during start-up or before the fault on some
# seed of tests/unit/health_replay_test.cpp (DEGRADED before the fault): not chosen.
estimator:
  q_weights: 2e-5
  adaptive_r: true
  adaptive_r_window: 200
  gate_nis: 13.8
  reset_after_rejections: 3

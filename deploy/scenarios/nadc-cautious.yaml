# nadc.yaml with the cautious law (issue 13, the paper's future work; docs/MODEL.md "Cautious
# control"): tau_k minimises the expected squared velocity error of the next sample under the
# estimator's posterior w ~ N(w_hat, P) (to second order in P), instead of using f_hat and G_hat
# as if exact (34). Each wheel mode's commanded increment shrinks by about 1 - 2 var(g)/g^2.
# A mode whose gain's relative variance exceeds controller.caution_rho_max (default 0.1) is
# treated as if it were 0.1 (else the law stops acting at start-up: turn-off).
# Compared with nadc.yaml over 100 randomised faults (README "Cautious control"):
#   nadc mc --runs 100 --compare deploy/scenarios/nadc.yaml deploy/scenarios/nadc-cautious.yaml
# Caution does NOT help (this minus nadc.yaml, mean [95 % CI], Wilcoxon exact p): peak error in
# the 5 s after the fault +0.79 mm [+0.62, +0.96] (p 3e-22), RMS over [t_f, t_f + 30] s
# +0.064 mm [+0.050, +0.079] (p 9e-21), saturation fraction -0.003 % [-0.008, +0.001] (p 0.10),
# settled RMS +0.0016 mm (p 0.34). Kept to compare with, not the product's scenario.
controller:
  law: cautious
estimator:
  q_weights: 2e-5
  adaptive_r: true
  adaptive_r_window: 200
  gate_nis: 13.8
  reset_after_rejections: 3

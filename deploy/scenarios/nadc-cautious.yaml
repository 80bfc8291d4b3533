# nadc.yaml with the cautious law (issue 13, the paper's future work; docs/MODEL.md "Cautious
# control"): tau_k minimises the expected squared velocity error of the next sample under the
# estimator's posterior w ~ N(w_hat, P) (to second order in P), instead of using f_hat and G_hat
# as if exact (34). Each wheel mode's commanded increment shrinks by about 1 - 2 var(g)/g^2.
# Compared with nadc.yaml over 100 randomised faults (README "Cautious control"):
#   nadc mc --runs 100 --compare deploy/scenarios/nadc.yaml deploy/scenarios/nadc-cautious.yaml
controller:
  law: cautious
estimator:
  q_weights: 2e-5
  adaptive_r: true
  adaptive_r_window: 200
  gate_nis: 13.8
  reset_after_rejections: 3

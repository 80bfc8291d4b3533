# The paper scenario (Bugeja & Fabri 2006, Section 5) with every choice docs/MODEL.md makes.
# These are exactly the keys' defaults: run the paper's estimator with --scenario and this file
# (without --scenario, nadc runs its own default, deploy/scenarios/nadc.yaml).
# Regenerate: build/bin/nadc scenario --paper > deploy/scenarios/paper.yaml
# nadc scenario (every key; see `nadc scenario --keys`)

robot:
  b_m: 0.5  # half wheel track, P_o to each wheel [m] (number)
  r_m: 0.15  # wheel radius [m] (number)
  d_m: 0.2  # P_o to the centre of mass P_c, along the heading [m] (number)
  m_c_kg: 30  # platform mass without wheels and motors [kg] (number)
  m_w_kg: 1  # mass of one wheel with its motor [kg] (number)
  I_c_kgm2: 15.625  # platform inertia about the vertical axis through P_c [kg m^2] (number)
  I_w_kgm2: 0.005  # wheel and motor inertia about the wheel axis [kg m^2] (number)
  I_m_kgm2: 0.0025  # wheel and motor inertia about a wheel diameter [kg m^2] (number)
  friction_x: 2  # viscous friction on x (F_c of (1)) [N s/m] (number)
  friction_y: 2  # viscous friction on y [N s/m] (number)
  friction_phi: 5  # viscous friction on phi [N m s] (number)
  friction_r: 0.5  # viscous friction, right wheel [N m s] (number)
  friction_l: 0.5  # viscous friction, left wheel [N m s] (number)

plant:
  engine: model  # the robot: the analytic model (4), (6) by RK4, or MuJoCo (contacts, casters, slip) (one of model|mujoco)
  mjcf: ""  # mujoco: a user's MJCF robot (contract: plant_sim/mujoco/README.md); empty: generated from robot.* (path)
  floor_friction: 1  # mujoco: wheel-floor sliding friction coefficient (number)
  caster_friction: 0  # mujoco: caster-floor sliding friction coefficient, 0 = frictionless (number)
  casters: 2  # mujoco: passive ball casters, 1 (ahead of P_o) or 2 (ahead and behind) (integer)
  caster_offset_m: 0.4  # mujoco: P_o to each caster along the heading [m] (number)
  contact_time_constant_s: 0.005  # mujoco: contact softness, solref time constant (>= 2 physics steps) [s] (number)
  contact_damping_ratio: 1  # mujoco: contact softness, solref damping ratio (number)

disturbance:
  payload_enabled: true  # add the payload during the run (bool)
  payload_mass_kg: 15  # payload point mass [kg] (number)
  payload_offset_m: 0.4  # payload distance ahead of P_o [m] (number)
  payload_time_s: 10  # when the payload is added [s] (number)
  fault_enabled: true  # apply the wheel friction fault (bool)
  fault_wheel: right  # wheel with the friction fault (one of right|left)
  fault_factor: 10  # multiplies that wheel's viscous friction (number)
  fault_time_s: 10  # when the fault starts [s] (number)

noise:
  enabled: true  # measurement noise on (bool)
  sigma_xy_m: 0.001  # std dev of x and y samples [m] (number)
  sigma_phi_rad: 0.001  # std dev of phi samples [rad] (number)
  sigma_nu_radps: 0.01  # std dev of each wheel velocity sample [rad/s] (number)

trajectory:
  kind: figure8  # reference curve (one of figure8|circle|line)
  speed_mps: 1.2  # peak (figure8) or constant (circle, line) speed [m/s] (number)
  amplitude_x_m: 3  # figure8: x_r = A_x sin(a t) [m] (number)
  amplitude_y_m: 4  # figure8: y_r = A_y sin(2 a t) [m] (number)
  radius_m: 2  # circle radius (counter-clockwise, starts heading +x) [m] (number)
  heading_rad: 0  # line heading [rad] (number)
  origin_x_m: 0  # translation of the whole curve, x [m] (number)
  origin_y_m: 0  # translation of the whole curve, y [m] (number)

start:
  dx_m: -0.2  # initial pose minus reference p_0 - p_r(0), x [m] (number)
  dy_m: 0.2  # initial pose minus reference, y [m] (number)
  dphi_rad: -0.1  # initial pose minus reference, phi [rad] (number)

controller:
  k1_per_s: 6  # Kanayama k1 of (30) [1/s] (number)
  k2_per_m2: 10  # Kanayama k2 of (30) [1/m^2] (number)
  k3_per_m: 5  # Kanayama k3 of (30) [1/m] (number)
  kd: 0.5  # velocity error gain of (32)/(34) (number)
  torque_limit_Nm: 50  # per-wheel torque saturation [N m] (number)
  law: certainty_equivalence  # adaptive law: (34), or cautious (least expected velocity error under P) (one of certainty_equivalence|cautious)
  caution_rho_max: 0.1  # cautious law: largest relative gain variance it acts on (number)

estimator:
  nu_r_min_radps: -4  # RBF grid chi, first centre in nu_r [rad/s] (number)
  nu_r_max_radps: 10  # RBF grid chi, last centre in nu_r [rad/s] (number)
  nu_l_min_radps: -4  # RBF grid chi, first centre in nu_l [rad/s] (number)
  nu_l_max_radps: 10  # RBF grid chi, last centre in nu_l [rad/s] (number)
  rbf_variance: 100  # R_f = variance * I of (12) [(rad/s)^2] (number)
  p0: 100  # P_0 = p0 * I (number)
  r_Nm2: 0.1  # R = r * I, covariance of the model error of (10) [N^2 m^2] (number)
  covariance_form: standard  # covariance update: (28) P - K H P, or the Joseph form (one of standard|joseph)
  symmetrise: true  # Joseph form: symmetrise P after each update (bool)
  variance_floor: 0  # floor on diag(P), 0 = off (number)
  variance_ceiling: 0  # ceiling on diag(P), 0 = off (number)
  gate_nis: 0  # reject an update whose NIS exceeds this, 0 = off (number)
  reset_after_rejections: 0  # rejections in a row that reset P, 0 = never (integer)
  reset_trace: 0  # reset P when trace(P) exceeds this, 0 = off (number)
  q_weights: 0  # random-walk process noise on the weights, P <- P + q * I per update, 0 = off (number)
  forgetting: 1  # exponential forgetting lambda, P <- P / lambda per update, 1 = off (number)
  adaptive_r: false  # estimate R from the residuals (covariance matching), starting at r * I (bool)
  adaptive_r_window: 200  # adaptive R: averaging time constant in updates (integer)
  adaptive_r_floor_Nm2: 1e-04  # adaptive R: smallest eigenvalue of R-hat [N^2 m^2] (number)
  w0_sigma: 0.01  # initial weights ~ N(0, sigma^2), from the seed (number)
  fixed_initial_gain: false  # start g1, g2 at g1_0, g2_0 (bool)
  g1_0: 1  # initial g1 when fixed [N m s/rad] (number)
  g2_0: 0  # initial g2 when fixed [N m s/rad] (number)
  project_gain: false  # project G-hat to g1 >= |g2| + margin before use in (34) (bool)
  gain_margin: 0.1  # margin of that projection [N m s/rad] (number)

timing:
  T_s: 0.05  # sampling interval [s] (number)
  substep_s: 0.001  # longest plant RK4 substep [s] (number)
  duration_s: 180  # run length (N = duration / T intervals after k = 0) [s] (number)
  mode: lockstep  # service timing (one of lockstep|realtime)
  deadline_s: 0.1  # realtime: a command older than this is not applied [s] (number)

gate:
  stop_hold_s: 0  # command gate: usable commands this long before Stop steps down to Degraded [s] (number)
  clear_hold_s: 1  # command gate: on-time commands this long before Degraded clears to Nominal [s] (number)

fleet:
  spacing_x_m: 10  # robot i's curve shifted by (i-1) * spacing in x [m] (number)
  spacing_y_m: 0  # robot i's curve shifted by (i-1) * spacing in y [m] (number)

health:
  nis_bound: 9.21  # NIS above this is an exceedance (chi2(2) 99 %) (number)
  nis_rate_window_s: 30  # time constant of the filtered NIS exceedance rate [s] (number)
  nis_rate_degraded: 0.25  # exceedance rate that degrades (consistent filter: 0.01) (number)
  nis_rate_clear: 0.15  # exceedance rate below which nis_rate_high clears (number)
  innovation_window_s: 1  # time constant of the filtered innovation norm [s] (number)
  innovation_degraded_Nm: 5  # filtered innovation norm that degrades [N m] (number)
  innovation_clear_Nm: 2.5  # filtered innovation norm below which it clears [N m] (number)
  tracking_error_degraded_m: 0.5  # tracking error norm (m and rad combined) that degrades [m] (number)
  tracking_error_fault_m: 2  # tracking error norm that is a fault [m] (number)
  saturation_window_s: 5  # time constant of the filtered saturated fraction [s] (number)
  saturation_degraded: 0.5  # filtered fraction of samples with a saturated wheel that degrades (number)
  clear_ratio: 0.8  # tracking error, saturation: clear below ratio * threshold (number)
  clear_hold_s: 5  # a value must stay below its clear level this long [s] (number)
  event_hold_s: 5  # a counter reason (deadline miss, ...) stays up this long [s] (number)
  silence_fault_s: 2  # realtime: a service silent this long is a fault [s] (number)
  stale_after_s: 5  # a robot with no data this long is STALE (OK/WARN/ERROR/STALE) [s] (number)

diagnostics:
  every_n_steps: 1  # the controller publishes each robot's EstimatorDiagnostics of every n-th step only (k mod n = 0); the monitor judges those (integer)
seed: 1  # random seed (noise, initial weights) (integer)
deterministic: false  # no noise, zero network weights, G_0 = I (docs/MODEL.md) (bool)

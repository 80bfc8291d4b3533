# The paper scenario (Bugeja & Fabri 2006, Section 5) with every choice docs/MODEL.md makes.
# These are exactly the built-in defaults: a run with this file equals a run without it.
# Regenerate: build/bin/nadc scenario > deploy/scenarios/paper.yaml
# nadc scenario (every key; see `nadc scenario --keys`)

robot:
  b_m: 0.5  # half wheel track, P_o to each wheel [m] (number)
  r_m: 0.15  # wheel radius [m] (number)
  d_m: 0.2  # P_o to the centre of mass P_c [m] (number)
  m_c_kg: 30  # platform mass [kg] (number)
  m_w_kg: 1  # mass of one wheel with motor [kg] (number)
  I_c_kgm2: 15.625  # platform inertia about P_c [kg m^2] (number)
  I_w_kgm2: 0.005  # wheel inertia about its axis [kg m^2] (number)
  I_m_kgm2: 0.0025  # wheel inertia about a diameter [kg m^2] (number)
  friction_x: 2  # viscous friction on x [N s/m] (number)
  friction_y: 2  # viscous friction on y [N s/m] (number)
  friction_phi: 5  # viscous friction on phi [N m s] (number)
  friction_r: 0.5  # viscous friction, right wheel [N m s] (number)
  friction_l: 0.5  # viscous friction, left wheel [N m s] (number)

disturbance:
  payload_enabled: true  # add the payload during the run (bool)
  payload_mass_kg: 15  # payload point mass [kg] (number)
  payload_offset_m: 0.4  # payload distance ahead of P_o [m] (number)
  payload_time_s: 10  # when the payload is added [s] (number)
  fault_enabled: true  # apply the wheel friction fault (bool)
  fault_wheel: right  # wheel with the friction fault (one of right|left)
  fault_factor: 10  # friction multiplier of that wheel (number)
  fault_time_s: 10  # when the fault starts [s] (number)

noise:
  enabled: true  # measurement noise on (bool)
  sigma_xy_m: 0.001  # std dev of x and y samples [m] (number)
  sigma_phi_rad: 0.001  # std dev of phi samples [rad] (number)
  sigma_nu_radps: 0.01  # std dev of wheel velocity samples [rad/s] (number)

trajectory:
  kind: figure8  # reference curve (one of figure8|circle|line)
  speed_mps: 1.2  # peak (figure8) or constant speed [m/s] (number)
  amplitude_x_m: 3  # figure8 x amplitude [m] (number)
  amplitude_y_m: 4  # figure8 y amplitude [m] (number)
  radius_m: 2  # circle radius [m] (number)
  heading_rad: 0  # line heading [rad] (number)
  origin_x_m: 0  # translation of the curve, x [m] (number)
  origin_y_m: 0  # translation of the curve, y [m] (number)

start:
  dx_m: -0.2  # initial pose minus reference, x [m] (number)
  dy_m: 0.2  # initial pose minus reference, y [m] (number)
  dphi_rad: -0.1  # initial pose minus reference, phi [rad] (number)

controller:
  k1_per_s: 6  # Kanayama k1 [1/s] (number)
  k2_per_m2: 10  # Kanayama k2 [1/m^2] (number)
  k3_per_m: 5  # Kanayama k3 [1/m] (number)
  kd: 0.5  # velocity error gain of (32)/(34), |kd| < 1 (number)
  torque_limit_Nm: 50  # per-wheel torque saturation [N m] (number)

estimator:
  nu_r_min_radps: -4  # RBF grid, first centre in nu_r [rad/s] (number)
  nu_r_max_radps: 10  # RBF grid, last centre in nu_r [rad/s] (number)
  nu_l_min_radps: -4  # RBF grid, first centre in nu_l [rad/s] (number)
  nu_l_max_radps: 10  # RBF grid, last centre in nu_l [rad/s] (number)
  rbf_variance: 100  # R_f = variance * I [(rad/s)^2] (number)
  p0: 100  # P_0 = p0 * I (number)
  r_Nm2: 0.1  # R = r * I [N^2 m^2] (number)
  covariance_form: standard  # covariance update form (one of joseph|standard)
  symmetrise: true  # symmetrise P after each update (bool)
  variance_floor: 0  # floor on diag(P), 0 = off (number)
  variance_ceiling: 0  # ceiling on diag(P), 0 = off (number)
  gate_nis: 0  # reject updates with NIS above this, 0 = off (number)
  reset_after_rejections: 0  # rejections in a row that reset P, 0 = never (integer)
  reset_trace: 0  # reset P when trace(P) exceeds this, 0 = off (number)
  w0_sigma: 0.01  # initial weights ~ N(0, sigma^2) (number)
  fixed_initial_gain: false  # start g1, g2 at the values below (bool)
  g1_0: 1  # initial g1 when fixed [N m s/rad] (number)
  g2_0: 0  # initial g2 when fixed [N m s/rad] (number)
  project_gain: false  # project G-hat to g1 >= |g2| + margin before use (bool)
  gain_margin: 0.1  # margin of that projection [N m s/rad] (number)

timing:
  T_s: 0.05  # sampling interval [s] (number)
  substep_s: 0.001  # plant RK4 substep [s] (number)
  duration_s: 180  # run length [s] (number)
  mode: lockstep  # service timing (one of lockstep|realtime)
  deadline_s: 0.1  # realtime: oldest command still applied [s] (number)

fleet:
  spacing_x_m: 10  # robot i's curve shifted by (i-1)*spacing in x [m] (number)
  spacing_y_m: 0  # robot i's curve shifted by (i-1)*spacing in y [m] (number)
seed: 1  # random seed (noise, initial weights) (integer)
deterministic: false  # no noise, zero network weights, G_0 = I (bool)

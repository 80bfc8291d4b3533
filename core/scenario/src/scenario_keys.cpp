#include "nadc/scenario/scenario_keys.hpp"

#include <charconv>
#include <functional>
#include <limits>
#include <system_error>
#include <utility>

#include "nadc/base/format_number.hpp"

namespace nadc {
namespace {

struct KeyEntry {
  ScenarioKey info;
  std::function<std::optional<std::string>(Scenario&, std::string_view)> set;
  std::function<std::string(const Scenario&)> get;
};

std::string bad(std::string_view key, std::string_view value, std::string_view expected) {
  return std::string(key) + ": '" + std::string(value) + "' is not " + std::string(expected);
}

std::optional<double> parseNumber(std::string_view text) {
  double v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return v;
}

template <typename Field>
KeyEntry number(std::string name, std::string description, Field field) {
  KeyEntry e;
  e.info = {name, "number", std::move(description)};
  e.set = [name, field](Scenario& s, std::string_view value) -> std::optional<std::string> {
    const auto v = parseNumber(value);
    if (!v) return bad(name, value, "a number");
    field(s) = *v;
    return std::nullopt;
  };
  e.get = [field](const Scenario& s) { return formatNumber(field(const_cast<Scenario&>(s))); };
  return e;
}

template <typename Field>
KeyEntry integer(std::string name, std::string description, Field field, long long lo,
                 unsigned long long hi) {
  KeyEntry e;
  e.info = {name, "integer", std::move(description)};
  e.set = [name, field, lo, hi](Scenario& s, std::string_view value) -> std::optional<std::string> {
    unsigned long long u = 0;
    long long sgn = 0;
    const char* end = value.data() + value.size();
    if (!value.empty() && value.front() == '-') {
      const auto [p, ec] = std::from_chars(value.data(), end, sgn);
      if (ec != std::errc() || p != end || sgn < lo)
        return bad(name, value,
                   "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
      field(s) = static_cast<std::remove_reference_t<decltype(field(s))>>(sgn);
      return std::nullopt;
    }
    const auto [p, ec] = std::from_chars(value.data(), end, u);
    if (ec != std::errc() || p != end || u > hi)
      return bad(name, value,
                 "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    field(s) = static_cast<std::remove_reference_t<decltype(field(s))>>(u);
    return std::nullopt;
  };
  e.get = [field](const Scenario& s) { return std::to_string(field(const_cast<Scenario&>(s))); };
  return e;
}

template <typename Field>
KeyEntry boolean(std::string name, std::string description, Field field) {
  KeyEntry e;
  e.info = {name, "bool", std::move(description)};
  e.set = [name, field](Scenario& s, std::string_view value) -> std::optional<std::string> {
    if (value == "true" || value == "on" || value == "yes") {
      field(s) = true;
    } else if (value == "false" || value == "off" || value == "no") {
      field(s) = false;
    } else {
      return bad(name, value, "true or false");
    }
    return std::nullopt;
  };
  e.get = [field](const Scenario& s) {
    return std::string(field(const_cast<Scenario&>(s)) ? "true" : "false");
  };
  return e;
}

template <typename Enum, typename Field>
KeyEntry choice(std::string name, std::string description, Field field,
                std::vector<std::pair<std::string, Enum>> options) {
  std::string names;
  for (const auto& [n, _] : options) names += (names.empty() ? "" : "|") + n;
  KeyEntry e;
  e.info = {name, "one of " + names, std::move(description)};
  e.set = [name, field, options, names](Scenario& s,
                                        std::string_view value) -> std::optional<std::string> {
    for (const auto& [n, v] : options)
      if (value == n) {
        field(s) = v;
        return std::nullopt;
      }
    return bad(name, value, "one of " + names);
  };
  e.get = [field, options](const Scenario& s) {
    for (const auto& [n, v] : options)
      if (field(const_cast<Scenario&>(s)) == v) return n;
    return std::string("?");
  };
  return e;
}

#define NADC_FIELD(expr) \
  [](Scenario & s) -> auto& { return s.expr; }

std::vector<KeyEntry> makeTable() {
  std::vector<KeyEntry> t;
  t.push_back(
      number("robot.b_m", "half wheel track, P_o to each wheel [m]", NADC_FIELD(robot.b_m)));
  t.push_back(number("robot.r_m", "wheel radius [m]", NADC_FIELD(robot.r_m)));
  t.push_back(number("robot.d_m", "P_o to the centre of mass P_c [m]", NADC_FIELD(robot.d_m)));
  t.push_back(number("robot.m_c_kg", "platform mass [kg]", NADC_FIELD(robot.m_c_kg)));
  t.push_back(
      number("robot.m_w_kg", "mass of one wheel with motor [kg]", NADC_FIELD(robot.m_w_kg)));
  t.push_back(
      number("robot.I_c_kgm2", "platform inertia about P_c [kg m^2]", NADC_FIELD(robot.I_c_kgm2)));
  t.push_back(number("robot.I_w_kgm2", "wheel inertia about its axis [kg m^2]",
                     NADC_FIELD(robot.I_w_kgm2)));
  t.push_back(number("robot.I_m_kgm2", "wheel inertia about a diameter [kg m^2]",
                     NADC_FIELD(robot.I_m_kgm2)));
  t.push_back(
      number("robot.friction_x", "viscous friction on x [N s/m]", NADC_FIELD(robot.friction[0])));
  t.push_back(
      number("robot.friction_y", "viscous friction on y [N s/m]", NADC_FIELD(robot.friction[1])));
  t.push_back(number("robot.friction_phi", "viscous friction on phi [N m s]",
                     NADC_FIELD(robot.friction[2])));
  t.push_back(number("robot.friction_r", "viscous friction, right wheel [N m s]",
                     NADC_FIELD(robot.friction[3])));
  t.push_back(number("robot.friction_l", "viscous friction, left wheel [N m s]",
                     NADC_FIELD(robot.friction[4])));
  t.push_back(boolean("disturbance.payload_enabled", "add the payload during the run",
                      NADC_FIELD(disturbances.payload_enabled)));
  t.push_back(number("disturbance.payload_mass_kg", "payload point mass [kg]",
                     NADC_FIELD(disturbances.payload.mass_kg)));
  t.push_back(number("disturbance.payload_offset_m", "payload distance ahead of P_o [m]",
                     NADC_FIELD(disturbances.payload.offset_m)));
  t.push_back(number("disturbance.payload_time_s", "when the payload is added [s]",
                     NADC_FIELD(disturbances.payload_time_s)));
  t.push_back(boolean("disturbance.fault_enabled", "apply the wheel friction fault",
                      NADC_FIELD(disturbances.fault_enabled)));
  t.push_back(choice<Wheel>("disturbance.fault_wheel", "wheel with the friction fault",
                            NADC_FIELD(disturbances.fault.wheel),
                            {{"right", Wheel::kRight}, {"left", Wheel::kLeft}}));
  t.push_back(number("disturbance.fault_factor", "friction multiplier of that wheel",
                     NADC_FIELD(disturbances.fault.factor)));
  t.push_back(number("disturbance.fault_time_s", "when the fault starts [s]",
                     NADC_FIELD(disturbances.fault_time_s)));
  t.push_back(boolean("noise.enabled", "measurement noise on", NADC_FIELD(noise.enabled)));
  t.push_back(
      number("noise.sigma_xy_m", "std dev of x and y samples [m]", NADC_FIELD(noise.sigma_xy_m)));
  t.push_back(number("noise.sigma_phi_rad", "std dev of phi samples [rad]",
                     NADC_FIELD(noise.sigma_phi_rad)));
  t.push_back(number("noise.sigma_nu_radps", "std dev of wheel velocity samples [rad/s]",
                     NADC_FIELD(noise.sigma_nu_radps)));
  t.push_back(choice<TrajectoryKind>("trajectory.kind", "reference curve",
                                     NADC_FIELD(trajectory.kind),
                                     {{"figure8", TrajectoryKind::kFigureEight},
                                      {"circle", TrajectoryKind::kCircle},
                                      {"line", TrajectoryKind::kLine}}));
  t.push_back(number("trajectory.speed_mps", "peak (figure8) or constant speed [m/s]",
                     NADC_FIELD(trajectory.speed_mps)));
  t.push_back(number("trajectory.amplitude_x_m", "figure8 x amplitude [m]",
                     NADC_FIELD(trajectory.amplitude_x_m)));
  t.push_back(number("trajectory.amplitude_y_m", "figure8 y amplitude [m]",
                     NADC_FIELD(trajectory.amplitude_y_m)));
  t.push_back(number("trajectory.radius_m", "circle radius [m]", NADC_FIELD(trajectory.radius_m)));
  t.push_back(
      number("trajectory.heading_rad", "line heading [rad]", NADC_FIELD(trajectory.heading_rad)));
  t.push_back(number("trajectory.origin_x_m", "translation of the curve, x [m]",
                     NADC_FIELD(trajectory.origin_x_m)));
  t.push_back(number("trajectory.origin_y_m", "translation of the curve, y [m]",
                     NADC_FIELD(trajectory.origin_y_m)));
  t.push_back(number("start.dx_m", "initial pose minus reference, x [m]", NADC_FIELD(start.dx_m)));
  t.push_back(number("start.dy_m", "initial pose minus reference, y [m]", NADC_FIELD(start.dy_m)));
  t.push_back(number("start.dphi_rad", "initial pose minus reference, phi [rad]",
                     NADC_FIELD(start.dphi_rad)));
  t.push_back(number("controller.k1_per_s", "Kanayama k1 [1/s]", NADC_FIELD(kinematic.k1_per_s)));
  t.push_back(
      number("controller.k2_per_m2", "Kanayama k2 [1/m^2]", NADC_FIELD(kinematic.k2_per_m2)));
  t.push_back(number("controller.k3_per_m", "Kanayama k3 [1/m]", NADC_FIELD(kinematic.k3_per_m)));
  t.push_back(
      number("controller.kd", "velocity error gain of (32)/(34), |kd| < 1", NADC_FIELD(kd)));
  t.push_back(number("controller.torque_limit_Nm", "per-wheel torque saturation [N m]",
                     NADC_FIELD(torque_limit_Nm)));
  t.push_back(number("estimator.nu_r_min_radps", "RBF grid, first centre in nu_r [rad/s]",
                     NADC_FIELD(rbf.nu_r_min_radps)));
  t.push_back(number("estimator.nu_r_max_radps", "RBF grid, last centre in nu_r [rad/s]",
                     NADC_FIELD(rbf.nu_r_max_radps)));
  t.push_back(number("estimator.nu_l_min_radps", "RBF grid, first centre in nu_l [rad/s]",
                     NADC_FIELD(rbf.nu_l_min_radps)));
  t.push_back(number("estimator.nu_l_max_radps", "RBF grid, last centre in nu_l [rad/s]",
                     NADC_FIELD(rbf.nu_l_max_radps)));
  t.push_back(
      number("estimator.rbf_variance", "R_f = variance * I [(rad/s)^2]", NADC_FIELD(rbf.variance)));
  t.push_back(number("estimator.p0", "P_0 = p0 * I", NADC_FIELD(kalman.p0)));
  t.push_back(number("estimator.r_Nm2", "R = r * I [N^2 m^2]", NADC_FIELD(kalman.r_Nm2)));
  t.push_back(choice<CovarianceForm>(
      "estimator.covariance_form", "covariance update form", NADC_FIELD(kalman.form),
      {{"joseph", CovarianceForm::kJoseph}, {"standard", CovarianceForm::kStandard}}));
  t.push_back(boolean("estimator.symmetrise", "symmetrise P after each update",
                      NADC_FIELD(kalman.symmetrise)));
  t.push_back(number("estimator.variance_floor", "floor on diag(P), 0 = off",
                     NADC_FIELD(kalman.variance_floor)));
  t.push_back(number("estimator.variance_ceiling", "ceiling on diag(P), 0 = off",
                     NADC_FIELD(kalman.variance_ceiling)));
  t.push_back(number("estimator.gate_nis", "reject updates with NIS above this, 0 = off",
                     NADC_FIELD(kalman.gate_nis)));
  t.push_back(integer("estimator.reset_after_rejections",
                      "rejections in a row that reset P, 0 = never",
                      NADC_FIELD(kalman.reset_after_rejections), 0, 1000000));
  t.push_back(number("estimator.reset_trace", "reset P when trace(P) exceeds this, 0 = off",
                     NADC_FIELD(kalman.reset_trace)));
  t.push_back(
      number("estimator.w0_sigma", "initial weights ~ N(0, sigma^2)", NADC_FIELD(init.w0_sigma)));
  t.push_back(boolean("estimator.fixed_initial_gain", "start g1, g2 at the values below",
                      NADC_FIELD(init.fixed_gain)));
  t.push_back(number("estimator.g1_0", "initial g1 when fixed [N m s/rad]", NADC_FIELD(init.g1_0)));
  t.push_back(number("estimator.g2_0", "initial g2 when fixed [N m s/rad]", NADC_FIELD(init.g2_0)));
  t.push_back(boolean("estimator.project_gain", "project G-hat to g1 >= |g2| + margin before use",
                      NADC_FIELD(project_gain)));
  t.push_back(number("estimator.gain_margin", "margin of that projection [N m s/rad]",
                     NADC_FIELD(gain_margin)));
  t.push_back(number("timing.T_s", "sampling interval [s]", NADC_FIELD(timing.T_s)));
  t.push_back(number("timing.substep_s", "plant RK4 substep [s]", NADC_FIELD(timing.substep_s)));
  t.push_back(number("timing.duration_s", "run length [s]", NADC_FIELD(timing.duration_s)));
  t.push_back(choice<TimingMode>(
      "timing.mode", "service timing", NADC_FIELD(timing.mode),
      {{"lockstep", TimingMode::kLockstep}, {"realtime", TimingMode::kRealtime}}));
  t.push_back(number("timing.deadline_s", "realtime: oldest command still applied [s]",
                     NADC_FIELD(timing.deadline_s)));
  t.push_back(number("fleet.spacing_x_m", "robot i's curve shifted by (i-1)*spacing in x [m]",
                     NADC_FIELD(fleet.spacing_x_m)));
  t.push_back(number("fleet.spacing_y_m", "robot i's curve shifted by (i-1)*spacing in y [m]",
                     NADC_FIELD(fleet.spacing_y_m)));
  // nadc-monitor health rules (HealthConfig, core/health/include/nadc/health/health_rules.hpp).
  t.push_back(number("health.nis_bound", "NIS above this is an exceedance (chi2(2) 99 % = 9.21)",
                     NADC_FIELD(health.nis_bound)));
  t.push_back(number("health.nis_rate_window_s", "time constant of the NIS exceedance rate [s]",
                     NADC_FIELD(health.nis_rate_window_s)));
  t.push_back(number("health.nis_rate_degraded", "exceedance rate that degrades (consistent: 0.01)",
                     NADC_FIELD(health.nis_rate_degraded)));
  t.push_back(number("health.nis_rate_clear", "exceedance rate below which nis_rate_high clears",
                     NADC_FIELD(health.nis_rate_clear)));
  t.push_back(number("health.innovation_window_s",
                     "time constant of the filtered innovation norm [s]",
                     NADC_FIELD(health.innovation_window_s)));
  t.push_back(number("health.innovation_degraded_Nm",
                     "filtered innovation norm that degrades [N m]",
                     NADC_FIELD(health.innovation_degraded_Nm)));
  t.push_back(number("health.innovation_clear_Nm", "filtered innovation norm that clears [N m]",
                     NADC_FIELD(health.innovation_clear_Nm)));
  t.push_back(number("health.tracking_error_degraded_m", "tracking error norm that degrades",
                     NADC_FIELD(health.tracking_error_degraded_m)));
  t.push_back(number("health.tracking_error_fault_m", "tracking error norm that is a fault",
                     NADC_FIELD(health.tracking_error_fault_m)));
  t.push_back(number("health.saturation_window_s", "time constant of the saturation ratio [s]",
                     NADC_FIELD(health.saturation_window_s)));
  t.push_back(number("health.saturation_degraded", "filtered saturated fraction that degrades",
                     NADC_FIELD(health.saturation_degraded)));
  t.push_back(number("health.clear_ratio",
                     "tracking error, saturation clear below ratio x threshold",
                     NADC_FIELD(health.clear_ratio)));
  t.push_back(number("health.clear_hold_s", "a value must stay below its clear level this long [s]",
                     NADC_FIELD(health.clear_hold_s)));
  t.push_back(number("health.event_hold_s", "a counter reason stays up this long [s]",
                     NADC_FIELD(health.event_hold_s)));
  t.push_back(number("health.silence_fault_s",
                     "realtime: a service silent this long is a fault [s]",
                     NADC_FIELD(health.silence_fault_s)));
  t.push_back(integer("seed", "random seed (noise, initial weights)", NADC_FIELD(seed), 0,
                      std::numeric_limits<std::uint64_t>::max()));
  t.push_back(boolean("deterministic", "no noise, zero network weights, G_0 = I",
                      NADC_FIELD(deterministic)));
  return t;
}

#undef NADC_FIELD

const std::vector<KeyEntry>& table() {
  static const std::vector<KeyEntry> t = makeTable();
  return t;
}

const KeyEntry* find(std::string_view key) {
  for (const auto& e : table())
    if (e.info.name == key) return &e;
  return nullptr;
}

}  // namespace

const std::vector<ScenarioKey>& scenarioKeys() {
  static const std::vector<ScenarioKey> keys = [] {
    std::vector<ScenarioKey> k;
    for (const auto& e : table()) k.push_back(e.info);
    return k;
  }();
  return keys;
}

std::optional<std::string> setScenarioValue(Scenario& s, std::string_view key,
                                            std::string_view value) {
  const KeyEntry* e = find(key);
  if (!e) return "unknown key '" + std::string(key) + "'";
  return e->set(s, value);
}

std::optional<std::string> getScenarioValue(const Scenario& s, std::string_view key) {
  const KeyEntry* e = find(key);
  if (!e) return std::nullopt;
  return e->get(s);
}

}  // namespace nadc

// The one declaration of every scenario key (makeTable) and of the cross-key rules
// (kRelations); everything else in this file derives from them. Adding a key: one line in
// makeTable() (plus the struct field it sets). Defaults are docs/MODEL.md's "default
// scenario" (the paper's, Section 5).
#include "nadc/scenario/scenario_keys.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <limits>
#include <system_error>
#include <utility>

#include "nadc/base/format_number.hpp"

namespace nadc {
namespace {

enum class Kind { kNumber, kInteger, kBool, kChoice, kPath };

/// One side of a range: none, open (strict) or closed.
struct Bound {
  enum class Type { kNone, kOpen, kClosed } type{Type::kNone};
  double value{0};
};
constexpr Bound kNone{};
constexpr Bound gt(double v) { return {Bound::Type::kOpen, v}; }  ///< lower bound, > v
constexpr Bound ge(double v) { return {Bound::Type::kClosed, v}; }
constexpr Bound lt(double v) { return {Bound::Type::kOpen, v}; }  ///< upper bound, < v
constexpr Bound le(double v) { return {Bound::Type::kClosed, v}; }

bool withinLower(double v, Bound b) {
  return b.type == Bound::Type::kNone ||
         (b.type == Bound::Type::kOpen ? v > b.value : v >= b.value);
}
bool withinUpper(double v, Bound b) {
  return b.type == Bound::Type::kNone ||
         (b.type == Bound::Type::kOpen ? v < b.value : v <= b.value);
}

/// "> 0", ">= 0", "< 1", "(-1, 1)", "(0, 1]", or "finite" when unbounded.
std::string rangeText(Bound lo, Bound hi) {
  const bool has_lo = lo.type != Bound::Type::kNone;
  const bool has_hi = hi.type != Bound::Type::kNone;
  if (has_lo && has_hi)
    return std::string(lo.type == Bound::Type::kOpen ? "(" : "[") + formatNumber(lo.value) + ", " +
           formatNumber(hi.value) + (hi.type == Bound::Type::kOpen ? ")" : "]");
  if (has_lo) return (lo.type == Bound::Type::kOpen ? "> " : ">= ") + formatNumber(lo.value);
  if (has_hi) return (hi.type == Bound::Type::kOpen ? "< " : "<= ") + formatNumber(hi.value);
  return "finite";
}

struct KeyEntry {
  ScenarioKey info;
  Kind kind{Kind::kNumber};
  Bound lower, upper;  ///< numbers and integers
  std::function<void(Scenario&)> set_default;
  std::function<std::optional<std::string>(Scenario&, std::string_view)> set;
  std::function<std::string(const Scenario&)> get;
  std::function<double(const Scenario&)> value;  ///< numbers and integers, for the ranges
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
KeyEntry number(const std::string& name, Field field, double default_value, std::string unit,
                Bound lower, Bound upper, std::string description) {
  KeyEntry e;
  e.info = {name,
            "number",
            formatNumber(default_value),
            std::move(unit),
            rangeText(lower, upper),
            std::move(description)};
  e.kind = Kind::kNumber;
  e.lower = lower;
  e.upper = upper;
  e.set_default = [field, default_value](Scenario& s) { field(s) = default_value; };
  e.set = [name, field](Scenario& s, std::string_view value) -> std::optional<std::string> {
    const auto v = parseNumber(value);
    if (!v) return bad(name, value, "a number");
    field(s) = *v;
    return std::nullopt;
  };
  e.get = [field](const Scenario& s) { return formatNumber(field(const_cast<Scenario&>(s))); };
  e.value = [field](const Scenario& s) { return field(const_cast<Scenario&>(s)); };
  return e;
}

/// A non-negative integer in [lo, hi], checked when set (the field could not hold more).
template <typename Field>
KeyEntry integer(const std::string& name, Field field, std::uint64_t default_value,
                 std::string unit, std::uint64_t lo, std::uint64_t hi, std::string description) {
  using T = std::remove_reference_t<decltype(field(std::declval<Scenario&>()))>;
  std::string range = "[";  // appended piecewise: GCC 12 warns (-Wrestrict) on "[" + string
  range.append(std::to_string(lo)).append(", ").append(std::to_string(hi)).append("]");
  KeyEntry e;
  e.info = {name,
            "integer",
            std::to_string(default_value),
            std::move(unit),
            range,
            std::move(description)};
  e.kind = Kind::kInteger;
  e.lower = ge(static_cast<double>(lo));
  e.upper = le(static_cast<double>(hi));
  e.set_default = [field, default_value](Scenario& s) { field(s) = static_cast<T>(default_value); };
  e.set = [name, field, lo, hi, range](Scenario& s,
                                       std::string_view value) -> std::optional<std::string> {
    std::uint64_t u = 0;
    const char* end = value.data() + value.size();
    const auto [p, ec] = std::from_chars(value.data(), end, u);  // refuses a leading '-'
    if (ec != std::errc() || p != end || u < lo || u > hi)
      return bad(name, value, "an integer in " + range);
    field(s) = static_cast<T>(u);
    return std::nullopt;
  };
  e.get = [field](const Scenario& s) { return std::to_string(field(const_cast<Scenario&>(s))); };
  e.value = [field](const Scenario& s) {
    return static_cast<double>(field(const_cast<Scenario&>(s)));
  };
  return e;
}

template <typename Field>
KeyEntry boolean(const std::string& name, Field field, bool default_value,
                 std::string description) {
  KeyEntry e;
  e.info = {name, "bool",       default_value ? "true" : "false",
            "",   "true|false", std::move(description)};
  e.kind = Kind::kBool;
  e.set_default = [field, default_value](Scenario& s) { field(s) = default_value; };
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

/// One of a few names; the default is the first option.
template <typename Enum, typename Field>
KeyEntry choice(std::string name, Field field, std::vector<std::pair<std::string, Enum>> options,
                std::string description) {
  std::string names;
  for (const auto& [n, _] : options) names += (names.empty() ? "" : "|") + n;
  KeyEntry e;
  e.info = {name, "one of " + names, options.front().first, "", names, std::move(description)};
  e.kind = Kind::kChoice;
  e.set_default = [field, first = options.front().second](Scenario& s) { field(s) = first; };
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

/// A file path (empty: none; no control characters: a newline in a path is a mistake, and the
/// YAML form would fold it). Whether the file exists is checked by its user.
template <typename Field>
KeyEntry path(const std::string& name, Field field, std::string description) {
  KeyEntry e;
  e.info = {name, "path", "", "", "a file path, empty for none", std::move(description)};
  e.kind = Kind::kPath;
  e.set_default = [field](Scenario& s) { field(s).clear(); };
  e.set = [field, name](Scenario& s, std::string_view value) -> std::optional<std::string> {
    for (const char c : value) {
      const auto byte = static_cast<unsigned char>(c);
      if (byte < 0x20 || byte == 0x7f) {
        std::string why = name;
        why += ": a path may not contain control characters (byte ";
        why += std::to_string(byte);
        why += ')';
        return why;
      }
    }
    field(s) = std::string(value);
    return std::nullopt;
  };
  e.get = [field](const Scenario& s) { return field(const_cast<Scenario&>(s)); };
  return e;
}

#define NADC_FIELD(expr) ([](Scenario & s) -> auto& { return s.expr; })

std::vector<KeyEntry> makeTable() {
  std::vector<KeyEntry> t;
  // The robot, paper Fig. 1 and Section 5 (docs/MODEL.md "Robot").
  t.push_back(number("robot.b_m", NADC_FIELD(robot.b_m), 0.5, "m", gt(0), kNone,
                     "half wheel track, P_o to each wheel"));
  t.push_back(number("robot.r_m", NADC_FIELD(robot.r_m), 0.15, "m", gt(0), kNone, "wheel radius"));
  t.push_back(number("robot.d_m", NADC_FIELD(robot.d_m), 0.2, "m", ge(0), kNone,
                     "P_o to the centre of mass P_c, along the heading"));
  t.push_back(number("robot.m_c_kg", NADC_FIELD(robot.m_c_kg), 30.0, "kg", gt(0), kNone,
                     "platform mass without wheels and motors"));
  t.push_back(number("robot.m_w_kg", NADC_FIELD(robot.m_w_kg), 1.0, "kg", ge(0), kNone,
                     "mass of one wheel with its motor"));
  t.push_back(number("robot.I_c_kgm2", NADC_FIELD(robot.I_c_kgm2), 15.625, "kg m^2", gt(0), kNone,
                     "platform inertia about the vertical axis through P_c"));
  t.push_back(number("robot.I_w_kgm2", NADC_FIELD(robot.I_w_kgm2), 0.005, "kg m^2", ge(0), kNone,
                     "wheel and motor inertia about the wheel axis"));
  t.push_back(number("robot.I_m_kgm2", NADC_FIELD(robot.I_m_kgm2), 0.0025, "kg m^2", ge(0), kNone,
                     "wheel and motor inertia about a wheel diameter"));
  t.push_back(number("robot.friction_x", NADC_FIELD(robot.friction[0]), 2.0, "N s/m", ge(0), kNone,
                     "viscous friction on x (F_c of (1))"));
  t.push_back(number("robot.friction_y", NADC_FIELD(robot.friction[1]), 2.0, "N s/m", ge(0), kNone,
                     "viscous friction on y"));
  t.push_back(number("robot.friction_phi", NADC_FIELD(robot.friction[2]), 5.0, "N m s", ge(0),
                     kNone, "viscous friction on phi"));
  t.push_back(number("robot.friction_r", NADC_FIELD(robot.friction[3]), 0.5, "N m s", ge(0), kNone,
                     "viscous friction, right wheel"));
  t.push_back(number("robot.friction_l", NADC_FIELD(robot.friction[4]), 0.5, "N m s", ge(0), kNone,
                     "viscous friction, left wheel"));
  // The engine that runs the robot; the rest of plant.* is what only MuJoCo can express
  // (plant_sim/mujoco/README.md: the generated robot and a user's MJCF contract).
  t.push_back(choice<PlantEngineKind>(
      "plant.engine", NADC_FIELD(plant.kind),
      {{"model", PlantEngineKind::kModel}, {"mujoco", PlantEngineKind::kMujoco}},
      "the robot: the analytic model (4), (6) by RK4, or MuJoCo (contacts, casters, slip)"));
  t.push_back(path("plant.mjcf", NADC_FIELD(plant.mjcf_path),
                   "mujoco: a user's MJCF robot (contract: plant_sim/mujoco/README.md); empty: "
                   "generated from robot.*"));
  t.push_back(number("plant.floor_friction", NADC_FIELD(plant.floor_friction), 1.0, "", gt(0),
                     kNone, "mujoco: wheel-floor sliding friction coefficient"));
  t.push_back(number("plant.caster_friction", NADC_FIELD(plant.caster_friction), 0.0, "", ge(0),
                     kNone, "mujoco: caster-floor sliding friction coefficient, 0 = frictionless"));
  t.push_back(integer("plant.casters", NADC_FIELD(plant.casters), 2, "", 1, 2,
                      "mujoco: passive ball casters, 1 (ahead of P_o) or 2 (ahead and behind)"));
  t.push_back(number("plant.caster_offset_m", NADC_FIELD(plant.caster_offset_m), 0.4, "m", gt(0),
                     kNone, "mujoco: P_o to each caster along the heading"));
  t.push_back(number("plant.contact_time_constant_s", NADC_FIELD(plant.contact_time_constant_s),
                     0.005, "s", gt(0), kNone,
                     "mujoco: contact softness, solref time constant (>= 2 physics steps)"));
  t.push_back(number("plant.contact_damping_ratio", NADC_FIELD(plant.contact_damping_ratio), 1.0,
                     "", gt(0), kNone, "mujoco: contact softness, solref damping ratio"));
  // The paper's disturbances: both at t = 10 s.
  t.push_back(boolean("disturbance.payload_enabled", NADC_FIELD(disturbances.payload_enabled), true,
                      "add the payload during the run"));
  t.push_back(number("disturbance.payload_mass_kg", NADC_FIELD(disturbances.payload.mass_kg), 15.0,
                     "kg", ge(0), kNone, "payload point mass"));
  t.push_back(number("disturbance.payload_offset_m", NADC_FIELD(disturbances.payload.offset_m), 0.4,
                     "m", kNone, kNone, "payload distance ahead of P_o"));
  t.push_back(number("disturbance.payload_time_s", NADC_FIELD(disturbances.payload_time_s), 10.0,
                     "s", ge(0), kNone, "when the payload is added"));
  t.push_back(boolean("disturbance.fault_enabled", NADC_FIELD(disturbances.fault_enabled), true,
                      "apply the wheel friction fault"));
  t.push_back(choice<Wheel>("disturbance.fault_wheel", NADC_FIELD(disturbances.fault.wheel),
                            {{"right", Wheel::kRight}, {"left", Wheel::kLeft}},
                            "wheel with the friction fault"));
  t.push_back(number("disturbance.fault_factor", NADC_FIELD(disturbances.fault.factor), 10.0, "",
                     ge(0), kNone, "multiplies that wheel's viscous friction"));
  t.push_back(number("disturbance.fault_time_s", NADC_FIELD(disturbances.fault_time_s), 10.0, "s",
                     ge(0), kNone, "when the fault starts"));
  // Measurement noise of the sampled state.
  t.push_back(boolean("noise.enabled", NADC_FIELD(noise.enabled), true, "measurement noise on"));
  t.push_back(number("noise.sigma_xy_m", NADC_FIELD(noise.sigma_xy_m), 0.001, "m", ge(0), kNone,
                     "std dev of x and y samples"));
  t.push_back(number("noise.sigma_phi_rad", NADC_FIELD(noise.sigma_phi_rad), 0.001, "rad", ge(0),
                     kNone, "std dev of phi samples"));
  t.push_back(number("noise.sigma_nu_radps", NADC_FIELD(noise.sigma_nu_radps), 0.01, "rad/s", ge(0),
                     kNone, "std dev of each wheel velocity sample"));
  // The reference (docs/MODEL.md "Reference").
  t.push_back(choice<TrajectoryKind>("trajectory.kind", NADC_FIELD(trajectory.kind),
                                     {{"figure8", TrajectoryKind::kFigureEight},
                                      {"circle", TrajectoryKind::kCircle},
                                      {"line", TrajectoryKind::kLine}},
                                     "reference curve"));
  t.push_back(number("trajectory.speed_mps", NADC_FIELD(trajectory.speed_mps), 1.2, "m/s", gt(0),
                     kNone, "peak (figure8) or constant (circle, line) speed"));
  t.push_back(number("trajectory.amplitude_x_m", NADC_FIELD(trajectory.amplitude_x_m), 3.0, "m",
                     gt(0), kNone, "figure8: x_r = A_x sin(a t)"));
  t.push_back(number("trajectory.amplitude_y_m", NADC_FIELD(trajectory.amplitude_y_m), 4.0, "m",
                     gt(0), kNone, "figure8: y_r = A_y sin(2 a t)"));
  t.push_back(number("trajectory.radius_m", NADC_FIELD(trajectory.radius_m), 2.0, "m", gt(0), kNone,
                     "circle radius (counter-clockwise, starts heading +x)"));
  t.push_back(number("trajectory.heading_rad", NADC_FIELD(trajectory.heading_rad), 0.0, "rad",
                     kNone, kNone, "line heading"));
  t.push_back(number("trajectory.origin_x_m", NADC_FIELD(trajectory.origin_x_m), 0.0, "m", kNone,
                     kNone, "translation of the whole curve, x"));
  t.push_back(number("trajectory.origin_y_m", NADC_FIELD(trajectory.origin_y_m), 0.0, "m", kNone,
                     kNone, "translation of the whole curve, y"));
  t.push_back(number("start.dx_m", NADC_FIELD(start.dx_m), -0.2, "m", kNone, kNone,
                     "initial pose minus reference p_0 - p_r(0), x"));
  t.push_back(number("start.dy_m", NADC_FIELD(start.dy_m), 0.2, "m", kNone, kNone,
                     "initial pose minus reference, y"));
  t.push_back(number("start.dphi_rad", NADC_FIELD(start.dphi_rad), -0.1, "rad", kNone, kNone,
                     "initial pose minus reference, phi"));
  // The laws: Kanayama (30), dynamic (32)/(34).
  t.push_back(number("controller.k1_per_s", NADC_FIELD(kinematic.k1_per_s), 6.0, "1/s", gt(0),
                     kNone, "Kanayama k1 of (30)"));
  t.push_back(number("controller.k2_per_m2", NADC_FIELD(kinematic.k2_per_m2), 10.0, "1/m^2", gt(0),
                     kNone, "Kanayama k2 of (30)"));
  t.push_back(number("controller.k3_per_m", NADC_FIELD(kinematic.k3_per_m), 5.0, "1/m", gt(0),
                     kNone, "Kanayama k3 of (30)"));
  t.push_back(number("controller.kd", NADC_FIELD(kd), 0.5, "", gt(-1), lt(1),
                     "velocity error gain of (32)/(34)"));
  t.push_back(number("controller.torque_limit_Nm", NADC_FIELD(torque_limit_Nm), 50.0, "N m", gt(0),
                     kNone, "per-wheel torque saturation"));
  t.push_back(choice<ControlLaw>(
      "controller.law", NADC_FIELD(law),
      {{"certainty_equivalence", ControlLaw::kCertaintyEquivalence},
       {"cautious", ControlLaw::kCautious}},
      "adaptive law: (34), or cautious (least expected velocity error under P)"));
  t.push_back(number("controller.caution_rho_max", NADC_FIELD(caution_rho_max), 0.1, "", gt(0),
                     kNone, "cautious law: largest relative gain variance it acts on"));
  // The estimator: RBF network (12)-(13), Kalman tuner (23)-(28) and its guards.
  t.push_back(number("estimator.nu_r_min_radps", NADC_FIELD(rbf.nu_r_min_radps), -4.0, "rad/s",
                     kNone, kNone, "RBF grid chi, first centre in nu_r"));
  t.push_back(number("estimator.nu_r_max_radps", NADC_FIELD(rbf.nu_r_max_radps), 10.0, "rad/s",
                     kNone, kNone, "RBF grid chi, last centre in nu_r"));
  t.push_back(number("estimator.nu_l_min_radps", NADC_FIELD(rbf.nu_l_min_radps), -4.0, "rad/s",
                     kNone, kNone, "RBF grid chi, first centre in nu_l"));
  t.push_back(number("estimator.nu_l_max_radps", NADC_FIELD(rbf.nu_l_max_radps), 10.0, "rad/s",
                     kNone, kNone, "RBF grid chi, last centre in nu_l"));
  t.push_back(number("estimator.rbf_variance", NADC_FIELD(rbf.variance), 100.0, "(rad/s)^2", gt(0),
                     kNone, "R_f = variance * I of (12)"));
  t.push_back(
      number("estimator.p0", NADC_FIELD(kalman.p0), 100.0, "", gt(0), kNone, "P_0 = p0 * I"));
  t.push_back(number("estimator.r_Nm2", NADC_FIELD(kalman.r_Nm2), 0.1, "N^2 m^2", gt(0), kNone,
                     "R = r * I, covariance of the model error of (10)"));
  t.push_back(choice<CovarianceForm>(
      "estimator.covariance_form", NADC_FIELD(kalman.form),
      {{"standard", CovarianceForm::kStandard}, {"joseph", CovarianceForm::kJoseph}},
      "covariance update: (28) P - K H P, or the Joseph form"));
  t.push_back(boolean("estimator.symmetrise", NADC_FIELD(kalman.symmetrise), true,
                      "Joseph form: symmetrise P after each update"));
  t.push_back(number("estimator.variance_floor", NADC_FIELD(kalman.variance_floor), 0.0, "", ge(0),
                     kNone, "floor on diag(P), 0 = off"));
  t.push_back(number("estimator.variance_ceiling", NADC_FIELD(kalman.variance_ceiling), 0.0, "",
                     ge(0), kNone, "ceiling on diag(P), 0 = off"));
  t.push_back(number("estimator.gate_nis", NADC_FIELD(kalman.gate_nis), 0.0, "", ge(0), kNone,
                     "reject an update whose NIS exceeds this, 0 = off"));
  t.push_back(integer("estimator.reset_after_rejections", NADC_FIELD(kalman.reset_after_rejections),
                      0, "", 0, 1000000, "rejections in a row that reset P, 0 = never"));
  t.push_back(number("estimator.reset_trace", NADC_FIELD(kalman.reset_trace), 0.0, "", ge(0), kNone,
                     "reset P when trace(P) exceeds this, 0 = off"));
  t.push_back(
      number("estimator.q_weights", NADC_FIELD(kalman.q_weights), 0.0, "", ge(0), kNone,
             "random-walk process noise on the weights, P <- P + q * I per update, 0 = off"));
  t.push_back(number("estimator.forgetting", NADC_FIELD(kalman.forgetting), 1.0, "", gt(0), le(1),
                     "exponential forgetting lambda, P <- P / lambda per update, 1 = off"));
  t.push_back(boolean("estimator.adaptive_r", NADC_FIELD(kalman.adaptive_r), false,
                      "estimate R from the residuals (covariance matching), starting at r * I"));
  t.push_back(integer("estimator.adaptive_r_window", NADC_FIELD(kalman.adaptive_r_window), 200, "",
                      1, 1000000, "adaptive R: averaging time constant in updates"));
  t.push_back(number("estimator.adaptive_r_floor_Nm2", NADC_FIELD(kalman.adaptive_r_floor_Nm2),
                     1e-4, "N^2 m^2", gt(0), kNone, "adaptive R: smallest eigenvalue of R-hat"));
  t.push_back(number("estimator.w0_sigma", NADC_FIELD(init.w0_sigma), 0.01, "", ge(0), kNone,
                     "initial weights ~ N(0, sigma^2), from the seed"));
  t.push_back(boolean("estimator.fixed_initial_gain", NADC_FIELD(init.fixed_gain), false,
                      "start g1, g2 at g1_0, g2_0"));
  t.push_back(number("estimator.g1_0", NADC_FIELD(init.g1_0), 1.0, "N m s/rad", kNone, kNone,
                     "initial g1 when fixed"));
  t.push_back(number("estimator.g2_0", NADC_FIELD(init.g2_0), 0.0, "N m s/rad", kNone, kNone,
                     "initial g2 when fixed"));
  t.push_back(boolean("estimator.project_gain", NADC_FIELD(project_gain), false,
                      "project G-hat to g1 >= |g2| + margin before use in (34)"));
  t.push_back(number("estimator.gain_margin", NADC_FIELD(gain_margin), 0.1, "N m s/rad", ge(0),
                     kNone, "margin of that projection"));
  // Timing of a run.
  t.push_back(
      number("timing.T_s", NADC_FIELD(timing.T_s), 0.05, "s", gt(0), kNone, "sampling interval"));
  t.push_back(number("timing.substep_s", NADC_FIELD(timing.substep_s), 0.001, "s", gt(0), kNone,
                     "longest plant RK4 substep"));
  t.push_back(number("timing.duration_s", NADC_FIELD(timing.duration_s), 180.0, "s", gt(0), kNone,
                     "run length (N = duration / T intervals after k = 0)"));
  t.push_back(
      choice<TimingMode>("timing.mode", NADC_FIELD(timing.mode),
                         {{"lockstep", TimingMode::kLockstep}, {"realtime", TimingMode::kRealtime}},
                         "service timing"));
  t.push_back(number("timing.deadline_s", NADC_FIELD(timing.deadline_s), 0.1, "s", gt(0), kNone,
                     "realtime: a command older than this is not applied"));
  t.push_back(number("gate.stop_hold_s", NADC_FIELD(gate.stop_hold_s), 0.0, "s", ge(0), le(10),
                     "command gate: usable commands this long before Stop steps down to Degraded"));
  t.push_back(number("gate.clear_hold_s", NADC_FIELD(gate.clear_hold_s), 1.0, "s", ge(0), le(60),
                     "command gate: on-time commands this long before Degraded clears to Nominal"));
  t.push_back(number("fleet.spacing_x_m", NADC_FIELD(fleet.spacing_x_m), 10.0, "m", kNone, kNone,
                     "robot i's curve shifted by (i-1) * spacing in x"));
  t.push_back(number("fleet.spacing_y_m", NADC_FIELD(fleet.spacing_y_m), 0.0, "m", kNone, kNone,
                     "robot i's curve shifted by (i-1) * spacing in y"));
  // nadc-monitor health rules (HealthConfig, core/health/include/nadc/health/health_rules.hpp).
  t.push_back(number("health.nis_bound", NADC_FIELD(health.nis_bound), kChiSquare2Dof99, "", gt(0),
                     kNone, "NIS above this is an exceedance (chi2(2) 99 %)"));
  t.push_back(number("health.nis_rate_window_s", NADC_FIELD(health.nis_rate_window_s), 30.0, "s",
                     gt(0), kNone, "time constant of the filtered NIS exceedance rate"));
  t.push_back(number("health.nis_rate_degraded", NADC_FIELD(health.nis_rate_degraded), 0.25, "",
                     gt(0), le(1), "exceedance rate that degrades (consistent filter: 0.01)"));
  t.push_back(number("health.nis_rate_clear", NADC_FIELD(health.nis_rate_clear), 0.15, "", ge(0),
                     kNone, "exceedance rate below which nis_rate_high clears"));
  t.push_back(number("health.innovation_window_s", NADC_FIELD(health.innovation_window_s), 1.0, "s",
                     gt(0), kNone, "time constant of the filtered innovation norm"));
  t.push_back(number("health.innovation_degraded_Nm", NADC_FIELD(health.innovation_degraded_Nm),
                     5.0, "N m", gt(0), kNone, "filtered innovation norm that degrades"));
  t.push_back(number("health.innovation_clear_Nm", NADC_FIELD(health.innovation_clear_Nm), 2.5,
                     "N m", ge(0), kNone, "filtered innovation norm below which it clears"));
  t.push_back(number("health.tracking_error_degraded_m",
                     NADC_FIELD(health.tracking_error_degraded_m), 0.5, "m", gt(0), kNone,
                     "tracking error norm (m and rad combined) that degrades"));
  t.push_back(number("health.tracking_error_fault_m", NADC_FIELD(health.tracking_error_fault_m),
                     2.0, "m", gt(0), kNone, "tracking error norm that is a fault"));
  t.push_back(number("health.saturation_window_s", NADC_FIELD(health.saturation_window_s), 5.0, "s",
                     gt(0), kNone, "time constant of the filtered saturated fraction"));
  t.push_back(number("health.saturation_degraded", NADC_FIELD(health.saturation_degraded), 0.5, "",
                     gt(0), le(1),
                     "filtered fraction of samples with a saturated wheel that degrades"));
  t.push_back(number("health.clear_ratio", NADC_FIELD(health.clear_ratio), 0.8, "", gt(0), le(1),
                     "tracking error, saturation: clear below ratio * threshold"));
  t.push_back(number("health.clear_hold_s", NADC_FIELD(health.clear_hold_s), 5.0, "s", ge(0), kNone,
                     "a value must stay below its clear level this long"));
  t.push_back(number("health.event_hold_s", NADC_FIELD(health.event_hold_s), 5.0, "s", ge(0), kNone,
                     "a counter reason (deadline miss, ...) stays up this long"));
  t.push_back(number("health.silence_fault_s", NADC_FIELD(health.silence_fault_s), 2.0, "s", gt(0),
                     kNone, "realtime: a service silent this long is a fault"));
  t.push_back(number("health.stale_after_s", NADC_FIELD(health.stale_after_s), 5.0, "s", gt(0),
                     kNone, "a robot with no data this long is STALE (OK/WARN/ERROR/STALE)"));
  t.push_back(integer("diagnostics.every_n_steps", NADC_FIELD(diagnostics.every_n_steps), 1, "", 1,
                      20,
                      "the controller publishes each robot's EstimatorDiagnostics of every n-th "
                      "step only (k mod n = 0); the monitor judges those"));
  t.push_back(integer("seed", NADC_FIELD(seed), 1, "", 0, std::numeric_limits<std::uint64_t>::max(),
                      "random seed (noise, initial weights)"));
  t.push_back(boolean("deterministic", NADC_FIELD(deterministic), false,
                      "no noise, zero network weights, G_0 = I (docs/MODEL.md)"));
  return t;
}

#undef NADC_FIELD

/// A rule between two keys: `key` must be OP `other` (the value of another key).
struct Relation {
  enum class Op {
    kGreater,        ///< key > other
    kLess,           ///< key < other
    kAtMost,         ///< key <= other
    kZeroOrGreater,  ///< key == 0 (off) or key > other
    kRatioAtMost,    ///< key / other <= factor
  };
  const char* key;
  Op op;
  const char* other;
  double factor{0};
};

// The cross-key rules, part of the schema (each also shows in its key's range).
const Relation kRelations[] = {
    {"estimator.nu_r_max_radps", Relation::Op::kGreater, "estimator.nu_r_min_radps"},
    {"estimator.nu_l_max_radps", Relation::Op::kGreater, "estimator.nu_l_min_radps"},
    {"estimator.variance_ceiling", Relation::Op::kZeroOrGreater, "estimator.variance_floor"},
    {"estimator.adaptive_r_floor_Nm2", Relation::Op::kAtMost, "estimator.r_Nm2"},
    {"timing.substep_s", Relation::Op::kAtMost, "timing.T_s"},
    {"timing.duration_s", Relation::Op::kRatioAtMost, "timing.T_s", 1e8},
    {"health.nis_rate_clear", Relation::Op::kLess, "health.nis_rate_degraded"},
    {"health.innovation_clear_Nm", Relation::Op::kLess, "health.innovation_degraded_Nm"},
    {"health.tracking_error_fault_m", Relation::Op::kGreater, "health.tracking_error_degraded_m"},
};

std::string relationText(const Relation& r) {
  const std::string other = r.other;
  switch (r.op) {
    case Relation::Op::kGreater:
      return "> " + other;
    case Relation::Op::kLess:
      return "< " + other;
    case Relation::Op::kAtMost:
      return "<= " + other;
    case Relation::Op::kZeroOrGreater:
      return "0 (off) or > " + other;
    case Relation::Op::kRatioAtMost:
      return "<= " + formatNumber(r.factor) + " * " + other;
  }
  return "?";
}

bool holds(const Relation& r, double v, double other) {
  switch (r.op) {
    case Relation::Op::kGreater:
      return v > other;
    case Relation::Op::kLess:
      return v < other;
    case Relation::Op::kAtMost:
      return v <= other;
    case Relation::Op::kZeroOrGreater:
      return v == 0.0 || v > other;
    case Relation::Op::kRatioAtMost:
      return v / other <= r.factor;
  }
  return false;
}

struct Schema {
  std::vector<KeyEntry> entries;
  std::vector<ScenarioKey> keys;
};

const KeyEntry* findEntry(const std::vector<KeyEntry>& entries, std::string_view name) {
  for (const auto& e : entries)
    if (e.info.name == name) return &e;
  return nullptr;
}

Schema makeSchema() {
  Schema s{makeTable(), {}};
  for (const Relation& r : kRelations) {
    auto it = std::find_if(s.entries.begin(), s.entries.end(),
                           [&](const KeyEntry& e) { return e.info.name == r.key; });
    const KeyEntry* other = findEntry(s.entries, r.other);
    // A relation naming a key that is not a number is a defect of the table above.
    if (it == s.entries.end() || !other || !it->value || !other->value) std::abort();
    std::string& range = it->info.range;
    range += ", ";
    range += relationText(r);
  }
  for (const auto& e : s.entries) s.keys.push_back(e.info);
  return s;
}

const Schema& schema() {
  static const Schema s = makeSchema();
  return s;
}

const KeyEntry* find(std::string_view key) { return findEntry(schema().entries, key); }

std::string violation(const std::string& key, double value, const std::string& rule) {
  return key + " = " + formatNumber(value) + ": must be " + rule;
}

std::string markdownCell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out.empty() ? "-" : out;
}

}  // namespace

const std::vector<ScenarioKey>& scenarioKeys() { return schema().keys; }

const ScenarioKey* findScenarioKey(std::string_view name) {
  const KeyEntry* e = find(name);
  return e ? &schema().keys[static_cast<std::size_t>(e - schema().entries.data())] : nullptr;
}

bool isScenarioSection(std::string_view prefix) {
  if (prefix.empty()) return false;
  return std::ranges::any_of(scenarioKeys(), [prefix](const ScenarioKey& key) {
    return key.name.size() > prefix.size() && key.name.compare(0, prefix.size(), prefix) == 0 &&
           key.name[prefix.size()] == '.';
  });
}

void applyScenarioDefaults(Scenario& s) {
  for (const auto& e : schema().entries) e.set_default(s);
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

std::vector<std::string> scenarioViolations(const Scenario& s) {
  std::vector<std::string> messages;
  for (const auto& e : schema().entries) {
    if (!e.value) continue;  // bool, choice: every stored value is allowed
    const double v = e.value(s);
    const std::string& name = e.info.name;
    const std::string bounds = rangeText(e.lower, e.upper);
    const bool bounded = bounds != "finite";
    if (!std::isfinite(v)) {
      messages.push_back(violation(name, v, bounded ? "finite and " + bounds : bounds));
      continue;
    }
    if (!withinLower(v, e.lower) || !withinUpper(v, e.upper)) {
      const bool interval =
          e.lower.type != Bound::Type::kNone && e.upper.type != Bound::Type::kNone;
      messages.push_back(violation(name, v, interval ? "in " + bounds : bounds));
      continue;
    }
    for (const Relation& r : kRelations) {
      if (name != r.key) continue;
      const double other = find(r.other)->value(s);
      if (!holds(r, v, other))
        messages.push_back(violation(name, v, relationText(r) + " (" + formatNumber(other) + ")"));
    }
  }
  return messages;
}

std::string scenarioKeysText() {
  const auto& keys = scenarioKeys();
  std::size_t w[5] = {3, 4, 7, 4, 5};
  for (const auto& k : keys) {
    w[0] = std::max(w[0], k.name.size());
    w[1] = std::max(w[1], k.type.size());
    w[2] = std::max(w[2], k.default_value.size());
    w[3] = std::max(w[3], k.unit.size());
    w[4] = std::max(w[4], k.range.size());
  }
  std::string out;
  auto row = [&](const std::string(&cells)[6]) {
    std::string line;
    for (int i = 0; i < 5; ++i) {
      line += cells[i];
      line.append(w[i] + 2 - cells[i].size(), ' ');
    }
    out += line + cells[5] + '\n';
  };
  row({"key", "type", "default", "unit", "range", "description"});
  for (const auto& k : keys)
    row({k.name, k.type, k.default_value, k.unit.empty() ? "-" : k.unit, k.range, k.description});
  return out;
}

std::string scenarioKeysMarkdown() {
  std::string out =
      "| key | type | default | unit | range | description |\n"
      "|---|---|---|---|---|---|\n";
  for (const auto& k : scenarioKeys())
    out += "| `" + k.name + "` | " + markdownCell(k.type) + " | " + markdownCell(k.default_value) +
           " | " + markdownCell(k.unit) + " | " + markdownCell(k.range) + " | " +
           markdownCell(k.description) + " |\n";
  return out;
}

}  // namespace nadc

#include "nadc/scenario/scenario.hpp"

#include <cmath>
#include <sstream>

#include "nadc/base/random.hpp"

namespace nadc {
namespace {

// Collects "key = value: must be …" messages.
class Violations {
 public:
  void positive(const char* key, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) add(key, v, "must be > 0");
  }
  void nonNegative(const char* key, double v) {
    if (!(v >= 0.0) || !std::isfinite(v)) add(key, v, "must be >= 0");
  }
  void finite(const char* key, double v) {
    if (!std::isfinite(v)) add(key, v, "must be finite");
  }
  void openRange(const char* key, double v, double lo, double hi) {
    if (!(v > lo && v < hi)) {
      std::ostringstream range;
      range << "must be in (" << lo << ", " << hi << ")";
      add(key, v, range.str());
    }
  }
  void check(bool ok, const char* key, double v, const std::string& rule) {
    if (!ok) add(key, v, rule);
  }
  std::vector<std::string> take() { return std::move(messages_); }

 private:
  void add(const char* key, double v, const std::string& rule) {
    std::ostringstream m;
    m.precision(17);
    m << key << " = " << v << ": " << rule;
    messages_.push_back(m.str());
  }
  std::vector<std::string> messages_;
};

}  // namespace

std::vector<std::string> Scenario::validate() const {
  Violations v;
  v.positive("robot.b_m", robot.b_m);
  v.positive("robot.r_m", robot.r_m);
  v.nonNegative("robot.d_m", robot.d_m);
  v.positive("robot.m_c_kg", robot.m_c_kg);
  v.nonNegative("robot.m_w_kg", robot.m_w_kg);
  v.positive("robot.I_c_kgm2", robot.I_c_kgm2);
  v.nonNegative("robot.I_w_kgm2", robot.I_w_kgm2);
  v.nonNegative("robot.I_m_kgm2", robot.I_m_kgm2);
  const char* friction_keys[5] = {"robot.friction_x", "robot.friction_y", "robot.friction_phi",
                                  "robot.friction_r", "robot.friction_l"};
  for (int i = 0; i < 5; ++i) v.nonNegative(friction_keys[i], robot.friction[i]);
  v.nonNegative("disturbance.payload_mass_kg", disturbances.payload.mass_kg);
  v.finite("disturbance.payload_offset_m", disturbances.payload.offset_m);
  v.nonNegative("disturbance.payload_time_s", disturbances.payload_time_s);
  v.nonNegative("disturbance.fault_factor", disturbances.fault.factor);
  v.nonNegative("disturbance.fault_time_s", disturbances.fault_time_s);
  v.nonNegative("noise.sigma_xy_m", noise.sigma_xy_m);
  v.nonNegative("noise.sigma_phi_rad", noise.sigma_phi_rad);
  v.nonNegative("noise.sigma_nu_radps", noise.sigma_nu_radps);
  v.positive("trajectory.speed_mps", trajectory.speed_mps);
  v.positive("trajectory.amplitude_x_m", trajectory.amplitude_x_m);
  v.positive("trajectory.amplitude_y_m", trajectory.amplitude_y_m);
  v.positive("trajectory.radius_m", trajectory.radius_m);
  v.finite("trajectory.heading_rad", trajectory.heading_rad);
  v.finite("trajectory.origin_x_m", trajectory.origin_x_m);
  v.finite("trajectory.origin_y_m", trajectory.origin_y_m);
  v.finite("start.dx_m", start.dx_m);
  v.finite("start.dy_m", start.dy_m);
  v.finite("start.dphi_rad", start.dphi_rad);
  v.positive("controller.k1_per_s", kinematic.k1_per_s);
  v.positive("controller.k2_per_m2", kinematic.k2_per_m2);
  v.positive("controller.k3_per_m", kinematic.k3_per_m);
  v.openRange("controller.kd", kd, -1.0, 1.0);
  v.positive("controller.torque_limit_Nm", torque_limit_Nm);
  v.finite("estimator.nu_r_min_radps", rbf.nu_r_min_radps);
  v.finite("estimator.nu_r_max_radps", rbf.nu_r_max_radps);
  v.finite("estimator.nu_l_min_radps", rbf.nu_l_min_radps);
  v.finite("estimator.nu_l_max_radps", rbf.nu_l_max_radps);
  v.check(rbf.nu_r_max_radps > rbf.nu_r_min_radps, "estimator.nu_r_max_radps", rbf.nu_r_max_radps,
          "must be > estimator.nu_r_min_radps");
  v.check(rbf.nu_l_max_radps > rbf.nu_l_min_radps, "estimator.nu_l_max_radps", rbf.nu_l_max_radps,
          "must be > estimator.nu_l_min_radps");
  v.positive("estimator.rbf_variance", rbf.variance);
  v.positive("estimator.p0", kalman.p0);
  v.positive("estimator.r_Nm2", kalman.r_Nm2);
  v.nonNegative("estimator.variance_floor", kalman.variance_floor);
  v.nonNegative("estimator.variance_ceiling", kalman.variance_ceiling);
  v.check(kalman.variance_ceiling == 0.0 || kalman.variance_ceiling > kalman.variance_floor,
          "estimator.variance_ceiling", kalman.variance_ceiling,
          "must be 0 (off) or > estimator.variance_floor");
  v.nonNegative("estimator.gate_nis", kalman.gate_nis);
  v.check(kalman.reset_after_rejections >= 0, "estimator.reset_after_rejections",
          kalman.reset_after_rejections, "must be >= 0");
  v.nonNegative("estimator.reset_trace", kalman.reset_trace);
  v.nonNegative("estimator.w0_sigma", init.w0_sigma);
  v.finite("estimator.g1_0", init.g1_0);
  v.finite("estimator.g2_0", init.g2_0);
  v.nonNegative("estimator.gain_margin", gain_margin);
  v.positive("timing.T_s", timing.T_s);
  v.positive("timing.substep_s", timing.substep_s);
  v.check(timing.substep_s <= timing.T_s, "timing.substep_s", timing.substep_s,
          "must be <= timing.T_s");
  v.positive("timing.duration_s", timing.duration_s);
  v.check(timing.duration_s / timing.T_s <= 1e8, "timing.duration_s", timing.duration_s,
          "must be <= 1e8 sampling intervals");
  v.positive("timing.deadline_s", timing.deadline_s);
  v.finite("fleet.spacing_x_m", fleet.spacing_x_m);
  v.finite("fleet.spacing_y_m", fleet.spacing_y_m);
  std::vector<std::string> messages = v.take();
  for (std::string& m : health.validate()) messages.push_back(std::move(m));  // health.*
  return messages;
}

long Scenario::steps() const {
  return static_cast<long>(std::llround(timing.duration_s / timing.T_s));
}

ControllerConfig controllerConfig(const Scenario& s, ControllerKind kind) {
  ControllerConfig c;
  c.kind = kind;
  c.kinematic = s.kinematic;
  c.kd = s.kd;
  c.T_s = s.timing.T_s;
  c.torque_limit_Nm = s.torque_limit_Nm;
  c.nominal = s.robot;
  c.rbf = s.rbf;
  c.kalman = s.kalman;
  c.init = s.init;
  c.project_gain = s.project_gain;
  c.gain_margin = s.gain_margin;
  if (s.deterministic) {
    c.init.zero_network = true;
    c.init.fixed_gain = true;
    c.init.g1_0 = 1.0;
    c.init.g2_0 = 0.0;
  }
  return c;
}

RobotSimulatorConfig simulatorConfig(const Scenario& s) {
  RobotSimulatorConfig c;
  c.params = s.robot;
  c.disturbances = s.disturbances;
  c.noise = s.noise;
  if (s.deterministic) c.noise.enabled = false;
  c.T_s = s.timing.T_s;
  c.substep_s = s.timing.substep_s;
  c.torque_limit_Nm = s.torque_limit_Nm;
  return c;
}

TrajectoryConfig trajectoryForRobot(const Scenario& s, std::uint32_t robot_id) {
  TrajectoryConfig t = s.trajectory;
  const double index = robot_id > 0 ? static_cast<double>(robot_id - 1) : 0.0;
  t.origin_x_m += index * s.fleet.spacing_x_m;
  t.origin_y_m += index * s.fleet.spacing_y_m;
  return t;
}

PlantState initialPlantState(const Scenario& s, std::uint32_t robot_id) {
  const ReferencePoint r0 = sampleTrajectory(trajectoryForRobot(s, robot_id), 0.0);
  PlantState x = PlantState::Zero();
  x(0) = r0.pose(0) + s.start.dx_m;
  x(1) = r0.pose(1) + s.start.dy_m;
  x(2) = r0.pose(2) + s.start.dphi_rad;
  return x;
}

std::uint64_t noiseSeed(const Scenario& s, std::uint32_t robot_id) {
  return streamSeed(s.seed, RngStream::kMeasurementNoise, robot_id);
}
std::uint64_t weightSeed(const Scenario& s, std::uint32_t robot_id) {
  return streamSeed(s.seed, RngStream::kInitialWeights, robot_id);
}

}  // namespace nadc

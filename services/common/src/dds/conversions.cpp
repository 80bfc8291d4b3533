#include "nadc/dds/conversions.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace nadc::dds {

namespace {

bool finiteWithin(double v, double bound) { return std::isfinite(v) && std::abs(v) <= bound; }

template <std::size_t N>
bool allWithin(const std::array<double, N>& a, double bound) {
  for (double v : a) {
    if (!finiteWithin(v, bound)) return false;
  }
  return true;
}

bool isValidPoint(const msg::ReferencePoint& p) {
  return finiteWithin(p.pose()[0], kMaxPosition_m) && finiteWithin(p.pose()[1], kMaxPosition_m) &&
         finiteWithin(p.pose()[2], kMaxAngle_rad) && finiteWithin(p.v_mps(), kMaxSpeed) &&
         finiteWithin(p.omega_radps(), kMaxSpeed);
}

// PlanKind ↔ msg::PlanKind, in one table.
constexpr std::array<std::pair<PlanKind, msg::PlanKind>, 4> kPlanKinds{{
    {PlanKind::kFigureEight, msg::PLAN_FIGURE8},
    {PlanKind::kCircle, msg::PLAN_CIRCLE},
    {PlanKind::kLine, msg::PLAN_LINE},
    {PlanKind::kWaypoints, msg::PLAN_WAYPOINTS},
}};

}  // namespace

msg::GateLevelCode toMsg(GateLevel level) {
  switch (level) {
    case GateLevel::kNominal:
      return msg::GATE_LEVEL_NOMINAL;
    case GateLevel::kDegraded:
      return msg::GATE_LEVEL_DEGRADED;
    case GateLevel::kStop:
      return msg::GATE_LEVEL_STOP;
    case GateLevel::kEstop:
      return msg::GATE_LEVEL_ESTOP;
  }
  return msg::GATE_LEVEL_ESTOP;  // unreachable: every level is named above
}

std::optional<GateLevel> toCore(msg::GateLevelCode code) {
  switch (code) {
    case msg::GATE_LEVEL_NOMINAL:
      return GateLevel::kNominal;
    case msg::GATE_LEVEL_DEGRADED:
      return GateLevel::kDegraded;
    case msg::GATE_LEVEL_STOP:
      return GateLevel::kStop;
    case msg::GATE_LEVEL_ESTOP:
      return GateLevel::kEstop;
  }
  return std::nullopt;
}

msg::HealthLevel toMsg(HealthLevel level) {
  switch (level) {
    case HealthLevel::kOk:
      return msg::HEALTH_OK;
    case HealthLevel::kDegraded:
      return msg::HEALTH_DEGRADED;
    case HealthLevel::kFault:
      return msg::HEALTH_FAULT;
  }
  return msg::HEALTH_FAULT;  // unreachable: every level is named above
}

std::optional<HealthLevel> toCore(msg::HealthLevel level) {
  switch (level) {
    case msg::HEALTH_OK:
      return HealthLevel::kOk;
    case msg::HEALTH_DEGRADED:
      return HealthLevel::kDegraded;
    case msg::HEALTH_FAULT:
      return HealthLevel::kFault;
  }
  return std::nullopt;
}

msg::ReferencePoint toMsg(const ReferencePoint& ref) {
  msg::ReferencePoint m;
  m.pose({ref.pose(0), ref.pose(1), ref.pose(2)});
  m.v_mps(ref.v_mps);
  m.omega_radps(ref.omega_radps);
  return m;
}

ReferencePoint toCore(const msg::ReferencePoint& m) {
  ReferencePoint ref;
  ref.pose = Pose{m.pose()[0], m.pose()[1], m.pose()[2]};
  ref.v_mps = m.v_mps();
  ref.omega_radps = m.omega_radps();
  return ref;
}

msg::RobotState makeRobotState(std::uint32_t robot_id, long k, double t_s, const Measurement& m,
                               const PlantState& x, const Vec2& tau_applied_Nm) {
  msg::RobotState s;
  s.robot_id(robot_id);
  s.k(k);
  s.t_s(t_s);
  s.pose({m.pose(0), m.pose(1), m.pose(2)});
  s.nu_radps({m.nu_radps(0), m.nu_radps(1)});
  s.true_state({x(0), x(1), x(2), x(3), x(4), x(5), x(6)});
  s.tau_applied_Nm({tau_applied_Nm(0), tau_applied_Nm(1)});
  return s;
}

ControllerInput makeControllerInput(const msg::RobotState& s, const msg::Reference& r) {
  ControllerInput in;
  in.pose = Pose{s.pose()[0], s.pose()[1], s.pose()[2]};
  in.nu_radps = Vec2{s.nu_radps()[0], s.nu_radps()[1]};
  in.tau_applied_Nm = Vec2{s.tau_applied_Nm()[0], s.tau_applied_Nm()[1]};
  in.ref_now = toCore(r.ref_now());
  in.ref_next = toCore(r.ref_next());
  return in;
}

msg::WheelTorque makeWheelTorque(std::uint32_t robot_id, long k, const ControllerOutput& out) {
  msg::WheelTorque w;
  w.robot_id(robot_id);
  w.k(k);
  w.tau_Nm({out.tau_Nm(0), out.tau_Nm(1)});
  w.tau_cmd_Nm({out.tau_cmd_Nm(0), out.tau_cmd_Nm(1)});
  return w;
}

void fillDiagnostics(std::uint32_t robot_id, long k, const ControllerOutput& out,
                     const ControllerState& state, msg::EstimatorDiagnostics& d) {
  d.robot_id(robot_id);
  d.k(k);
  d.innovation_Nm({out.innovation_Nm(0), out.innovation_Nm(1)});
  d.nis(out.nis);
  d.p_trace(out.p_trace);
  d.p_diag_mean(out.p_diag_mean);
  static_assert(kNumWeights <= msg::P_DIAG_MAX, "diag(P) does not fit its IDL bound");
  std::vector<double>& diag = d.p_diag();  // its capacity is kept: no allocation after the first
  diag.resize(static_cast<std::size_t>(kNumWeights));
  for (int i = 0; i < kNumWeights; ++i) diag[static_cast<std::size_t>(i)] = state.kalman.P(i, i);
  d.f_hat_Nm({out.f_hat_Nm(0), out.f_hat_Nm(1)});
  d.g1(out.G_hat(0, 0));
  d.g2(out.G_hat(0, 1));
  d.tracking_error({out.tracking_error(0), out.tracking_error(1), out.tracking_error(2)});
  d.nu_c_now_radps({out.nu_c_now(0), out.nu_c_now(1)});
  d.nu_c_next_radps({out.nu_c_next(0), out.nu_c_next(1)});
  d.tau_cmd_Nm({out.tau_cmd_Nm(0), out.tau_cmd_Nm(1)});
  d.tau_Nm({out.tau_Nm(0), out.tau_Nm(1)});
  d.kalman_result(static_cast<std::uint8_t>(out.kalman));
  d.step_status(static_cast<std::uint8_t>(out.status));
  d.saturated(out.saturated);
  d.rejected_inputs(state.rejected);
}

bool isValid(const msg::RobotState& s) {
  return s.k() >= 0 && std::isfinite(s.t_s()) && s.t_s() >= 0 &&
         finiteWithin(s.pose()[0], kMaxPosition_m) && finiteWithin(s.pose()[1], kMaxPosition_m) &&
         finiteWithin(s.pose()[2], kMaxAngle_rad) && allWithin(s.nu_radps(), kMaxSpeed) &&
         allWithin(s.tau_applied_Nm(), kMaxTorque_Nm) && allWithin(s.true_state(), 1e9);
}

bool isValid(const msg::Reference& r) {
  return r.k() >= 0 && isValidPoint(r.ref_now()) && isValidPoint(r.ref_next());
}

bool isValid(const msg::WheelTorque& w) {
  return w.k() >= 0 && allWithin(w.tau_Nm(), kMaxTorque_Nm);
}

bool isValid(const msg::EstimatorDiagnostics& d) { return d.k() >= 0; }

std::optional<DisturbanceEvent> toCore(const msg::Disturbance& d, double now_s, std::string& why) {
  DisturbanceEvent e;
  e.time_s = d.now() ? now_s : d.time_s();
  if (!std::isfinite(e.time_s) || e.time_s < 0) {
    why = "time_s must be finite and >= 0";
    return std::nullopt;
  }
  if (d.kind() == msg::DISTURBANCE_PAYLOAD) {
    if (!std::isfinite(d.payload_mass_kg()) || d.payload_mass_kg() < 0 ||
        d.payload_mass_kg() > 1000) {
      why = "payload_mass_kg must be in [0, 1000]";
      return std::nullopt;
    }
    if (!finiteWithin(d.payload_offset_m(), 10)) {
      why = "payload_offset_m must be in [-10, 10]";
      return std::nullopt;
    }
    e.kind = DisturbanceEvent::Kind::kPayload;
    e.payload = Payload{d.payload_mass_kg(), d.payload_offset_m()};
    return e;
  }
  if (d.kind() == msg::DISTURBANCE_FRICTION_FAULT) {
    if (d.wheel() > 1) {
      why = "wheel must be 0 (right) or 1 (left)";
      return std::nullopt;
    }
    if (!std::isfinite(d.friction_factor()) || d.friction_factor() <= 0 ||
        d.friction_factor() > 1000) {
      why = "friction_factor must be in (0, 1000]";
      return std::nullopt;
    }
    e.kind = DisturbanceEvent::Kind::kFrictionFault;
    e.fault = FrictionFault{d.wheel() == 0 ? Wheel::kRight : Wheel::kLeft, d.friction_factor()};
    return e;
  }
  why = "unknown disturbance kind";
  return std::nullopt;
}

std::optional<PlanSpec> toCore(const msg::PlanRequest& p, std::string& why) {
  const auto kind = std::find_if(kPlanKinds.begin(), kPlanKinds.end(),
                                 [&p](const auto& pair) { return pair.second == p.kind(); });
  if (kind == kPlanKinds.end()) {
    why = "unknown plan kind";
    return std::nullopt;
  }
  PlanSpec s;
  s.kind = kind->first;
  s.speed_mps = p.speed_mps();
  s.accel_mps2 = p.accel_mps2();
  s.amplitude_x_m = p.amplitude_x_m();
  s.amplitude_y_m = p.amplitude_y_m();
  s.radius_m = p.radius_m();
  s.heading_rad = p.heading_rad();
  s.origin_x_m = p.origin_x_m();
  s.origin_y_m = p.origin_y_m();
  for (const msg::Waypoint& w : p.waypoints()) s.waypoints_m.emplace_back(w.x_m(), w.y_m());
  return s;
}

msg::PlanRequest toMsg(const PlanSpec& spec) {
  msg::PlanRequest r;
  for (const auto& [core_kind, msg_kind] : kPlanKinds) {
    if (core_kind == spec.kind) r.kind(msg_kind);
  }
  r.speed_mps(spec.speed_mps);
  r.accel_mps2(spec.accel_mps2);
  r.amplitude_x_m(spec.amplitude_x_m);
  r.amplitude_y_m(spec.amplitude_y_m);
  r.radius_m(spec.radius_m);
  r.heading_rad(spec.heading_rad);
  r.origin_x_m(spec.origin_x_m);
  r.origin_y_m(spec.origin_y_m);
  std::vector<msg::Waypoint> points;
  for (const Eigen::Vector2d& p : spec.waypoints_m) {
    msg::Waypoint w;
    w.x_m(p.x());
    w.y_m(p.y());
    points.push_back(w);
  }
  r.waypoints(points);
  return r;
}

}  // namespace nadc::dds

// `nadc plan KIND`: checks the plan with the planner's own validation (validatePlan), then
// publishes a PlanRequest to a robot's planner and waits until its references carry the new
// plan id.
#include <charconv>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "commands.hpp"
#include "dds_client.hpp"
#include "nadc/dds/conversions.hpp"
#include "nadc/dds/types.hpp"
#include "nadc/reference/plan_spec.hpp"

namespace nadc::cli {

namespace {

struct PlanOptions {
  DdsClientOptions dds;
  std::string kind;
  std::string points;
  std::uint32_t robot{1};
  double speed_mps{1.0};
  double accel_mps2{0.5};
  double amplitude_x_m{3.0};
  double amplitude_y_m{4.0};
  double radius_m{2.0};
  double heading_rad{0.0};
  double origin_x_m{0.0};
  double origin_y_m{0.0};
  double wait_s{10.0};
};

double parseNumber(const std::string& text, const std::string& where) {
  double v = 0;
  const char* b = text.data();
  const char* e = b + text.size();
  while (b < e && *b == ' ') ++b;
  while (e > b && e[-1] == ' ') --e;
  const auto [ptr, ec] = std::from_chars(b, e, v);
  if (b == e || ec != std::errc() || ptr != e || !std::isfinite(v)) {
    throw std::invalid_argument("--points: bad number '" + text + "' in " + where);
  }
  return v;
}

}  // namespace

/// "x,y;x,y;…" → waypoints; throws std::invalid_argument naming the bad point.
std::vector<msg::Waypoint> parseWaypoints(const std::string& text) {
  std::vector<msg::Waypoint> points;
  std::stringstream in(text);
  std::string item;
  int index = 0;
  while (std::getline(in, item, ';')) {
    ++index;
    if (item.find_first_not_of(' ') == std::string::npos) continue;  // "a;;b" or a trailing ';'
    const auto comma = item.find(',');
    const std::string where = "point " + std::to_string(index) + " '" + item + "'";
    if (comma == std::string::npos || item.find(',', comma + 1) != std::string::npos) {
      throw std::invalid_argument("--points: " + where + " is not x,y");
    }
    msg::Waypoint w;
    w.x_m(parseNumber(item.substr(0, comma), where));
    w.y_m(parseNumber(item.substr(comma + 1), where));
    points.push_back(w);
  }
  if (points.size() < 2) throw std::invalid_argument("--points: a path needs at least 2 points");
  if (points.size() > msg::WAYPOINTS_MAX) {
    throw std::invalid_argument("--points: at most " + std::to_string(msg::WAYPOINTS_MAX) +
                                " points");
  }
  return points;
}

namespace {

// The plan the options ask for, or std::invalid_argument with the planner's reason.
PlanSpec planSpecOf(const PlanOptions& o, const std::vector<msg::Waypoint>& points) {
  PlanSpec s;
  for (const PlanKind kind :
       {PlanKind::kFigureEight, PlanKind::kCircle, PlanKind::kLine, PlanKind::kWaypoints}) {
    if (o.kind == planKindName(kind)) s.kind = kind;
  }
  s.speed_mps = o.speed_mps;
  s.accel_mps2 = o.accel_mps2;
  s.amplitude_x_m = o.amplitude_x_m;
  s.amplitude_y_m = o.amplitude_y_m;
  s.radius_m = o.radius_m;
  s.heading_rad = o.heading_rad;
  s.origin_x_m = o.origin_x_m;
  s.origin_y_m = o.origin_y_m;
  for (const msg::Waypoint& w : points) s.waypoints_m.emplace_back(w.x_m(), w.y_m());
  if (const std::string why = validatePlan(s); !why.empty()) {
    throw std::invalid_argument("the planner would refuse this plan: " + why);
  }
  return s;
}

int runPlan(const PlanOptions& o) {
  installInterruptHandler();
  std::vector<msg::Waypoint> points;
  if (o.kind == "waypoints") {
    if (o.points.empty())
      throw std::invalid_argument("waypoints: --points \"x,y;x,y;…\" is required");
    points = parseWaypoints(o.points);
  } else if (!o.points.empty()) {
    throw std::invalid_argument("--points is only for waypoints plans");
  }
  // Refused at once, before any DDS traffic, with the planner's own reason.
  msg::PlanRequest r = dds::toMsg(planSpecOf(o, points));
  r.robot_id(o.robot);

  std::mutex mutex;
  std::map<std::uint32_t, msg::Reference> newest;
  // Every announced PlanRequest reader (the planners, a recorder) gets the request.
  CommandAudience audience(dds::topic::kPlanRequest);
  auto participant = o.dds.participant("plan", &audience);
  dds::TakeListener<msg::Reference> refs([&](const msg::Reference& ref, const auto&) {
    std::lock_guard lock(mutex);
    newest[ref.robot_id()] = ref;
  });
  auto& p = *participant;
  p.reader(dds::topicOf<msg::Reference>(p, dds::topic::kReference), "realtime_reader", &refs);
  audience.makeWriter(p, dds::topicOf<msg::PlanRequest>(p, dds::topic::kPlanRequest));
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<long>(o.wait_s * 1000));
  const auto fail = [&](const std::string& why) {
    participant.reset();
    std::cerr << "nadc plan: " << why << '\n';
    return 1;
  };
  // The planner's current plan id: the new one must be larger.
  std::uint32_t current = 0;
  for (;;) {
    std::string missing;  // the message, built under the lock; the participant goes after it
    {
      std::lock_guard lock(mutex);
      if (auto it = newest.find(o.robot); it != newest.end()) {
        current = it->second.plan_id();
        break;
      }
      if (std::chrono::steady_clock::now() > deadline || interrupted()) {
        std::string seen;
        for (const auto& [id, _] : newest) seen += (seen.empty() ? "" : ", ") + std::to_string(id);
        missing = "no such robot " + std::to_string(o.robot) + " on domain " +
                  std::to_string(o.dds.domain) +
                  " (Reference seen from robots: " + (seen.empty() ? "none" : seen) + ")";
      }
    }
    if (!missing.empty()) return fail(missing);
    sleepUnlessInterrupted(std::chrono::milliseconds(20));
  }
  r.plan_id(current + 1);
  if (!audience.waitForAudience(1, deadline)) {
    return fail("not every subscriber of " + std::string(dds::topic::kPlanRequest) +
                " matched: " + audience.describe());
  }
  if (!audience.deliver(&r, deadline)) {
    return fail("plan " + std::to_string(r.plan_id()) + " not acknowledged by every subscriber (" +
                audience.describe() + ")");
  }
  std::cout << "sent plan " << r.plan_id() << " (" << o.kind << ") to robot " << o.robot << '\n';
  for (;;) {
    {
      std::lock_guard lock(mutex);
      const msg::Reference& ref = newest[o.robot];
      if (ref.plan_id() >= r.plan_id()) {
        std::cout << "robot " << o.robot << " follows plan " << ref.plan_id()
                  << " (reference k = " << ref.k() << ")\n";
        break;
      }
    }
    if (std::chrono::steady_clock::now() > deadline || interrupted()) {
      return fail("robot " + std::to_string(o.robot) + "'s planner did not switch to plan " +
                  std::to_string(r.plan_id()) + " (refused? see the planner's log)");
    }
    sleepUnlessInterrupted(std::chrono::milliseconds(20));
  }
  participant.reset();
  return 0;
}

}  // namespace

void addPlanCommand(CLI::App& app, Action& action) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* c = app.add_subcommand("plan", "Send a new trajectory to a robot's planner");
  c->add_option("kind", o->kind, "figure8, circle, line or waypoints")
      ->required()
      ->check(CLI::IsMember({"figure8", "circle", "line", "waypoints"}));
  c->add_option("--points", o->points, "waypoints: the path, \"x,y;x,y;…\" [m]");
  c->add_option("--robot", o->robot, "robot id")
      ->check(CLI::Range(1u, 1000000u))
      ->capture_default_str();
  c->add_option("--speed", o->speed_mps,
                "figure8: peak, circle/line: constant, waypoints: limit [m/s]")
      ->capture_default_str();
  c->add_option("--accel", o->accel_mps2,
                "acceleration limit of the join to the new path (and of a waypoint path) [m/s^2]")
      ->capture_default_str();
  c->add_option("--amplitude-x", o->amplitude_x_m, "figure8 x amplitude [m]")
      ->capture_default_str();
  c->add_option("--amplitude-y", o->amplitude_y_m, "figure8 y amplitude [m]")
      ->capture_default_str();
  c->add_option("--radius", o->radius_m, "circle radius [m]")->capture_default_str();
  c->add_option("--heading", o->heading_rad, "line heading [rad]")->capture_default_str();
  c->add_option("--origin-x", o->origin_x_m, "translation of the curve, x [m]")
      ->capture_default_str();
  c->add_option("--origin-y", o->origin_y_m, "translation of the curve, y [m]")
      ->capture_default_str();
  c->add_option("--wait", o->wait_s, "seconds to wait for the robot and the switch")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  o->dds.addTo(*c);
  c->footer(
      "The plan is in the robot's own area (the planner adds its fleet offset) and starts with\n"
      "a smooth join from where the robot's reference is.\n"
      "Examples: nadc plan circle --radius 2 --speed 0.8 --robot 1\n"
      "          nadc plan waypoints --points \"0,0;2,0;2,2;0,2\" --speed 0.5");
  c->callback([o, &action] { action = [o] { return runPlan(*o); }; });
}

}  // namespace nadc::cli

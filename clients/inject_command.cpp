// `nadc inject payload|friction`: publishes a Disturbance to a running plant and confirms it
// arrived (the plant's RobotState counts the disturbances it queued). Every reader of the topic
// that discovery announces (a recorder included) gets it: see CommandAudience (dds_client.hpp).
#include <atomic>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>

#include "commands.hpp"
#include "dds_client.hpp"
#include "nadc/dds/types.hpp"

namespace nadc::cli {

namespace {

struct InjectOptions {
  DdsClientOptions dds;
  std::string kind;  ///< "payload" or "friction"
  double mass_kg{15.0};
  double offset_m{0.4};
  std::string wheel{"right"};
  double factor{10.0};
  std::optional<double> at_s;
  std::uint32_t robot{1};
  double wait_s{10.0};
  int subscribers{1};  ///< Disturbance readers to wait for before sending (the plant, a recorder…)
};

std::string robotList(const std::map<std::uint32_t, std::uint64_t>& seen) {
  std::string s;
  for (const auto& [id, _] : seen) s += (s.empty() ? "" : ", ") + std::to_string(id);
  return s.empty() ? "none" : s;
}

std::string formatSeconds(double s) {
  std::ostringstream out;
  out << s << " s";
  return out.str();
}

int runInject(const InjectOptions& o) {
  installInterruptHandler();
  msg::Disturbance d;
  d.robot_id(o.robot);
  if (o.kind == "payload") {
    d.kind(msg::DISTURBANCE_PAYLOAD);
    d.payload_mass_kg(o.mass_kg);
    d.payload_offset_m(o.offset_m);
  } else {
    d.kind(msg::DISTURBANCE_FRICTION_FAULT);
    d.wheel(o.wheel == "right" ? 0 : 1);
    d.friction_factor(o.factor);
  }
  d.now(!o.at_s.has_value());
  d.time_s(o.at_s.value_or(0.0));
  d.request_id(static_cast<std::uint32_t>(std::chrono::system_clock::now().time_since_epoch() /
                                          std::chrono::milliseconds(1)));

  // Every object the participant calls back is declared before it, so it outlives it.
  std::mutex mutex;
  std::map<std::uint32_t, std::uint64_t> applied;  // robot → disturbances_applied
  std::map<std::uint32_t, double> robot_time_s;    // robot → t_k of its newest RobotState [s]
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<long>(o.wait_s * 1000));
  dds::TakeListener<msg::RobotState> states([&](const msg::RobotState& s, const auto&) {
    std::lock_guard lock(mutex);
    applied[s.robot_id()] = s.disturbances_applied();
    robot_time_s[s.robot_id()] = s.t_s();
  });
  CommandAudience audience(dds::topic::kDisturbance);
  auto participant = o.dds.participant("inject", &audience);
  auto& p = *participant;
  p.reader(dds::topicOf<msg::RobotState>(p, dds::topic::kRobotState), "realtime_reader", &states);
  audience.makeWriter(p, dds::topicOf<msg::Disturbance>(p, dds::topic::kDisturbance));
  // Every message is composed while the participant lives; it is deleted before printing.
  const auto fail = [&](const std::string& why) {
    const std::string text =
        interrupted() ? "interrupted by " + interruptSignalName() + " while " + why : why;
    participant.reset();
    std::cerr << "nadc inject: " << text << '\n';
    return interrupted() ? 128 + interruptSignal() : 1;
  };

  // The robot must exist: wait for its RobotState.
  // (fail() deletes the participant: never with `mutex` held, a callback may wait for it.)
  std::uint64_t before = 0;
  double now_s = 0;  // the robot's simulated time when it was found [s]
  for (;;) {
    std::string seen;
    {
      std::lock_guard lock(mutex);
      if (auto it = applied.find(o.robot); it != applied.end()) {
        before = it->second;
        now_s = robot_time_s[o.robot];
        break;
      }
      seen = robotList(applied);
    }
    if (std::chrono::steady_clock::now() > deadline || interrupted()) {
      return fail(interrupted() ? "waiting for robot " + std::to_string(o.robot)
                                : "no such robot " + std::to_string(o.robot) + " on domain " +
                                      std::to_string(o.dds.domain) +
                                      " (RobotState seen from robots: " + seen + " within " +
                                      formatSeconds(o.wait_s) + ")");
    }
    sleepUnlessInterrupted(std::chrono::milliseconds(20));
  }
  // The plant applies a change due in its past at once: say so (it is not an error).
  if (o.at_s && *o.at_s < now_s) {
    std::cerr << "nadc inject: warning: --at " << formatSeconds(*o.at_s) << " is in robot "
              << o.robot << "'s past (its time is " << formatSeconds(now_s)
              << "): the change applies at once\n";
  }
  // A command's writer leaves with this process: every reader that must get the sample (the
  // plant, any announced reader, a running `nadc record`) is matched before it is written,
  // and has acknowledged it before the writer goes (CommandAudience).
  if (!audience.waitForAudience(o.subscribers, deadline)) {
    return fail(interrupted()
                    ? "waiting for the subscribers of " + std::string(dds::topic::kDisturbance)
                    : audience.describe() + " within " + formatSeconds(o.wait_s) +
                          "; wanted at least " + std::to_string(o.subscribers) +
                          " and every announced one (is the plant running?)");
  }
  if (!audience.deliver(&d, deadline)) {
    return fail(interrupted() ? "waiting for the acknowledgments"
                              : "not every subscriber acknowledged the disturbance within " +
                                    formatSeconds(o.wait_s) + " (" + audience.describe() + ")");
  }
  std::cout << "sent " << (o.kind == "payload" ? "payload" : "friction fault") << " to robot "
            << o.robot << (o.at_s ? " for t = " + std::to_string(*o.at_s) + " s" : " (now)")
            << ", request " << d.request_id() << " (" << audience.matched() << " subscribers)\n";
  // Confirmation: the plant counts what it queued.
  for (;;) {
    std::uint64_t now_applied = 0;
    {
      std::lock_guard lock(mutex);
      now_applied = applied[o.robot];
    }
    if (now_applied > before) {
      std::cout << "robot " << o.robot << " queued it (disturbances " << before << " -> "
                << now_applied << ")\n";
      break;
    }
    if (std::chrono::steady_clock::now() > deadline || interrupted()) {
      return fail(interrupted() ? "waiting for robot " + std::to_string(o.robot) + "'s confirmation"
                                : "robot " + std::to_string(o.robot) +
                                      " did not report the disturbance within " +
                                      formatSeconds(o.wait_s) + " (refused? see the plant's log)");
    }
    sleepUnlessInterrupted(std::chrono::milliseconds(20));
  }
  participant.reset();
  return 0;
}

void addCommonOptions(CLI::App* c, InjectOptions& o) {
  c->add_option("--at", o.at_s, "simulated time of the change [s] (default: now)")
      ->check(CLI::Range(0.0, 1e9));
  c->add_option("--robot", o.robot, "robot id")
      ->check(CLI::Range(1u, 1000000u))
      ->capture_default_str();
  c->add_option("--wait", o.wait_s, "seconds to wait for the robot and the confirmation")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  c->add_option("--subscribers", o.subscribers,
                "send once this many Disturbance subscribers matched (the plant, plus e.g. a "
                "recorder)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  o.dds.addTo(*c);
}

}  // namespace

void addInjectCommand(CLI::App& app, Action& action) {
  auto o = std::make_shared<InjectOptions>();
  CLI::App* c = app.add_subcommand("inject", "Publish a disturbance (payload or friction fault)");
  c->require_subcommand(1);
  c->footer(
      "Examples: nadc inject payload --mass 15 --offset 0.4 --at 10 --robot 1\n"
      "          nadc inject friction --wheel right --factor 10");
  CLI::App* payload = c->add_subcommand("payload", "Add a point mass to the platform");
  payload->add_option("--mass", o->mass_kg, "payload mass [kg]")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  payload->add_option("--offset", o->offset_m, "distance ahead of P_o [m]")
      ->check(CLI::Range(-10.0, 10.0))
      ->capture_default_str();
  addCommonOptions(payload, *o);
  payload->footer("Example: nadc inject payload --mass 15 --offset 0.4 --at 10 --robot 1");
  CLI::App* friction = c->add_subcommand("friction", "Multiply a wheel's viscous friction");
  friction->add_option("--wheel", o->wheel, "right or left")
      ->check(CLI::IsMember({"right", "left"}))
      ->capture_default_str();
  friction->add_option("--factor", o->factor, "friction multiplier")
      ->check(CLI::Range(1e-6, 1000.0))
      ->capture_default_str();
  addCommonOptions(friction, *o);
  friction->footer("Example: nadc inject friction --wheel right --factor 10 --robot 1");
  payload->callback([o, &action] {
    o->kind = "payload";
    action = [o] { return runInject(*o); };
  });
  friction->callback([o, &action] {
    o->kind = "friction";
    action = [o] { return runInject(*o); };
  });
}

}  // namespace nadc::cli

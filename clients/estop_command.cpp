// `nadc estop [--clear]`: an operator's E-stop of a running robot, or the clear of one. The
// plant's command gate latches an E-stop (zero torque) until a clear request and leaves it only
// while nothing would trigger it again; the plant confirms on GateStatus (last_request_id).
// Every announced GateRequest reader (a recorder included) gets the request: CommandAudience.
#include <chrono>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "dds_client.hpp"
#include "nadc/dds/conversions.hpp"
#include "nadc/dds/types.hpp"
#include "nadc/health/command_gate.hpp"

namespace nadc::cli {

namespace {

struct EstopOptions {
  DdsClientOptions dds;
  bool clear{false};
  std::string reason;
  std::uint32_t robot{1};
  double wait_s{10.0};
};

const char* levelName(const msg::GateStatus& s) {
  const auto level = dds::toCore(s.level());
  return level ? gateLevelName(*level) : "unknown";
}

std::string describe(const msg::GateStatus& s) {
  std::ostringstream out;
  out << "gate " << levelName(s) << " at t = " << s.t_s() << " s (E-stops " << s.estops()
      << ", clears " << s.estop_clears() << ", braked intervals " << s.braked_intervals() << ")";
  return out.str();
}

int runEstop(const EstopOptions& o) {
  installInterruptHandler();
  msg::GateRequest r;
  r.robot_id(o.robot);
  r.action(o.clear ? msg::GATE_REQUEST_CLEAR : msg::GATE_REQUEST_ESTOP);
  r.request_id(static_cast<std::uint32_t>(std::chrono::system_clock::now().time_since_epoch() /
                                          std::chrono::milliseconds(1)));
  r.reason(o.reason);
  const char* what = o.clear ? "E-stop clear" : "E-stop";

  // Every object the participant calls back is declared before it, so it outlives it.
  std::mutex mutex;
  std::map<std::uint32_t, msg::GateStatus> newest;  // robot → its newest GateStatus
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<long>(o.wait_s * 1000));
  dds::TakeListener<msg::GateStatus> statuses([&](const msg::GateStatus& s, const auto&) {
    std::lock_guard lock(mutex);
    newest[s.robot_id()] = s;
  });
  CommandAudience audience(dds::topic::kGateRequest);
  auto participant = o.dds.participant("estop", &audience);
  auto& p = *participant;
  p.reader(dds::topicOf<msg::GateStatus>(p, dds::topic::kGateStatus), "command_reader", &statuses);
  audience.makeWriter(p, dds::topicOf<msg::GateRequest>(p, dds::topic::kGateRequest));
  // Every message is composed while the participant lives; it is deleted before printing.
  const auto fail = [&](const std::string& why) {
    const std::string text =
        interrupted() ? "interrupted by " + interruptSignalName() + " while " + why : why;
    participant.reset();
    std::cerr << "nadc estop: " << text << '\n';
    return interrupted() ? 128 + interruptSignal() : 1;
  };
  // waitFor(done): polls the statuses under the lock until done(newest) or the deadline.
  const auto waitFor = [&](const auto& done) {
    for (;;) {
      {
        std::lock_guard lock(mutex);
        if (done(newest)) return true;
      }
      if (std::chrono::steady_clock::now() > deadline || interrupted()) return false;
      sleepUnlessInterrupted(std::chrono::milliseconds(20));
    }
  };

  // The robot must exist: its plant writes GateStatus from its first interval on.
  if (!waitFor([&](const auto& seen) { return seen.count(o.robot) > 0; })) {
    std::string seen;
    {
      std::lock_guard lock(mutex);
      for (const auto& [id, _] : newest) seen += (seen.empty() ? "" : ", ") + std::to_string(id);
    }
    return fail(interrupted()
                    ? "waiting for robot " + std::to_string(o.robot)
                    : "no such robot " + std::to_string(o.robot) + " on domain " +
                          std::to_string(o.dds.domain) +
                          " (GateStatus seen from robots: " + (seen.empty() ? "none" : seen) + ")");
  }
  if (!audience.waitForAudience(1, deadline)) {
    return fail("not every subscriber of " + std::string(dds::topic::kGateRequest) +
                " matched: " + audience.describe());
  }
  if (!audience.deliver(&r, deadline)) {
    return fail(std::string(what) + " not acknowledged by every subscriber (" +
                audience.describe() + ")");
  }
  std::cout << "sent " << what << " to robot " << o.robot << ", request " << r.request_id() << " ("
            << audience.matched() << " subscribers)\n";
  // Confirmation: the plant's GateStatus after the interval that handled the request.
  msg::GateStatus handled;
  if (!waitFor([&](const auto& seen) {
        const auto it = seen.find(o.robot);
        if (it == seen.end() || it->second.last_request_id() != r.request_id()) return false;
        handled = it->second;
        return true;
      })) {
    return fail("robot " + std::to_string(o.robot) + " did not confirm the " + what + " within " +
                std::to_string(o.wait_s) + " s (has its run finished? see the plant's log)");
  }
  participant.reset();
  if (!handled.last_request_done()) {
    std::cerr << "nadc estop: robot " << o.robot << " did not clear its E-stop: what triggered it "
              << "persists (" << describe(handled) << ")\n";
    return 1;
  }
  std::cout << "robot " << o.robot << ": " << describe(handled) << '\n';
  return 0;
}

}  // namespace

void addEstopCommand(CLI::App& app, Action& action) {
  auto o = std::make_shared<EstopOptions>();
  CLI::App* c = app.add_subcommand(
      "estop", "E-stop a robot (zero torque, latched), or clear its E-stop with --clear");
  c->add_flag("--clear", o->clear,
              "clear the E-stop (refused while what triggered it persists; the gate then goes "
              "to Stop and drives again once the commands are usable)");
  c->add_option("--reason", o->reason, "the operator's words, logged by the plant")
      ->check([](const std::string& s) {
        return s.size() <= 128 ? std::string() : "at most 128 characters";
      });
  c->add_option("--robot", o->robot, "robot id")
      ->check(CLI::Range(1u, 1000000u))
      ->capture_default_str();
  c->add_option("--wait", o->wait_s, "seconds to wait for the robot and its confirmation")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  o->dds.addTo(*c);
  c->footer(
      "Examples: nadc estop --robot 1 --reason \"person in the aisle\"\n"
      "          nadc estop --clear --robot 1");
  c->callback([o, &action] { action = [o] { return runEstop(*o); }; });
}

}  // namespace nadc::cli

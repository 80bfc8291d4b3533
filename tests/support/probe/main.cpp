// nadc-test-probe: the command line of the one probe of the script tests (probe.hpp).
//   nadc-test-probe --profile XML --domain D SUBCOMMAND [OPTIONS]
// The options before the subcommand may also follow it (the last --profile given counts, so
// tests/support/lib.sh passes the test's default and a script may override it).
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "nadc/dds/types.hpp"
#include "probe.hpp"

namespace {
void onSignal(int) { nadc::probe::g_stop.store(true); }
}  // namespace

int main(int argc, char** argv) {
  using namespace nadc::probe;
  CLI::App cli{"nadc-test-probe: the DDS probe of the nadc script tests (tests/support/lib.sh)"};
  Common c;
  cli.add_option("--profile", c.profile, "Fast DDS XML profile file")
      ->required()
      ->check(CLI::ExistingFile)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  cli.add_option("--domain", c.domain, "DDS domain id")
      ->required()
      ->check(CLI::Range(0, 232))
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  cli.add_option("--torque-strength", c.torque_strength,
                 "ownership strength of the probe's WheelTorque writers (EXCLUSIVE; the "
                 "controllers' are 100 and 50)")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  cli.require_subcommand(1);

  double duration_s = 30, startup_s = 60;
  std::vector<std::string> signals;
  auto* w = cli.add_subcommand("watch", "print every sample; send signals at given times");
  w->add_option("--duration-s", duration_s, "seconds after the first RobotState")
      ->check(CLI::Range(0.1, 600.0));
  w->add_option("--startup-s", startup_s, "seconds to wait for the first RobotState");
  w->add_option("--signal", signals, "AT_S:KILL|STOP|CONT|TERM:PID (after the first state)");

  std::vector<std::string> topics, modes;
  int count = 50;
  double rate_hz = 100, match_s = 10;
  auto* r = cli.add_subcommand("raw", "malformed payloads under the real type names");
  r->add_option("--topic", topics, "topics")->required();
  r->add_option("--mode", modes, "bad_encap truncated header_only huge_sequence over_bound garbage")
      ->required();
  r->add_option("--count", count, "samples per topic and mode")->check(CLI::Range(1, 10000));
  r->add_option("--rate-hz", rate_hz, "samples per second")->check(CLI::Range(1.0, 2000.0));
  r->add_option("--match-s", match_s, "seconds to wait for a reader per topic");

  std::vector<std::string> cases;
  auto* g = cli.add_subcommand("rogue", "well-formed samples with NaN/Inf or absurd values");
  g->add_option("--case", cases,
                "torque_nan torque_inf torque_huge state_huge state_nan reference_nan "
                "reference_inf")
      ->required();
  g->add_option("--count", count, "samples per case")->check(CLI::Range(1, 10000));
  g->add_option("--rate-hz", rate_hz, "samples per second")->check(CLI::Range(1.0, 2000.0));
  std::vector<int> readers{1, 1, 1};
  g->add_option("--readers", readers,
                "readers to wait for (10 s at most) of WheelTorque, RobotState and Reference")
      ->expected(3);

  std::uint32_t robot_id = 2;
  double flood_s = 10;
  auto* f = cli.add_subcommand("flood", "valid samples of another robot, bounded");
  f->add_option("--robot-id", robot_id, "robot id of the flood")->check(CLI::Range(2u, 1000u));
  f->add_option("--rate-hz", rate_hz, "samples per second per topic")
      ->check(CLI::Range(1.0, 2000.0));
  f->add_option("--duration-s", flood_s, "seconds")->check(CLI::Range(0.1, 30.0));

  MatchOptions o;
  std::string mode = "realtime";
  auto* m = cli.add_subcommand("match", "publish or subscribe one topic, report what happened");
  namespace topic = nadc::dds::topic;
  m->add_option("--topic", o.topic, "nadc topic name")
      ->required()
      ->check(CLI::IsMember({topic::kRobotState, topic::kReference, topic::kWheelTorque,
                             topic::kDiagnostics, topic::kHealth, topic::kDisturbance,
                             topic::kPlanRequest}));
  auto* pub = m->add_flag("--publish", o.publish, "create a writer and write every 20 ms");
  auto* sub = m->add_flag("--subscribe", o.subscribe, "create a reader and count samples");
  pub->excludes(sub);
  m->add_option("--duration-s", o.duration_s, "how long to try [s]")->check(CLI::Range(0.1, 600.0));
  m->add_option("--min-matched", o.min_matched, "remote endpoints that must match")
      ->check(CLI::Range(0, 1000));
  m->add_option("--max-matched", o.max_matched, "more matched remote endpoints fail (exit 7)")
      ->check(CLI::Range(0, 1000));
  m->add_flag("--full-duration", o.full_duration, "subscriber: stay the whole duration");
  m->add_option("--min-received", o.min_received, "samples a subscriber must receive")
      ->check(CLI::Range(0L, 100000000L));
  m->add_option("--qos", o.qos,
                "writer/reader profile of the XML file (default: what the services use)");
  m->add_option("--mode", mode, "QoS of which timing mode to mirror by default")
      ->check(CLI::IsMember({"lockstep", "realtime"}))
      ->capture_default_str();
  m->add_option("--robot-id", o.robot_id, "robot_id of the samples written");

  std::string what = "payload";
  std::uint32_t send_robot = 1;
  double hold_s = 2.0;
  auto* s = cli.add_subcommand("send", "one Disturbance or PlanRequest once a reader matched");
  s->add_option("what", what, "payload, friction, circle or waypoints")
      ->check(CLI::IsMember({"payload", "friction", "circle", "waypoints"}));
  s->add_option("--robot-id", send_robot, "robot id");
  s->add_option("--hold", hold_s, "seconds to keep the writer after the write")
      ->check(CLI::Range(0.0, 60.0));

  for (CLI::App* sc : {w, r, g, f, m, s}) sc->fallthrough();
  try {
    cli.parse(argc, argv);
    if (*m && o.publish == o.subscribe) throw CLI::ValidationError("give --publish or --subscribe");
    o.realtime = mode == "realtime";
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? kDone : kUsage;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    if (*w) return watch(c, duration_s, startup_s, signals);
    if (*r) return raw(c, topics, modes, count, rate_hz, match_s);
    if (*g) return rogue(c, cases, count, rate_hz, readers);
    if (*f) return flood(c, robot_id, rate_hz, flood_s);
    if (*m) return match(c, o);
    return send(c, what, send_robot, hold_s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nadc-test-probe: %s\n", e.what());
    return kFailed;
  }
}

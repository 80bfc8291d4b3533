// `nadc echo TOPIC`: the samples of one topic, human-readable or one JSON object per line.
#include <atomic>
#include <iostream>
#include <mutex>

#include "commands.hpp"
#include "dds_client.hpp"
#include "topic_catalog.hpp"

namespace nadc::cli {

namespace {

struct EchoOptions {
  DdsClientOptions dds;
  std::string topic;
  std::int64_t robot{-1};
  std::int64_t count{0};
  bool json{false};
  double timeout_s{0};
};

int runEcho(const EchoOptions& o) {
  const TopicInfo& topic = findTopic(o.topic);  // unknown topic: error before any DDS
  installInterruptHandler();
  std::mutex out_mutex;
  std::atomic<std::int64_t> printed{0};
  std::atomic<bool> done{false};
  auto participant = o.dds.participant("echo");
  TopicTap tap(*participant, topic, [&](const TopicInfo&, TapSample&& s) {
    if (done.load() || (o.robot >= 0 && s.robot_id != static_cast<std::uint32_t>(o.robot))) return;
    std::lock_guard lock(out_mutex);
    if (o.count > 0 && printed.load() >= o.count) return;
    if (o.json) {
      std::cout << s.value.dump() << '\n';
    } else {
      std::cout << "--- " << topic.name << '\n' << humanText(s.value);
    }
    std::cout.flush();
    if (o.count > 0 && printed.fetch_add(1) + 1 >= o.count) done.store(true);
    if (o.count == 0) printed.fetch_add(1);
  });
  std::cerr << "echo " << topic.name << " (" << topic.type_name << ") on domain " << o.dds.domain
            << (o.robot >= 0 ? ", robot " + std::to_string(o.robot) : std::string())
            << "; Ctrl-C to stop\n";
  const auto start = std::chrono::steady_clock::now();
  while (!done.load() && sleepUnlessInterrupted(std::chrono::milliseconds(50))) {
    const double waited =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (o.timeout_s > 0 && printed.load() == 0 && waited > o.timeout_s) {
      done.store(true);
      const auto matched = tap.matchedWriters();  // the reader dies with the participant
      participant.reset();
      std::cerr << "nadc echo: no sample on " << topic.name
                << (o.robot >= 0 ? " from robot " + std::to_string(o.robot) : std::string())
                << " within " << o.timeout_s << " s (publishers matched: " << matched << ")\n";
      return 1;
    }
  }
  done.store(true);
  participant.reset();
  return 0;
}

}  // namespace

void addEchoCommand(CLI::App& app, Action& action) {
  auto o = std::make_shared<EchoOptions>();
  CLI::App* c = app.add_subcommand("echo", "Print the samples of a topic");
  c->add_option("topic", o->topic,
                "topic name or type (RobotState, Reference, WheelTorque, EstimatorDiagnostics, "
                "HealthStatus, Disturbance, PlanRequest)")
      ->required();
  c->add_option("--robot", o->robot, "only this robot id")->check(CLI::Range(0, 1000000));
  c->add_option("--count", o->count, "stop after N samples (0: until Ctrl-C)")
      ->check(CLI::Range(0, 1000000000));
  c->add_flag("--json", o->json, "one JSON object per line");
  c->add_option("--timeout", o->timeout_s, "fail if no sample arrives within S seconds (0: wait)")
      ->check(CLI::Range(0.0, 1e6));
  o->dds.addTo(*c);
  c->footer("Example: nadc echo EstimatorDiagnostics --robot 1 --count 5 --json");
  c->callback([o, &action] { action = [o] { return runEcho(*o); }; });
}

}  // namespace nadc::cli

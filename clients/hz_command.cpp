// `nadc hz TOPIC`: arrival rate and period jitter of a topic, per robot, once per window.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <mutex>

#include "commands.hpp"
#include "dds_client.hpp"
#include "nadc/health/period_stats.hpp"
#include "topic_catalog.hpp"

namespace nadc::cli {

namespace {

struct HzOptions {
  DdsClientOptions dds;
  std::string topic;
  std::int64_t robot{-1};
  double window_s{1.0};
  int windows{0};
  double timeout_s{0};
};

int runHz(const HzOptions& o) {
  const TopicInfo& topic = findTopic(o.topic);
  installInterruptHandler();
  std::mutex mutex;
  std::map<std::uint32_t, PeriodWindow> robots;
  const auto start = std::chrono::steady_clock::now();
  const auto seconds = [&](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(t - start).count();
  };
  // Only live samples count: a durable writer sends its history to a new reader in one burst
  // at connect, samples written (source timestamp, same host clock) before this reader
  // existed. 10 ms of margin for the clock reads (a live sample at 1 kHz is 1 ms apart).
  const double opened_s =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count() -
      0.01;
  std::uint64_t history = 0;
  auto participant = o.dds.participant("hz");
  TopicTap tap(*participant, topic, [&](const TopicInfo&, TapSample&& s) {
    if (o.robot >= 0 && s.robot_id != static_cast<std::uint32_t>(o.robot)) return;
    std::lock_guard lock(mutex);
    if (!isLiveSample(s.source_s, opened_s)) {
      ++history;
      return;
    }
    robots[s.robot_id].add(seconds(s.received));
  });
  std::cerr << "rate of " << topic.name << " every " << o.window_s << " s; Ctrl-C to stop\n";
  int printed = 0;
  bool any = false;
  const auto window = std::chrono::milliseconds(static_cast<long>(o.window_s * 1000));
  const auto opened = std::chrono::steady_clock::now();
  const auto give_up = opened + std::chrono::milliseconds(static_cast<long>(o.timeout_s * 1000));
  auto next_report = opened + window;
  bool seen = false;  // a live sample arrived (then --timeout no longer applies)
  // Wake at the window's end, or earlier at --timeout while nothing has arrived yet.
  const auto wake = [&] {
    const bool waiting = o.timeout_s > 0 && !seen && next_report > give_up;
    return waiting ? std::max(give_up, std::chrono::steady_clock::now()) : next_report;
  };
  while (sleepUnlessInterrupted(remaining(wake()))) {
    std::lock_guard lock(mutex);
    const auto now = std::chrono::steady_clock::now();
    if (now < next_report) {             // woken early: for --timeout, or a short sleep
      if (!robots.empty()) seen = true;  // a sample came: report at the window's end
      if (seen || o.timeout_s <= 0 || now < give_up) continue;
      participant.reset();
      std::cerr << "nadc hz: no sample on " << topic.name << " within " << o.timeout_s << " s\n";
      return 1;
    }
    next_report += window;
    if (history > 0) {
      std::cout << topic.short_name << ": " << history
                << " sample(s) of the writers' history (written before this reader) not counted\n";
      history = 0;
    }
    if (robots.empty()) {
      if (o.timeout_s > 0 && seconds(std::chrono::steady_clock::now()) > o.timeout_s) {
        participant.reset();
        std::cerr << "nadc hz: no sample on " << topic.name << " within " << o.timeout_s << " s\n";
        return 1;
      }
      std::cout << topic.short_name << ": no sample yet\n" << std::flush;
      continue;
    }
    for (auto& [id, w] : robots) {
      char line[256];
      std::snprintf(line, sizeof line,
                    "%s robot %u: %8.2f Hz  period %7.3f ms  jitter (sd) %7.3f ms  min %7.3f  "
                    "max %7.3f ms  (%llu samples)",
                    topic.short_name.c_str(), id, w.rateHz(), w.meanS() * 1e3, w.stddevS() * 1e3,
                    w.minS() * 1e3, w.maxS() * 1e3, static_cast<unsigned long long>(w.arrivals()));
      std::cout << line << '\n';
      any = any || w.arrivals() > 0;
      w.reset();
    }
    std::cout << std::flush;
    if (o.windows > 0 && ++printed >= o.windows) break;
  }
  participant.reset();
  return any || o.windows == 0 ? 0 : 1;
}

}  // namespace

void addHzCommand(CLI::App& app, Action& action) {
  auto o = std::make_shared<HzOptions>();
  CLI::App* c = app.add_subcommand("hz", "Rate and period jitter of a topic");
  c->add_option("topic", o->topic, "topic name or type, e.g. RobotState")->required();
  c->add_option("--robot", o->robot, "only this robot id")->check(CLI::Range(0, 1000000));
  c->add_option("--window", o->window_s, "seconds per report")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  c->add_option("--windows", o->windows, "stop after N reports (0: until Ctrl-C)")
      ->check(CLI::Range(0, 1000000));
  c->add_option("--timeout", o->timeout_s, "fail if no sample arrives within S seconds")
      ->check(CLI::Range(0.0, 1e6));
  o->dds.addTo(*c);
  c->footer("Example: nadc hz RobotState --window 2");
  c->callback([o, &action] { action = [o] { return runHz(*o); }; });
}

}  // namespace nadc::cli

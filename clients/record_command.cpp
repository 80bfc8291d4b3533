// `nadc record --out DIR`: every topic to DIR/<Type>.csv (header row, one row per sample), and
// DIR/trace_robot<N>.csv in docs/MODEL.md's trace format when RobotState, Reference and WheelTorque
// were recorded for a robot (assembled as it goes: memory stays bounded, see
// trace_assembler.hpp).
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>

#include "commands.hpp"
#include "dds_client.hpp"
#include "nadc/scenario/scenario.hpp"
#include "topic_catalog.hpp"
#include "trace_assembler.hpp"

namespace nadc::cli {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

struct RecordOptions {
  DdsClientOptions dds;
  std::string out_dir;
  double duration_s{0};
};

/// One CSV file per topic; the header comes from the first sample.
struct TopicFile {
  std::ofstream out;
  std::vector<std::string> columns;
  std::uint64_t rows{0};
};

int runRecord(const RecordOptions& o) {
  fs::create_directories(o.out_dir);
  installInterruptHandler();
  std::mutex mutex;
  std::map<std::string, TopicFile> files;
  std::map<std::uint32_t, TraceAssembler> traces;
  const RobotParams nominal = paperScenario().robot;
  std::string write_error;
  const auto on_sample = [&](const TopicInfo& topic, TapSample&& s) {
    std::lock_guard lock(mutex);
    TopicFile& f = files[topic.short_name];
    const auto cells = flatten(s.value);
    if (!f.out.is_open()) {
      const fs::path path = fs::path(o.out_dir) / (topic.short_name + ".csv");
      f.out.open(path);
      if (!f.out) {
        write_error = "cannot write " + path.string();
        return;
      }
      for (std::size_t i = 0; i < cells.size(); ++i) {
        f.columns.push_back(cells[i].first);
        f.out << (i ? "," : "") << cells[i].first;
      }
      f.out << '\n';
    }
    // Columns by name: a sample with a longer sequence (p_diag, waypoints) keeps the header's.
    std::map<std::string, const std::string*> by_name;
    for (const auto& [name, value] : cells) by_name[name] = &value;
    for (std::size_t i = 0; i < f.columns.size(); ++i) {
      const auto it = by_name.find(f.columns[i]);
      f.out << (i ? "," : "") << (it == by_name.end() ? "" : csvCell(*it->second));
    }
    f.out << '\n';
    ++f.rows;
    auto t = traces.find(s.robot_id);
    if (t == traces.end()) {
      const fs::path path =
          fs::path(o.out_dir) / ("trace_robot" + std::to_string(s.robot_id) + ".csv");
      t = traces.try_emplace(s.robot_id, path.string(), nominal).first;
    }
    try {
      t->second.add(topic.short_name, s.value,
                    std::chrono::duration<double>(s.received.time_since_epoch()).count());
    } catch (const std::exception& e) {
      write_error = e.what();
    }
  };

  auto participant = o.dds.participant("record");
  std::vector<std::unique_ptr<TopicTap>> taps;
  for (const TopicInfo& t : topicCatalog()) {
    taps.push_back(std::make_unique<TopicTap>(*participant, t, on_sample));
  }
  std::cerr << "recording every nadc topic on domain " << o.dds.domain << " to " << o.out_dir
            << (o.duration_s > 0 ? " for " + std::to_string(o.duration_s) + " s" : "")
            << "; Ctrl-C to stop\n";
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  const auto start = std::chrono::steady_clock::now();
  double last_print = 0;
  for (;;) {
    if (!sleepUnlessInterrupted(std::chrono::milliseconds(100))) break;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (o.duration_s > 0 && elapsed >= o.duration_s) break;
    if (elapsed - last_print >= (tty ? 0.5 : 5.0)) {
      last_print = elapsed;
      std::string line;
      {
        std::lock_guard lock(mutex);
        for (const auto& [name, f] : files) line += " " + name + " " + std::to_string(f.rows);
      }
      std::cerr << (tty ? "\r" : "") << "recorded " << static_cast<int>(elapsed)
                << " s:" << (line.empty() ? " nothing yet" : line) << (tty ? "   " : "\n")
                << std::flush;
    }
  }
  participant.reset();  // stops the callbacks
  if (tty) std::cerr << '\n';
  if (!write_error.empty()) throw std::runtime_error(write_error);
  std::uint64_t total = 0;
  for (auto& [name, f] : files) {
    f.out.close();
    total += f.rows;
    std::cout << "  " << name << ".csv: " << f.rows << " rows\n";
  }
  for (auto& [id, t] : traces) {
    t.finish();
    if (t.rows() == 0) continue;
    std::cout << "  trace_robot" << id << ".csv: " << t.rows() << " rows (k = " << t.firstK()
              << " … " << t.lastK() << ")";
    if (t.incomplete() > 0) std::cout << ", " << t.incomplete() << " steps incomplete";
    std::cout << '\n';
  }
  if (total == 0) {
    std::cerr << "nadc record: no sample on domain " << o.dds.domain
              << " (is the system running there?)\n";
    return 1;
  }
  return 0;
}

}  // namespace

void addRecordCommand(CLI::App& app, Action& action) {
  auto o = std::make_shared<RecordOptions>();
  CLI::App* c = app.add_subcommand("record", "Record every topic to CSV (and the run's trace)");
  c->add_option("--out", o->out_dir, "output directory (created if missing)")->required();
  c->add_option("--duration", o->duration_s, "seconds to record (0: until Ctrl-C)")
      ->check(CLI::Range(0.0, 1e7));
  o->dds.addTo(*c);
  c->footer("Example: nadc record --out run1/ --duration 60 && nadc plot run1/");
  c->callback([o, &action] { action = [o] { return runRecord(*o); }; });
}

}  // namespace nadc::cli

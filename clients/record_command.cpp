// `nadc record --out DIR`: every topic to DIR/<Type>.csv (header row, one row per sample), and
// DIR/trace_robot<N>.csv in MODEL.md's trace format when RobotState, Reference and WheelTorque
// were recorded for a robot.
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>

#include "commands.hpp"
#include "dds_client.hpp"
#include "nadc/common/trace_csv.hpp"
#include "nadc/simulation.hpp"
#include "topic_catalog.hpp"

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

struct RobotTrace {
  std::map<long, json> states, references, torques, diagnostics;
};

double at(const json& a, std::size_t i) {
  return a.at(i).is_number() ? a.at(i).get<double>() : NAN;
}

std::vector<TraceRow> buildTrace(const RobotTrace& r, const RobotParams& nominal) {
  std::vector<TraceRow> rows;
  for (const auto& [k, s] : r.states) {
    const auto ref = r.references.find(k);
    const auto torque = r.torques.find(k);
    if (ref == r.references.end() || torque == r.torques.end()) continue;
    PlantState x;
    for (int i = 0; i < 7; ++i) x(i) = at(s["true_state"], static_cast<std::size_t>(i));
    ReferencePoint rp;
    const json& now = ref->second["ref_now"];
    rp.pose = Vec3{at(now["pose"], 0), at(now["pose"], 1), at(now["pose"], 2)};
    rp.v_mps = now["v_mps"].get<double>();
    rp.omega_radps = now["omega_radps"].get<double>();
    ControllerOutput out;
    out.tau_Nm = Vec2{at(torque->second["tau_Nm"], 0), at(torque->second["tau_Nm"], 1)};
    out.tau_cmd_Nm = Vec2{at(torque->second["tau_cmd_Nm"], 0), at(torque->second["tau_cmd_Nm"], 1)};
    if (const auto d = r.diagnostics.find(k); d != r.diagnostics.end()) {
      const json& j = d->second;
      out.innovation_Nm = Vec2{at(j["innovation_Nm"], 0), at(j["innovation_Nm"], 1)};
      out.nis = j["nis"].is_number() ? j["nis"].get<double>() : NAN;
      out.p_diag_mean = j["p_diag_mean"].is_number() ? j["p_diag_mean"].get<double>() : NAN;
      out.p_trace = j["p_trace"].is_number() ? j["p_trace"].get<double>() : NAN;
      out.G_hat(0, 0) = out.G_hat(1, 1) = j["g1"].get<double>();
      out.G_hat(0, 1) = out.G_hat(1, 0) = j["g2"].get<double>();
      out.nu_c_now = Vec2{at(j["nu_c_now_radps"], 0), at(j["nu_c_now_radps"], 1)};
    }
    // The torque applied on [t_k, t_{k+1}) is what the plant reports at k+1.
    Vec2 applied = out.tau_Nm;
    if (const auto next = r.states.find(k + 1); next != r.states.end()) {
      applied = Vec2{at(next->second["tau_applied_Nm"], 0), at(next->second["tau_applied_Nm"], 1)};
    }
    TraceRow row = makeTraceRow(k, s["t_s"].get<double>(), x, rp, out, applied, nominal);
    row.v_r = rp.v_mps;
    row.omega_r = rp.omega_radps;
    rows.push_back(row);
  }
  return rows;
}

int runRecord(const RecordOptions& o) {
  fs::create_directories(o.out_dir);
  installInterruptHandler();
  std::mutex mutex;
  std::map<std::string, TopicFile> files;
  std::map<std::uint32_t, RobotTrace> traces;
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
    const long k = s.value.contains("k") ? s.value["k"].get<long>() : -1;
    RobotTrace& t = traces[s.robot_id];
    if (topic.short_name == "RobotState") t.states[k] = std::move(s.value);
    if (topic.short_name == "Reference") t.references[k] = std::move(s.value);
    if (topic.short_name == "WheelTorque") t.torques[k] = std::move(s.value);
    if (topic.short_name == "EstimatorDiagnostics") t.diagnostics[k] = std::move(s.value);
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
  const RobotParams nominal = paperScenario().robot;
  for (const auto& [id, t] : traces) {
    if (t.states.empty() || t.references.empty() || t.torques.empty()) continue;
    const std::vector<TraceRow> rows = buildTrace(t, nominal);
    if (rows.empty()) continue;
    const std::string path =
        (fs::path(o.out_dir) / ("trace_robot" + std::to_string(id) + ".csv")).string();
    writeTraceCsv(path, rows);
    std::cout << "  trace_robot" << id << ".csv: " << rows.size() << " rows (k = " << rows.front().k
              << " … " << rows.back().k << ")\n";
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

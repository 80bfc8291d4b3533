// nadc-test-probe watch (probe.hpp): subscribes RobotState, WheelTorque, EstimatorDiagnostics
// and HealthStatus and prints one line per sample of robot 1 (times on the steady clock, the
// clock of the plant's sent_ns); optionally sends signals to a PID at given times after the
// first RobotState, so the kill instant and the samples share one clock:
//   S recv_ns k t_s tau_r tau_l stale_intervals late_commands sent_ns
//   T recv_ns k tau_r tau_l state_sent_ns sent_ns          (WheelTorque of robot 1)
//   D recv_ns k dropped_samples rejected_inputs missing_reference |e_k|
//   H recv_ns service level deadline_missed liveliness_lost stale dropped codes
//   K ns signal pid                                         (a signal sent)
//   Q recv_ns topic deadline_total get_key_value_rc robot   (requested deadline missed)
//   L recv_ns topic alive not_alive not_alive_change        (liveliness changed)
// Read by tests/fault/analyse.py. Exit 3: no RobotState within --startup-s.
#include <signal.h>
#include <sys/types.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "nadc/dds/participant.hpp"
#include "nadc/dds/service.hpp"
#include "nadc/dds/types.hpp"
#include "probe.hpp"

namespace nadc::probe {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace msg = nadc::msg;
namespace topic = nadc::dds::topic;

template <class Msg>
class PrintListener : public fdds::DataReaderListener {
 public:
  explicit PrintListener(std::function<void(const Msg&)> print) : print_(std::move(print)) {}
  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) print_(sample_);
    }
  }

 private:
  std::function<void(const Msg&)> print_;
  Msg sample_;
};

/// A PrintListener that also prints what DDS reports about the topic's writers, as an
/// independent reader with the services' QoS sees it:
///   Q recv_ns topic deadline_total get_key_value_rc robot     (requested deadline missed)
///   L recv_ns topic alive not_alive not_alive_change            (liveliness changed)
template <class Msg>
class QosPrintListener : public PrintListener<Msg> {
 public:
  QosPrintListener(std::string name, std::function<void(const Msg&)> print,
                   std::function<void(const std::string&)> line)
      : PrintListener<Msg>(std::move(print)), name_(std::move(name)), line_(std::move(line)) {}
  void on_requested_deadline_missed(fdds::DataReader* reader,
                                    const fdds::RequestedDeadlineMissedStatus& s) override {
    Msg key;
    const ReturnCode_t rc = reader->get_key_value(&key, s.last_instance_handle);
    line_("Q " + std::to_string(nowNs()) + " " + name_ + " " + std::to_string(s.total_count) + " " +
          std::to_string(rc()) + " " + std::to_string(key.robot_id()) + "\n");
  }
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) override {
    line_("L " + std::to_string(nowNs()) + " " + name_ + " " + std::to_string(s.alive_count) + " " +
          std::to_string(s.not_alive_count) + " " + std::to_string(s.not_alive_count_change) +
          "\n");
  }

 private:
  std::string name_;
  std::function<void(const std::string&)> line_;
};

struct SignalPlan {
  double at_s;
  int signal;
  pid_t pid;
  bool sent{false};
};

int signalNumber(const std::string& name) {
  if (name == "KILL") return SIGKILL;
  if (name == "STOP") return SIGSTOP;
  if (name == "CONT") return SIGCONT;
  if (name == "TERM") return SIGTERM;
  return -1;
}

}  // namespace

int watch(const Common& c, double duration_s, double startup_s,
          const std::vector<std::string>& signal_specs) {
  std::vector<SignalPlan> plan;
  for (const std::string& spec : signal_specs) {  // AT_S:SIG:PID
    const auto a = spec.find(':');
    const auto b = spec.rfind(':');
    if (a == std::string::npos || b == a) return kUsage;
    const int sig = signalNumber(spec.substr(a + 1, b - a - 1));
    if (sig < 0) return kUsage;
    plan.push_back(
        {std::stod(spec.substr(0, a)), sig, static_cast<pid_t>(std::stol(spec.substr(b + 1)))});
  }
  std::mutex out;
  std::atomic<std::int64_t> first_state_ns{0};
  const auto line = [&out](const std::string& text) {
    std::lock_guard lock(out);
    std::fputs(text.c_str(), stdout);
    std::fflush(stdout);
  };
  PrintListener<msg::RobotState> states([&](const msg::RobotState& s) {
    if (s.robot_id() != 1) return;
    const std::int64_t t = nowNs();
    std::int64_t zero = 0;
    first_state_ns.compare_exchange_strong(zero, t);
    char buf[256];
    std::snprintf(
        buf, sizeof buf, "S %lld %lld %.3f %.17g %.17g %llu %llu %lld\n", static_cast<long long>(t),
        static_cast<long long>(s.k()), s.t_s(), s.tau_applied_Nm()[0], s.tau_applied_Nm()[1],
        static_cast<unsigned long long>(s.stale_intervals()),
        static_cast<unsigned long long>(s.late_commands()), static_cast<long long>(s.sent_ns()));
    line(buf);
  });
  QosPrintListener<msg::WheelTorque> torques(
      "WheelTorque",
      [&](const msg::WheelTorque& w) {
        if (w.robot_id() != 1) return;
        char buf[256];
        std::snprintf(buf, sizeof buf, "T %lld %lld %.17g %.17g %lld %lld\n",
                      static_cast<long long>(nowNs()), static_cast<long long>(w.k()), w.tau_Nm()[0],
                      w.tau_Nm()[1], static_cast<long long>(w.state_sent_ns()),
                      static_cast<long long>(w.sent_ns()));
        line(buf);
      },
      line);
  PrintListener<msg::EstimatorDiagnostics> diags([&](const msg::EstimatorDiagnostics& d) {
    if (d.robot_id() != 1) return;
    char buf[256];
    const auto& e = d.tracking_error();
    std::snprintf(buf, sizeof buf, "D %lld %lld %llu %llu %llu %.6g\n",
                  static_cast<long long>(nowNs()), static_cast<long long>(d.k()),
                  static_cast<unsigned long long>(d.dropped_samples()),
                  static_cast<unsigned long long>(d.rejected_inputs()),
                  static_cast<unsigned long long>(d.missing_reference()),
                  std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]));
    line(buf);
  });
  PrintListener<msg::HealthStatus> health([&](const msg::HealthStatus& h) {
    if (h.robot_id() != 1) return;
    std::string codes;
    for (const msg::HealthReason& r : h.reasons()) {
      codes += (codes.empty() ? "" : ",") + r.code().to_string();
    }
    static const char* const levels[] = {"OK", "DEGRADED", "FAULT"};
    char buf[512];
    std::snprintf(
        buf, sizeof buf, "H %lld %s %s %llu %llu %llu %llu %s\n", static_cast<long long>(nowNs()),
        h.service().c_str(), levels[std::min<int>(static_cast<int>(h.level()), 2)],
        static_cast<unsigned long long>(h.deadline_missed()),
        static_cast<unsigned long long>(h.liveliness_lost()),
        static_cast<unsigned long long>(h.stale_intervals()),
        static_cast<unsigned long long>(h.dropped_samples()), codes.empty() ? "-" : codes.c_str());
    line(buf);
  });

  nadc::dds::Participant p(c.profile, c.domain, "fault_watch");
  const auto qos = nadc::dds::qosProfiles(/*realtime=*/true);
  p.reader(nadc::dds::topicOf<msg::RobotState>(p, topic::kRobotState), qos.control_reader, &states);
  p.reader(nadc::dds::topicOf<msg::WheelTorque>(p, topic::kWheelTorque), qos.torque_reader,
           &torques);
  p.reader(nadc::dds::topicOf<msg::EstimatorDiagnostics>(p, topic::kDiagnostics), qos.stream_reader,
           &diags);
  p.reader(nadc::dds::topicOf<msg::HealthStatus>(p, topic::kHealth), qos.command_reader, &health);

  const auto startup_end = Clock::now() + seconds(startup_s);
  while (first_state_ns.load() == 0) {
    if (g_stop.load() || Clock::now() > startup_end) {
      line("watch: no RobotState\n");
      return kNothing;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const std::int64_t t0 = first_state_ns.load();
  const auto elapsed_s = [t0] { return static_cast<double>(nowNs() - t0) * 1e-9; };
  while (!g_stop.load() && elapsed_s() < duration_s) {
    for (SignalPlan& s : plan) {
      if (s.sent || elapsed_s() < s.at_s) continue;
      const std::int64_t t = nowNs();
      ::kill(s.pid, s.signal);
      s.sent = true;
      line("K " + std::to_string(t) + " " + std::to_string(s.signal) + " " + std::to_string(s.pid) +
           "\n");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  line("watch: done\n");
  return kDone;
}

}  // namespace nadc::probe

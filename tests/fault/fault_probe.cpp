// fault_probe: the DDS side of the fault tests (tests/fault/*.sh). One participant created, like
// every nadc participant, from the "nadc_participant" profile (nadc::dds::Participant), on the
// test's own domain, inside the test's private network namespace. Subcommands:
//
//   watch  subscribes RobotState, WheelTorque, EstimatorDiagnostics and HealthStatus and prints
//          one line per sample (times on the steady clock, the clock of the plant's sent_ns);
//          optionally sends signals to a PID at given times after the first RobotState, so the
//          kill instant and the samples share one clock:
//            S recv_ns k t_s tau_r tau_l stale_intervals late_commands sent_ns
//            T recv_ns k tau_r tau_l state_sent_ns sent_ns          (WheelTorque of robot 1)
//            D recv_ns k dropped_samples rejected_inputs missing_reference |e_k|
//            H recv_ns service level deadline_missed liveliness_lost stale dropped codes
//            K ns signal pid                                         (a signal sent)
//   raw    registers a raw-bytes type under each real type name and publishes malformed
//          payloads (bad encapsulation, truncated, header only, oversized sequence length)
//          on the real topics; prints "raw: topic=... mode=... written=... matched=..."
//   rogue  publishes well-formed samples with NaN/Inf or absurd values on the real topics
//   flood  publishes valid samples of another robot at a given rate for a bounded time
//
// Exit codes: 0 done, 2 usage, 3 nothing to observe (no RobotState, no reader matched).
#include <fastcdr/Cdr.h>
#include <signal.h>
#include <sys/types.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "nadc/dds/participant.hpp"
#include "nadc/dds/service.hpp"
#include "nadc/dds/types.hpp"

namespace {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
namespace msg = nadc::msg;
namespace topic = nadc::dds::topic;
using Clock = std::chrono::steady_clock;

enum Exit : int { kDone = 0, kUsage = 2, kNothing = 3 };

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

std::int64_t nowNs() { return nadc::dds::steadyNowNs(); }

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

struct Common {
  std::string profile;
  int domain{0};
};

/// The QoS profile a writer of `name` needs to match the services' readers (deadline and
/// liveliness on the control topics, durability on commands).
std::string writerProfileOf(const std::string& name) {
  if (name == topic::kRobotState || name == topic::kWheelTorque) return "realtime_control_writer";
  if (name == topic::kDisturbance || name == topic::kPlanRequest || name == topic::kHealth) {
    return "command_writer";
  }
  return "realtime_writer";
}

/// A listener that prints every valid sample with `print`.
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

// ---------------------------------------------------------------------------------- watch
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
  p.reader(nadc::dds::topicOf<msg::WheelTorque>(p, topic::kWheelTorque), qos.control_reader,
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

// ------------------------------------------------------------------------------------ raw
/// Whatever bytes it is given, under a real type name: a payload the real type cannot read.
struct RawSample {
  std::vector<unsigned char> bytes;  ///< the whole payload, encapsulation header included
  std::uint32_t robot_id{1};
};

class RawType : public fdds::TopicDataType {
 public:
  static constexpr std::uint32_t kMaxBytes = 16384;
  explicit RawType(const std::string& name) {
    setName(name.c_str());
    m_typeSize = kMaxBytes + 4;
    m_isGetKeyDefined = true;  // the real types are keyed: the topic kinds must match
  }
  bool serialize(void* data, rtps::SerializedPayload_t* payload) override {
    const auto* s = static_cast<RawSample*>(data);
    if (s->bytes.size() > payload->max_size) return false;
    if (!s->bytes.empty()) std::memcpy(payload->data, s->bytes.data(), s->bytes.size());
    payload->length = static_cast<std::uint32_t>(s->bytes.size());
    payload->encapsulation = CDR_LE;
    return true;
  }
  bool deserialize(rtps::SerializedPayload_t* payload, void* data) override {
    auto* s = static_cast<RawSample*>(data);
    s->bytes.assign(payload->data, payload->data + payload->length);
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    const auto* s = static_cast<RawSample*>(data);
    return [s] { return static_cast<std::uint32_t>(s->bytes.size()); };
  }
  void* createData() override { return new RawSample(); }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
  bool getKey(void* data, rtps::InstanceHandle_t* handle, bool) override {
    // The key hash the generated types compute for a robot_id key: big-endian, zero padded.
    const auto* s = static_cast<RawSample*>(data);
    std::memset(handle->value, 0, sizeof handle->value);
    handle->value[0] = static_cast<rtps::octet>(s->robot_id >> 24);
    handle->value[1] = static_cast<rtps::octet>(s->robot_id >> 16);
    handle->value[2] = static_cast<rtps::octet>(s->robot_id >> 8);
    handle->value[3] = static_cast<rtps::octet>(s->robot_id);
    return true;
  }
};

/// The real serialisation of `sample` (encapsulation header included).
template <class PubSubType, class Msg>
std::vector<unsigned char> serialized(Msg sample) {
  PubSubType type;
  rtps::SerializedPayload_t payload(type.m_typeSize);
  if (!type.serialize(&sample, &payload)) throw std::runtime_error("cannot serialise");
  return {payload.data, payload.data + payload.length};
}

constexpr double kMarker = 1234567.890625;       ///< a double that is exactly representable
constexpr std::uint32_t kHugeLength = 1u << 20;  ///< a sequence length beyond any payload

/// Offset in `bytes` of the uint32 length of the sequence whose first element is kMarker.
std::size_t sequenceLengthOffset(const std::vector<unsigned char>& bytes, std::uint32_t length) {
  for (std::size_t i = 8; i + 8 <= bytes.size(); ++i) {
    double d;
    std::memcpy(&d, &bytes[i], 8);
    if (d != kMarker) continue;
    for (std::size_t j = i - 4; j + 8 >= i && j >= 4; --j) {
      std::uint32_t n;
      std::memcpy(&n, &bytes[j], 4);
      if (n == length) return j;
    }
  }
  throw std::runtime_error("sequence length not found");
}

struct RawTopic {
  std::string topic;
  std::string type_name;
  std::vector<unsigned char> valid;  ///< a valid serialised sample of robot 1
  long sequence_length_at{-1};       ///< offset of a sequence length field, -1: no sequence
};

std::vector<RawTopic> rawTopics() {
  std::vector<RawTopic> all;
  {
    msg::RobotState s;
    s.robot_id(1);
    s.k(5);
    all.push_back({topic::kRobotState, msg::RobotStatePubSubType().getName(),
                   serialized<msg::RobotStatePubSubType>(s)});
  }
  {
    msg::WheelTorque w;
    w.robot_id(1);
    w.k(5);
    all.push_back({topic::kWheelTorque, msg::WheelTorquePubSubType().getName(),
                   serialized<msg::WheelTorquePubSubType>(w)});
  }
  {
    msg::Reference r;
    r.robot_id(1);
    r.k(5);
    all.push_back({topic::kReference, msg::ReferencePubSubType().getName(),
                   serialized<msg::ReferencePubSubType>(r)});
  }
  {
    msg::EstimatorDiagnostics d;
    d.robot_id(1);
    d.k(5);
    d.p_diag({kMarker, kMarker, kMarker});
    RawTopic t{topic::kDiagnostics, msg::EstimatorDiagnosticsPubSubType().getName(),
               serialized<msg::EstimatorDiagnosticsPubSubType>(d)};
    t.sequence_length_at = static_cast<long>(sequenceLengthOffset(t.valid, 3));
    all.push_back(t);
  }
  {
    msg::PlanRequest p;
    p.robot_id(1);
    p.plan_id(1000000);
    p.kind(msg::PLAN_WAYPOINTS);
    msg::Waypoint w;
    w.x_m(kMarker);
    w.y_m(kMarker);
    p.waypoints({w, w, w});
    RawTopic t{topic::kPlanRequest, msg::PlanRequestPubSubType().getName(),
               serialized<msg::PlanRequestPubSubType>(p)};
    t.sequence_length_at = static_cast<long>(sequenceLengthOffset(t.valid, 3));
    all.push_back(t);
  }
  {
    msg::Disturbance d;
    d.robot_id(1);
    all.push_back({topic::kDisturbance, msg::DisturbancePubSubType().getName(),
                   serialized<msg::DisturbancePubSubType>(d)});
  }
  return all;
}

/// The malformed payload of `mode` made from a valid one; empty when not applicable.
std::vector<unsigned char> malformed(const RawTopic& t, const std::string& mode) {
  std::vector<unsigned char> b = t.valid;
  if (mode == "bad_encap") {
    b[0] = 0x7f;  // no such representation identifier
    b[1] = 0x7e;
  } else if (mode == "truncated") {
    b.resize(4 + (b.size() - 4) / 2);
  } else if (mode == "header_only") {
    b.resize(4);
  } else if (mode == "huge_sequence") {
    // Far beyond the payload and the IDL bound (fastcdr 1.0.26 compares the element count
    // with the bytes left before it resizes, so this must throw, not allocate).
    if (t.sequence_length_at < 0) return {};
    std::memcpy(&b[static_cast<std::size_t>(t.sequence_length_at)], &kHugeLength, 4);
  } else if (mode == "over_bound") {
    // A sequence one element past its IDL bound, every element present. Not on PlanRequest:
    // there the elements (kMarker m) would make a real, absurd plan if it were accepted.
    if (t.sequence_length_at < 0 || t.topic == topic::kPlanRequest) return {};
    const std::size_t at = static_cast<std::size_t>(t.sequence_length_at);
    const std::uint32_t old_n = 3;
    const std::size_t element = t.topic == topic::kPlanRequest ? 16 : 8;
    const std::uint32_t bound = t.topic == topic::kPlanRequest ? 256 : 100;
    const std::uint32_t n = bound + 1;
    std::vector<unsigned char> elements(element * n);
    for (std::size_t i = 0; i < n * element; i += 8) std::memcpy(&elements[i], &kMarker, 8);
    // The 3 elements follow the length (after alignment padding): replace them, keep the rest.
    std::size_t data_at = at + 4;
    for (double d = 0; std::memcpy(&d, &b[data_at], 8), d != kMarker;) ++data_at;
    std::vector<unsigned char> out(b.begin(), b.begin() + static_cast<long>(data_at));
    std::memcpy(&out[at], &n, 4);
    out.insert(out.end(), elements.begin(), elements.end());
    out.insert(out.end(), b.begin() + static_cast<long>(data_at + old_n * element), b.end());
    b = out;
  } else if (mode == "garbage") {
    for (std::size_t i = 4; i < b.size(); ++i) b[i] = 0xff;
    // The sequence length too: beyond the payload (see huge_sequence).
    if (t.sequence_length_at >= 0) {
      std::memcpy(&b[static_cast<std::size_t>(t.sequence_length_at)], &kHugeLength, 4);
    }
  } else {
    throw std::runtime_error("unknown mode " + mode);
  }
  return b;
}

int raw(const Common& c, const std::vector<std::string>& topics,
        const std::vector<std::string>& modes, int count, double rate_hz, double match_s) {
  nadc::dds::Participant p(c.profile, c.domain, "fault_raw");
  struct Target {
    RawTopic topic;
    fdds::DataWriter* writer;
  };
  std::vector<Target> targets;
  for (const RawTopic& t : rawTopics()) {
    if (std::find(topics.begin(), topics.end(), t.topic) == topics.end()) continue;
    fdds::Topic* ft = p.topic(t.topic, fdds::TypeSupport(new RawType(t.type_name)));
    targets.push_back({t, p.writer(ft, writerProfileOf(t.topic))});
    std::printf("raw: topic=%s type=%s valid_bytes=%zu\n", t.topic.c_str(), t.type_name.c_str(),
                t.valid.size());
  }
  // Every service reading the topic must have matched before the first sample.
  const auto keep = [] { return !g_stop.load(); };
  for (Target& t : targets) {
    nadc::dds::waitForReaders(t.writer, 1,
                              std::chrono::milliseconds(static_cast<int>(match_s * 1e3)), keep);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the other readers
  const auto period = seconds(1.0 / rate_hz);
  long total = 0;
  std::printf("mark start %lld\n", static_cast<long long>(nowNs()));
  for (const std::string& mode : modes) {
    for (Target& t : targets) {
      RawSample s;
      s.bytes = malformed(t.topic, mode);
      if (s.bytes.empty()) continue;
      fdds::PublicationMatchedStatus m;
      t.writer->get_publication_matched_status(m);
      int written = 0;
      auto next = Clock::now();
      for (int i = 0; i < count && !g_stop.load(); ++i) {
        if (t.writer->write(&s)) ++written;
        next += period;
        std::this_thread::sleep_until(next);
      }
      total += written;
      std::printf("raw: topic=%s mode=%s bytes=%zu written=%d matched=%d\n", t.topic.topic.c_str(),
                  mode.c_str(), s.bytes.size(), written, m.current_count);
      std::fflush(stdout);
    }
  }
  // Reliable delivery of the last samples before the writers go.
  for (Target& t : targets)
    t.writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  std::printf("mark end %lld\n", static_cast<long long>(nowNs()));
  std::printf("raw: total_written=%ld\n", total);
  return total > 0 ? kDone : kNothing;
}

// ---------------------------------------------------------------------------------- rogue
template <class Msg>
fdds::DataWriter* writerOf(nadc::dds::Participant& p, const char* name) {
  return p.writer(nadc::dds::topicOf<Msg>(p, name), writerProfileOf(name));
}

int rogue(const Common& c, const std::vector<std::string>& cases, int count, double rate_hz) {
  nadc::dds::Participant p(c.profile, c.domain, "fault_rogue");
  fdds::DataWriter* torque = writerOf<msg::WheelTorque>(p, topic::kWheelTorque);
  fdds::DataWriter* state = writerOf<msg::RobotState>(p, topic::kRobotState);
  fdds::DataWriter* reference = writerOf<msg::Reference>(p, topic::kReference);
  const auto keep = [] { return !g_stop.load(); };
  for (auto* w : {torque, state, reference}) {
    nadc::dds::waitForReaders(w, 1, std::chrono::seconds(10), keep);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const auto period = seconds(1.0 / rate_hz);
  std::printf("mark start %lld\n", static_cast<long long>(nowNs()));
  for (const std::string& what : cases) {
    int written = 0;
    auto next = Clock::now();
    for (int i = 0; i < count && !g_stop.load(); ++i) {
      bool ok = false;
      // k far ahead: if accepted, the plant would take it as the answer of every step.
      const long k = 1000000 + i;
      if (what == "torque_nan" || what == "torque_inf" || what == "torque_huge") {
        msg::WheelTorque w;
        w.robot_id(1);
        w.k(k);
        const double v = what == "torque_nan" ? nan : what == "torque_inf" ? inf : 1e12;
        w.tau_Nm({v, -v});
        w.tau_cmd_Nm({v, -v});
        w.sent_ns(nowNs());
        ok = torque->write(&w);
      } else if (what == "state_huge" || what == "state_nan") {
        msg::RobotState s;
        s.robot_id(1);
        s.k(k);
        s.t_s(static_cast<double>(k) * 0.05);
        const double v = what == "state_nan" ? nan : 1e12;
        s.pose({v, v, 0});
        s.sent_ns(nowNs());
        ok = state->write(&s);
      } else if (what == "reference_nan" || what == "reference_inf") {
        msg::Reference r;
        r.robot_id(1);
        r.k(k);
        msg::ReferencePoint pt;
        const double v = what == "reference_nan" ? nan : inf;
        pt.pose({v, 0, 0});
        pt.v_mps(v);
        r.ref_now(pt);
        r.ref_next(pt);
        ok = reference->write(&r);
      } else {
        throw std::runtime_error("unknown rogue case " + what);
      }
      if (ok) ++written;
      next += period;
      std::this_thread::sleep_until(next);
    }
    std::printf("rogue: case=%s written=%d\n", what.c_str(), written);
    std::fflush(stdout);
  }
  for (auto* w : {torque, state, reference})
    w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  std::printf("mark end %lld\n", static_cast<long long>(nowNs()));
  return kDone;
}

// ---------------------------------------------------------------------------------- flood
int flood(const Common& c, std::uint32_t robot_id, double rate_hz, double duration_s) {
  nadc::dds::Participant p(c.profile, c.domain, "fault_flood");
  fdds::DataWriter* torque = writerOf<msg::WheelTorque>(p, topic::kWheelTorque);
  fdds::DataWriter* state = writerOf<msg::RobotState>(p, topic::kRobotState);
  fdds::DataWriter* reference = writerOf<msg::Reference>(p, topic::kReference);
  const auto keep = [] { return !g_stop.load(); };
  for (auto* w : {torque, state, reference}) {
    nadc::dds::waitForReaders(w, 1, std::chrono::seconds(10), keep);
  }
  const auto period = seconds(1.0 / rate_hz);
  const long n = std::lround(rate_hz * duration_s);  // bounded count
  const auto start = Clock::now();
  const auto end = start + seconds(duration_s + 2.0);  // bounded time
  long written = 0;
  auto next = start;
  std::printf("mark start %lld\n", static_cast<long long>(nowNs()));
  for (long k = 0; k < n && !g_stop.load() && Clock::now() < end; ++k) {
    msg::RobotState s;
    s.robot_id(robot_id);
    s.k(k);
    s.t_s(static_cast<double>(k) * 0.05);
    s.pose({0.1, 0.2, 0.3});
    s.realtime(true);
    s.sent_ns(nowNs());
    msg::Reference r;
    r.robot_id(robot_id);
    r.k(k);
    msg::ReferencePoint pt;
    pt.pose({0.1, 0.2, 0.3});
    pt.v_mps(0.1);
    r.ref_now(pt);
    r.ref_next(pt);
    msg::WheelTorque w;
    w.robot_id(robot_id);
    w.k(k);
    w.sent_ns(nowNs());
    written += reference->write(&r) + state->write(&s) + torque->write(&w);
    next += period;
    std::this_thread::sleep_until(next);
  }
  std::printf("mark end %lld\n", static_cast<long long>(nowNs()));
  std::printf("flood: robot=%u samples_per_topic=%ld written=%ld seconds=%.2f\n", robot_id, n,
              written, std::chrono::duration<double>(Clock::now() - start).count());
  return written > 0 ? kDone : kNothing;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"fault_probe: DDS observer, malformed/rogue/flood writer of the fault tests"};
  Common c;
  cli.add_option("--profile", c.profile, "Fast DDS XML profile file")
      ->required()
      ->check(CLI::ExistingFile);
  cli.add_option("--domain", c.domain, "DDS domain id")->required()->check(CLI::Range(0, 232));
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

  std::uint32_t robot_id = 2;
  double flood_s = 10;
  auto* f = cli.add_subcommand("flood", "valid samples of another robot, bounded");
  f->add_option("--robot-id", robot_id, "robot id of the flood")->check(CLI::Range(2u, 1000u));
  f->add_option("--rate-hz", rate_hz, "samples per second per topic")
      ->check(CLI::Range(1.0, 2000.0));
  f->add_option("--duration-s", flood_s, "seconds")->check(CLI::Range(0.1, 30.0));

  CLI11_PARSE(cli, argc, argv);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    if (*w) return watch(c, duration_s, startup_s, signals);
    if (*r) return raw(c, topics, modes, count, rate_hz, match_s);
    if (*g) return rogue(c, cases, count, rate_hz);
    return flood(c, robot_id, rate_hz, flood_s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fault_probe: %s\n", e.what());
    return 1;
  }
}

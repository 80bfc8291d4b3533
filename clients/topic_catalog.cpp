#include "topic_catalog.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <stdexcept>

namespace nadc::cli {

namespace {

using json = nlohmann::ordered_json;

template <class Array>
json array(const Array& a) {
  json j = json::array();
  for (const auto& v : a) j.push_back(v);
  return j;
}

json point(const msg::ReferencePoint& p) {
  return {{"pose", array(p.pose())}, {"v_mps", p.v_mps()}, {"omega_radps", p.omega_radps()}};
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

/// Shortest round-trip text of a double (CSV cells and human text).
std::string numberText(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string scalarText(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_float()) return numberText(v.get<double>());
  if (v.is_null()) return "nan";  // nlohmann stores non-finite doubles it cannot print as null
  return v.dump();
}

void flattenInto(const json& v, const std::string& name,
                 std::vector<std::pair<std::string, std::string>>& out) {
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it) {
      flattenInto(it.value(), name.empty() ? it.key() : name + "_" + it.key(), out);
    }
  } else if (v.is_array()) {
    const bool scalars =
        std::all_of(v.begin(), v.end(), [](const json& e) { return e.is_primitive(); });
    if (!scalars) {
      out.emplace_back(name, v.dump());
      return;
    }
    for (std::size_t i = 0; i < v.size(); ++i) {
      out.emplace_back(name + "_" + std::to_string(i), scalarText(v[i]));
    }
  } else {
    out.emplace_back(name, scalarText(v));
  }
}

template <class Msg>
class JsonListener : public dds::fdds::DataReaderListener {
 public:
  JsonListener(const TopicInfo& topic, TopicTap::Callback callback)
      : topic_(topic), callback_(std::move(callback)) {}
  void on_data_available(dds::fdds::DataReader* reader) override {
    dds::fdds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const auto& ts = info.source_timestamp;  // RTPS time: seconds since the epoch
      const double source_s = ts.seconds() < 0 ? std::nan("")
                                               : static_cast<double>(ts.seconds()) +
                                                     1e-9 * static_cast<double>(ts.nanosec());
      callback_(topic_, TapSample{sample_.robot_id(), toJson(sample_),
                                  std::chrono::steady_clock::now(), source_s});
    }
  }

 private:
  TopicInfo topic_;
  TopicTap::Callback callback_;
  Msg sample_;
};

template <class Msg>
std::pair<std::unique_ptr<dds::fdds::DataReaderListener>, dds::fdds::DataReader*> makeReader(
    dds::Participant& p, const TopicInfo& t, TopicTap::Callback callback) {
  auto listener = std::make_unique<JsonListener<Msg>>(t, std::move(callback));
  auto* reader = p.reader(dds::topicOf<Msg>(p, t.name), t.reader_profile, listener.get());
  return {std::move(listener), reader};
}

}  // namespace

const std::vector<TopicInfo>& topicCatalog() {
  // Observers read every stream reliably but keep only the newest samples (they never hold
  // up a lockstep writer for long); commands and health with TRANSIENT_LOCAL, so a late
  // reader gets the last ones.
  static const std::vector<TopicInfo> topics{
      {dds::topic::kRobotState, "RobotState", "nadc::msg::RobotState", "realtime_reader"},
      {dds::topic::kReference, "Reference", "nadc::msg::Reference", "realtime_reader"},
      {dds::topic::kWheelTorque, "WheelTorque", "nadc::msg::WheelTorque", "torque_observer_reader",
       "realtime_reader"},
      {dds::topic::kDiagnostics, "EstimatorDiagnostics", "nadc::msg::EstimatorDiagnostics",
       "realtime_reader"},
      {dds::topic::kHealth, "HealthStatus", "nadc::msg::HealthStatus", "command_reader"},
      {dds::topic::kDisturbance, "Disturbance", "nadc::msg::Disturbance", "command_reader"},
      {dds::topic::kPlanRequest, "PlanRequest", "nadc::msg::PlanRequest", "command_reader"},
      {dds::topic::kGateRequest, "GateRequest", "nadc::msg::GateRequest", "command_reader"},
      {dds::topic::kGateStatus, "GateStatus", "nadc::msg::GateStatus", "command_reader"},
  };
  return topics;
}

const TopicInfo& findTopic(const std::string& name_or_type) {
  const std::string wanted = lower(name_or_type);
  for (const TopicInfo& t : topicCatalog()) {
    if (lower(t.name) == wanted || lower(t.short_name) == wanted || lower(t.type_name) == wanted)
      return t;
  }
  std::string known;
  for (const TopicInfo& t : topicCatalog()) known += (known.empty() ? "" : ", ") + t.short_name;
  throw std::invalid_argument("unknown topic '" + name_or_type + "' (known: " + known + ")");
}

json toJson(const msg::RobotState& m) {
  return {{"robot_id", m.robot_id()},
          {"k", m.k()},
          {"t_s", m.t_s()},
          {"pose", array(m.pose())},
          {"nu_radps", array(m.nu_radps())},
          {"true_state", array(m.true_state())},
          {"tau_applied_Nm", array(m.tau_applied_Nm())},
          {"stale_intervals", m.stale_intervals()},
          {"braked_intervals", m.braked_intervals()},
          {"late_commands", m.late_commands()},
          {"disturbances_applied", m.disturbances_applied()},
          {"realtime", m.realtime()},
          {"sent_ns", m.sent_ns()}};
}

json toJson(const msg::Reference& m) {
  return {{"robot_id", m.robot_id()},
          {"k", m.k()},
          {"ref_now", point(m.ref_now())},
          {"ref_next", point(m.ref_next())},
          {"plan_id", m.plan_id()}};
}

json toJson(const msg::WheelTorque& m) {
  return {{"robot_id", m.robot_id()},           {"k", m.k()},
          {"tau_Nm", array(m.tau_Nm())},        {"tau_cmd_Nm", array(m.tau_cmd_Nm())},
          {"state_sent_ns", m.state_sent_ns()}, {"sent_ns", m.sent_ns()}};
}

json toJson(const msg::EstimatorDiagnostics& m) {
  return {{"robot_id", m.robot_id()},
          {"k", m.k()},
          {"innovation_Nm", array(m.innovation_Nm())},
          {"nis", m.nis()},
          {"p_trace", m.p_trace()},
          {"p_diag_mean", m.p_diag_mean()},
          {"f_hat_Nm", array(m.f_hat_Nm())},
          {"g1", m.g1()},
          {"g2", m.g2()},
          {"tracking_error", array(m.tracking_error())},
          {"nu_c_now_radps", array(m.nu_c_now_radps())},
          {"nu_c_next_radps", array(m.nu_c_next_radps())},
          {"tau_cmd_Nm", array(m.tau_cmd_Nm())},
          {"tau_Nm", array(m.tau_Nm())},
          {"kalman_result", m.kalman_result()},
          {"step_status", m.step_status()},
          {"saturated", m.saturated()},
          {"rejected_inputs", m.rejected_inputs()},
          {"dropped_samples", m.dropped_samples()},
          {"missing_reference", m.missing_reference()},
          {"p_diag", array(m.p_diag())}};
}

json toJson(const msg::HealthStatus& m) {
  static const char* levels[] = {"OK", "DEGRADED", "FAULT"};
  json reasons = json::array();
  for (const auto& r : m.reasons()) reasons.push_back({{"code", r.code()}, {"detail", r.detail()}});
  const auto level = static_cast<std::size_t>(m.level());
  return {{"robot_id", m.robot_id()},
          {"service", m.service()},
          {"k", m.k()},
          {"level", level < 3 ? levels[level] : "?"},
          {"reasons", reasons},
          {"samples_seen", m.samples_seen()},
          {"deadline_missed", m.deadline_missed()},
          {"liveliness_lost", m.liveliness_lost()},
          {"stale_intervals", m.stale_intervals()},
          {"dropped_samples", m.dropped_samples()}};
}

json toJson(const msg::Disturbance& m) {
  return {{"robot_id", m.robot_id()},
          {"kind", m.kind() == msg::DISTURBANCE_PAYLOAD ? "payload" : "friction_fault"},
          {"payload_mass_kg", m.payload_mass_kg()},
          {"payload_offset_m", m.payload_offset_m()},
          {"wheel", m.wheel() == 0 ? "right" : "left"},
          {"friction_factor", m.friction_factor()},
          {"now", m.now()},
          {"time_s", m.time_s()},
          {"request_id", m.request_id()}};
}

json toJson(const msg::PlanRequest& m) {
  static const char* kinds[] = {"figure8", "circle", "line", "waypoints"};
  json points = json::array();
  for (const auto& w : m.waypoints()) points.push_back({w.x_m(), w.y_m()});
  const auto kind = static_cast<std::size_t>(m.kind());
  return {{"robot_id", m.robot_id()},
          {"plan_id", m.plan_id()},
          {"kind", kind < 4 ? kinds[kind] : "?"},
          {"speed_mps", m.speed_mps()},
          {"accel_mps2", m.accel_mps2()},
          {"amplitude_x_m", m.amplitude_x_m()},
          {"amplitude_y_m", m.amplitude_y_m()},
          {"radius_m", m.radius_m()},
          {"heading_rad", m.heading_rad()},
          {"origin_x_m", m.origin_x_m()},
          {"origin_y_m", m.origin_y_m()},
          {"waypoints", points}};
}

json toJson(const msg::GateRequest& m) {
  return {{"robot_id", m.robot_id()},
          {"action", m.action() == msg::GATE_REQUEST_ESTOP   ? "estop"
                     : m.action() == msg::GATE_REQUEST_CLEAR ? "clear"
                                                             : "?"},
          {"request_id", m.request_id()},
          {"reason", m.reason().to_string()}};
}

json toJson(const msg::GateStatus& m) {
  static const char* levels[] = {"nominal", "degraded", "stop", "estop"};
  const auto level = static_cast<std::size_t>(m.level());
  return {{"robot_id", m.robot_id()},
          {"k", m.k()},
          {"t_s", m.t_s()},
          {"level", level < 4 ? levels[level] : "?"},
          {"level_reasons", m.level_reasons()},
          {"estops", m.estops()},
          {"estop_clears", m.estop_clears()},
          {"braked_intervals", m.braked_intervals()},
          {"last_request_id", m.last_request_id()},
          {"last_request_done", m.last_request_done()}};
}

std::vector<std::pair<std::string, std::string>> flatten(const json& sample) {
  std::vector<std::pair<std::string, std::string>> out;
  flattenInto(sample, "", out);
  return out;
}

std::string csvCell(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string q = "\"";
  for (char c : text) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string humanText(const json& sample) {
  std::string out;
  for (auto it = sample.begin(); it != sample.end(); ++it) {
    out += it.key() + ": ";
    if (it.value().is_primitive()) {
      out += scalarText(it.value());
    } else if (it.value().is_array() &&
               std::all_of(it.value().begin(), it.value().end(),
                           [](const json& e) { return e.is_primitive(); })) {
      out += "[";
      for (std::size_t i = 0; i < it.value().size(); ++i)
        out += (i ? ", " : "") + scalarText(it.value()[i]);
      out += "]";
    } else {
      out += it.value().dump();
    }
    out += '\n';
  }
  return out;
}

bool isLiveSample(double source_s, double opened_s) {
  return !(source_s < opened_s);  // NaN (no source timestamp): nothing tells; count it
}

TopicTap::TopicTap(dds::Participant& participant, const TopicInfo& topic, Callback callback)
    : topic_(topic) {
  const auto make = [&](const TopicInfo& t)
      -> std::pair<std::unique_ptr<dds::fdds::DataReaderListener>, dds::fdds::DataReader*> {
    if (t.short_name == "RobotState") return makeReader<msg::RobotState>(participant, t, callback);
    if (t.short_name == "Reference") return makeReader<msg::Reference>(participant, t, callback);
    if (t.short_name == "WheelTorque")
      return makeReader<msg::WheelTorque>(participant, t, callback);
    if (t.short_name == "EstimatorDiagnostics")
      return makeReader<msg::EstimatorDiagnostics>(participant, t, callback);
    if (t.short_name == "HealthStatus")
      return makeReader<msg::HealthStatus>(participant, t, callback);
    if (t.short_name == "Disturbance")
      return makeReader<msg::Disturbance>(participant, t, callback);
    if (t.short_name == "PlanRequest")
      return makeReader<msg::PlanRequest>(participant, t, callback);
    if (t.short_name == "GateRequest")
      return makeReader<msg::GateRequest>(participant, t, callback);
    if (t.short_name == "GateStatus") return makeReader<msg::GateStatus>(participant, t, callback);
    throw std::invalid_argument("no reader for topic " + t.name);
  };
  std::vector<TopicInfo> readers{topic};
  if (!topic.second_reader_profile.empty()) {
    readers.push_back(topic);
    readers.back().reader_profile = topic.second_reader_profile;
  }
  for (const TopicInfo& t : readers) {
    auto made = make(t);
    listeners_.push_back(std::move(made.first));
    readers_.push_back(made.second);
  }
}

// The participant owns the reader and must be destroyed first (it deletes the reader, which
// stops the callbacks into the listener held here).
TopicTap::~TopicTap() = default;

int TopicTap::matchedWriters() const {
  int matched = 0;
  for (dds::fdds::DataReader* reader : readers_) {
    dds::fdds::SubscriptionMatchedStatus s;
    reader->get_subscription_matched_status(s);
    matched += s.current_count;
  }
  return matched;
}

}  // namespace nadc::cli

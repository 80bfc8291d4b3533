#pragma once
// The topics of nadc as the client commands see them: name, type, a JSON view of every sample,
// CSV flattening, and a type-erased "tap" (a reader whose samples arrive as JSON) so `echo`,
// `hz` and `record` handle every topic with the same code.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "nadc/dds/participant.hpp"
#include "nadc/dds/types.hpp"

namespace nadc::cli {

struct TopicInfo {
  std::string name;            ///< DDS topic name, e.g. "nadc/RobotState"
  std::string short_name;      ///< type's short name, e.g. "RobotState"
  std::string type_name;       ///< registered type, e.g. "nadc::msg::RobotState"
  std::string reader_profile;  ///< QoS profile of an observer's reader
  /// A second observer reader's profile (empty: none). WheelTorque is EXCLUSIVE in realtime
  /// and SHARED in lockstep (docs/TOPICS.md), and a reader matches only writers of its own
  /// kind: an observer, which does not know the mode, reads with one of each.
  std::string second_reader_profile{};
};

const std::vector<TopicInfo>& topicCatalog();
/// The topic named `name_or_type` (topic name, short type name, case-insensitive);
/// throws std::invalid_argument "unknown topic 'X' (known: …)".
const TopicInfo& findTopic(const std::string& name_or_type);

nlohmann::ordered_json toJson(const msg::RobotState& m);
nlohmann::ordered_json toJson(const msg::Reference& m);
nlohmann::ordered_json toJson(const msg::WheelTorque& m);
nlohmann::ordered_json toJson(const msg::EstimatorDiagnostics& m);
nlohmann::ordered_json toJson(const msg::HealthStatus& m);
nlohmann::ordered_json toJson(const msg::Disturbance& m);
nlohmann::ordered_json toJson(const msg::PlanRequest& m);
nlohmann::ordered_json toJson(const msg::GateRequest& m);
nlohmann::ordered_json toJson(const msg::GateStatus& m);

/// CSV columns of a JSON sample: nested objects and number arrays become name_sub, name_0 …;
/// arrays of objects become one JSON text cell.
std::vector<std::pair<std::string, std::string>> flatten(const nlohmann::ordered_json& sample);
/// A CSV cell (quoted when it holds a comma, a quote or a newline).
std::string csvCell(const std::string& text);
/// Human-readable "key: value" lines of a sample.
std::string humanText(const nlohmann::ordered_json& sample);

/// One received sample.
struct TapSample {
  std::uint32_t robot_id{0};
  nlohmann::ordered_json value;
  std::chrono::steady_clock::time_point received;
  /// The writer's source timestamp [s since the epoch, system clock]; NaN when it has none.
  /// A durable writer's history sent to a new reader carries the time it was first written.
  double source_s{0};
};

/// `nadc hz`: whether a sample written at source_s [s since the epoch] is live for a reader
/// opened at opened_s, not history of a durable writer (a sample without a timestamp is live).
bool isLiveSample(double source_s, double opened_s);

/// A reader of one topic whose samples are handed, as JSON, to a callback (from a DDS thread).
class TopicTap {
 public:
  using Callback = std::function<void(const TopicInfo&, TapSample&&)>;
  TopicTap(dds::Participant& participant, const TopicInfo& topic, Callback callback);
  ~TopicTap();
  TopicTap(const TopicTap&) = delete;
  TopicTap& operator=(const TopicTap&) = delete;
  const TopicInfo& topic() const { return topic_; }
  int matchedWriters() const;

 private:
  TopicInfo topic_;
  std::vector<std::unique_ptr<dds::fdds::DataReaderListener>> listeners_;
  std::vector<dds::fdds::DataReader*> readers_;
};

}  // namespace nadc::cli

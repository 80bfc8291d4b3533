// nadc-test-probe raw (probe.hpp): registers a raw-bytes type under each real type name and
// publishes malformed payloads (bad encapsulation, truncated, header only, all 0xff, a
// sequence length far beyond the payload, a sequence past its IDL bound) on the real topics;
// prints "raw: topic=... mode=... written=... matched=..." and "mark start|end NS".
#include <fastcdr/Cdr.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <functional>
#include <stdexcept>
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
namespace rtps = eprosima::fastrtps::rtps;
namespace msg = nadc::msg;
namespace topic = nadc::dds::topic;

/// Whatever bytes it is given, under a real type name: a payload the real type cannot read.
struct RawSample {
  std::vector<unsigned char> bytes;  ///< the whole payload, encapsulation header included
  std::uint32_t robot_id{1};
};

class RawType : public fdds::TopicDataType {
 public:
  static constexpr std::uint32_t kMaxBytes = 16384;
  RawType(const std::string& name, bool keyed) {
    setName(name.c_str());
    m_typeSize = kMaxBytes + 4;
    m_isGetKeyDefined = keyed;  // as the real type (the batches have no key): the kinds must match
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
  bool keyed{true};                  ///< false: a lockstep batch (its samples' count at 4)
};

/// The lockstep batch of `sample` alone, on `topic` (a batch or log topic): its sample count is
/// the first field, right after the encapsulation header.
template <class BatchPubSubType, class Batch, class Msg>
RawTopic batchOf(const std::string& topic, const Msg& sample) {
  Batch b;
  b.samples({sample});
  return {topic, BatchPubSubType().getName(), serialized<BatchPubSubType>(b), 4, false};
}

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
  {
    msg::RobotState s;
    s.robot_id(1);
    s.k(5);
    using nadc::dds::batchTopicName;
    using nadc::dds::logTopicName;
    all.push_back(batchOf<msg::RobotStateBatchPubSubType, msg::RobotStateBatch>(
        batchTopicName(topic::kRobotState), s));
    all.push_back(batchOf<msg::RobotStateBatchPubSubType, msg::RobotStateBatch>(
        logTopicName(topic::kRobotState), s));
    msg::WheelTorque w;
    w.robot_id(1);
    w.k(5);
    all.push_back(batchOf<msg::WheelTorqueBatchPubSubType, msg::WheelTorqueBatch>(
        batchTopicName(topic::kWheelTorque), w));
    msg::Reference r;
    r.robot_id(1);
    r.k(5);
    all.push_back(batchOf<msg::ReferenceBatchPubSubType, msg::ReferenceBatch>(
        batchTopicName(topic::kReference), r));
    msg::EstimatorDiagnostics d;
    d.robot_id(1);
    d.k(5);
    all.push_back(batchOf<msg::EstimatorDiagnosticsBatchPubSubType, msg::EstimatorDiagnosticsBatch>(
        logTopicName(topic::kDiagnostics), d));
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
    // there the elements (kMarker m) would make a real, absurd plan if it were accepted. Not on
    // a batch: one past its bound is past this type's kMaxBytes (tests/unit: the bound).
    if (t.sequence_length_at < 0 || t.topic == topic::kPlanRequest || !t.keyed) return {};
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

}  // namespace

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
    fdds::Topic* ft = p.topic(t.topic, fdds::TypeSupport(new RawType(t.type_name, t.keyed)));
    targets.push_back({t, testWriter(c, p, ft)});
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

}  // namespace nadc::probe

#include "nadc/dds/shard_filter.hpp"

#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <string>
#include <vector>

#include "nadc/dds/participant.hpp"

namespace nadc::dds {

namespace fdds = eprosima::fastdds::dds;
using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;

std::optional<std::uint32_t> serializedRobotId(const std::uint8_t* data, std::uint32_t length) {
  // Encapsulation (RTPS 10.5): 0x0000 CDR big-endian, 0x0001 CDR little-endian.
  if (data == nullptr || length < 8 || data[0] != 0 || data[1] > 1) return std::nullopt;
  const std::uint8_t* p = data + 4;
  if (data[1] == 1) {
    return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
           static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
  }
  return static_cast<std::uint32_t>(p[3]) | static_cast<std::uint32_t>(p[2]) << 8 |
         static_cast<std::uint32_t>(p[1]) << 16 | static_cast<std::uint32_t>(p[0]) << 24;
}

namespace {

// Fast DDS 2.9's IContentFilter and IContentFilterFactory have no virtual destructor: a filter
// is deleted as a ShardFilter (delete_content_filter), the factory is never deleted.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnon-virtual-dtor"
class ShardFilter final : public fdds::IContentFilter {
 public:
  explicit ShardFilter(Shard shard) : shard_(shard) {}
  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo&,
                const GUID_t&) const override {
    const auto id = serializedRobotId(payload.data, payload.length);
    return id && shard_.owns(*id);
  }

 private:
  Shard shard_;
};

// Expression "robot_id mod %0 = %1", parameters N and I.
class ShardFilterFactory final : public fdds::IContentFilterFactory {
 public:
  ReturnCode_t create_content_filter(const char*, const char*, const fdds::TopicDataType*,
                                     const char*, const ParameterSeq& parameters,
                                     fdds::IContentFilter*& filter) override {
    if (parameters.length() != 2) return ReturnCode_t::RETCODE_BAD_PARAMETER;
    std::string why;
    const auto shard =
        parseShard(std::string(parameters[1]) + "/" + std::string(parameters[0]), why);
    if (!shard) return ReturnCode_t::RETCODE_BAD_PARAMETER;
    delete static_cast<ShardFilter*>(filter);  // an update replaces the previous instance
    filter = new ShardFilter(*shard);
    return ReturnCode_t::RETCODE_OK;
  }
  ReturnCode_t delete_content_filter(const char*, fdds::IContentFilter* filter) override {
    delete static_cast<ShardFilter*>(filter);
    return ReturnCode_t::RETCODE_OK;
  }
};
#pragma GCC diagnostic pop

}  // namespace

void registerShardFilter(fdds::DomainParticipant* participant) {
  static ShardFilterFactory factory;  // outlives every participant
  if (participant->register_content_filter_factory(kShardFilterClass, &factory) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError(std::string("cannot register the content filter class ") + kShardFilterClass);
  }
}

fdds::ContentFilteredTopic* shardTopic(fdds::DomainParticipant* participant, fdds::Topic* topic,
                                       const Shard& shard) {
  const std::string name = topic->get_name() + "/shard_" + std::to_string(shard.index) + "_of_" +
                           std::to_string(shard.count);
  if (auto* existing =
          dynamic_cast<fdds::ContentFilteredTopic*>(participant->lookup_topicdescription(name))) {
    return existing;
  }
  const std::vector<std::string> parameters{std::to_string(shard.count),
                                            std::to_string(shard.index)};
  fdds::ContentFilteredTopic* filtered = participant->create_contentfilteredtopic(
      name, topic, "robot_id mod %0 = %1", parameters, kShardFilterClass);
  if (filtered == nullptr) throw DdsError("cannot create the content-filtered topic " + name);
  return filtered;
}

}  // namespace nadc::dds

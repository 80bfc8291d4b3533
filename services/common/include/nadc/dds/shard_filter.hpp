#pragma once
// The content filter of a controller shard (robot_set.hpp Shard): a reader of shard I of N
// takes only samples with robot_id mod N = I. Every nadc participant registers the filter
// class, so a writer evaluates its readers' filters before it sends (Fast DDS writer-side
// filtering): the other shards' samples are not even delivered. The filter reads robot_id
// from the serialized sample: every nadc type is @final with `@key unsigned long robot_id`
// first (tests/checks/idl_extensibility.py), so it is the 4 bytes after the encapsulation.
#include <cstdint>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/topic/IContentFilterFactory.hpp>
#include <optional>

#include "nadc/scenario/robot_set.hpp"

namespace nadc::dds {

inline constexpr const char* kShardFilterClass = "NADC_SHARD";

/// robot_id of a serialized nadc sample (CDR, either endianness); nullopt when too short or
/// of an unknown encapsulation.
std::optional<std::uint32_t> serializedRobotId(const std::uint8_t* data, std::uint32_t length);

/// Registers the shard filter class with `participant` (once per participant).
void registerShardFilter(eprosima::fastdds::dds::DomainParticipant* participant);

/// A content-filtered topic of `topic` for `shard` (created once per name).
eprosima::fastdds::dds::ContentFilteredTopic* shardTopic(
    eprosima::fastdds::dds::DomainParticipant* participant, eprosima::fastdds::dds::Topic* topic,
    const Shard& shard);

}  // namespace nadc::dds

#pragma once
// A DDS writer's identity as the services log and compare it: its GUID (the participant's
// 12-byte prefix, then the 4-byte entity id), from a sample's publication handle or from the
// writer itself. The two agree: Fast DDS's instance handle of a writer is its GUID.
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <string>

#include "nadc/health/health_rules.hpp"

namespace nadc::dds {

using WriterId = OwnerChanges::WriterId;

/// The writer of a sample (SampleInfo::publication_handle).
WriterId writerId(const eprosima::fastdds::dds::InstanceHandle_t& publication);
/// A writer of this process.
WriterId writerId(const eprosima::fastdds::dds::DataWriter& writer);
/// Whether two writers belong to one participant (the same GUID prefix): one process's.
bool sameParticipant(const WriterId& a, const WriterId& b);
/// The GUID in hex, prefix then entity id (32 digits), as the logs print it.
std::string writerName(const WriterId& id);

}  // namespace nadc::dds

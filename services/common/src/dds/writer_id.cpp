#include "nadc/dds/writer_id.hpp"

#include <algorithm>
#include <cstdio>

namespace nadc::dds {

WriterId writerId(const eprosima::fastdds::dds::InstanceHandle_t& publication) {
  WriterId id{};
  for (std::size_t i = 0; i < id.size(); ++i) id[i] = publication.value[i];
  return id;
}

WriterId writerId(const eprosima::fastdds::dds::DataWriter& writer) {
  const eprosima::fastrtps::rtps::GUID_t& guid = writer.guid();
  WriterId id{};
  const auto prefix_end =
      std::copy(std::begin(guid.guidPrefix.value), std::end(guid.guidPrefix.value), id.begin());
  std::copy(std::begin(guid.entityId.value), std::end(guid.entityId.value), prefix_end);
  return id;
}

bool sameParticipant(const WriterId& a, const WriterId& b) {
  constexpr std::size_t kPrefixBytes = 12;
  return std::equal(a.begin(), a.begin() + kPrefixBytes, b.begin());
}

std::string writerName(const WriterId& id) {
  std::string text;
  char byte[3];
  for (const std::uint8_t b : id) {
    std::snprintf(byte, sizeof byte, "%02x", b);
    text += byte;
  }
  return text;
}

}  // namespace nadc::dds
